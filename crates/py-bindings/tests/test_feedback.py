"""Eq. 7 and the closed loop: the pose controller's arithmetic, an open-loop
controller equal to the bare network, and the documented result arrays."""

import numpy as np
import pytest

import nao_cpg


def test_pose_controller_is_eq_7() -> None:
    c = nao_cpg.PoseController(k1=10, theta_ref=0.02)
    r = c.correct(-0.6, 0.05)
    assert r.error == pytest.approx(0.03)
    assert r.correction == pytest.approx(0.3)
    assert r.bias1 == pytest.approx(-0.3)
    assert nao_cpg.PoseController().k1 == 10
    assert r.integral == 0.0


def test_the_integral_term_accumulates_the_error_and_is_bounded() -> None:
    c = nao_cpg.PoseController(k1=0.5, theta_ref=0.0, ki=2.0)
    acc = 0.0
    for _ in range(100):
        acc = c.integrate(acc, 0.01, 0.01)
    assert acc == pytest.approx(0.01, rel=1e-4)
    r = c.correct(-0.6, 0.01, acc)
    assert r.integral == pytest.approx(0.02, rel=1e-4)
    assert r.correction == pytest.approx(0.005 + 0.02, rel=1e-4)
    # A lasting 0.5 rad error winds the term up to its bound and no further.
    for _ in range(1000):
        acc = c.integrate(acc, 0.5, 0.01)
    assert c.correct(-0.6, 0.0, acc).integral == pytest.approx(nao_cpg.INTEGRAL_LIMIT_RAD)
    # Without ki nothing accumulates: eq. 7 as published.
    assert nao_cpg.PoseController(k1=1.0).integrate(0.0, 0.5, 1.0) == 0.0


def test_open_loop_controller_equals_the_network() -> None:
    n = 800
    ctl = nao_cpg.CpgController(phase_reset=False, pose_control=False)
    run = ctl.run(np.full(n, 20.0), np.full(n, 5.0), np.zeros(n), dt=0.01)
    bare = nao_cpg.Network().run(n, dt=0.01)
    np.testing.assert_array_equal(run.targets, bare.targets)
    np.testing.assert_array_equal(run.outputs, bare.outputs)
    assert np.all(np.isnan(run.bias1))


def test_pose_control_moves_bias1_with_the_trunk() -> None:
    n = 300
    pitch = np.full(n, 0.01)
    run = nao_cpg.CpgController(phase_reset=False).run(np.zeros(n), np.zeros(n), pitch)
    bias1 = nao_cpg.CpgParams.table_4()["BIAS1"]
    np.testing.assert_allclose(run.bias1, bias1 + 0.1, rtol=1e-6)
    # The hip pitch now swings around the corrected offset.
    hips = run.targets[n // 2 :, nao_cpg.JOINT_NAMES.index("LHipPitch")]
    assert hips.mean() == pytest.approx(bias1 + 0.1, abs=0.05)


def test_gyro_feedback_moves_both_ankles_by_k_g_times_the_rate() -> None:
    n = 400
    t = np.arange(n) * 0.01
    rate = 3.0 * np.sin(2 * np.pi * t)
    left, right, pitch = np.zeros(n), np.zeros(n), np.zeros(n)
    on = nao_cpg.CpgController(gyro=0.05).run(left, right, pitch, pitch_rate=rate)
    off = nao_cpg.CpgController().run(left, right, pitch, pitch_rate=rate)
    delta = on.targets - off.targets
    ankles = [nao_cpg.JOINT_NAMES.index(j) for j in ("LAnklePitch", "RAnklePitch")]
    expected = np.clip(0.05 * rate, -nao_cpg.GYRO_LIMIT_RAD, nao_cpg.GYRO_LIMIT_RAD)
    for a in ankles:
        np.testing.assert_allclose(delta[:, a], expected, atol=1e-6)
    others = [i for i in range(delta.shape[1]) if i not in ankles]
    np.testing.assert_array_equal(delta[:, others], 0.0)
    # Without a rate the gyro has nothing to act on.
    quiet = nao_cpg.CpgController(gyro=0.05).run(left, right, pitch)
    np.testing.assert_array_equal(quiet.targets, off.targets)


def test_gyro_gain_and_rate_are_checked() -> None:
    with pytest.raises(nao_cpg.InvalidParameterError, match="k_g"):
        nao_cpg.CpgController(gyro=-0.1)
    with pytest.raises(nao_cpg.InvalidParameterError, match="pitch_rate"):
        nao_cpg.CpgController().run(np.zeros(3), np.zeros(3), np.zeros(3), pitch_rate=np.zeros(2))
    with pytest.raises(nao_cpg.InvalidParameterError, match=r"pitch_rate\[1\]"):
        nao_cpg.CpgController().run(np.zeros(2), np.zeros(2), np.zeros(2), pitch_rate=[0.0, np.nan])


def test_result_arrays_and_phase() -> None:
    n = 1000
    ctl = nao_cpg.CpgController()
    run = ctl.run(np.full(n, 30.0), np.zeros(n), np.zeros(n))
    assert run.targets.shape == (n, 24) and run.phase.shape == (n,)
    assert run.resets.dtype == np.bool_ and run.support_change.dtype == np.int8
    # One foot loaded throughout: no support change, no reset.
    assert not run.resets.any() and np.all(run.support_change == -1) and ctl.resets == 0
    phase = run.phase[~np.isnan(run.phase)]
    assert phase.size > n // 2 and np.all((phase >= 0) & (phase < 1))
    # The phase grows by dt / period between crossings.
    steps = np.diff(phase)
    regular = steps[steps > 0]
    assert np.median(regular) == pytest.approx(0.01 / ctl.period, rel=0.05)


def test_support_changes_are_reported() -> None:
    n = 600
    t = np.arange(n) * 0.01
    left = np.where(np.sin(2 * np.pi * t / 1.0) > 0, 30.0, 0.0)
    right = 30.0 - left
    run = nao_cpg.CpgController().run(left, right, np.zeros(n))
    changes = run.support_change[run.support_change >= 0]
    assert len(changes) >= 8
    assert set(changes.tolist()) == {0, 1}


def test_jump_reset_keeps_the_phase_hold_suspends_it() -> None:
    # Support changes every half period for 20 s, then one 0.3 periods after
    # the last instead of 0.5: too soon, so each controller resets once.
    period = nao_cpg.CpgController().period
    n, dt = 2600, 0.01
    half = 0.5 * period
    steady = np.arange(0.0, 20.0, half)
    changes = np.concatenate([steady, steady[-1] + 0.3 * period + np.arange(0.0, 6.0, half)])
    t = np.arange(n) * dt
    left = np.where(np.searchsorted(changes, t, side="right") % 2 == 0, 30.0, 0.0)
    right = 30.0 - left
    runs = {}
    for method in ("hold", "jump"):
        ctl = nao_cpg.CpgController(pose_control=False, reset_method=method)
        runs[method] = (ctl.run(left, right, np.zeros(n), dt=dt), ctl.resets)
    for method, (run, resets) in runs.items():
        assert resets >= 1 and run.resets.sum() == resets, method
    hold, jump = runs["hold"][0], runs["jump"][0]
    first = int(np.argmax(hold.resets))
    # Holding, the phase is unknown from the step after the request until
    # release; jumping, it never is.
    assert np.isnan(hold.phase[first + 1 : first + 5]).all()
    j = int(np.argmax(jump.resets))
    assert not np.isnan(jump.phase[j:]).any()
    # Within the step of the early touchdown the phase jumps ahead (by
    # about the 0.2 periods the touchdown came early), beyond one step's dt/T.
    shift = (jump.phase[j] - jump.phase[j - 1] - dt / period + 0.5) % 1.0 - 0.5
    assert abs(shift) > 0.05


def test_phase_resetter_is_held_then_released() -> None:
    r = nao_cpg.PhaseResetter()
    period = r.period(0.462)
    r.request(0.5 * period, period)
    assert r.is_active
    osc = nao_cpg.Oscillator(kf=0.462)
    released = False
    for _ in range(200):
        s = r.step(osc.state.tolist(), 0.462, dt=0.01)
        osc.step(0.01, f1=s.f1, f2=s.f2)
        if s.released:
            released = True
            break
    assert released and not r.is_active


def test_support_detector() -> None:
    d = nao_cpg.SupportDetector()
    assert d.update(20.0, 0.0) is None and d.support == "left"
    assert d.update(0.0, 20.0) == "right"
