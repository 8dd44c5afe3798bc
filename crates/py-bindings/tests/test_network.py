"""The network's batch run returns arrays of the documented shapes and
dtypes, the hips swing in anti-phase, and batch runs release the GIL."""

import threading

import numpy as np
import pytest

import nao_cpg

STEPS = 3000  # 30 s at 10 ms


@pytest.fixture(scope="module")
def run() -> nao_cpg.NetworkRun:
    return nao_cpg.Network().run(STEPS, dt=0.01)


def test_shapes_and_dtypes(run: nao_cpg.NetworkRun) -> None:
    assert run.t.shape == (STEPS,) and run.t.dtype == np.float64
    assert run.pacemaker.shape == (STEPS,) and run.pacemaker.dtype == np.float32
    assert run.outputs.shape == (STEPS, 13) and run.outputs.dtype == np.float32
    assert run.targets.shape == (STEPS, 24) and run.targets.dtype == np.float32
    assert run.joint_names == nao_cpg.JOINT_NAMES == nao_cpg.Network.joint_names
    np.testing.assert_array_equal(run.pacemaker, run.outputs[:, nao_cpg.Network.pacemaker])
    assert run.outputs.flags.c_contiguous and run.targets.flags.c_contiguous


def test_hip_pitches_swing_in_anti_phase(run: nao_cpg.NetworkRun) -> None:
    half = STEPS // 2  # after the transient
    left = run.target("LHipPitch")[half:].astype(np.float64)
    right = run.target("RHipPitch")[half:].astype(np.float64)
    left -= left.mean()
    right -= right.mean()
    correlation = np.dot(left, right) / np.sqrt(np.dot(left, left) * np.dot(right, right))
    assert correlation < -0.95
    # Both swing around BIAS1 of Table 4.
    assert run.target("LHipPitch")[half:].mean() == pytest.approx(-0.606, abs=0.05)


def test_undriven_joints_hold_table_2(run: nao_cpg.NetworkRun) -> None:
    elbow = run.target("LElbowYaw")
    assert np.all(elbow == np.float32(-1.51))


def test_step_matches_run() -> None:
    a, b = nao_cpg.Network(), nao_cpg.Network()
    batch = a.run(20)
    for i in range(20):
        outputs, targets = b.step(0.01)
        np.testing.assert_array_equal(outputs, batch.outputs[i])
        np.testing.assert_array_equal(targets, batch.targets[i])


def test_params_and_states_round_trip() -> None:
    net = nao_cpg.Network()
    assert net.params == nao_cpg.CpgParams.table_4()
    net.run(100)
    saved = net.states
    assert saved.shape == (13, 4)
    after = net.run(50).targets
    net.states = saved
    np.testing.assert_array_equal(net.run(50).targets, after)
    slower = nao_cpg.CpgParams.table_4().with_gene("kf", 0.5)
    net.params = slower
    assert net.params.kf == pytest.approx(0.5)


def test_batch_run_releases_the_gil() -> None:
    net = nao_cpg.Network()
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
        net.run(400_000)
        during = ticks - before
    finally:
        stop.set()
        thread.join()
    # Holding the GIL would let the counter run only at switch intervals.
    assert during > 1000


def test_ctrl_c_stops_a_batch_run_at_a_stretch_boundary(sigint_raises: None) -> None:
    import _thread

    stretch = 1 << 16
    steps = 20_000_000  # not a multiple of the stretch
    net = nao_cpg.Network()
    threading.Timer(0.1, _thread.interrupt_main).start()
    with pytest.raises(KeyboardInterrupt):
        net.run(steps)
    # The run stopped after a whole number of stretches, short of the end.
    reference = nao_cpg.Network()
    for k in range(1, steps // stretch + 1):
        reference.run(stretch)
        if np.array_equal(reference.states, net.states):
            break
    else:
        pytest.fail("the interrupted state is not a whole number of stretches")
    assert k * stretch < steps
