"""``python -m nao_cpg.evolve``: ``nao-cpg evolve`` from Python, its generations evaluated on
this machine's threads or, with ``--ray ADDRESS``, as Ray tasks on a cluster.

The options are the command's own (parsed by the command's parser: ``--help`` lists them), the
output folder is the command's (best.json, history.csv, fitness.png/.svg, checkpoint.json,
evolve.json) and so is the result: the same seed gives the same bits wherever the walks run,
since each walk is a pure function of its genes. ``--resume DIR`` continues a run whose driver
was killed; a Ray worker that dies mid-walk has its task retried by Ray, with no change to the
result. ``--ray-chunk N`` sends N genomes per task (default 1).
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable, Sequence

from . import _nao_cpg, _ray
from ._nao_cpg import EvolveFitness, EvolveJob

Evaluator = Callable[[list[list[float]]], list[float]]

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
    return _ray.mapper(address, retries, chunk, (job.settings, job.urdf), _evaluate_chunk)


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
            print(f"generation {generation}: {len(candidates)} walks in {took:.2f} s",
                  file=sys.stderr, flush=True)
    job.finish()


def _run(own: argparse.Namespace, rest: list[str]) -> None:
    job = EvolveJob(rest)
    if own.ray is None:
        run(job, job.evaluate, quiet=job.quiet)
    else:
        with _ray.stdout_to_stderr():
            run(job, ray_evaluator(job, own.ray, own.ray_chunk, own.ray_retries), quiet=job.quiet)


def main(argv: Sequence[str] | None = None) -> int:
    """The command line; returns the exit status (2 for bad options or a failed run)."""
    return _ray.command("evolve", argv, _nao_cpg.evolve_help, _run)


if __name__ == "__main__":
    # Run as the package's module, not as __main__, so that Ray pickles the task by reference
    # to nao_cpg.evolve (importable on every worker) rather than by value.
    from nao_cpg.evolve import main as package_main

    sys.exit(package_main())
