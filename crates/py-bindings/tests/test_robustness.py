"""`python -m nao_cpg.robustness` is `nao-cpg robustness`: the same report in-process and on a
Ray cluster, in chunks or one course per task, with a killed worker retried; bad options and
misuse are named errors."""

from __future__ import annotations

import json
import subprocess
import sys
from types import ModuleType

import pytest
from conftest import kill_one_ray_worker

import nao_cpg

# Six short courses of two obstacles, the paper's gait.
SMALL = ["--courses", "6", "--obstacles", "2", "--seconds", "3", "--seed", "4", "--json"]


def robustness(*args: str, wait: bool = True) -> subprocess.Popen[str]:
    p = subprocess.Popen([sys.executable, "-m", "nao_cpg.robustness", *args],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if wait:
        p.wait(timeout=600)
    return p


def report(p: subprocess.Popen[str]) -> dict[str, object]:
    stdout, stderr = p.communicate(timeout=600)
    assert p.returncode == 0, stderr
    assert stdout, stderr
    parsed: dict[str, object] = json.loads(stdout)
    return parsed


def address(ray: ModuleType) -> str:
    return str(ray.get_runtime_context().gcs_address)


def test_ray_gives_the_in_process_report(ray_cluster: ModuleType) -> None:
    local = report(robustness(*SMALL))
    runs = local["runs"]
    assert isinstance(runs, list) and len(runs) == 6
    assert report(robustness(*SMALL, "--ray", address(ray_cluster))) == local
    assert report(robustness(*SMALL, "--ray", address(ray_cluster), "--ray-chunk", "4")) == local
    # The table is the command's too.
    table = robustness(*[a for a in SMALL if a != "--json"])
    out, _ = table.communicate()
    assert "paired: both fell on" in out and "open loop" in out


def test_the_job_walks_each_course_as_the_whole_run_does() -> None:
    job = nao_cpg.RobustnessJob(SMALL)
    assert job.courses == 6
    whole = job.run(list(range(6)))
    # Course by course, in another order, in a worker rebuilt from the driver's job.
    worker = nao_cpg.RobustnessJob.worker(job.argv, job.params, job.urdf)
    assert [worker.run([i], threads=1)[0] for i in reversed(range(6))] == list(reversed(whole))
    pairs = [json.loads(r) for r in whole]
    assert {p[0]["course_seed"] for p in pairs} == {p[1]["course_seed"] for p in pairs}
    assert len({p[0]["course_seed"] for p in pairs}) == 6


def test_a_killed_worker_is_retried_with_no_change_to_the_report(ray_cluster: ModuleType) -> None:
    args = [*SMALL[:-5], "--seconds", "8", "--seed", "4", "--json"]
    reference = report(robustness(*args))
    p = robustness(*args, "--ray", address(ray_cluster), wait=False)
    killed = kill_one_ray_worker(p, "_run_chunk")
    assert report(p) == reference
    assert killed == 1, "no worker was caught walking a course"


def test_bad_options_and_misuse_are_named(tmp_path: object) -> None:
    for args, named in [
        (["--courses", "0"], "--courses"),
        (["--params", "/no/such/gait.json"], "gait.json"),
        (["--push", "-1"], "--push"),
        (["--ray-retries", "-1"], "--ray-retries"),
    ]:
        p = robustness(*args)
        _, stderr = p.communicate()
        assert p.returncode == 2 and named in stderr and "Traceback" not in stderr, (args, stderr)
    job = nao_cpg.RobustnessJob(SMALL)
    with pytest.raises(nao_cpg.InvalidParameterError, match="course 6 does not exist"):
        job.run([6])
    with pytest.raises(nao_cpg.InvalidParameterError, match="1 courses' results for a run of 6"):
        job.report(job.run([0]))
    with pytest.raises(nao_cpg.InvalidParameterError, match="course 0 is invalid"):
        job.report(["{}"] * 6)
    with pytest.raises(nao_cpg.InvalidParameterError, match="gait parameters"):
        nao_cpg.RobustnessJob.worker(job.argv, "[1, 2]")
