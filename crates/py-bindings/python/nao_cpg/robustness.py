"""``python -m nao_cpg.robustness``: ``nao-cpg robustness`` from Python, its courses walked on
this machine's threads or, with ``--ray ADDRESS``, as Ray tasks on a cluster.

The options and the report are the command's own (``--help`` lists them). Each course is
walked open and closed loop, a pure function of the options, the gait and the body: the
report is the same wherever the courses run. A Ray worker that dies mid-course has its task
retried. ``--ray-chunk N`` sends N courses per task (default 1).
"""

from __future__ import annotations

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


def main(argv: Sequence[str] | None = None) -> int:
    """The command line; returns the exit status (2 for bad options or a failed run)."""
    args = list(sys.argv[1:] if argv is None else argv)
    if "-h" in args or "--help" in args:
        print("usage: python -m nao_cpg.robustness [--ray ADDRESS] [--ray-chunk N] [--ray-retries N] "
              "[nao-cpg robustness options]\n\n" + _ray.USAGE
              + "\nThe options of nao-cpg robustness:\n" + _nao_cpg.robustness_help())
        return 0
    own, rest = _ray.parser().parse_known_args(args)
    if (problem := _ray.check(own)) is not None:
        print(f"error: {problem}", file=sys.stderr)
        return 2
    try:
        job = RobustnessJob(rest)
        indices = list(range(job.courses))
        if own.ray is None:
            runs = job.run(indices, threads=_ray.threads(rest))
        else:
            spec = (tuple(job.argv), job.params, job.urdf)
            with _ray.stdout_to_stderr():
                runs = _ray.mapper(own.ray, own.ray_retries, own.ray_chunk, spec, _run_chunk)(indices)
        job.report(runs)
    except (ValueError, _nao_cpg.NaoCpgError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    # As in nao_cpg.evolve: Ray pickles the task by reference to the package's module.
    from nao_cpg.robustness import main as package_main

    sys.exit(package_main())
