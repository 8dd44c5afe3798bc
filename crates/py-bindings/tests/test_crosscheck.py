"""MuJoCo as a second engine (nao_cpg.mujoco_nao, nao_cpg.crosscheck): the MuJoCo robot
stands, its servo is the closed form, its sensors are current, a foot-shuffling gait is
reported as not transferring, a stepping gait as transferring, both engines measure the same
foot slip, and bad input exits with code 2 and a message."""

import dataclasses
import json
import math
import pathlib
import subprocess
import sys

import numpy as np
import numpy.typing as npt
import pytest

pytest.importorskip("mujoco", reason="the mujoco package is not installed (pip install mujoco)")

from nao_cpg import crosscheck, mujoco_nao  # noqa: E402
from nao_cpg.spec import Feedback, WalkSpec, replay  # noqa: E402

DOCS = pathlib.Path(__file__).resolve().parents[3] / "gaits"
SEED_2 = DOCS / "evolved-seed-2.json"
TRAVERSE = DOCS / "traverse-gait.json"
GYRO = DOCS / "gyro-gait.json"
SLIDE = DOCS / "slide-gait.json"
STEP_CREDIT = DOCS / "step-credit-gait.json"
SEED_3 = DOCS / "seed-3-gait.json"
JUMP = DOCS / "jump-gait.json"


def test_the_mujoco_robot_stands_on_its_weight() -> None:
    nao = mujoco_nao.NaoMujoco()
    weight = nao.robot.total_mass() * mujoco_nao.GRAVITY
    assert len(nao.robot.links) >= 25
    assert nao.total_mass() == pytest.approx(nao.robot.total_mass(), rel=1e-9)
    recorder = mujoco_nao.WalkRecorder()
    recorder.record(nao.time(), nao.sensors())
    late = []
    for k in range(1000):  # 10 s
        s = nao.step_control()
        assert not recorder.record(nao.time(), s), f"fell at {nao.time():.2f} s"
        if k >= 100:
            late.append(sum(s.foot_n))
    assert min(late) == pytest.approx(weight, rel=0.05)
    assert max(late) == pytest.approx(weight, rel=0.05)
    assert abs(s.pitch) < 0.05 and abs(s.roll) < 0.01
    assert abs(recorder.metrics()["forward_slip_m"]) < 1e-3, "the standing feet slipped"


def _knee() -> mujoco_nao.ServoJoint:
    return next(s for s in mujoco_nao.servo_model() if s.name == "LKneePitch")


def test_the_servo_matches_the_closed_form() -> None:
    servo = _knee()
    # Unsaturated, on a link as light as the NAO's: I q'' + kd q' + kp q = kp target.
    inertia, target = 3e-4, 0.02
    t, q, _ = mujoco_nao.servo_response(servo, inertia, target, 0.1)
    kp, kd = servo.kp, servo.kd
    disc = math.sqrt(kd * kd - 4 * inertia * kp)
    r1, r2 = (-kd + disc) / (2 * inertia), (-kd - disc) / (2 * inertia)
    closed = target * (1 + (r2 * np.exp(r1 * t) - r1 * np.exp(r2 * t)) / (r1 - r2))
    assert np.max(np.abs(q - closed)) < 0.03 * target
    # Stable on a ten times lighter link too.
    _, q_light, _ = mujoco_nao.servo_response(servo, inertia / 10, target, 0.1)
    assert abs(q_light[-1] - target) < 1e-3 * target

    # Saturated: the effort limit, then the torque-speed line, on a heavy link.
    inertia, target = 0.01, 1.5
    t, q, qd = mujoco_nao.servo_response(servo, inertia, target, 0.06)
    e, stall, w = servo.effort_nm, servo.stall_nm, servo.velocity_rad_s
    v1 = w * (1 - e / stall)
    t1, a = inertia * v1 / e, stall / (inertia * w)
    speed = np.where(t < t1, e / inertia * t, w - (w - v1) * np.exp(-a * (t - t1)))
    angle = np.where(
        t < t1,
        0.5 * e / inertia * t**2,
        0.5 * e / inertia * t1**2 + w * (t - t1) - (w - v1) / a * (1 - np.exp(-a * (t - t1))),
    )
    assert np.max(np.abs(q - angle)) < 2e-3
    assert qd[-1] == pytest.approx(speed[-1], rel=0.01)
    assert np.all(qd <= w + 1e-9), "the motor never runs faster than its no-load speed"


def _currency(gyro: npt.NDArray[np.float64], pitch: npt.NDArray[np.float64]) -> tuple[float, float]:
    """Correlations of gyro[s] with (pitch[s] - pitch[s-1]) / dt and with
    (pitch[s-1] - pitch[s-2]) / dt."""
    dt = mujoco_nao.CONTROL_DT
    g = gyro[2:]
    now = (pitch[2:] - pitch[1:-1]) / dt
    before = (pitch[1:-1] - pitch[:-2]) / dt
    return float(np.corrcoef(g, now)[0, 1]), float(np.corrcoef(g, before)[0, 1])


def test_the_sensors_are_current() -> None:
    trace: list[mujoco_nao.Sensors] = []
    m = mujoco_nao.walk_mujoco(TRAVERSE, spec=WalkSpec(seconds=6.0), trace=trace)
    assert not m["fell"] and m["swings"] > 5, m
    skip = 150  # after the start-up ramp
    pitch = np.array([s.pitch for s in trace])[skip:]
    gyro = np.array([s.gyro[1] for s in trace])[skip:]
    now, before = _currency(gyro, pitch)
    assert now > before + 0.02, (now, before)
    # A gyro one control period stale fails the same check.
    stale_now, stale_before = _currency(gyro[:-1], pitch[1:])
    assert not stale_now > stale_before + 0.02, (stale_now, stale_before)


def test_a_foot_shuffling_gait_does_not_transfer() -> None:
    result = crosscheck.crosscheck(SEED_2, runs=3)  # its replay: open loop
    v = result["verdict"]["soft"]
    assert v["transfers"] is False, result
    assert v["reason"]
    assert "does not transfer" in crosscheck.format_table(result)


def test_a_stepping_gait_with_gyro_feedback_transfers_under_both_contacts() -> None:
    # The step-credit gait with gyro feedback alone: in both engines it steps (tens of swings)
    # and falls in no more than 1 of 7 runs, and MuJoCo covers at least 60% of Rapier's
    # distance.
    spec = dataclasses.replace(replay(STEP_CREDIT), feedback=Feedback(gyro=0.06))
    result = crosscheck.crosscheck(STEP_CREDIT, runs=7, spec=spec, contacts=("soft", "stiff"))
    feedback = result["walk"]["feedback"]
    assert feedback["gyro"] == pytest.approx(0.06), feedback
    assert not feedback["phase_reset"] and not feedback["pose_control"], feedback
    assert result["rapier"]["swings"] >= 20, result["rapier"]
    for contact in ("soft", "stiff"):
        assert result["verdict"][contact]["transfers"] is True, result["verdict"][contact]
        assert result["mujoco"][contact]["swings"] >= 15, result["mujoco"][contact]
    # It walks by stepping, not sliding: in each engine its feet's forward slip is under a
    # tenth of its distance (they slip back, 0.1-0.17 m), and its swings make the distance.
    for s in [result["rapier"], *result["mujoco"].values()]:
        assert s["forward_slip_m"] < 0.1 * s["distance_m"], s
        assert s["swing_advance_m"] > 0.7 * s["distance_m"], s
    assert "transfers" in crosscheck.format_table(result)


def test_a_gait_that_slides_its_soles_slips_for_much_of_its_distance_in_both_engines() -> None:
    # At most one swing in 16 s: its soles slide, the swings make under a tenth of the
    # distance, and the forward slip is over 40% of it in Rapier and in MuJoCo's soft contacts
    # alike, the engines' measure of the same thing.
    result = crosscheck.crosscheck(SLIDE, runs=1)
    for s in (result["rapier"], result["mujoco"]["soft"]):
        assert s["swings"] <= 1, s
        assert s["forward_slip_m"] > 0.4 * s["distance_m"] > 0.0, s
        assert s["swing_advance_m"] < 0.1 * s["distance_m"], s


def test_the_rigid_contacts_are_the_limit_of_stiffening_mujocos_contact() -> None:
    # The jump gait's nominal walk: at the rigid contacts' step (0.25 ms, time constant 1 ms)
    # and at half of it the swings carry the feet as far (within 5%), where the stiff
    # contacts' 4 ms time constant at 1 ms carries them much less far. Rapier's swings, whose
    # default contact is the rigid one's law, carry the best gait's feet as far as MuJoCo's
    # rigid ones do (the jump gait's 16% less far).
    def walk(contact: mujoco_nao.Contact, dt: float) -> dict[str, float]:
        return mujoco_nao.walk_mujoco(JUMP, sim=mujoco_nao.NaoMujoco(contact=contact, dt=dt))

    rigid = walk("rigid", mujoco_nao.RIGID_DT)
    finer = walk("rigid", mujoco_nao.RIGID_DT / 2)
    stiff = walk("stiff", mujoco_nao.PHYSICS_DT)
    for m in (rigid, finer):
        assert not m["fell"] and m["swings"] >= 40, m
    gap = abs(rigid["swing_advance_m"] - finer["swing_advance_m"])
    assert gap < 0.05 * rigid["swing_advance_m"], (rigid, finer)
    assert abs(stiff["swing_advance_m"] - rigid["swing_advance_m"]) > 3 * gap, (stiff, rigid)
    result = crosscheck.crosscheck(SEED_3, runs=1, contacts=("rigid",))
    rapier, rigid = result["rapier"], result["mujoco"]["rigid"]
    assert rapier["swings"] >= 50 and rigid["swings"] >= 50, result
    assert rapier["swing_advance_m"] == pytest.approx(rigid["swing_advance_m"], rel=0.1)
    with pytest.raises(ValueError, match="rigid contacts need a physics step"):
        mujoco_nao.NaoMujoco(contact="rigid", dt=mujoco_nao.PHYSICS_DT)


def _run(args: list[str], tmp_path: pathlib.Path) -> tuple[int, str]:
    proc = subprocess.run(
        [sys.executable, "-m", "nao_cpg.crosscheck", *args],
        capture_output=True, text=True, cwd=tmp_path, timeout=60,
    )
    assert "Traceback" not in proc.stderr, proc.stderr
    return proc.returncode, proc.stderr


def test_bad_input_exits_2_naming_the_problem(
    tmp_path: pathlib.Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, err = _run(["missing.json"], tmp_path)
    assert code == 2 and "missing.json" in err, err
    bad = tmp_path / "bad.json"
    bad.write_text("{ not json")
    no_params = tmp_path / "no-params.json"
    no_params.write_text(json.dumps({"fitness": 1.0}))
    short = tmp_path / "short.json"
    short.write_text(json.dumps({"params": {"kf": 0.3}}))
    bare = tmp_path / "bare.json"
    bare.write_text(json.dumps(json.loads(GYRO.read_text(encoding="utf-8"))["params"]))
    cases = [
        ([str(bad)], "not JSON"),
        ([str(no_params)], "params"),
        ([str(short)], "params"),
        ([str(SEED_2), "--runs", "0"], "--runs"),
        ([str(SEED_2), "--runs", "many"], "--runs"),
        ([str(SEED_2), "--contact", "wet"], "--contact"),
        ([str(SEED_2), "--reset-method", "skip"], "--reset-method"),
        ([str(SEED_2), "--gyro", "nan"], "gyro"),
        ([str(SEED_2), "--open-loop", "--gyro", "0.06"], "--open-loop"),
        ([str(SEED_2), "--mujoco-dt", "0.003"], "MuJoCo step"),
        (["table4", "--write"], "--write"),
        ([str(bare), "--write"], "--write"),
        ([str(SEED_2), "--open-loop", "--closed-loop"], "--closed-loop"),
    ]
    for args, word in cases:
        assert crosscheck.main(args) == 2, args
        err = capsys.readouterr().err
        assert word in err, (args, err)
    # Without mujoco: a message saying how to install it.
    proc = subprocess.run(
        [sys.executable, "-c",
         "import sys; sys.modules['mujoco'] = None\n"
         "from nao_cpg import crosscheck\n"
         f"sys.exit(crosscheck.main([{str(SEED_2)!r}]))"],
        capture_output=True, text=True, timeout=60,
    )
    assert proc.returncode == 2 and "mujoco" in proc.stderr, proc.stderr
    assert "Traceback" not in proc.stderr


def test_options_replace_parts_of_the_gaits_replay_and_write_stores_the_result(
    tmp_path: pathlib.Path, capsys: pytest.CaptureFixture[str]
) -> None:
    gait = tmp_path / "gyro.json"
    gait.write_text(GYRO.read_text(encoding="utf-8"), encoding="utf-8")
    before = json.loads(gait.read_text(encoding="utf-8"))
    args = [str(gait), "--runs", "1", "--seconds", "2", "--gyro", "0.03", "--write", "--json"]
    assert crosscheck.main(args) == 0
    result = json.loads(capsys.readouterr().out)
    walk = result["walk"]
    assert walk["seconds"] == 2.0 and walk["feedback"]["gyro"] == pytest.approx(0.03)
    assert walk["feedback"]["reset_method"] == before["replay"]["feedback"]["reset_method"]
    after = json.loads(gait.read_text(encoding="utf-8"))
    stored = after.pop("crosscheck")
    before.pop("crosscheck", None)
    assert after == before, "--write changes the crosscheck field only"
    assert stored["transfers"] == crosscheck.summary_line(result)
    assert stored["rapier"] == result["rapier"] and stored["mujoco"] == result["mujoco"]
    assert "--gyro 0.03" in stored["how"], stored["how"]
    assert "Rapier gyro 0.03, flat, 2 s," in stored["how"], stored["how"]
