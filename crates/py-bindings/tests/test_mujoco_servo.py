"""The MuJoCo robot's servo runs natively inside ``mj_step`` (nao_cpg.mujoco_nao.driving): its
torque is the numpy formula's bit for bit, a control period stepped in one call ends in the
same state, bit for bit, as one Python-driven physics step at a time, it drives only the data
it is bound to, and bad arrays are refused naming the problem."""

import gc
import weakref

import numpy as np
import numpy.typing as npt
import pytest

pytest.importorskip("mujoco", reason="the mujoco package is not installed (pip install mujoco)")

import mujoco  # noqa: E402

import nao_cpg  # noqa: E402
from nao_cpg import mujoco_nao  # noqa: E402

F64 = npt.NDArray[np.float64]


def numpy_torque(s: mujoco_nao.ServoArrays, target: F64, q: F64, qd: F64) -> F64:
    """The servo as numpy writes it: the reference the native servo must match bit for bit."""
    tau = s.kp * (target - q) - s.kd * qd
    line = np.maximum(0.0, np.minimum(s.effort, s.stall * (1.0 - np.abs(qd) / s.omega)))
    limit = np.where((tau * qd > 0.0) & s.speed_limited, line, s.effort)
    out: F64 = np.minimum(np.maximum(tau, -limit), limit)
    return out


def test_the_native_torque_is_numpys_bit_for_bit() -> None:
    arrays = mujoco_nao.ServoArrays.of(mujoco_nao.servo_model())
    n = len(arrays.kp)
    # One joint not speed-limited, so that both limits are taken.
    arrays = mujoco_nao.ServoArrays(arrays.kp, arrays.kd, arrays.effort, arrays.stall,
                                    arrays.omega, np.arange(n) != 3)
    servo = mujoco_nao.native_servo(arrays)
    rng = np.random.default_rng(7)
    special = np.array([0.0, -0.0, np.nan, 1e-300, -1e-300, 50.0, -50.0])
    for k in range(2000):
        target, q = rng.normal(0, 1, n), rng.normal(0, 1, n)
        qd = rng.normal(0, 1 + 10 * (k % 3), n)
        if k % 5 == 0:
            for a in (target, q, qd):
                a[rng.integers(0, n, 3)] = rng.choice(special, 3)
        want = numpy_torque(arrays, target, q, qd)
        got = servo.torque(target, q, qd)
        assert got.dtype == np.float64
        assert want.tobytes() == got.tobytes(), (k, want, got)


def python_period(nao: mujoco_nao.NaoMujoco, pushes: list[mujoco_nao.Push]) -> None:
    """A control period as one physics step at a time, the servo's forces set from Python."""
    m, d = nao.model, nao.data
    for _ in range(nao.substeps):
        start, end = nao.steps * nao.dt, (nao.steps + 1) * nao.dt
        impulse = sum((np.asarray(j, dtype=np.float64) for at, j in pushes if start <= at < end),
                      np.zeros(3))
        qd = d.qvel[nao.dof_idx]
        tau = numpy_torque(nao.servo, nao.targets, d.qpos[nao.qpos_idx], qd)
        d.qfrc_applied[nao.dof_idx] = tau + nao.servo.kd * qd
        if np.any(impulse):
            d.xfrc_applied[nao.torso_id, 0:3] = impulse / nao.dt
        mujoco.mj_step(m, d)
        d.xfrc_applied[nao.torso_id, 0:3] = 0.0
        nao.steps += 1
    nao.sensors()


@pytest.mark.parametrize("contact", ["stiff", "rigid"])
def test_a_control_period_in_one_call_is_one_step_at_a_time_bit_for_bit(contact: str) -> None:
    native = mujoco_nao.NaoMujoco(contact=contact)  # type: ignore[arg-type]
    python = mujoco_nao.NaoMujoco(contact=contact)  # type: ignore[arg-type]
    stand = native.targets.copy()
    # Blows within the 0.5 s, one of them on a physics step inside a period, one at its start.
    pushes: list[mujoco_nao.Push] = [(0.1234, (0.0, 3.0, 0.0)), (0.3, (2.0, 0.0, 0.5))]
    for k in range(50):
        targets = stand + 0.3 * np.sin(0.2 * k + np.arange(len(stand)))
        native.set_targets(targets)
        python.set_targets(targets)
        a = native.step_control(pushes)
        python_period(python, pushes)
        b = python.sensors()
        for name in ("qpos", "qvel", "qfrc_applied", "qacc"):
            assert getattr(native.data, name).tobytes() == getattr(python.data, name).tobytes(), (
                k, name)
        assert (a.foot_n, a.torso, a.pitch) == (b.foot_n, b.torso, b.pitch)
    assert native.steps == python.steps == 50 * native.substeps


def test_the_servo_drives_only_the_data_it_is_bound_to() -> None:
    bound, other = mujoco_nao.NaoMujoco(contact="stiff"), mujoco_nao.NaoMujoco(contact="stiff")
    before = other.data.qfrc_applied.copy()
    with mujoco_nao.driving(bound._native, bound.data, bound.targets + 0.2, bound._qpos,
                            bound._dof):
        mujoco.mj_step(other.model, other.data, 5)
        assert other.data.qfrc_applied.tobytes() == before.tobytes()
        mujoco.mj_step(bound.model, bound.data)
        assert np.any(bound.data.qfrc_applied != 0.0)
    # Unbound, the callback (still installed) leaves its forces alone.
    assert mujoco.get_mjcb_control() is mujoco_nao._CONTROL
    forces = bound.data.qfrc_applied.copy()
    mujoco.mj_step(bound.model, bound.data)
    assert bound.data.qfrc_applied.tobytes() == forces.tobytes()


def test_another_control_callback_is_not_replaced() -> None:
    nao = mujoco_nao.NaoMujoco(contact="stiff")
    calls: list[int] = []
    mujoco.set_mjcb_control(lambda m, d: calls.append(1))
    try:
        with pytest.raises(RuntimeError, match="another one is installed"):
            nao.step_control()
        mujoco.mj_step(nao.model, nao.data)
        assert calls, "the user's callback was replaced"
    finally:
        mujoco.set_mjcb_control(None)
    nao.step_control()
    assert mujoco.get_mjcb_control() is mujoco_nao._CONTROL


def test_bad_arrays_are_refused_naming_the_problem() -> None:
    nao = mujoco_nao.NaoMujoco(contact="stiff")
    servo, d = nao._native, nao.data
    q, qd, f = d.qpos[nao._qpos], d.qvel[nao._dof], d.qfrc_applied[nao._dof]
    err = nao_cpg.InvalidParameterError
    with pytest.raises(err, match="targets has 3 joints, the servo 12"):
        servo.bind(d._address, q, qd, f, np.zeros(3))
    with pytest.raises(err, match="qvel must be a contiguous slice of 12 joints, got 11"):
        servo.bind(d._address, q, qd[:11], f, nao.targets)
    with pytest.raises(err, match="qpos must be a contiguous slice.*strided"):
        servo.bind(d._address, d.qpos[0:24:2], qd, f, nao.targets)
    read_only = f.copy()
    read_only.flags.writeable = False
    with pytest.raises(err, match="qfrc"):
        servo.bind(d._address, q, qd, read_only, nao.targets)
    a = mujoco_nao.ServoArrays.of(mujoco_nao.servo_model())
    with pytest.raises(err, match="kd has 2 joints, kp has 12"):
        nao_cpg._nao_cpg.MujocoServo(a.kp, a.kd[:2], a.effort, a.stall, a.omega,
                                     a.speed_limited)
    with pytest.raises(err, match="omega must be positive"):
        nao_cpg._nao_cpg.MujocoServo(a.kp, a.kd, a.effort, a.stall, 0.0 * a.omega,
                                     a.speed_limited)
    with pytest.raises(err, match="stall must be finite, got NaN"):
        nao_cpg._nao_cpg.MujocoServo(a.kp, a.kd, a.effort, np.full(12, np.nan), a.omega,
                                     a.speed_limited)
    with pytest.raises(TypeError):
        nao_cpg._nao_cpg.MujocoServo(a.kp, a.kd, a.effort, a.stall, a.omega, a.kp)


def test_a_binding_holds_its_arrays_until_unbound() -> None:
    nao = mujoco_nao.NaoMujoco(contact="stiff")
    d = nao.data
    with mujoco_nao.driving(nao._native, d, nao.targets, nao._qpos, nao._dof):
        pass  # installs the callback
    forces = np.zeros(12)
    held = weakref.ref(forces)
    nao._native.bind(d._address, d.qpos[nao._qpos], d.qvel[nao._dof], forces, nao.targets + 0.2)
    del forces
    gc.collect()
    written = held()
    assert written is not None, "the binding let go of the array it writes to"
    mujoco.mj_step(nao.model, d)
    assert np.any(written != 0.0), "bound, it did not write"
    nao._native.unbind(d._address)
    del written
    gc.collect()
    assert held() is None
