"""The acceptance check (nao_cpg.acceptance): each of its rules is applied and named, the
project's best gait meets it, a known artifact does not, and bad input exits with code 2."""

import pathlib

import pytest

pytest.importorskip("mujoco", reason="the mujoco package is not installed (pip install mujoco)")

import nao_cpg  # noqa: E402
from nao_cpg import acceptance  # noqa: E402

GAITS = pathlib.Path(__file__).resolve().parents[3] / "gaits"
SEED_3 = GAITS / "seed-3-gait.json"
SEED_2 = GAITS / "evolved-seed-2.json"


def _summary(falls: int, distance_m: float) -> dict[str, float]:
    return {"runs": 7, "falls": falls, "distance_m": distance_m}


NOMINAL = {"distance_m": 1.8, "fell": False, "lateral_deviation_m": 0.01}


def _missing(nominal: dict[str, object] | None = None, seconds: float = 16.0,
             rapier: tuple[int, float] = (0, 1.8), fine: tuple[int, float] = (0, 1.7),
             mujoco: tuple[int, float] = (1, 1.2)) -> list[str]:
    return acceptance.judge({**NOMINAL, **(nominal or {})}, seconds, _summary(*rapier),
                            _summary(*fine), _summary(*mujoco))


def test_a_walk_that_holds_everywhere_misses_nothing() -> None:
    assert _missing() == []


def test_no_ratio_is_taken_of_a_distance_that_is_not_forward() -> None:
    assert _missing(rapier=(0, 0.0), fine=(0, -0.2), mujoco=(0, -0.3)) == []


@pytest.mark.parametrize(("case", "named"), [
    ({"nominal": {"distance_m": 1.5}}, "0.094 m/s, below 0.10"),
    ({"nominal": {"fell": True}}, "the nominal walk falls"),
    ({"nominal": {"lateral_deviation_m": 0.06}}, "0.060 m off the line"),
    ({"seconds": 10.0, "nominal": {"distance_m": 1.2}}, "walks 10 s, not 16"),
    ({"rapier": (1, 1.8)}, "falls in 1 of 7 runs in Rapier"),
    ({"fine": (2, 1.7)}, "falls in 2 of 7 at the finer step"),
    ({"fine": (0, 1.0)}, "walks 1.000 m at the finer step, below 60% of Rapier's 1.800 m"),
    ({"mujoco": (2, 1.2)}, "falls in 2 of 7 in MuJoCo"),
    ({"mujoco": (0, 1.0)}, "walks 1.000 m in MuJoCo, below 60%"),
])
def test_each_rule_is_named_when_missed(case: dict[str, object], named: str) -> None:
    missing = _missing(**case)  # type: ignore[arg-type]
    assert len(missing) == 1 and named in missing[0], missing


def _run(**kw: object) -> dict[str, object]:
    return {"distance_m": 1.8, "fell": False, "swings": 40, "forward_slip_m": 0.3,
            "stepping": True, **kw}


def test_slides_stops_and_veers_are_noted_not_failed() -> None:
    straight = {"lateral_deviation_m": 0.04, "swings": 38}
    runs = [_run() for _ in range(7)]
    assert acceptance.notes(runs, straight) == []
    slide = acceptance.notes([_run(swings=2, stepping=False), *runs[1:]], straight)
    assert slide == ["slides in Rapier: 2 swings, forward slip 0.30 of 1.80 m"]
    assert acceptance.notes(runs, {**straight, "lateral_deviation_m": 1.3}) == [
        "veers in MuJoCo: 1.30 m off the line (median), 38 swings"]
    # Stepping unpushed and standing after two of the pushes; a pushed fall is the judge's.
    stands = [*runs[:4], _run(swings=1, distance_m=0.19, stepping=False),
              _run(swings=0, distance_m=0.17, stepping=False),
              _run(fell=True, stepping=False)]
    assert acceptance.notes(stands, straight) == [
        "stops stepping in 2 of Rapier's 6 pushed runs (fewest: 0 swings, 0.17 m)"]
    # A nominal fall is the judge's too, and it is no slide.
    assert acceptance.notes([_run(fell=True, stepping=False), *runs[1:]], straight) == []


def test_the_best_gait_meets_it_and_an_artifact_does_not(
        capsys: pytest.CaptureFixture[str], tmp_path: pathlib.Path) -> None:
    run = tmp_path / "run"
    run.mkdir()
    (run / "best.json").write_bytes(SEED_3.read_bytes())  # a search folder names its best.json
    assert acceptance.main([str(run), str(SEED_2), "--runs", "2"]) == 1
    out = capsys.readouterr().out
    rows = [line for line in out.splitlines() if line.startswith("| ")]
    assert rows[1].startswith(f"| {run / 'best.json'} (open loop") and rows[1].endswith("| yes |")
    assert rows[2].startswith(f"| {SEED_2} (") and rows[2].endswith("| no |")
    assert f"{SEED_2}: misses the nominal walk falls" in out
    assert f"{run / 'best.json'}: note: slides" not in out  # it steps
    assert "1 of 2 meet the acceptance" in out


def test_the_figures_are_the_gaits_own_walks() -> None:
    result = acceptance.check(SEED_3, runs=1)
    walked = nao_cpg.walk(str(SEED_3))
    assert result["nominal"]["distance_m"] == walked.distance_m
    assert result["velocity_mps"] == pytest.approx(walked.distance_m / 16.0)
    assert result["fine"]["dt"] == 0.001 and result["mujoco"]["dt"] == 0.00025
    # The finer step is a different walk, not the default's again.
    assert result["fine"]["distance_m"] != result["rapier"]["distance_m"]
    assert result["missing"] == []


@pytest.mark.parametrize(("args", "message"), [
    (["no-such-gait.json"], "no gait file at no-such-gait.json"),
    ([str(GAITS)], "best.json"),  # a folder without a best.json
    ([str(SEED_3), "--runs", "0"], "--runs must be at least 1"),
    ([str(SEED_3), "--fine-dt", "0.002"], "is not finer than the gait's 0.002 s"),
    ([str(SEED_3), "--fine-dt", "nan"], "must be positive"),
])
def test_bad_input_is_named(args: list[str], message: str,
                            capsys: pytest.CaptureFixture[str]) -> None:
    assert acceptance.main(args) == 2
    err = capsys.readouterr().err
    assert "acceptance: error:" in err and message in err, err
