//! One Matsuoka oscillator: `OscillatorParams`, `Oscillator` and the arrays
//! of a batch run, `OscillatorRun`.

use cpg_core::oscillator::LimitCycle;
use cpg_core::{
    Coupling, Feedback, Integrator, Oscillator, OscillatorParams, OscillatorState, TimeStep,
};
use numpy::{PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays;
use crate::errors;

/// The integrator named `"rk4"` or `"euler"`.
pub fn integrator(name: &str) -> PyResult<Integrator> {
    match name {
        "rk4" => Ok(Integrator::RungeKutta4),
        "euler" => Ok(Integrator::ForwardEuler),
        _ => Err(errors::invalid(format!(
            "integrator {name:?} is unknown: use \"rk4\" or \"euler\""
        ))),
    }
}

/// A validated time step.
pub fn time_step(dt: f32) -> PyResult<TimeStep> {
    TimeStep::new(dt).map_err(errors::cpg)
}

/// A state from four numbers `(u1, v1, u2, v2)`.
pub fn state_from(values: [f32; 4]) -> OscillatorState {
    let [u1, v1, u2, v2] = values;
    OscillatorState { u1, v1, u2, v2 }
}

/// A state's four numbers `(u1, v1, u2, v2)`.
pub fn state_values(s: &OscillatorState) -> [f32; 4] {
    [s.u1, s.v1, s.u2, s.v2]
}

/// The internal parameters of a Matsuoka oscillator (paper Table 1 by
/// default), validated on construction and immutable.
#[pyclass(name = "OscillatorParams", module = "nao_cpg", frozen, eq)]
#[derive(Debug, Clone, PartialEq)]
pub struct PyOscillatorParams {
    pub inner: OscillatorParams,
}

const FIELDS: [&str; 8] = ["tau0", "tau0_adapt", "beta", "w0", "ue", "m1", "m2", "a"];

impl PyOscillatorParams {
    fn values(&self) -> [f32; 8] {
        let p = &self.inner;
        [p.tau0, p.tau0_adapt, p.beta, p.w0, p.ue, p.m1, p.m2, p.a]
    }
}

/// The parameters an optional argument stands for: Table 1 when `None`.
pub fn params_or_default(p: Option<PyRef<'_, PyOscillatorParams>>) -> OscillatorParams {
    p.map_or(OscillatorParams::TABLE_1, |p| p.inner)
}

#[pymethods]
impl PyOscillatorParams {
    #[new]
    #[pyo3(signature = (*, tau0=0.28, tau0_adapt=0.4977, beta=2.5, w0=2.2829, ue=0.4111, m1=1.0, m2=1.0, a=1.0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        tau0: f32,
        tau0_adapt: f32,
        beta: f32,
        w0: f32,
        ue: f32,
        m1: f32,
        m2: f32,
        a: f32,
    ) -> PyResult<Self> {
        let inner = OscillatorParams {
            tau0,
            tau0_adapt,
            beta,
            w0,
            ue,
            m1,
            m2,
            a,
        };
        inner.validate().map_err(errors::cpg)?;
        Ok(Self { inner })
    }

    /// Table 1 of the paper.
    #[staticmethod]
    fn table_1() -> Self {
        Self {
            inner: OscillatorParams::TABLE_1,
        }
    }

    /// The `k_f` of Table 1, 0.2193.
    #[classattr]
    #[allow(non_snake_case)]
    fn TABLE_1_KF() -> f32 {
        OscillatorParams::TABLE_1_KF
    }

    /// Parameters from a dict with some or all of the field names; missing
    /// ones take Table 1's value, unknown ones are an error.
    #[staticmethod]
    fn from_dict(d: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut v = Self::table_1().values();
        for (key, value) in d.iter() {
            let key: String = key.extract()?;
            let i = FIELDS.iter().position(|f| *f == key).ok_or_else(|| {
                errors::invalid(format!(
                    "unknown oscillator parameter {key:?}; the parameters are {FIELDS:?}"
                ))
            })?;
            v[i] = value.extract()?;
        }
        Self::new(v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7])
    }

    /// Every field by name.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in FIELDS.iter().zip(self.values()) {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// The period of the isolated oscillator's limit cycle at a given `k_f`,
    /// seconds (found by integration; the period is proportional to `k_f`).
    fn period(&self, py: Python<'_>, kf: f32) -> PyResult<f32> {
        self.inner.time_constants(kf).map_err(errors::cpg)?;
        let inner = self.inner;
        let cycle = py.detach(|| LimitCycle::of(&inner)).map_err(errors::cpg)?;
        Ok(cycle.period(kf))
    }

    #[getter]
    fn tau0(&self) -> f32 {
        self.inner.tau0
    }
    #[getter]
    fn tau0_adapt(&self) -> f32 {
        self.inner.tau0_adapt
    }
    #[getter]
    fn beta(&self) -> f32 {
        self.inner.beta
    }
    #[getter]
    fn w0(&self) -> f32 {
        self.inner.w0
    }
    #[getter]
    fn ue(&self) -> f32 {
        self.inner.ue
    }
    #[getter]
    fn m1(&self) -> f32 {
        self.inner.m1
    }
    #[getter]
    fn m2(&self) -> f32 {
        self.inner.m2
    }
    #[getter]
    fn a(&self) -> f32 {
        self.inner.a
    }

    fn __repr__(&self) -> String {
        let fields: Vec<String> = FIELDS
            .iter()
            .zip(self.values())
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        format!("OscillatorParams({})", fields.join(", "))
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyDict>,))> {
        let from_dict = slf.get_type().getattr("from_dict")?;
        Ok((from_dict, (slf.get().to_dict(slf.py())?,)))
    }
}

/// The arrays of an oscillator's batch run, one sample after each step.
#[pyclass(name = "OscillatorRun", module = "nao_cpg", frozen, get_all)]
#[derive(Debug)]
pub struct PyOscillatorRun {
    /// Time after each step, s (float64).
    t: Py<PyArray1<f64>>,
    /// Extensor membrane potential (float32).
    u1: Py<PyArray1<f32>>,
    /// Extensor adaptation (float32).
    v1: Py<PyArray1<f32>>,
    /// Flexor membrane potential (float32).
    u2: Py<PyArray1<f32>>,
    /// Flexor adaptation (float32).
    v2: Py<PyArray1<f32>>,
    /// The output of eq. 4 (float32).
    output: Py<PyArray1<f32>>,
}

#[pymethods]
impl PyOscillatorRun {
    fn __len__(&self, py: Python<'_>) -> usize {
        self.t.bind(py).len()
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!("OscillatorRun(steps={})", self.t.bind(py).len())
    }
}

/// A single Matsuoka oscillator (paper Fig. 2), starting from
/// `(u1, v1, u2, v2) = (0.1, 0, 0, 0)`.
#[pyclass(name = "Oscillator", module = "nao_cpg")]
#[derive(Debug)]
pub struct PyOscillator {
    inner: Oscillator,
}

#[pymethods]
impl PyOscillator {
    #[new]
    #[pyo3(signature = (kf=0.2193, params=None, *, integrator="rk4"))]
    fn new(
        kf: f32,
        params: Option<PyRef<'_, PyOscillatorParams>>,
        integrator: &str,
    ) -> PyResult<Self> {
        let inner = Oscillator::new(params_or_default(params), kf)
            .map_err(errors::cpg)?
            .with_integrator(self::integrator(integrator)?);
        Ok(Self { inner })
    }

    /// The frequency gain `k_f`.
    #[getter]
    fn kf(&self) -> f32 {
        self.inner.kf()
    }

    /// The internal parameters.
    #[getter]
    fn params(&self) -> PyOscillatorParams {
        PyOscillatorParams {
            inner: *self.inner.params(),
        }
    }

    /// `(τ, τ')` after eq. 5, seconds.
    #[getter]
    fn time_constants(&self) -> (f32, f32) {
        let tc = self.inner.time_constants();
        (tc.tau, tc.tau_adapt)
    }

    /// The state `[u1, v1, u2, v2]` (float32); settable from four finite numbers.
    #[getter]
    fn get_state<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f32>> {
        PyArray1::from_slice(py, &state_values(self.inner.state()))
    }

    #[setter]
    fn set_state(&mut self, values: [f32; 4]) -> PyResult<()> {
        self.inner
            .set_state(state_from(values))
            .map_err(errors::cpg)
    }

    /// The current output `o` of eq. 4.
    #[getter]
    fn output(&self) -> f32 {
        self.inner.output()
    }

    /// Advances one step with the given coupling `s` and feedback `f` held
    /// over it; returns the output.
    #[pyo3(signature = (dt=0.001, *, s1=0.0, s2=0.0, f1=0.0, f2=0.0))]
    fn step(&mut self, dt: f32, s1: f32, s2: f32, f1: f32, f2: f32) -> PyResult<f32> {
        let dt = time_step(dt)?;
        Ok(self
            .inner
            .step(dt, Coupling { s1, s2 }, Feedback { f1, f2 })
            .output)
    }

    /// Runs `steps` steps of `dt` seconds (without the GIL) and returns every
    /// sample after each step.
    #[pyo3(signature = (steps, dt=0.001, *, f1=0.0, f2=0.0))]
    fn run(
        &mut self,
        py: Python<'_>,
        steps: i64,
        dt: f32,
        f1: f32,
        f2: f32,
    ) -> PyResult<PyOscillatorRun> {
        let n = arrays::steps(steps)?;
        let h = time_step(dt)?;
        let t = arrays::times(py, n, dt)?;
        let cols: [Bound<'_, PyArray1<f32>>; 5] = [
            arrays::zeros(py, &[n])?,
            arrays::zeros(py, &[n])?,
            arrays::zeros(py, &[n])?,
            arrays::zeros(py, &[n])?,
            arrays::zeros(py, &[n])?,
        ];
        {
            let mut w = cols.each_ref().map(|c| c.readwrite());
            let [u1, v1, u2, v2, output] = &mut w;
            let (u1, v1, u2, v2, output) = (
                u1.as_slice_mut()?,
                v1.as_slice_mut()?,
                u2.as_slice_mut()?,
                v2.as_slice_mut()?,
                output.as_slice_mut()?,
            );
            let osc = &mut self.inner;
            let feedback = Feedback { f1, f2 };
            arrays::without_gil(py, n, |i| {
                let out = osc.step(h, Coupling::NONE, feedback);
                let s = osc.state();
                (u1[i], v1[i], u2[i], v2[i], output[i]) = (s.u1, s.v1, s.u2, s.v2, out.output);
            })?;
        }
        let [u1, v1, u2, v2, output] = cols.map(Bound::unbind);
        Ok(PyOscillatorRun {
            t: t.unbind(),
            u1,
            v1,
            u2,
            v2,
            output,
        })
    }

    fn __repr__(&self) -> String {
        let s = self.inner.state();
        format!(
            "Oscillator(kf={}, state=[{}, {}, {}, {}])",
            self.inner.kf(),
            s.u1,
            s.v1,
            s.u2,
            s.v2
        )
    }
}
