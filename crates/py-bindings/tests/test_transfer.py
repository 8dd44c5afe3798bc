"""`python -m nao_cpg.evolve --transfer N`: each generation's best are walked again in MuJoCo and
keep the lower score; the rule, its log, its resume after a kill, Ray, and its refusals; and
`--transfer-kept`, the same check on what a search with `--keep-pushes` keeps."""

from __future__ import annotations

import csv
import json
import pathlib
import subprocess
import sys
from types import ModuleType
from typing import Any

import pytest
from test_evolve import evolve, kill_after_a_checkpoint, ray_address, result

import nao_cpg
from nao_cpg import transfer
from nao_cpg.spec import KeepBy, Shaping
from nao_cpg.transfer import TransferCheck, TransferSettings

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

    def walk(genes: list[list[float]]) -> list[dict[str, Any]]:
        asked.extend(g[0] for g in genes)
        return [mujoco[g[0]] for g in genes]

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

    def walk(genes: list[list[float]]) -> list[dict[str, Any]]:
        asked.extend(g[0] for g in genes)
        return [mujoco[g[0]] for g in genes]

    check = TransferCheck(TransferSettings(best=0, kept=True), Shaping(), 16.0, walk,
                          tmp_path / "log.csv")
    genes = [[float(i)] * 11 for i in range(4)]
    # Keep scores: 0 held (the falls rule's "no bound"), 1 fell under a push, 2 and 3 held.
    after = check.adjust_kept(5, genes, [sys.float_info.max, 0.0, 3.0, 9.0])
    assert asked == [0.0, 2.0, 3.0]
    assert after == [4.0, 0.0, 0.0, 9.0]  # MuJoCo's 4.0; 2 falls there; 3's 16.0 is no lower
    rows = log_rows(tmp_path / "log.csv")
    assert [r["check"] for r in rows] == ["kept"] * 3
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


def test_a_run_checking_what_it_keeps_reports_a_genome_mujoco_walks(tmp_path: pathlib.Path) -> None:
    out = tmp_path / "run"
    evolve(out, "--population", "16", "--seconds", "8", "--seed", "10", "--quiet",
           "--generations", "3", "--elites", "2", "--keep-pushes", "2", "--keep-by", "falls",
           "--transfer-kept", "--transfer-contact", "stiff")
    assert json.loads((out / transfer.SETTINGS_FILE).read_text()) == {
        "best": 0, "contact": "stiff", "kept": True}
    rows = log_rows(out)
    assert rows and {r["check"] for r in rows} == {"kept"}
    best = json.loads((out / "best.json").read_text())
    genes = [best["params"][name] for name in nao_cpg.GENE_NAMES]
    mine = [r for r in rows if json.loads(r["genes"]) == pytest.approx(genes, rel=1e-6)]
    assert mine, "the reported best was never walked in MuJoCo"
    # By falls, the cross-check's verdict decides: MuJoCo stood and went 60% of Rapier's way.
    assert mine[0]["mujoco_fell"] == "False"
    assert float(mine[0]["mujoco_distance_m"]) >= 0.6 * float(mine[0]["rapier_distance_m"]) > 0
    assert best["fitness"] > 0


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


def test_a_killed_run_resumes_to_the_same_result_and_log(tmp_path: pathlib.Path) -> None:
    args = [*SMALL, "--generations", "4"]
    whole = tmp_path / "whole"
    evolve(whole, *args)
    killed = tmp_path / "killed"
    kill_after_a_checkpoint(evolve(killed, *args, wait=False), killed)
    evolve(killed, "--resume", str(killed), "--quiet")
    assert result(killed) == result(whole)
    assert log_rows(killed) == log_rows(whole)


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
        (["--resume", str(done), "--transfer", "2"], "--transfer-kept and --transfer-contact are refused"),
        (["--resume", str(done), "--transfer-kept"], "--transfer-kept and --transfer-contact are refused"),
        (["--transfer-kept"], "it needs --keep-pushes N"),
        (["--resume", str(corrupt)], "transfer.json is not a transfer check's settings"),
    ]
    for args, named in cases:
        cmd = [sys.executable, "-m", "nao_cpg.evolve", *args, "--population", "4", "--seconds", "1"]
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
