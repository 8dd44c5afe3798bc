"""``python -m nao_cpg.evolve``: ``nao-cpg evolve`` from Python, its generations evaluated on
this machine's threads or, with ``--ray ADDRESS``, as Ray tasks on a cluster.

The options are the command's own (parsed by the command's parser: ``--help`` lists them), the
output folder is the command's (best.json, history.csv, fitness.png/.svg, checkpoint.json,
evolve.json) and so is the result: the same seed gives the same bits wherever the walks run,
since each walk is a pure function of its genes. ``--resume DIR`` continues a run whose driver
was killed; a Ray worker that dies mid-walk has its task retried by Ray, with no change to the
result. ``--ray-chunk N`` sends N genomes per task (default 1).

``--transfer N`` adds the transferability check (:mod:`nao_cpg.transfer`): each generation's
best N walks are walked again in MuJoCo, and each keeps the lower of the two engines' scores.
The MuJoCo walks run in worker processes here, or as Ray tasks with ``--ray``; the run's
folder keeps the check's settings (transfer.json, which ``--resume`` reads) and each MuJoCo
walk's scores (transfer.csv). ``--transfer-kept`` (with ``--keep-pushes``) applies the check
to what the search keeps instead: a genome that held its pushed walks is walked in MuJoCo and
judged by the search's keep rule (:mod:`nao_cpg.transfer`; with ``--transfer N`` too, both
checks run); ``--transfer-runs R`` widens that verdict to the nominal walk and R - 1 pushed runs.

As the command's, the search is ``--preset walks`` unless another is named (``--preset paper``:
the paper's, Rapier's alone) or the run has its own settings (``--spec``, ``--resume``): the
options it stands for, the MuJoCo check's included, come before the typed ones, which override
them.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import itertools
import multiprocessing
import os
import sys
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import ExitStack, contextmanager
from pathlib import Path
from typing import Any

from . import _nao_cpg, _ray, mujoco_nao, transfer
from ._nao_cpg import EvolveFitness, EvolveJob
from .transfer import TransferCheck, TransferSettings

# Evaluates genomes: their fitness, or with keep=True their keep scores (--keep-pushes).
Evaluator = Callable[[list[list[float]], bool], list[float]]

# The fitness each worker process evaluates, built once per (settings, URDF).
_FITNESS: dict[tuple[str, str | None], EvolveFitness] = {}


def _fitness(spec: tuple[str, str | None]) -> EvolveFitness:
    fitness = _FITNESS.get(spec)
    if fitness is None:
        _FITNESS.clear()
        fitness = _FITNESS[spec] = EvolveFitness(spec[0], spec[1])
    return fitness


def _evaluate_chunk(spec: tuple[str, str | None], genes: list[list[float]]) -> list[float]:
    """A Ray task: the fitness of `genes` under the run's settings, in this worker process."""
    return _fitness(spec).evaluate(genes, threads=1)


def _keep_chunk(spec: tuple[str, str | None], genes: list[list[float]]) -> list[float]:
    """A Ray task: the keep scores of `genes` (their pushed walks, for --keep-pushes)."""
    return _fitness(spec).evaluate(genes, threads=1, keep=True)


def ray_evaluator(job: EvolveJob, address: str, chunk: int = 1, retries: int = 3) -> Evaluator:
    """An evaluator that spreads each generation over the Ray cluster at `address`, `chunk`
    genomes per task, each task retried `retries` times if its worker dies."""
    spec = (job.settings, job.urdf)
    fitness = _ray.mapper(address, retries, chunk, spec, _evaluate_chunk)
    keep = _ray.mapper(address, retries, chunk, spec, _keep_chunk)
    return lambda genes, kept: (keep if kept else fitness)(genes)


def local_evaluator(job: EvolveJob) -> Evaluator:
    """An evaluator on this process's threads (the job's ``--threads``)."""
    return lambda genes, keep: job.evaluate(genes, keep=keep)


def run(job: EvolveJob, evaluate: Evaluator, *, quiet: bool = True,
        check: TransferCheck | None = None) -> None:
    """Runs `job` to its end, each generation's genomes evaluated by `evaluate` (and their
    best by `check`, if given), then writes its outputs (``job.finish()``)."""
    while (ask := job.ask()) is not None:
        generation, candidates = ask
        keep = job.keep_asked
        started = time.perf_counter()
        genes = [g for _, g, _ in candidates]
        values = evaluate(genes, keep) if candidates else []
        before = check.checked if check is not None else 0
        if check is not None and keep and check.settings.kept:
            values = check.adjust_kept(generation, genes, values)
        elif check is not None and not keep and check.settings.best > 0:
            values = check.adjust(generation, genes, values)
        job.tell(generation, values)
        if not quiet:
            took = time.perf_counter() - started
            what = "keep checks" if keep else "walks"
            also = f" and {check.checked - before} in MuJoCo" if check is not None else ""
            print(f"generation {generation}: {len(candidates)} {what}{also} in {took:.2f} s",
                  file=sys.stderr, flush=True)
    job.finish()


def _add_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--transfer", type=int, metavar="N")
    p.add_argument("--transfer-kept", action="store_true")
    p.add_argument("--transfer-contact", choices=mujoco_nao.CONTACTS, metavar="CONTACT")
    p.add_argument("--transfer-runs", type=int, metavar="R")


OPTIONS = _ray.Options(
    add=_add_options,
    usage="[--transfer N] [--transfer-kept] [--transfer-runs R] [--transfer-contact CONTACT]",
    help="""  --transfer N       walk each generation's best N again in MuJoCo, each keeping the
                     lower of the two engines' eq. 6 scores (nao_cpg.transfer); default: off
  --transfer-kept    with --keep-pushes: walk each genome that held its pushed walks again in
                     MuJoCo and keep it only if MuJoCo agrees (by the keep rule: the lower
                     score, or with --keep-by falls or steps the cross-check's verdict);
                     default: off
  --transfer-runs R  with --transfer-kept and --keep-by falls or steps: judge the kept over
                     MuJoCo's nominal walk and pushed runs 1 to R-1 (at most --keep-pushes),
                     as the cross-check does: the nominal walk stands, at most one run falls,
                     the median distance is 60% of Rapier's; default 1 (the nominal walk)
  --transfer-contact MuJoCo's contact for it: soft, stiff or rigid (default rigid)
""",
)


def transfer_settings(own: argparse.Namespace, resumed: bool, out: Path
                      ) -> TransferSettings | None:
    """The run's check: the options' for a new run, the folder's for a resumed one."""
    if resumed:
        if (own.transfer is not None or own.transfer_contact is not None or own.transfer_kept
                or own.transfer_runs is not None):
            raise ValueError("--resume continues the run's own transfer check (its"
                             " transfer.json); --transfer, --transfer-kept, --transfer-runs"
                             " and --transfer-contact are refused")
        return TransferSettings.read(out)
    if own.transfer is None and not own.transfer_kept:
        if own.transfer_contact is not None:
            raise ValueError("--transfer-contact needs --transfer N or --transfer-kept")
        if own.transfer_runs is not None:
            raise ValueError("--transfer-runs judges what the search keeps: it needs"
                             " --transfer-kept")
        return None
    return TransferSettings(best=0 if own.transfer is None else own.transfer,
                            contact=own.transfer_contact or "rigid", kept=own.transfer_kept,
                            runs=1 if own.transfer_runs is None else own.transfer_runs)


def _exit_with_parent(parent: int) -> None:
    """A MuJoCo worker's initializer: the worker ends once the search that spawned it has, even
    one killed with SIGKILL, whose pool's queues would otherwise keep it waiting for ever."""

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(1.0)
        os._exit(0)

    threading.Thread(target=watch, name="exit-with-parent", daemon=True).start()


@contextmanager
def _local_walks(spec: tuple[str, str, bool], workers: int) -> Iterator[transfer.Checker]:
    """MuJoCo walks on `workers` processes of this machine (MuJoCo's Python loop holds the
    GIL, so threads would not run them side by side). Spawned, not forked: the Rust side
    already runs threads."""
    context = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(workers, mp_context=context,
                                                initializer=_exit_with_parent,
                                                initargs=(os.getpid(),)) as pool:

        def walk(jobs: list[transfer.Job]) -> list[dict[str, Any]]:
            parts = pool.map(transfer.walk_chunk, itertools.repeat(spec), [[j] for j in jobs])
            return [m for part in parts for m in part]

        yield walk


@contextmanager
def transfer_check(job: EvolveJob, settings: TransferSettings | None, resumed: bool,
                   own: argparse.Namespace) -> Iterator[TransferCheck | None]:
    """The run's check, its MuJoCo walks spread over Ray (with ``--ray``) or local processes;
    refused before the first walk if MuJoCo cannot walk the search's walks. A new run's
    folder gets the check's settings and an empty log; a resumed run's log loses the rows of
    the generation that was cut short, which is checked again."""
    out = Path(job.out)
    if not resumed:
        (out / transfer.SETTINGS_FILE).unlink(missing_ok=True)
        (out / transfer.LOG_FILE).unlink(missing_ok=True)
    if settings is None:
        yield None
        return
    # A gait file's command runs its search again: with the check, or it would run without.
    job.add_to_command(settings.options())
    from .spec import Experiment, Shaping

    try:
        mujoco_nao.require_mujoco()
    except mujoco_nao.MujocoMissingError as e:
        raise ValueError(f"--transfer: {e}") from None
    if job.urdf is not None:
        raise ValueError("--transfer walks the built-in NAO in MuJoCo; this search walks"
                         " the robot of --urdf")
    experiment = Experiment.from_json(job.settings)
    search = experiment.search
    if search is not None and search.courses is not None:
        raise ValueError("--transfer walks flat ground in MuJoCo; this search walks"
                         " obstacle courses")
    try:
        mujoco_nao.mujoco_pushes(experiment.walk)
    except ValueError as e:
        raise ValueError(f"--transfer: {e}") from None
    if settings.kept and (search is None or search.fitness.keep_pushes == 0):
        raise ValueError("--transfer-kept checks what the search keeps: it needs --keep-pushes N")
    if settings.runs > 1:
        assert search is not None  # --transfer-kept needs a search's --keep-pushes
        if search.fitness.keep_by == "score":
            raise ValueError("--transfer-runs widens the verdict of --keep-by falls or steps;"
                             " by score the kept keep the lower score of the nominal walk")
        if settings.runs > search.fitness.keep_pushes + 1:
            raise ValueError(f"--transfer-runs {settings.runs} walks more runs in MuJoCo than"
                             f" Rapier's keep check did (the nominal walk and"
                             f" --keep-pushes {search.fitness.keep_pushes})")
    if resumed:
        transfer.drop_rows_from(out / transfer.LOG_FILE, job.generation)
    else:
        out.mkdir(parents=True, exist_ok=True)
        (out / transfer.SETTINGS_FILE).write_text(settings.to_json(), encoding="utf-8")
    shaping = search.fitness if search is not None else Shaping()
    # Only the verdict on the kept compares distances; a score check needs no Rapier walk.
    spec = (job.settings, settings.contact, settings.kept and shaping.keep_by != "score")
    with ExitStack() as stack:
        if own.ray is None:
            walk = stack.enter_context(_local_walks(spec, os.cpu_count() or 1))
        else:
            walk = _ray.mapper(own.ray, own.ray_retries, 1, spec, transfer.walk_chunk)
        # Rapier's distances of the walks the keep check made here (not on Ray's workers).
        yield TransferCheck(settings, shaping, experiment.walk.seconds, walk,
                            out / transfer.LOG_FILE, known=job.walked_distance)


def _run(own: argparse.Namespace, rest: list[str]) -> None:
    job = EvolveJob(rest)
    resumed = "--resume" in rest
    settings = transfer_settings(own, resumed, Path(job.out))
    if own.ray is None:
        with transfer_check(job, settings, resumed, own) as check:
            run(job, local_evaluator(job), quiet=job.quiet, check=check)
    else:
        with _ray.stdout_to_stderr(), transfer_check(job, settings, resumed, own) as check:
            run(job, ray_evaluator(job, own.ray, own.ray_chunk, own.ray_retries),
                quiet=job.quiet, check=check)


def main(argv: Sequence[str] | None = None) -> int:
    """The command line; returns the exit status (2 for bad options or a failed run)."""
    args = list(sys.argv[1:] if argv is None else argv)
    try:
        # A preset's options go first, so that the module's own take their value from it too.
        args = _nao_cpg.evolve_argv(args, command_default=True)
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return _ray.command("evolve", args, _nao_cpg.evolve_help, _run, OPTIONS)


if __name__ == "__main__":
    # Run as the package's module, not as __main__, so that Ray pickles the task by reference
    # to nao_cpg.evolve (importable on every worker) rather than by value.
    from nao_cpg.evolve import main as package_main

    sys.exit(package_main())
