"""``python -m nao_cpg.robustness``: ``nao-cpg robustness`` from Python, its courses walked on
this machine's threads or, with ``--ray ADDRESS``, as Ray tasks on a cluster.

The options and the report are the command's own (``--help`` lists them). Each course is
walked open and closed loop, a pure function of the options, the gait and the body: the
report is the same wherever the courses run. A Ray worker that dies mid-course has its task
retried. ``--ray-chunk N`` sends N courses per task (default 1).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from . import _nao_cpg, _ray
from ._nao_cpg import RobustnessJob

# The job each worker process walks courses of, built once per (argv, gait, URDF).
_JOBS: dict[tuple[tuple[str, ...], str, str | None], RobustnessJob] = {}


def _run_chunk(spec: tuple[tuple[str, ...], str, str | None], indices: list[int]) -> list[str]:
    """A Ray task: courses `indices` of the driver's job, in this worker process."""
    job = _JOBS.get(spec)
    if job is None:
        _JOBS.clear()
        job = _JOBS[spec] = RobustnessJob.worker(list(spec[0]), spec[1], spec[2])
    return job.run(indices, threads=1)


def _run(own: argparse.Namespace, rest: list[str]) -> None:
    job = RobustnessJob(rest)
    indices = list(range(job.courses))
    if own.ray is None:
        runs = job.run(indices)
    else:
        spec = (tuple(job.argv), job.params, job.urdf)
        with _ray.stdout_to_stderr():
            runs = _ray.mapper(own.ray, own.ray_retries, own.ray_chunk, spec, _run_chunk)(indices)
    job.report(runs)


def main(argv: Sequence[str] | None = None) -> int:
    """The command line; returns the exit status (2 for bad options or a failed run)."""
    return _ray.command("robustness", argv, _nao_cpg.robustness_help, _run)


if __name__ == "__main__":
    # As in nao_cpg.evolve: Ray pickles the task by reference to the package's module.
    from nao_cpg.robustness import main as package_main

    sys.exit(package_main())
