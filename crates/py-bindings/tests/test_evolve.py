"""`python -m nao_cpg.evolve` is `nao-cpg evolve`: the same search as the in-process GA, the same
bits on a Ray cluster, a killed driver resumed to the same end, a killed Ray worker retried with
no change to the result; bad options and misuse are named errors."""

from __future__ import annotations

import json
import pathlib
import signal
import subprocess
import sys
import time
from collections.abc import Sequence
from types import ModuleType

import pytest
from conftest import kill_one_ray_worker

import nao_cpg
from nao_cpg import ga
from nao_cpg.spec import (
    Courses,
    Experiment,
    Feedback,
    GaSettings,
    GaussianMutation,
    RandomCourse,
    SearchSpec,
    Shaping,
    WalkSpec,
)

# A small search: 8 genomes, a few generations of short walks.
SMALL = ["--population", "8", "--seed", "3", "--quiet"]
# One whose 2 s walks score from generation 0 (seed 10), so that there is something to keep.
KEEPING = ["--population", "8", "--seed", "10", "--quiet"]


def paper_unless_named(args: Sequence[str]) -> list[str]:
    """`args` as the tests mean them: a search that names no preset, and runs no settings of
    its own (--spec, --resume), is the paper's, Rapier's alone; the module's default search,
    checked in MuJoCo, is tested where it is named."""
    own = ("--preset", "--spec", "--resume")
    if any(a in own or a.startswith(tuple(f"{o}=" for o in own)) for a in args):
        return list(args)
    return ["--preset", "paper", *args]


def evolve(out: pathlib.Path, *args: str, ray: str | None = None, wait: bool = True) -> subprocess.Popen[str]:
    """`python -m nao_cpg.evolve ... --out OUT` (or `--resume OUT` among `args`) in a subprocess,
    the paper's search unless `args` name a preset."""
    cmd = [sys.executable, "-m", "nao_cpg.evolve", *paper_unless_named(args)]
    if "--resume" not in args:
        cmd += ["--out", str(out)]
    if ray is not None:
        cmd += ["--ray", ray]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if wait:
        stdout, stderr = p.communicate(timeout=600)
        assert p.returncode == 0, stderr
    return p


def result(out: pathlib.Path) -> tuple[str, list[list[str]], list[object]]:
    """What a run's folder says of its result: best.json, history.csv without its wall-clock
    column, and the last generation of the checkpoint (genes and fitness)."""
    rows = [line.split(",")[:-1] for line in (out / "history.csv").read_text().splitlines()]
    cp = json.loads((out / "checkpoint.json").read_text())
    return (out / "best.json").read_text(), rows, [cp["generation"], cp["population"], cp["best"]]


def children(pid: int) -> list[int]:
    """The processes `pid` started that still run."""
    listed = subprocess.run(["ps", "--ppid", str(pid), "-o", "pid="], capture_output=True,
                            text=True, check=True).stdout
    return [int(p) for p in listed.split()]


def running(pid: int) -> bool:
    """Whether `pid` runs (a zombie, dead but not yet reaped, does not)."""
    try:
        state = pathlib.Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, IndexError):
        return False
    return state != "Z"


def kill_after_a_checkpoint(p: subprocess.Popen[str], out: pathlib.Path,
                            spawned: list[int] | None = None) -> int:
    """SIGKILLs the run `p` once it has checkpointed a generation after the first in `out`
    (first noting in `spawned`, if given, the processes it had started); returns the
    checkpoint's generation."""
    checkpoint = out / "checkpoint.json"
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and p.poll() is None:
        if checkpoint.is_file() and json.loads(checkpoint.read_text())["generation"] >= 1:
            if spawned is not None:
                spawned.extend(children(p.pid))
            p.send_signal(signal.SIGKILL)
            break
        time.sleep(0.02)
    p.wait(timeout=60)
    assert p.returncode == -signal.SIGKILL, "the run ended before it could be killed"
    return int(json.loads(checkpoint.read_text())["generation"])


def ray_address(ray: ModuleType) -> str:
    return str(ray.get_runtime_context().gcs_address)


def test_the_module_runs_the_search_of_the_in_process_ga(tmp_path: pathlib.Path) -> None:
    evolve(tmp_path, *SMALL, "--generations", "3", "--seconds", "2")
    for name in ["best.json", "history.csv", "fitness.png", "fitness.svg", "checkpoint.json", "evolve.json"]:
        assert (tmp_path / name).is_file(), name
    small = SearchSpec(ga=GaSettings(population=8, generations=3, seed=3))
    reference = ga.run_walk(Experiment(walk=WalkSpec(seconds=2.0), search=small), threads=2)
    best = json.loads((tmp_path / "best.json").read_text())
    assert best["fitness"] == reference.best_fitness
    assert [best["params"][name] for name in nao_cpg.GENE_NAMES] == pytest.approx(
        list(reference.best_genes), rel=1e-6
    )
    history = [line.split(",") for line in (tmp_path / "history.csv").read_text().splitlines()[1:]]
    assert [float(r[1]) for r in history] == [s.best for s in reference.history]
    assert [float(r[2]) for r in history] == [s.mean for s in reference.history]
    # Genomes known from the generation before (the elite at least) are not walked again.
    assert all(int(r[6]) < 8 for r in history[1:]), history


def test_any_experiment_runs_in_process_as_the_command_runs_it(tmp_path: pathlib.Path) -> None:
    # Closed loop, on two courses, shaped, with another mutation: the command's search of the
    # spec file and ga.run_walk of the same Experiment find the same genes, bit for bit.
    experiment = Experiment(
        walk=WalkSpec(seconds=1.5, feedback=Feedback.paper()),
        search=SearchSpec(
            courses=Courses(count=2, course=RandomCourse(seed=5, obstacles=2, max_height_m=0.004)),
            fitness=Shaping(fall_credit=0.5, gamma=20.0),
            ga=GaSettings(population=6, generations=2, seed=9, mutation=GaussianMutation(0.2)),
        ),
    )
    spec = tmp_path / "spec.json"
    spec.write_text(experiment.to_json())
    evolve(tmp_path / "cli", "--spec", str(spec), "--quiet")
    mine = ga.run_walk(experiment, checkpoint_dir=tmp_path / "py", threads=2)
    cli = json.loads((tmp_path / "cli" / "checkpoint.json").read_text())
    py = json.loads((tmp_path / "py" / "checkpoint.json").read_text())
    assert py["problem"] == cli["problem"] and py["population"] == cli["population"]
    assert cli["best"]["fitness"] == mine.best_fitness
    # The folder ga.run_walk wrote is one the command resumes (here: already finished).
    assert (tmp_path / "py" / "evolve.json").read_text() == (tmp_path / "cli" / "evolve.json").read_text()
    resumed = ga.resume_walk(tmp_path / "cli")
    assert resumed.best_fitness == mine.best_fitness


def test_ray_gives_the_in_process_result_bit_for_bit(tmp_path: pathlib.Path, ray_cluster: ModuleType) -> None:
    local, remote = tmp_path / "local", tmp_path / "ray"
    evolve(local, *SMALL, "--generations", "3", "--seconds", "2")
    evolve(remote, *SMALL, "--generations", "3", "--seconds", "2", ray=ray_address(ray_cluster))
    assert result(remote) == result(local)
    # Chunks of genomes per task change nothing either.
    chunked = tmp_path / "chunked"
    evolve(chunked, *SMALL, "--generations", "3", "--seconds", "2", "--ray-chunk", "3", ray=ray_address(ray_cluster))
    assert result(chunked) == result(local)
    # Nor do the keep checks of --keep-pushes, which Ray walks as tasks too.
    kept_local, kept_remote = tmp_path / "kept-local", tmp_path / "kept-ray"
    keeping = [*KEEPING, "--generations", "3", "--seconds", "2", "--elites", "2", "--keep-pushes", "2"]
    evolve(kept_local, *keeping)
    evolve(kept_remote, *keeping, ray=ray_address(ray_cluster))
    assert result(kept_remote) == result(kept_local)


def test_keep_checks_run_as_the_in_process_ga_runs_them(tmp_path: pathlib.Path) -> None:
    # The elites and the best are ranked by their worst score over 2 pushed walks, asked of the
    # few that could be kept: the module's ask/tell loop gives ga.run_walk's search bit for bit.
    evolve(tmp_path, *KEEPING, "--generations", "3", "--seconds", "2", "--elites", "2", "--keep-pushes", "2")
    small = SearchSpec(fitness=Shaping(keep_pushes=2), ga=GaSettings(population=8, generations=3, seed=10, elites=2))
    experiment = Experiment(walk=WalkSpec(seconds=2.0), search=small)
    reference = ga.run_walk(experiment, checkpoint_dir=tmp_path / "py", threads=2)
    mine = json.loads((tmp_path / "checkpoint.json").read_text())
    theirs = json.loads((tmp_path / "py" / "checkpoint.json").read_text())
    assert mine["population"] == theirs["population"] and mine["best"] == theirs["best"]
    assert mine["best"]["fitness"] == reference.best_fitness
    checked = [i for i in mine["population"] if "kept" in i]
    assert checked and all(i["kept"] <= i["fitness"] for i in checked), mine["population"]
    assert json.loads((tmp_path / "best.json").read_text())["kept"] == mine["best"]["kept"]
    assert Experiment.from_json((tmp_path / "evolve.json").read_text()) == experiment


def test_a_killed_driver_resumes_to_the_uninterrupted_result(tmp_path: pathlib.Path, ray_cluster: ModuleType) -> None:
    args = [*SMALL, "--generations", "6", "--seconds", "3"]
    whole = tmp_path / "whole"
    evolve(whole, *args)
    killed = tmp_path / "killed"
    cut = kill_after_a_checkpoint(evolve(killed, *args, ray=ray_address(ray_cluster), wait=False), killed)
    assert 1 <= cut < 5, cut
    evolve(killed, "--resume", str(killed), "--quiet", ray=ray_address(ray_cluster))
    assert result(killed) == result(whole)


def test_a_killed_worker_is_retried_with_no_change_to_the_result(tmp_path: pathlib.Path, ray_cluster: ModuleType) -> None:
    args = [*SMALL, "--generations", "3", "--seconds", "6"]
    reference = tmp_path / "reference"
    evolve(reference, *args)
    out = tmp_path / "ray"
    p = evolve(out, *args, ray=ray_address(ray_cluster), wait=False)
    killed = kill_one_ray_worker(p, "_evaluate_chunk")
    _, stderr = p.communicate(timeout=300)
    assert p.returncode == 0, stderr
    assert killed == 1, "no worker was caught running a walk"
    assert result(out) == result(reference)


def test_bad_options_are_named_and_exit_2(tmp_path: pathlib.Path) -> None:
    cases = [
        (["--population", "1"], "population"),
        (["--seconds", "nan"], "seconds"),
        (["--no-such-option"], "--no-such-option"),
        (["--resume", str(tmp_path / "missing")], "missing"),
        (["--ray-chunk", "0"], "--ray-chunk"),
        # Nothing listens there: named at once, not after Ray's minutes of retries.
        (["--ray", "127.0.0.1:1", "--population", "4", "--seconds", "1"], "no Ray cluster at 127.0.0.1:1"),
    ]
    for args, named in cases:
        p = subprocess.run(
            [sys.executable, "-m", "nao_cpg.evolve", *paper_unless_named(args), "--out", str(tmp_path / "o")]
            if "--resume" not in args
            else [sys.executable, "-m", "nao_cpg.evolve", *args],
            capture_output=True,
            text=True,
            timeout=60,
        )
        assert p.returncode == 2, (args, p.stdout, p.stderr)
        assert named in p.stderr and "Traceback" not in p.stderr, (args, p.stderr)
    helped = subprocess.run([sys.executable, "-m", "nao_cpg.evolve", "--help"], capture_output=True, text=True)
    assert helped.returncode == 0 and "--ray ADDRESS" in helped.stdout and "--perturbed-runs" in helped.stdout


def test_the_job_refuses_misuse_with_named_errors(tmp_path: pathlib.Path) -> None:
    with pytest.raises(nao_cpg.InvalidParameterError, match="population"):
        nao_cpg.EvolveJob(["--population", "0", "--out", str(tmp_path / "a")])
    with pytest.raises(ValueError, match="--live streams from the command only"):
        nao_cpg.EvolveJob(["--live", "--out", str(tmp_path / "a")])
    with pytest.raises(ValueError, match="options of `python -m nao_cpg.evolve`"):
        nao_cpg.EvolveJob(["--transfer-kept", "--keep-pushes", "1", "--out", str(tmp_path / "a")])
    with pytest.raises(ValueError, match="options of `python -m nao_cpg.evolve`"):
        nao_cpg.EvolveJob(["--preset", "walks", "--out", str(tmp_path / "a")])
    with pytest.raises(ValueError, match="the presets are paper, walks"):
        nao_cpg.EvolveJob(["--preset", "fast", "--out", str(tmp_path / "a")])
    job = nao_cpg.EvolveJob(["--population", "4", "--generations", "2", "--seconds", "1", "--out", str(tmp_path / "b")])
    asked = job.ask()
    assert asked is not None
    generation, candidates = asked
    assert generation == 0 and len(candidates) == 4
    with pytest.raises(nao_cpg.InvalidParameterError, match="3 fitness values for the 4"):
        job.tell(0, [1.0, 2.0, 3.0])
    with pytest.raises(nao_cpg.InvalidParameterError, match="generation 1"):
        job.tell(1, [1.0] * 4)
    with pytest.raises(TypeError):
        job.tell(0, ["fast"] * 4)  # type: ignore[list-item]
    with pytest.raises(nao_cpg.GeneError):
        job.evaluate([[float("nan")] * 11])
    with pytest.raises(nao_cpg.InvalidParameterError, match="not evaluated a generation"):
        job.finish()
    # The worker side: the job's own fitness, rebuilt from its settings, gives its values.
    values = job.evaluate([g for _, g, _ in candidates])
    remote = nao_cpg.EvolveFitness(job.settings, job.urdf)
    assert remote.evaluate([g for _, g, _ in candidates]) == values
    with pytest.raises(nao_cpg.InvalidParameterError, match="settings"):
        nao_cpg.EvolveFitness("{not json")
    with pytest.raises(nao_cpg.RobotModelError):
        nao_cpg.EvolveFitness(job.settings, "<robot>")
    job.tell(0, values)
    assert job.generation == 1 and not job.finished
    with pytest.raises(nao_cpg.InvalidParameterError, match="not finished"):
        job.finish()
