"""A single Matsuoka oscillator reproduces the paper's frequency from the
returned numpy arrays, and its period scales with k_f."""

import numpy as np
import pytest
from conftest import upward_crossings

import nao_cpg


def test_frequency_at_kf_0_2_is_2_28_hz() -> None:
    run = nao_cpg.Oscillator(kf=0.2).run(20_000, dt=0.001)
    crossings = upward_crossings(run.t, run.output)
    assert len(crossings) > 20
    # Skip the start-up transient.
    frequency = 1.0 / np.mean(np.diff(crossings[5:]))
    assert frequency == pytest.approx(2.28, rel=0.01)


def test_arrays_have_one_sample_per_step() -> None:
    run = nao_cpg.Oscillator().run(1000, dt=0.002)
    assert len(run) == 1000
    for name in ("u1", "v1", "u2", "v2", "output"):
        a = getattr(run, name)
        assert a.shape == (1000,) and a.dtype == np.float32, name
    assert run.t.dtype == np.float64
    np.testing.assert_allclose(run.t[[0, -1]], [0.002, 2.0], rtol=1e-6)
    # Eq. 4 with m1 = m2 = 1: o = -max(0, u1) + max(0, u2).
    np.testing.assert_array_equal(run.output, -np.maximum(run.u1, 0) + np.maximum(run.u2, 0))


def test_period_is_proportional_to_kf() -> None:
    p = nao_cpg.OscillatorParams()
    assert p.period(0.4) == pytest.approx(2 * p.period(0.2), rel=1e-5)
    assert 1.0 / p.period(0.2) == pytest.approx(2.28, rel=0.01)


def test_state_round_trips_and_a_batch_run_continues_the_state() -> None:
    a = nao_cpg.Oscillator(kf=0.3)
    b = nao_cpg.Oscillator(kf=0.3)
    whole = a.run(400).output
    first = b.run(150).output
    rest = b.run(250).output
    np.testing.assert_array_equal(whole, np.concatenate([first, rest]))
    b.state = [0.1, 0.0, 0.0, 0.0]
    np.testing.assert_array_equal(b.state, np.array([0.1, 0, 0, 0], dtype=np.float32))


def test_params_defaults_are_table_1_and_round_trip() -> None:
    p = nao_cpg.OscillatorParams()
    assert p == nao_cpg.OscillatorParams.table_1()
    assert p.to_dict()["w0"] == pytest.approx(2.2829)
    assert nao_cpg.OscillatorParams.from_dict({"beta": 3.0}).beta == 3.0
    assert nao_cpg.OscillatorParams.TABLE_1_KF == pytest.approx(0.2193)
