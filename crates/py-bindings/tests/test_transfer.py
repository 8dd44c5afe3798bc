"""`python -m nao_cpg.evolve --transfer N`: each generation's best are walked again in MuJoCo and
keep the lower score; the rule, its log, its resume after a kill, Ray, and its refusals; and
`--transfer-kept`, the same check on what a search with `--keep-pushes` keeps."""

from __future__ import annotations

import csv
import json
import os
import pathlib
import subprocess
import sys
import time
from types import ModuleType
from typing import Any

import pytest
from test_evolve import (evolve, kill_after_a_checkpoint, paper_unless_named, ray_address, result,
                         running)

import nao_cpg
from nao_cpg import crosscheck, transfer
from nao_cpg.spec import KeepBy, Shaping
from nao_cpg.transfer import TransferCheck, TransferSettings

GAITS = pathlib.Path(__file__).resolve().parents[3] / "gaits"

# A small search whose first generation already has walks that score: 8 s walks, seed 10.
SMALL = ["--population", "16", "--seconds", "8", "--seed", "10", "--quiet",
         "--transfer", "2", "--transfer-contact", "stiff"]


def walked(fell: bool, velocity: float, deviation: float = 0.0) -> dict[str, Any]:
    return {"fell": fell, "velocity_mps": velocity, "lateral_deviation_m": deviation,
            "distance_m": 16 * velocity}


def log_rows(out: pathlib.Path) -> list[dict[str, str]]:
    """The run's transfer.csv (or the log file `out`) as rows."""
    path = out / transfer.LOG_FILE if out.is_dir() else out
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


def test_the_best_n_are_checked_until_the_best_n_are_all_checked(tmp_path: pathlib.Path) -> None:
    # MuJoCo's walk of each genome (its first gene names it): 0 falls, 1 is faster than in
    # Rapier, 2 is slower, 3 a little faster; 4 and 5 score nothing in Rapier.
    mujoco = {0.0: walked(True, 0.1), 1.0: walked(False, 0.2), 2.0: walked(False, 0.0125),
              3.0: walked(False, 0.03125, 0.0)}
    asked: list[float] = []

    def walk(jobs: list[transfer.Job]) -> list[dict[str, Any]]:
        assert all(run == 0 and known is None for _, run, known in jobs)
        asked.extend(g[0] for g, _, _ in jobs)
        return [mujoco[g[0]] for g, _, _ in jobs]

    check = TransferCheck(TransferSettings(best=2), Shaping(), 16.0, walk, tmp_path / "log.csv")
    genes = [[float(i)] * 11 for i in range(6)]
    after = check.adjust(7, genes, [5.0, 4.0, 3.0, 2.0, 0.0, -1.0])
    # 0 and 1 first; 0's fall moves 2 up, and 2's MuJoCo score moves 3 up; then the best two
    # (1 and 3) are both checked.
    assert asked == [0.0, 1.0, 2.0, 3.0]
    assert after == [0.0, 4.0, 1.0, 2.0, 0.0, -1.0]
    assert check.checked == 4
    rows = log_rows(tmp_path / "log.csv")
    assert [r["generation"] for r in rows] == ["7"] * 4
    assert [float(r["mujoco_fitness"]) for r in rows] == [0.0, 16.0, 1.0, 2.5]
    assert [json.loads(r["genes"])[0] for r in rows] == [0.0, 1.0, 2.0, 3.0]


def test_the_kept_check_walks_only_what_held_and_keeps_the_lower(tmp_path: pathlib.Path) -> None:
    mujoco = {0.0: walked(False, 0.05), 2.0: walked(True, 0.1), 3.0: walked(False, 0.2)}
    asked: list[float] = []

    def walk(jobs: list[transfer.Job]) -> list[dict[str, Any]]:
        assert all(run == 0 and known is None for _, run, known in jobs)
        asked.extend(g[0] for g, _, _ in jobs)
        return [mujoco[g[0]] for g, _, _ in jobs]

    check = TransferCheck(TransferSettings(best=0, kept=True), Shaping(), 16.0, walk,
                          tmp_path / "log.csv")
    genes = [[float(i)] * 11 for i in range(4)]
    # Keep scores: 0 held (the falls rule's "no bound"), 1 fell under a push, 2 and 3 held.
    after = check.adjust_kept(5, genes, [sys.float_info.max, 0.0, 3.0, 9.0])
    assert asked == [0.0, 2.0, 3.0]
    assert after == [4.0, 0.0, 0.0, 9.0]  # MuJoCo's 4.0; 2 falls there; 3's 16.0 is no lower
    rows = log_rows(tmp_path / "log.csv")
    assert [r["check"] for r in rows] == ["kept"] * 3 and {r["run"] for r in rows} == {"0"}
    assert [float(r["mujoco_fitness"]) for r in rows] == [4.0, 0.0, 16.0]
    assert check.checked == 3
    assert check.adjust_kept(6, genes[:2], [0.0, -1.0]) == [0.0, -1.0] and check.checked == 3


@pytest.mark.parametrize("keep_by", ["falls", "steps"])
def test_by_falls_the_kept_check_is_the_cross_checks_verdict(
        tmp_path: pathlib.Path, keep_by: KeepBy) -> None:
    def mj(fell: bool, distance: float, rapier: float) -> dict[str, Any]:
        return {**walked(fell, distance / 16, 0.3), "rapier_distance_m": rapier}

    mujoco = [mj(False, 0.6, 1.0), mj(False, 0.59, 1.0), mj(True, 1.0, 1.0), mj(False, 0.2, -0.1)]
    check = TransferCheck(TransferSettings(best=0, kept=True), Shaping(keep_by=keep_by), 16.0,
                          lambda genes: mujoco[: len(genes)], tmp_path / "log.csv")
    genes = [[float(i)] * 11 for i in range(4)]
    # Eq. 6 in MuJoCo is below 0 for all four (0.3 m off the line): by falls it does not count.
    assert check.adjust_kept(0, genes, [7.0, 7.0, 7.0, 7.0]) == [7.0, 0.0, 0.0, 0.0]
    assert [float(r["rapier_distance_m"]) for r in log_rows(tmp_path / "log.csv")] == [
        1.0, 1.0, 1.0, -0.1]


@pytest.mark.parametrize("keep_by", ["falls", "steps"])
def test_over_r_runs_the_kept_check_is_the_cross_checks_verdict_over_them(
        tmp_path: pathlib.Path, keep_by: KeepBy) -> None:
    def mj(fell: bool, distance: float) -> dict[str, Any]:
        return {**walked(fell, distance / 16), "rapier_distance_m": 1.0}

    # Per genome (its first gene) and run: 0 stands in all but one pushed run; 1 falls in two
    # pushed runs; 2 falls in its nominal walk; 3 stands but its median is 0.525 of Rapier's;
    # 4 falls only in its nominal walk.
    mujoco = {
        0.0: [mj(False, 0.9), mj(True, 0.2), mj(False, 0.7), mj(False, 0.6)],
        1.0: [mj(False, 0.9), mj(True, 0.2), mj(True, 0.3), mj(False, 0.9)],
        2.0: [mj(True, 0.9)],
        3.0: [mj(False, 0.9), mj(False, 0.5), mj(False, 0.55), mj(False, 0.5)],
        4.0: [mj(True, 0.9), mj(False, 0.9), mj(False, 0.9), mj(False, 0.9)],
    }
    asked: list[list[transfer.Job]] = []

    def walk(jobs: list[transfer.Job]) -> list[dict[str, Any]]:
        asked.append(jobs)
        return [mujoco[g[0]][run] for g, run, _ in jobs]

    check = TransferCheck(TransferSettings(best=0, kept=True, runs=4), Shaping(keep_by=keep_by),
                          16.0, walk, tmp_path / "log.csv")
    genes = [[float(i)] * 11 for i in range(5)]
    assert check.adjust_kept(3, genes, [5.0, 6.0, 7.0, 8.0, 9.0]) == [5.0, 0.0, 0.0, 0.0, 0.0]
    # The nominal walks first, all in one batch; then, in one batch, the pushed runs of the
    # genomes whose nominal walk stood and went 60% of the way.
    assert [[(g[0], run) for g, run, _ in jobs] for jobs in asked] == [
        [(0.0, 0), (1.0, 0), (2.0, 0), (3.0, 0), (4.0, 0)],
        [(i, k) for i in (0.0, 1.0, 3.0) for k in (1, 2, 3)],
    ]
    rows = log_rows(tmp_path / "log.csv")
    assert [r["run"] for r in rows] == ["0"] * 5 + ["1", "2", "3"] * 3
    assert check.checked == 14
    assert transfer.transfers([mj(False, 0.6)]) and not transfer.transfers([mj(False, 0.59)])


def test_the_settings_round_trip_with_their_runs(tmp_path: pathlib.Path) -> None:
    s = TransferSettings(best=0, kept=True, runs=7, contact="stiff")
    (tmp_path / transfer.SETTINGS_FILE).write_text(s.to_json())
    assert TransferSettings.read(tmp_path) == s
    # A run begun before the option reads as one run.
    (tmp_path / transfer.SETTINGS_FILE).write_text('{"best": 0, "contact": "rigid", "kept": true}')
    assert TransferSettings.read(tmp_path) == TransferSettings(best=0, kept=True)
    for bad, named in [('"runs": 2.5', "runs must be a whole number"),
                       ('"runs": true', "runs must be a whole number"),
                       ('"runs": 0', "--transfer-runs must be at least 1")]:
        (tmp_path / transfer.SETTINGS_FILE).write_text(
            '{"best": 0, "contact": "rigid", "kept": true, %s}' % bad)
        with pytest.raises(ValueError, match=named):
            TransferSettings.read(tmp_path)
    with pytest.raises(ValueError, match="it needs --transfer-kept"):
        TransferSettings(best=2, runs=3)


def test_a_run_checking_what_it_keeps_reports_a_genome_mujoco_walks(tmp_path: pathlib.Path) -> None:
    out = tmp_path / "run"
    evolve(out, "--population", "16", "--seconds", "8", "--seed", "10", "--quiet",
           "--generations", "3", "--elites", "2", "--keep-pushes", "2", "--keep-by", "falls",
           "--transfer-kept", "--transfer-runs", "2", "--transfer-contact", "stiff")
    assert json.loads((out / transfer.SETTINGS_FILE).read_text()) == {
        "best": 0, "contact": "stiff", "kept": True, "runs": 2}
    # The gait's own search again is this one, its check included.
    command = json.loads((out / "best.json").read_text())["provenance"]["command"]
    assert command == ("nao-cpg evolve --spec best.json --transfer-kept --transfer-runs 2"
                       " --transfer-contact stiff"), command
    rows = log_rows(out)
    assert rows and {r["check"] for r in rows} == {"kept"}
    best = json.loads((out / "best.json").read_text())
    genes = [best["params"][name] for name in nao_cpg.GENE_NAMES]
    mine = [r for r in rows if json.loads(r["genes"]) == pytest.approx(genes, rel=1e-6)]
    assert [r["run"] for r in mine[:2]] == ["0", "1"], "the best's two runs were not walked"
    # By falls, the cross-check's verdict over the two runs decides: the nominal walk stood,
    # and the median distance is 60% of Rapier's.
    nominal, pushed = mine[:2]
    assert nominal["mujoco_fell"] == "False"
    median = (float(nominal["mujoco_distance_m"]) + float(pushed["mujoco_distance_m"])) / 2
    rapier = (float(nominal["rapier_distance_m"]) + float(pushed["rapier_distance_m"])) / 2
    assert median >= 0.6 * rapier > 0
    # Run 1 is the cross-check's first pushed run, in Rapier as in the keep check.
    spec = nao_cpg.spec.Experiment.from_json((out / "evolve.json").read_text()).walk
    runs = crosscheck.rapier_walks(genes, spec, crosscheck.perturbations(2))
    assert [r["distance_m"] for r in runs] == [
        float(nominal["rapier_distance_m"]), float(pushed["rapier_distance_m"])]
    assert best["fitness"] > 0


def test_the_search_gives_the_rapier_walks_it_made_to_the_check(tmp_path: pathlib.Path) -> None:
    job = nao_cpg.EvolveJob(["--population", "4", "--generations", "1", "--seconds", "2",
                             "--keep-pushes", "3", "--keep-by", "falls", "--gyro", "0.06",
                             "--out", str(tmp_path / "run")])
    genes = nao_cpg.gait_genes(GAITS / "step-credit-gait.json")
    other = [*genes[:10], genes[10] + 0.01]
    assert job.walked_distance(genes, 0) is None
    job.evaluate([genes])
    assert job.walked_distance(other, 0) is None and job.walked_distance(genes, 1) is None
    job.evaluate([genes], keep=True)
    spec = nao_cpg.spec.Experiment.from_json(job.settings).walk
    runs = crosscheck.rapier_walks(genes, spec, crosscheck.perturbations(4))
    # The same walks as the check's own, bit for bit: pushed runs 1 to 3 and the nominal walk.
    assert [job.walked_distance(genes, k) for k in range(4)] == [r["distance_m"] for r in runs]
    assert job.walked_distance(genes, 4) is None
    with pytest.raises(nao_cpg.InvalidParameterError, match="3 genes given"):
        job.walked_distance([0.1, 0.2, 0.3], 0)


def test_the_walks_preset_is_its_options_and_typed_ones_override_it(tmp_path: pathlib.Path) -> None:
    out = tmp_path / "run"
    evolve(out, "--preset", "walks", "--population", "12", "--generations", "1", "--seconds", "1",
           "--transfer-runs", "3", "--quiet")
    assert json.loads((out / transfer.SETTINGS_FILE).read_text()) == {
        "best": 0, "contact": "rigid", "kept": True, "runs": 3}
    spec = json.loads((out / "evolve.json").read_text())
    assert spec["search"]["ga"]["generations"] == 1 and spec["search"]["ga"]["elites"] == 10
    assert spec["search"]["fitness"]["keep_pushes"] == 6
    assert spec["search"]["fitness"]["keep_by"] == "steps"
    assert spec["search"]["fitness"]["gamma"] == 20.0
    assert spec["walk"]["feedback"]["gyro"] == 0.06
    assert not spec["walk"]["feedback"]["phase_reset"]
    assert not spec["walk"]["feedback"]["pose_control"]
    assert nao_cpg._nao_cpg.evolve_argv(["--seed", "3", "--preset", "paper"]) == ["--seed", "3"]
    # The module's search, like the command's, is this preset unless another is named.
    walks = nao_cpg._nao_cpg.evolve_argv(["--preset", "walks", "--seed", "3"])
    assert nao_cpg._nao_cpg.evolve_argv(["--seed", "3"], command_default=True) == walks
    assert nao_cpg._nao_cpg.evolve_argv(["--seed", "3"]) == ["--seed", "3"]
    bad = subprocess.run([sys.executable, "-m", "nao_cpg.evolve", "--preset", "walks", "--resume",
                          str(out)], capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and "--resume runs its own settings" in bad.stderr, bad.stderr


def test_the_mujoco_score_is_eq_6_with_the_searchs_gamma_and_fall_credit() -> None:
    assert transfer.mujoco_score(walked(False, 0.1, 0.02), 100.0) == pytest.approx(8.0 - 2.0)
    assert transfer.mujoco_score(walked(False, 0.1, 0.02), 10.0) == pytest.approx(8.0 - 0.2)
    assert transfer.mujoco_score(walked(True, 0.1), 100.0) == 0.0
    # A fall keeps its credit of the distance before it, over the whole walk's duration.
    fell = {**walked(True, 0.1, 0.01), "distance_m": 0.8}
    assert transfer.mujoco_score(fell, 100.0, 0.5, 16.0) == pytest.approx(0.5 * (4.0 - 1.0))
    assert transfer.mujoco_score({**fell, "lateral_deviation_m": 0.5}, 100.0, 0.5) == 0.0


def test_a_run_with_the_check_keeps_only_what_mujoco_also_scores(tmp_path: pathlib.Path) -> None:
    out = tmp_path / "run"
    evolve(out, *SMALL, "--generations", "2")
    assert json.loads((out / transfer.SETTINGS_FILE).read_text()) == {"best": 2, "contact": "stiff"}
    rows = log_rows(out)
    assert rows and {r["generation"] for r in rows} <= {"0", "1"}
    best = json.loads((out / "best.json").read_text())
    genes = [best["params"][name] for name in nao_cpg.GENE_NAMES]
    mine = [r for r in rows if json.loads(r["genes"]) == pytest.approx(genes, rel=1e-6)]
    assert mine, "the best genome was never walked in MuJoCo"
    assert best["fitness"] <= min(float(r["mujoco_fitness"]) for r in mine) + 1e-12
    assert best["fitness"] <= float(mine[0]["rapier_fitness"])
    # Every genome checked scored above 0 in Rapier; one run's best of each generation is among
    # the checked, with the lower of the two scores as its history's best.
    assert all(float(r["rapier_fitness"]) > 0 for r in rows)
    # A check by score compares scores: it walks no Rapier distance for a ratio.
    assert all(r["rapier_distance_m"] == "" for r in rows)
    history = [line.split(",") for line in (out / "history.csv").read_text().splitlines()[1:]]
    checked = {round(min(float(r["rapier_fitness"]), float(r["mujoco_fitness"])), 9) for r in rows}
    assert all(round(float(h[1]), 9) in checked for h in history if float(h[1]) > 0), history


# A run of four generations, for what a killed and resumed one must end as.
FOUR = [*SMALL, "--generations", "4"]


@pytest.fixture(scope="module")
def whole(tmp_path_factory: pytest.TempPathFactory) -> pathlib.Path:
    """The run of FOUR, uninterrupted."""
    out = tmp_path_factory.mktemp("whole")
    evolve(out, *FOUR)
    return out


def test_a_killed_run_resumes_to_the_same_result_and_log(tmp_path: pathlib.Path,
                                                         whole: pathlib.Path) -> None:
    killed = tmp_path / "killed"
    spawned: list[int] = []
    kill_after_a_checkpoint(evolve(killed, *FOUR, wait=False), killed, spawned)
    # Its MuJoCo workers (and their resource tracker) end with it: none is left waiting.
    assert spawned, "the search had started no MuJoCo worker by its second generation"
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and any(running(p) for p in spawned):
        time.sleep(0.2)
    assert not [p for p in spawned if running(p)], "workers outlived the killed search"
    evolve(killed, "--resume", str(killed), "--quiet")
    assert result(killed) == result(whole)
    assert log_rows(killed) == log_rows(whole)


def test_the_command_hands_the_checked_search_and_its_resume_to_python(
        tmp_path: pathlib.Path, whole: pathlib.Path, nao_cpg_command: pathlib.Path) -> None:
    env = {**os.environ, "NAO_CPG_PYTHON": sys.executable}
    killed = tmp_path / "killed"
    started = subprocess.Popen([nao_cpg_command, "evolve", *paper_unless_named(FOUR), "--out",
                                str(killed)], env=env,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    kill_after_a_checkpoint(started, killed)
    resumed = subprocess.run([nao_cpg_command, "evolve", "--resume", str(killed), "--quiet"],
                             env=env, capture_output=True, text=True, timeout=600)
    assert resumed.returncode == 0, resumed.stderr
    assert result(killed) == result(whole)
    assert log_rows(killed) == log_rows(whole)
    # Python's refusals are the command's, with their exit status.
    bad = subprocess.run([nao_cpg_command, "evolve", "--preset", "paper", "--transfer-runs", "2",
                          "--out",
                          str(tmp_path / "bad")], env=env, capture_output=True, text=True,
                         timeout=120)
    assert bad.returncode == 2 and "it needs --transfer-kept" in bad.stderr, bad.stderr


def test_ray_checks_as_the_local_processes_do(tmp_path: pathlib.Path, ray_cluster: ModuleType) -> None:
    local, remote = tmp_path / "local", tmp_path / "ray"
    evolve(local, *SMALL, "--generations", "2")
    evolve(remote, *SMALL, "--generations", "2", ray=ray_address(ray_cluster))
    assert result(remote) == result(local)
    assert log_rows(remote) == log_rows(local)


def test_bad_transfer_options_are_named_and_exit_2(tmp_path: pathlib.Path) -> None:
    done = tmp_path / "done"
    evolve(done, "--population", "4", "--generations", "1", "--seconds", "1", "--quiet",
           "--transfer", "1")
    corrupt = tmp_path / "corrupt"
    evolve(corrupt, "--population", "4", "--generations", "1", "--seconds", "1", "--quiet",
           "--transfer", "1")
    (corrupt / transfer.SETTINGS_FILE).write_text("{\"best\": ")
    urdf = tmp_path / "nao.urdf"
    urdf.write_text(nao_cpg.nao_urdf())
    cases = [
        (["--transfer", "0"], "--transfer must be at least 1"),
        (["--transfer", "x"], "--transfer"),
        (["--transfer-contact", "stiff"], "--transfer-contact needs --transfer"),
        (["--transfer", "2", "--transfer-contact", "sticky"], "--transfer-contact"),
        (["--transfer", "2", "--obstacles", "2"], "obstacle courses"),
        (["--transfer", "2", "--urdf", str(urdf)], "the robot of --urdf"),
        (["--resume", str(done), "--transfer", "2"], "--transfer-runs and --transfer-contact are refused"),
        (["--resume", str(done), "--transfer-kept"], "--transfer-runs and --transfer-contact are refused"),
        (["--transfer-kept"], "it needs --keep-pushes N"),
        (["--transfer-runs", "2"], "it needs --transfer-kept"),
        (["--transfer-kept", "--keep-pushes", "2", "--keep-by", "falls", "--transfer-runs", "0"],
         "--transfer-runs must be at least 1"),
        (["--transfer-kept", "--keep-pushes", "2", "--transfer-runs", "2"],
         "--transfer-runs widens the verdict of --keep-by falls or steps"),
        (["--transfer-kept", "--keep-pushes", "2", "--keep-by", "steps", "--transfer-runs", "4"],
         "--transfer-runs 4 walks more runs in MuJoCo than Rapier's keep check did"),
        (["--resume", str(done), "--transfer-runs", "2"], "--transfer-runs"),
        (["--resume", str(corrupt)], "transfer.json is not a transfer check's settings"),
    ]
    for args, named in cases:
        cmd = [sys.executable, "-m", "nao_cpg.evolve", *paper_unless_named(args), "--population", "4",
               "--seconds", "1"]
        if "--resume" in args:
            cmd = [sys.executable, "-m", "nao_cpg.evolve", *args]
        else:
            cmd += ["--out", str(tmp_path / "o")]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        assert p.returncode == 2, (args, p.stdout, p.stderr)
        assert named in p.stderr and "Traceback" not in p.stderr, (args, p.stderr)
    helped = subprocess.run([sys.executable, "-m", "nao_cpg.evolve", "--help"],
                            capture_output=True, text=True)
    assert helped.returncode == 0 and "--transfer N" in helped.stdout
    # Listed once: as the module's options, not again among the command's.
    assert "MuJoCo's check (run by" not in helped.stdout, helped.stdout
    assert helped.stdout.count("--transfer-contact <CONTACT>") == 0, helped.stdout
