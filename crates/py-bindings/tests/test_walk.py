"""A simulated walk from Python: its metrics agree with its numpy
trajectories, open loop its pacemaker is exactly the free network's, it is
the walk fitness the GA uses, it is reproducible, it takes the course, the
time step, the URDF, the feedback and the pushes its spec gives, by default
the walk the gait replays, it says whether it steps as the search judges it, and it releases
the GIL."""

import json
import re
import pathlib
import threading

import numpy as np
import pytest

import nao_cpg
from nao_cpg.spec import Course, Experiment, Feedback, Physics, RandomCourse, WalkSpec

TABLE_4 = nao_cpg.CpgParams.table_4()
GAITS = pathlib.Path(__file__).resolve().parents[3] / "gaits"


@pytest.fixture(scope="module")
def open_walk() -> nao_cpg.WalkResult:
    return nao_cpg.walk(TABLE_4, WalkSpec())  # the paper's evaluation: 16 s, open loop


def test_metrics_agree_with_the_trajectories(open_walk: nao_cpg.WalkResult) -> None:
    r = open_walk
    n = len(r)
    assert r.dt == pytest.approx(0.01)  # a row per 10 ms control period
    assert n == round(16.0 / r.dt) if not r.fell else n < round(16.0 / r.dt)
    # One row after each control step.
    np.testing.assert_allclose(r.t, r.dt * np.arange(1, n + 1), rtol=1e-6)  # f32 steps
    assert r.torso.shape == (n, 3) and r.torso.dtype == np.float64
    joints = len(r.joint_names)
    assert joints >= 12 and "LHipPitch" in r.joint_names and "RAnkleRoll" in r.joint_names
    for name in ("joint_angles", "joint_targets"):
        a = getattr(r, name)
        assert a.shape == (n, joints) and a.dtype == np.float32, name
    assert r.fsr.shape == (n, 2, 4) and r.fsr.dtype == np.float32
    for name in ("trunk_pitch", "trunk_roll", "pacemaker"):
        assert getattr(r, name).shape == (n,), name
    assert r.resets.dtype == np.bool_
    # The metrics are those of the torso's path from its start.
    assert r.torso_start.shape == (3,) and r.torso_start[2] > 0.2
    assert r.distance_m == r.torso[-1, 0] - r.torso_start[0]
    assert r.lateral_deviation_m == abs(r.torso[-1, 1] - r.torso_start[1])
    assert r.max_lateral_deviation_m == np.max(np.abs(r.torso[:, 1] - r.torso_start[1]))
    assert r.duration_s == pytest.approx(r.t[-1])
    assert r.velocity_mps == pytest.approx(r.distance_m / r.duration_s)
    assert r.fell == (r.fall_time_s is not None)
    expected = 0.0 if r.strongly_oscillates else 80 * r.velocity_mps - 100 * r.lateral_deviation_m
    assert r.fitness == pytest.approx(expected, abs=1e-12)
    # Open loop: no reset, and the standing robot's weight is on its feet.
    assert r.open_loop and r.phase_resets == 0 and not r.resets.any()
    weight = r.fsr[0].sum()
    assert weight == pytest.approx(5.305 * 9.81, rel=0.25)
    # The servos follow their targets.
    assert np.median(np.abs(r.joint_angles - r.joint_targets)) < 0.05
    assert "WalkResult(distance_m=" in repr(r)


def test_swings_are_the_intervals_without_foot_force(open_walk: nao_cpg.WalkResult) -> None:
    # A swing: at least 0.1 s in which a foot's sensors read no force, counted when the foot
    # lands again; the walk's count must be the one its FSR trajectory shows.
    r = open_walk
    unloaded = r.fsr.sum(axis=2) <= 0.0
    swings = 0
    for side in range(2):
        start = None
        for k in range(len(r)):
            if unloaded[k, side]:
                start = r.t[k] if start is None else start
            elif start is not None:
                swings += r.t[k] - start >= 0.1 - 1e-9
                start = None
    assert swings > 0 and r.swings == swings
    assert 0.0 < r.swing_clearance_m < 0.1


@pytest.mark.parametrize(("gait", "steps"), [("seed-3-gait.json", True),
                                             ("slide-gait.json", False)])
def test_stepping_is_the_searchs_rule(gait: str, steps: bool) -> None:
    # The rule of `--keep-by steps`, on a gait that steps and one that slides its feet.
    w = nao_cpg.walk(str(GAITS / gait))
    seconds = 16.0
    assert w.stepping is steps
    assert w.stepping is (not w.fell and w.swings >= nao_cpg.MIN_SWING_RATE_HZ * seconds
                          and w.forward_slip_m <= nao_cpg.MAX_SLIP_SHARE * w.distance_m)


def test_open_loop_the_pacemaker_is_the_free_network(open_walk: nao_cpg.WalkResult) -> None:
    r = open_walk
    # The walk runs the network 3 s on its own first (300 control periods of 10 ms).
    warmup = round(3.0 / r.dt)
    free = nao_cpg.Network(TABLE_4).run(warmup + len(r), dt=r.dt)
    np.testing.assert_array_equal(r.pacemaker, free.pacemaker[warmup:])
    # And the joints are driven at the CPG's frequency (over 16 s: Table 4's gait falls within
    # 3 s, and open loop the targets do not depend on the body).
    full = nao_cpg.walk(TABLE_4, WalkSpec(stop_on_fall=False))
    hip = full.joint_targets[:, full.joint_names.index("LHipPitch")]
    spectrum = np.abs(np.fft.rfft(hip - hip.mean()))
    peak = np.fft.rfftfreq(len(full), full.dt)[np.argmax(spectrum)]
    expected = 1.0 / nao_cpg.OscillatorParams().period(TABLE_4.kf)
    assert peak == pytest.approx(expected, abs=1.5 / (len(full) * full.dt))


def test_the_walk_is_the_ga_fitness_and_reproducible(open_walk: nao_cpg.WalkResult) -> None:
    [fitness] = nao_cpg.walk_fitness([TABLE_4.genes])
    assert fitness == open_walk.fitness
    again = nao_cpg.walk(list(TABLE_4.genes.astype(float)), WalkSpec())
    np.testing.assert_array_equal(again.torso, open_walk.torso)
    np.testing.assert_array_equal(again.joint_angles, open_walk.joint_angles)
    # The closed loop (phase resetting, pose control) is another walk.
    closed = nao_cpg.walk(TABLE_4, WalkSpec(seconds=4.0, feedback=Feedback.paper()))
    assert not closed.open_loop and open_walk.open_loop
    assert closed.phase_resets == int(closed.resets.sum())
    assert not np.array_equal(closed.joint_targets[:50], open_walk.joint_targets[:50])


def test_a_fall_stops_the_walk_unless_told_otherwise() -> None:
    # Table 3's upper bounds throw the robot over at once.
    upper = nao_cpg.CpgParams.bounds()[:, 1]
    r = nao_cpg.walk(upper, WalkSpec(seconds=4.0))
    assert r.fell and r.fitness == 0.0
    assert r.fall_time_s == pytest.approx(r.t[-1])
    assert len(r) < round(4.0 / r.dt)
    on = nao_cpg.walk(upper, WalkSpec(seconds=4.0, stop_on_fall=False))
    assert len(on) == round(4.0 / on.dt)
    assert on.fall_time_s == r.fall_time_s and on.distance_m == r.distance_m
    np.testing.assert_array_equal(on.torso[: len(r)], r.torso)


JUMP_GAIT = pathlib.Path(__file__).parents[3] / "gaits/jump-gait.json"


def test_obstacles_and_course_files(tmp_path: pathlib.Path, open_walk: nao_cpg.WalkResult) -> None:
    # Obstacles from 0.2 m on, which the jump gait reaches (0.9 m in 16 s on flat ground).
    flat = nao_cpg.walk(JUMP_GAIT, WalkSpec())
    rough = nao_cpg.walk(JUMP_GAIT, WalkSpec(ground=RandomCourse(seed=1, obstacles=10)))
    assert rough.obstacles == 10 and flat.distance_m > 0.2
    course = json.loads(rough.course)
    assert len(course["obstacles"]) == 10
    assert not np.array_equal(rough.torso, flat.torso[: len(rough)])
    other = nao_cpg.walk(
        JUMP_GAIT, WalkSpec(seconds=0.1, ground=RandomCourse(seed=2, obstacles=10))
    )
    assert other.course != rough.course
    # The same course from a file is the same walk.
    path = tmp_path / "course.json"
    path.write_text(rough.course)
    from_file = nao_cpg.walk(JUMP_GAIT, WalkSpec(ground=Course.from_file(path)))
    np.testing.assert_array_equal(from_file.torso, rough.torso)
    assert json.loads(open_walk.course) == {"obstacles": []}


def test_a_gait_file_is_its_genes(tmp_path: pathlib.Path) -> None:
    gait = json.loads(JUMP_GAIT.read_text())
    genes = nao_cpg.CpgParams.from_dict(gait["params"])
    by_path = nao_cpg.walk(JUMP_GAIT, WalkSpec(seconds=1.0))
    np.testing.assert_array_equal(by_path.torso, nao_cpg.walk(genes, WalkSpec(seconds=1.0)).torso)
    with pytest.raises(nao_cpg.InputFileNotFoundError, match="missing.json"):
        nao_cpg.walk(str(tmp_path / "missing.json"))
    bad = tmp_path / "bad.json"
    bad.write_text('{"params": {"kf": 0.3}}')
    with pytest.raises(nao_cpg.InvalidParameterError, match="missing field `GAIN1`"):
        nao_cpg.Pilot(bad)
    # The MuJoCo side reads the same genes through the same reader.
    assert nao_cpg.gait_genes(JUMP_GAIT) == [float(g) for g in genes.genes]
    assert nao_cpg.gait_genes() == [float(g) for g in nao_cpg.CpgParams.table_4().genes]
    with pytest.raises(nao_cpg.InvalidParameterError, match="bad.json"):
        nao_cpg.gait_genes(bad)


def test_time_step_and_urdf(tmp_path: pathlib.Path) -> None:
    r = nao_cpg.walk(None, WalkSpec(seconds=1.0, physics=Physics(dt=0.01)))
    assert len(r) == 100 and r.dt == pytest.approx(0.01)
    np.testing.assert_allclose(r.t, 0.01 * np.arange(1, 101), rtol=1e-6)
    # The built-in URDF written to a file is the built-in NAO...
    urdf = nao_cpg.nao_urdf()
    assert "<robot" in urdf and "LHipPitch" in urdf
    path = tmp_path / "nao.urdf"
    path.write_text(urdf)
    one_second = WalkSpec(seconds=1.0)
    builtin = nao_cpg.walk(None, one_second)
    np.testing.assert_array_equal(nao_cpg.walk(None, one_second, urdf=path).torso, builtin.torso)
    # ...and a heavier torso is another robot.
    heavy = tmp_path / "heavy.urdf"
    heavy.write_text(re.sub(r'<mass value="[^"]+"', '<mass value="2.0"', urdf, count=1))
    assert heavy.read_text() != urdf
    assert not np.array_equal(nao_cpg.walk(None, one_second, urdf=heavy).torso, builtin.torso)


def test_a_walk_releases_the_gil() -> None:
    ticks = 0
    stop = threading.Event()

    def count() -> None:
        nonlocal ticks
        while not stop.is_set():
            ticks += 1

    thread = threading.Thread(target=count)
    thread.start()
    try:
        before = ticks
        nao_cpg.walk(None, WalkSpec(seconds=60.0, stop_on_fall=False))
        during = ticks - before
    finally:
        stop.set()
        thread.join()
    # Holding the GIL would let the counter run only at switch intervals.
    assert during > 1000


def _departure(w: nao_cpg.WalkResult, start: float, end: float) -> float:
    """Largest departure of the 1 s mean trunk pitch, from 2 s after `start`
    to `end`, from its mean over the 3 s before `start`."""
    dt = float(w.t[1] - w.t[0])
    window = round(1.0 / dt)
    mean = np.convolve(w.trunk_pitch, np.ones(window) / window, mode="valid")
    t = w.t[window - 1 :]
    base = mean[(t >= start - 3.0) & (t < start)].mean()
    return float(np.abs(mean[(t >= start + 2.0) & (t <= end)] - base).max())


def test_gyro_feedback_reaches_the_walk() -> None:
    gait = json.loads((pathlib.Path(__file__).parents[3] / "gaits/gyro-gait.json").read_text())
    params = nao_cpg.CpgParams.from_dict(gait["params"])
    plain = nao_cpg.walk(params, WalkSpec(seconds=4.0))
    gyro = nao_cpg.walk(params, WalkSpec(seconds=4.0, feedback=Feedback(gyro=0.06)))
    # The ankle targets move with the trunk's pitch rate: the walks part.
    ankle = plain.joint_names.index("LAnklePitch")
    assert not np.array_equal(plain.joint_targets[:, ankle], gyro.joint_targets[:, ankle])
    assert plain.open_loop and not gyro.open_loop
    with pytest.raises(nao_cpg.InvalidParameterError, match="k_g"):
        nao_cpg.walk(params, WalkSpec(seconds=1.0, feedback=Feedback(gyro=-0.1)))


def test_by_default_a_walk_is_the_walk_its_gait_replays() -> None:
    # Bare genes: the paper's feedback on flat ground, 16 s, as `nao-cpg walk --params` has it.
    paper = nao_cpg.walk(TABLE_4, WalkSpec(feedback=Feedback.paper()))
    default = nao_cpg.walk(TABLE_4)
    assert not default.open_loop
    np.testing.assert_array_equal(default.joint_targets, paper.joint_targets)
    assert np.array_equal(nao_cpg.walk().torso, default.torso)
    # A gait file: its own replay (the gyro gait's gyro feedback alone).
    gait = pathlib.Path(__file__).parents[3] / "gaits/gyro-gait.json"
    replay = json.loads(gait.read_text())["replay"]
    own = nao_cpg.walk(gait)
    spec = Experiment.from_json(json.dumps({"version": 1, "walk": replay})).walk
    assert spec.feedback == Feedback(gyro=0.06)
    assert own.distance_m == nao_cpg.walk(gait, spec).distance_m
