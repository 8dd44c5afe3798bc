//! Feedback (paper §3) and the closed loop: `PoseController`,
//! `PhaseResetter` and its `PhaseResetConfig`, `ResetTriggerConfig`,
//! `SupportDetector`, and `CpgController` with its batch `ControllerRun`.

use cpg_core::feedback::{
    GyroFeedback, Leg, PhaseResetConfig, PhaseResetter, PoseController, ResetTriggerConfig,
    SupportDetector,
};
use cpg_core::oscillator::OscillatorParams;
use cpg_core::{
    ControllerConfig, Coupling, CpgController, PAPER_OSCILLATORS, ResetMethod, Sensors,
};
use numpy::{
    AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArrayLike1, PyUntypedArrayMethods,
};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;

use crate::arrays;
use crate::errors;
use crate::network::{self, Columns, PyCpgParams, joint_names};
use crate::oscillator::{self, PyOscillatorParams, state_from, state_values};

fn leg_name(leg: Leg) -> &'static str {
    match leg {
        Leg::Left => "left",
        Leg::Right => "right",
    }
}

/// Eq. 7: `BIAS1_new = BIAS1 + k1 (θ_trunk − θ_ref)`, plus `ki ∫(θ_trunk − θ_ref) dt`
/// when `ki` (1/s) is not 0, an integral term beyond the paper (bounded to
/// `INTEGRAL_LIMIT_RAD`) that removes the offset a steady push leaves.
#[pyclass(name = "PoseController", module = "nao_cpg", frozen, eq)]
#[derive(Debug, Clone, PartialEq)]
pub struct PyPoseController {
    inner: PoseController,
}

/// One application of eq. 7, term by term (radians).
#[pyclass(name = "PoseCorrection", module = "nao_cpg", frozen, get_all)]
#[derive(Debug)]
pub struct PyPoseCorrection {
    /// `θ_trunk − θ_ref`.
    error: f32,
    /// `ki ∫(θ_trunk − θ_ref) dt` (0 when `ki` is).
    integral: f32,
    /// `k1 (θ_trunk − θ_ref)` plus the integral term.
    correction: f32,
    /// `BIAS1_new`.
    bias1: f32,
}

#[pymethods]
impl PyPoseCorrection {
    fn __repr__(&self) -> String {
        format!(
            "PoseCorrection(error={}, integral={}, correction={}, bias1={})",
            self.error, self.integral, self.correction, self.bias1
        )
    }
}

#[pymethods]
impl PyPoseController {
    #[new]
    #[pyo3(signature = (k1=10.0, theta_ref=0.0, ki=0.0))]
    fn new(k1: f32, theta_ref: f32, ki: f32) -> PyResult<Self> {
        Ok(Self {
            inner: PoseController::with_integral(k1, theta_ref, ki).map_err(errors::cpg)?,
        })
    }

    /// `K1`, rad of BIAS1 per rad of trunk pitch.
    #[getter]
    fn k1(&self) -> f32 {
        self.inner.k1
    }

    /// The reference trunk pitch, rad.
    #[getter]
    fn theta_ref(&self) -> f32 {
        self.inner.theta_ref
    }

    /// The integral term's gain, 1/s.
    #[getter]
    fn ki(&self) -> f32 {
        self.inner.ki
    }

    /// The accumulated pitch error, rad·s, after `dt` more seconds at `theta`
    /// (held where the integral term reaches its bound; 0 when `ki` is).
    fn integrate(&self, accumulated: f32, theta: f32, dt: f32) -> PyResult<f32> {
        if !(dt.is_finite() && dt >= 0.0) {
            return Err(errors::invalid(format!(
                "dt must be a finite time >= 0 s, got {dt}"
            )));
        }
        Ok(self.inner.integrate(accumulated, theta, dt))
    }

    /// Eq. 7 for the gene's `bias1` and the measured trunk pitch `theta`,
    /// with the integral term of the `accumulated` error (rad·s, from
    /// `integrate`).
    #[pyo3(signature = (bias1, theta, accumulated=0.0))]
    fn correct(&self, bias1: f32, theta: f32, accumulated: f32) -> PyPoseCorrection {
        let c = self.inner.correct_with(bias1, theta, accumulated);
        PyPoseCorrection {
            error: c.error,
            integral: c.integral,
            correction: c.correction,
            bias1: c.bias1,
        }
    }

    fn __repr__(&self) -> String {
        format!(
            "PoseController(k1={}, theta_ref={}, ki={})",
            self.inner.k1, self.inner.theta_ref, self.inner.ki
        )
    }
}

/// Tuning of the phase resetter; validated on construction.
#[pyclass(name = "PhaseResetConfig", module = "nao_cpg", frozen, eq)]
#[derive(Debug, Clone, PartialEq)]
pub struct PyPhaseResetConfig {
    inner: PhaseResetConfig,
}

#[pymethods]
impl PyPhaseResetConfig {
    #[new]
    #[pyo3(signature = (*, track_gain=0.5, steer_gain=4.0, align_fraction=0.04, min_lead_fraction=0.2))]
    fn new(
        track_gain: f32,
        steer_gain: f32,
        align_fraction: f32,
        min_lead_fraction: f32,
    ) -> PyResult<Self> {
        let inner = PhaseResetConfig {
            track_gain,
            steer_gain,
            align_fraction,
            min_lead_fraction,
        };
        inner.validate().map_err(errors::cpg)?;
        Ok(Self { inner })
    }

    #[getter]
    fn track_gain(&self) -> f32 {
        self.inner.track_gain
    }
    #[getter]
    fn steer_gain(&self) -> f32 {
        self.inner.steer_gain
    }
    #[getter]
    fn align_fraction(&self) -> f32 {
        self.inner.align_fraction
    }
    #[getter]
    fn min_lead_fraction(&self) -> f32 {
        self.inner.min_lead_fraction
    }
}

/// When a support change triggers a phase reset; validated on construction.
#[pyclass(name = "ResetTriggerConfig", module = "nao_cpg", frozen, eq)]
#[derive(Debug, Clone, PartialEq)]
pub struct PyResetTriggerConfig {
    inner: ResetTriggerConfig,
}

#[pymethods]
impl PyResetTriggerConfig {
    #[new]
    #[pyo3(signature = (*, tolerance=0.3, learn_changes=3, learn_rate=0.2, refractory_changes=2))]
    fn new(
        tolerance: f32,
        learn_changes: u8,
        learn_rate: f32,
        refractory_changes: u8,
    ) -> PyResult<Self> {
        let inner = ResetTriggerConfig {
            tolerance,
            learn_changes,
            learn_rate,
            refractory_changes,
        };
        inner.validate().map_err(errors::cpg)?;
        Ok(Self { inner })
    }

    #[getter]
    fn tolerance(&self) -> f32 {
        self.inner.tolerance
    }
    #[getter]
    fn learn_changes(&self) -> u8 {
        self.inner.learn_changes
    }
    #[getter]
    fn learn_rate(&self) -> f32 {
        self.inner.learn_rate
    }
    #[getter]
    fn refractory_changes(&self) -> u8 {
        self.inner.refractory_changes
    }
}

/// The support leg from the feet's normal forces (N).
#[pyclass(name = "SupportDetector", module = "nao_cpg")]
#[derive(Debug, Clone)]
pub struct PySupportDetector {
    inner: SupportDetector,
}

#[pymethods]
impl PySupportDetector {
    #[new]
    #[pyo3(signature = (min_load_n=5.0, switch_margin_n=5.0))]
    fn new(min_load_n: f32, switch_margin_n: f32) -> PyResult<Self> {
        Ok(Self {
            inner: SupportDetector::new(min_load_n, switch_margin_n).map_err(errors::cpg)?,
        })
    }

    #[getter]
    fn min_load_n(&self) -> f32 {
        self.inner.min_load_n
    }

    #[getter]
    fn switch_margin_n(&self) -> f32 {
        self.inner.switch_margin_n
    }

    /// The current support leg, `"left"` or `"right"`, once a foot was loaded.
    #[getter]
    fn support(&self) -> Option<&'static str> {
        self.inner.support().map(leg_name)
    }

    /// Takes the feet's forces; returns the new support leg when it changed.
    fn update(&mut self, left_n: f32, right_n: f32) -> Option<&'static str> {
        self.inner.update(left_n, right_n).map(leg_name)
    }
}

/// What the resetter did in one step.
#[pyclass(name = "ResetStep", module = "nao_cpg", frozen, get_all)]
#[derive(Debug)]
pub struct PyResetStep {
    /// Feedback to the extensor neuron over the step.
    f1: f32,
    /// Feedback to the flexor neuron over the step.
    f2: f32,
    /// The commanded `(u1, u2)` at the end of the step, while holding.
    command: Option<(f32, f32)>,
    /// Whether this step released the pacemaker (zero phase follows now).
    released: bool,
}

/// Drives a pacemaker to zero phase at a requested instant (§3.1).
#[pyclass(name = "PhaseResetter", module = "nao_cpg")]
#[derive(Debug)]
pub struct PyPhaseResetter {
    inner: PhaseResetter,
    params: OscillatorParams,
}

#[pymethods]
impl PyPhaseResetter {
    #[new]
    #[pyo3(signature = (params=None, config=None))]
    fn new(
        py: Python<'_>,
        params: Option<PyRef<'_, PyOscillatorParams>>,
        config: Option<PyRef<'_, PyPhaseResetConfig>>,
    ) -> PyResult<Self> {
        let params = oscillator::params_or_default(params);
        let config = config.map_or_else(PhaseResetConfig::default, |c| c.inner);
        let inner = py
            .detach(|| PhaseResetter::new(&params, config))
            .map_err(errors::cpg)?;
        Ok(Self { inner, params })
    }

    /// Whether a reset is being held.
    #[getter]
    fn is_active(&self) -> bool {
        self.inner.is_active()
    }

    /// The limit cycle's period at a given `k_f`, s.
    fn period(&self, kf: f32) -> f32 {
        self.inner.limit_cycle().period(kf)
    }

    /// The limit cycle's state at zero phase, `[u1, v1, u2, v2]`.
    #[getter]
    fn zero_phase_state<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f32>> {
        PyArray1::from_slice(
            py,
            &state_values(&self.inner.limit_cycle().zero_phase_state),
        )
    }

    /// The shortest lead time accepted at a given period, s.
    fn min_lead(&self, period_s: f32) -> f32 {
        self.inner.min_lead(period_s)
    }

    /// Asks for the next zero phase `lead_s` seconds from now.
    fn request(&mut self, lead_s: f32, period_s: f32) -> PyResult<()> {
        self.inner.request(lead_s, period_s).map_err(errors::cpg)
    }

    /// Abandons a reset in progress.
    fn cancel(&mut self) {
        self.inner.cancel();
    }

    /// The feedback for the next step of a pacemaker in `state`
    /// (`[u1, v1, u2, v2]`) at frequency gain `kf`.
    #[pyo3(signature = (state, kf, dt=0.01))]
    fn step(&mut self, state: [f32; 4], kf: f32, dt: f32) -> PyResult<PyResetStep> {
        let h = oscillator::time_step(dt)?;
        let tc = self.params.time_constants(kf).map_err(errors::cpg)?;
        let s = self
            .inner
            .step(h, &state_from(state), &self.params, tc, Coupling::NONE);
        Ok(PyResetStep {
            f1: s.feedback.f1,
            f2: s.feedback.f2,
            command: s.command,
            released: s.released,
        })
    }
}

/// The arrays of a closed-loop batch run, one row after each step.
#[pyclass(name = "ControllerRun", module = "nao_cpg", frozen, get_all)]
#[derive(Debug)]
pub struct PyControllerRun {
    /// Time after each step, s: (n,) float64.
    t: Py<PyArray1<f64>>,
    /// The pacemaker's output: (n,) float32.
    pacemaker: Py<PyArray1<f32>>,
    /// Every oscillator's output: (n, 13) float32.
    outputs: Py<PyArray2<f32>>,
    /// Joint targets, rad: (n, 24) float32, columns in `joint_names` order.
    targets: Py<PyArray2<f32>>,
    /// The pacemaker's phase in [0, 1): (n,) float32, NaN before the first
    /// zero crossing and while a reset is held.
    phase: Py<PyArray1<f32>>,
    /// The gait period used, s: (n,) float32.
    period: Py<PyArray1<f32>>,
    /// BIAS1 after eq. 7: (n,) float32, NaN with pose control off.
    bias1: Py<PyArray1<f32>>,
    /// Whether the step started a phase reset: (n,) bool.
    resets: Py<PyArray1<bool>>,
    /// Whether the step released the pacemaker from a reset: (n,) bool.
    released: Py<PyArray1<bool>>,
    /// A support-leg change in the step: (n,) int8, -1 none, 0 left, 1 right.
    support_change: Py<PyArray1<i8>>,
}

#[pymethods]
impl PyControllerRun {
    /// The targets' column names (NAOqi joint names).
    #[getter]
    fn joint_names(&self) -> Vec<&'static str> {
        joint_names()
    }

    fn __len__(&self, py: Python<'_>) -> usize {
        self.t.bind(py).len()
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!("ControllerRun(steps={})", self.t.bind(py).len())
    }
}

/// The paper's network with phase resetting and pose control (§3), stepped
/// from sensor readings. `reset_method`: `"hold"` holds the pacemaker by
/// feedback and releases it at the asked zero phase (the paper's, default);
/// `"jump"` advances the whole network to the asked phase within the step.
#[pyclass(name = "CpgController", module = "nao_cpg")]
#[derive(Debug)]
pub struct PyCpgController {
    inner: CpgController<PAPER_OSCILLATORS>,
}

/// `"hold"` or `"jump"`: how a phase reset reaches its phase.
pub fn parse_reset_method(name: &str) -> PyResult<ResetMethod> {
    nao_walk::spec::parse_name(name).map_err(|e| errors::invalid(format!("reset_method: {e}")))
}

/// A sensor array as `f32`: any 1-D array-like of finite numbers.
fn sensor_values(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vec<f32>> {
    let a: PyArrayLike1<'_, f64, AllowTypeChange> = obj
        .extract()
        .map_err(|e| PyTypeError::new_err(format!("{name} must be a 1-D array of numbers: {e}")))?;
    let view = a.as_array();
    let mut out = arrays::buffer(view.len())?;
    for (i, &v) in view.iter().enumerate() {
        if !v.is_finite() {
            return Err(errors::invalid(format!(
                "{name}[{i}] = {v} is not a finite number"
            )));
        }
        out.push(v as f32);
    }
    Ok(out)
}

#[pymethods]
impl PyCpgController {
    #[new]
    #[pyo3(signature = (params=None, oscillator_params=None, *, phase_reset=true, pose_control=true, pose=None, reset=None, trigger=None, support=None, integrator="rk4", reset_method="hold", gyro=0.0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        params: Option<PyRef<'_, PyCpgParams>>,
        oscillator_params: Option<PyRef<'_, PyOscillatorParams>>,
        phase_reset: bool,
        pose_control: bool,
        pose: Option<PyRef<'_, PyPoseController>>,
        reset: Option<PyRef<'_, PyPhaseResetConfig>>,
        trigger: Option<PyRef<'_, PyResetTriggerConfig>>,
        support: Option<PyRef<'_, PySupportDetector>>,
        integrator: &str,
        reset_method: &str,
        gyro: f32,
    ) -> PyResult<Self> {
        let net = network::paper_network(params, oscillator_params, integrator)?;
        let defaults = ControllerConfig::default();
        let config = ControllerConfig {
            phase_reset,
            reset_method: parse_reset_method(reset_method)?,
            pose_control,
            reset: reset.map_or(defaults.reset, |r| r.inner),
            trigger: trigger.map_or(defaults.trigger, |t| t.inner),
            support: support.map_or(defaults.support, |s| {
                // Only the thresholds: a controller starts without a support leg.
                SupportDetector::new(s.inner.min_load_n, s.inner.switch_margin_n)
                    .unwrap_or(defaults.support)
            }),
            pose: pose.map_or(defaults.pose, |p| p.inner),
            gyro: GyroFeedback::new(gyro).map_err(errors::cpg)?,
        };
        let inner = py
            .detach(|| CpgController::new(net, config))
            .map_err(errors::cpg)?;
        Ok(Self { inner })
    }

    /// How many phase resets were started so far.
    #[getter]
    fn resets(&self) -> u32 {
        self.inner.resets()
    }

    /// The gait period, s: as measured, or the nominal one before a full
    /// cycle was seen and after a reset.
    #[getter]
    fn period(&self) -> f32 {
        self.inner.period()
    }

    /// The network's genes.
    #[getter]
    fn params(&self) -> PyCpgParams {
        PyCpgParams {
            inner: *self.inner.network().params(),
        }
    }

    /// Every oscillator's state, (13, 4) float32.
    #[getter]
    fn states<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        network::states_array(py, &self.inner.network().states())
    }

    /// Steps once per sample of the sensor arrays (forces under the left and
    /// right foot in N, trunk pitch in rad, and optionally the trunk pitch
    /// rate in rad/s for the gyro feedback, 0 if not given; all the same
    /// length), without the GIL, and returns every step's result.
    #[pyo3(signature = (left_force, right_force, trunk_pitch, dt=0.01, pitch_rate=None))]
    fn run(
        &mut self,
        py: Python<'_>,
        left_force: &Bound<'_, PyAny>,
        right_force: &Bound<'_, PyAny>,
        trunk_pitch: &Bound<'_, PyAny>,
        dt: f32,
        pitch_rate: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyControllerRun> {
        let h = oscillator::time_step(dt)?;
        let left = sensor_values("left_force", left_force)?;
        let right = sensor_values("right_force", right_force)?;
        let pitch = sensor_values("trunk_pitch", trunk_pitch)?;
        let rate = match pitch_rate {
            Some(r) => sensor_values("pitch_rate", r)?,
            None => vec![0.0; pitch.len()],
        };
        if left.len() != right.len() || left.len() != pitch.len() || rate.len() != pitch.len() {
            return Err(errors::invalid(format!(
                "the sensor arrays must have one length: left_force {}, right_force {}, trunk_pitch {}, pitch_rate {}",
                left.len(),
                right.len(),
                pitch.len(),
                rate.len()
            )));
        }
        let n = left.len();
        let columns = Columns::zeros(py, n)?;
        let mut phase = arrays::buffer(n)?;
        let mut period = arrays::buffer(n)?;
        let mut bias1 = arrays::buffer(n)?;
        let mut resets = arrays::buffer(n)?;
        let mut released = arrays::buffer(n)?;
        let mut support = arrays::buffer(n)?;
        {
            let mut writers = columns.writers();
            let mut rows = writers.rows()?;
            let ctl = &mut self.inner;
            let pacemaker = ctl.network().topology().pacemaker();
            arrays::without_gil(py, n, |i| {
                let s = ctl.step(
                    h,
                    &Sensors {
                        left_foot_n: left[i],
                        right_foot_n: right[i],
                        trunk_pitch_rad: pitch[i],
                        trunk_pitch_rate_rad_s: rate[i],
                    },
                );
                rows.push(&s.network, pacemaker);
                phase.push(s.phase.unwrap_or(f32::NAN));
                period.push(ctl.period());
                bias1.push(s.pose.map_or(f32::NAN, |p| p.bias1));
                resets.push(s.reset_started);
                released.push(s.reset.released);
                support.push(s.support_change.map_or(-1, |c| c.leg.index() as i8));
            })?;
        }
        let base = columns.finish(py, n, dt)?;
        Ok(PyControllerRun {
            t: base.t,
            pacemaker: base.pacemaker,
            outputs: base.outputs,
            targets: base.targets,
            phase: phase.into_pyarray(py).unbind(),
            period: period.into_pyarray(py).unbind(),
            bias1: bias1.into_pyarray(py).unbind(),
            resets: resets.into_pyarray(py).unbind(),
            released: released.into_pyarray(py).unbind(),
            support_change: support.into_pyarray(py).unbind(),
        })
    }
}
