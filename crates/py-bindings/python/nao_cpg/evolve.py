"""``python -m nao_cpg.evolve``: ``nao-cpg evolve`` from Python, its generations evaluated on
this machine's threads or, with ``--ray ADDRESS``, as Ray tasks on a cluster.

The options are the command's own (parsed by the command's parser: ``--help`` lists them), the
output folder is the command's (best.json, history.csv, fitness.png/.svg, checkpoint.json,
evolve.json) and so is the result: the same seed gives the same bits wherever the walks run,
since each walk is a pure function of its genes. ``--resume DIR`` continues a run whose driver
was killed; a Ray worker that dies mid-walk has its task retried by Ray, with no change to the
result.

Options of this module, before or among the command's:

``--ray ADDRESS``
    Evaluate on the Ray cluster at ADDRESS (``auto``: the one this machine belongs to, or
    ``RAY_ADDRESS``; ``local``: start one on this machine). Without it: this process's threads.
``--ray-chunk N``
    Genomes per Ray task (default 1: the best balance when a walk takes 0.1-0.5 s).
``--ray-retries N``
    How often Ray retries a task whose worker died (default 3).
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable, Sequence
from typing import Any

from . import _nao_cpg
from ._nao_cpg import EvolveFitness, EvolveJob

Evaluator = Callable[[list[list[float]]], list[float]]

_USAGE = """usage: python -m nao_cpg.evolve [--ray ADDRESS] [--ray-chunk N] [--ray-retries N]
                                 [nao-cpg evolve options]

Options of this module:
  --ray ADDRESS      evaluate as Ray tasks on the cluster at ADDRESS ('auto': the one this
                     machine belongs to or RAY_ADDRESS; 'local': start one here); default:
                     this process's threads
  --ray-chunk N      genomes per Ray task (default 1)
  --ray-retries N    retries of a task whose worker died (default 3)

The options of nao-cpg evolve:
"""


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(add_help=False, allow_abbrev=False)
    p.add_argument("--ray", metavar="ADDRESS")
    p.add_argument("--ray-chunk", type=int, default=1, metavar="N")
    p.add_argument("--ray-retries", type=int, default=3, metavar="N")
    return p


# The fitness each worker process evaluates, built once per (settings, URDF).
_FITNESS: dict[tuple[str, str | None], EvolveFitness] = {}


def _evaluate_chunk(spec: tuple[str, str | None], genes: list[list[float]]) -> list[float]:
    """A Ray task: the fitness of `genes` under the run's settings, in this worker process."""
    fitness = _FITNESS.get(spec)
    if fitness is None:
        _FITNESS.clear()
        fitness = _FITNESS[spec] = EvolveFitness(spec[0], spec[1])
    return fitness.evaluate(genes, threads=1)


def ray_evaluator(job: EvolveJob, address: str, chunk: int = 1, retries: int = 3) -> Evaluator:
    """An evaluator that spreads each generation over the Ray cluster at `address`, `chunk`
    genomes per task, each task retried `retries` times if its worker dies."""
    import ray  # imported here: Ray is needed only with --ray

    if not ray.is_initialized():
        if address == "local":
            ray.init(include_dashboard=False, log_to_driver=False)
        else:
            ray.init(address=address, log_to_driver=False)
    spec = ray.put((job.settings, job.urdf))
    # A Python exception in a walk is the run's error, not a crash to retry.
    task: Any = ray.remote(num_cpus=1, max_retries=retries, retry_exceptions=False)(
        _evaluate_chunk
    )

    def evaluate(genes: list[list[float]]) -> list[float]:
        refs = [task.remote(spec, genes[i : i + chunk]) for i in range(0, len(genes), chunk)]
        return [v for part in ray.get(refs) for v in part]

    return evaluate


def run(job: EvolveJob, evaluate: Evaluator, *, quiet: bool = True) -> None:
    """Runs `job` to its end, each generation's genomes evaluated by `evaluate`, then writes
    its outputs (``job.finish()``)."""
    while (ask := job.ask()) is not None:
        generation, candidates = ask
        started = time.perf_counter()
        values = evaluate([genes for _, genes, _ in candidates]) if candidates else []
        job.tell(generation, values)
        if not quiet:
            took = time.perf_counter() - started
            print(
                f"generation {generation}: {len(candidates)} walks in {took:.2f} s",
                file=sys.stderr,
                flush=True,
            )
    job.finish()


def main(argv: Sequence[str] | None = None) -> int:
    """The command line; returns the exit status (2 for bad options or a failed run)."""
    args = list(sys.argv[1:] if argv is None else argv)
    if "-h" in args or "--help" in args:
        print(_USAGE + _nao_cpg.evolve_help())
        return 0
    own, rest = _parser().parse_known_args(args)
    if own.ray_chunk < 1 or own.ray_retries < 0:
        print("error: --ray-chunk must be at least 1 and --ray-retries at least 0", file=sys.stderr)
        return 2
    try:
        job = EvolveJob(rest)
        if own.ray is None:
            threads = _threads(rest)
            evaluate: Evaluator = lambda genes: job.evaluate(genes, threads=threads)  # noqa: E731
        else:
            evaluate = ray_evaluator(job, own.ray, own.ray_chunk, own.ray_retries)
        run(job, evaluate, quiet="--quiet" in rest)
    except (ValueError, _nao_cpg.NaoCpgError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


def _threads(rest: list[str]) -> int | None:
    """The command's --threads, for the in-process evaluation."""
    p = argparse.ArgumentParser(add_help=False, allow_abbrev=False)
    p.add_argument("--threads", type=int)
    threads: int | None = p.parse_known_args(rest)[0].threads
    return threads


if __name__ == "__main__":
    # Run as the package's module, not as __main__, so that Ray pickles the task by reference
    # to nao_cpg.evolve (importable on every worker) rather than by value.
    from nao_cpg.evolve import main as package_main

    sys.exit(package_main())
