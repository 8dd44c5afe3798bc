//! The MuJoCo robot's servo in native code: MuJoCo calls it back inside `mj_step` (its control
//! callback, `mjcb_control`), so a control period's physics steps run in one `mj_step` call
//! instead of one Python round trip each, which cost more than MuJoCo's own step.
//!
//! MuJoCo's callback gets only its model and data, so what it needs lives here, keyed by the
//! `mjData`'s address: the servo's parameters, the held targets and the joints' slices of
//! `qpos`, `qvel` and `qfrc_applied`, from `MujocoServo.bind` until `MujocoServo.unbind`.
//! Python binds around its `mj_step` calls only (`nao_cpg.mujoco_nao`); a binding holds the
//! arrays (and so the data's buffers) alive, and the callback does nothing for unbound data.
#![allow(unsafe_code)]

use std::ffi::c_void;
use std::sync::Mutex;

use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::errors;

/// The servo of each driven joint, in joint order: `τ = kp (target − q) − kd q̇`, limited by the
/// motor's torque-speed line `stall (1 − |q̇|/ω)` (at most `effort`) when it drives with the
/// motion and the joint is speed-limited, by `effort` otherwise.
#[derive(Debug, Clone)]
struct Servo {
    /// Stiffness, N m/rad.
    kp: Vec<f64>,
    /// Damping, N m s/rad.
    kd: Vec<f64>,
    /// Effort limit, N m.
    effort: Vec<f64>,
    /// Stall torque, N m.
    stall: Vec<f64>,
    /// No-load speed ω, rad/s.
    omega: Vec<f64>,
    speed_limited: Vec<bool>,
}

// numpy's maximum and minimum (its vector loops on x86-64): NaN if either is NaN, else the
// second on a tie, which decides the sign of a zero.
fn maximum(a: f64, b: f64) -> f64 {
    if a.is_nan() || (!b.is_nan() && a > b) { a } else { b }
}

fn minimum(a: f64, b: f64) -> f64 {
    if a.is_nan() || (!b.is_nan() && a < b) { a } else { b }
}

impl Servo {
    /// Joint `i`'s limited torque, N m, the arithmetic of the numpy formula operation for
    /// operation (the same bits).
    fn torque(&self, i: usize, target: f64, q: f64, qd: f64) -> f64 {
        let tau = self.kp[i] * (target - q) - self.kd[i] * qd;
        let line = maximum(
            0.0,
            minimum(self.effort[i], self.stall[i] * (1.0 - qd.abs() / self.omega[i])),
        );
        let limit = if tau * qd > 0.0 && self.speed_limited[i] {
            line
        } else {
            self.effort[i]
        };
        minimum(maximum(tau, -limit), limit)
    }
}

/// One bound `mjData`: where its driven joints' state is and where their forces go.
struct Binding {
    data: usize,
    servo: Servo,
    targets: Vec<f64>,
    qpos: *const f64,
    qvel: *const f64,
    qfrc: *mut f64,
    /// The arrays the pointers are into, held so that their memory (the data's, which numpy's
    /// views keep alive) outlives the binding.
    _arrays: [Py<PyArray1<f64>>; 3],
}

// The pointers are into memory `_arrays` keeps alive, dereferenced only under BINDINGS' lock.
unsafe impl Send for Binding {}

static BINDINGS: Mutex<Vec<Binding>> = Mutex::new(Vec::new());

/// Unbinds `data` and binds it to `binding` if given; what is unbound is dropped after the
/// lock is released (dropping an array may run Python code).
fn rebind(data: usize, binding: Option<Binding>) -> PyResult<()> {
    let unbound: Vec<Binding> = {
        let mut bindings = BINDINGS
            .lock()
            .map_err(|_| errors::invalid("the MuJoCo servo's lock is poisoned"))?;
        let (unbound, kept) = std::mem::take(&mut *bindings)
            .into_iter()
            .partition(|b| b.data == data);
        *bindings = kept;
        bindings.extend(binding);
        unbound
    };
    drop(unbound);
    Ok(())
}

/// MuJoCo's control callback: the bound data's applied forces, the limited servo torque plus
/// `kd q̇` (the joints' damping `kd`, integrated implicitly by MuJoCo, gives back `−kd q̇`).
extern "C" fn control(_model: *const c_void, data: *mut c_void) {
    let Ok(bindings) = BINDINGS.lock() else {
        return;
    };
    let Some(b) = bindings.iter().find(|b| b.data == data as usize) else {
        return;
    };
    for (i, &target) in b.targets.iter().enumerate() {
        // SAFETY: `bind` checked that each slice holds `targets.len()` values from these
        // pointers, and the binding holds the arrays they are into.
        unsafe {
            let (q, qd) = (*b.qpos.add(i), *b.qvel.add(i));
            *b.qfrc.add(i) = b.servo.torque(i, target, q, qd) + b.servo.kd[i] * qd;
        }
    }
}

/// The servo of MuJoCo's NAO, run by MuJoCo inside `mj_step` once bound to an `MjData`.
///
/// `kp`, `kd`, `effort`, `stall`, `omega` (float64) and `speed_limited` (bool) are per driven
/// joint, in the order of the joints' `qpos` and `qvel` slices.
#[pyclass(name = "MujocoServo", module = "nao_cpg")]
#[derive(Debug)]
pub struct PyMujocoServo {
    servo: Servo,
}

fn column(name: &str, values: PyReadonlyArray1<'_, f64>, n: Option<usize>) -> PyResult<Vec<f64>> {
    let v = values.as_array().to_vec();
    if let Some(n) = n.filter(|&n| n != v.len()) {
        return Err(errors::invalid(format!(
            "{name} has {} joints, kp has {n}",
            v.len()
        )));
    }
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(errors::invalid(format!("{name} must be finite, got {x}")));
    }
    Ok(v)
}

#[pymethods]
impl PyMujocoServo {
    #[new]
    fn new(
        kp: PyReadonlyArray1<'_, f64>,
        kd: PyReadonlyArray1<'_, f64>,
        effort: PyReadonlyArray1<'_, f64>,
        stall: PyReadonlyArray1<'_, f64>,
        omega: PyReadonlyArray1<'_, f64>,
        speed_limited: PyReadonlyArray1<'_, bool>,
    ) -> PyResult<Self> {
        let kp = column("kp", kp, None)?;
        let n = Some(kp.len());
        let omega = column("omega", omega, n)?;
        if let Some(w) = omega.iter().find(|&&w| w <= 0.0) {
            return Err(errors::invalid(format!("omega must be positive, got {w}")));
        }
        let speed_limited = speed_limited.as_array().to_vec();
        if speed_limited.len() != kp.len() {
            return Err(errors::invalid(format!(
                "speed_limited has {} joints, kp has {}",
                speed_limited.len(),
                kp.len()
            )));
        }
        Ok(Self {
            servo: Servo {
                kd: column("kd", kd, n)?,
                effort: column("effort", effort, n)?,
                stall: column("stall", stall, n)?,
                kp,
                omega,
                speed_limited,
            },
        })
    }

    /// The limited servo torques, N m, of the joints at `q` (rad) and `qd` (rad/s) driven to
    /// `target` (rad), without the `kd q̇` that `bind` adds for MuJoCo's implicit damping.
    fn torque<'py>(
        &self,
        py: Python<'py>,
        target: PyReadonlyArray1<'_, f64>,
        q: PyReadonlyArray1<'_, f64>,
        qd: PyReadonlyArray1<'_, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let n = self.servo.kp.len();
        let (target, q, qd) = (target.as_array(), q.as_array(), qd.as_array());
        if target.len() != n || q.len() != n || qd.len() != n {
            return Err(errors::invalid(format!(
                "target, q and qd need {n} joints each, got {}, {} and {}",
                target.len(),
                q.len(),
                qd.len()
            )));
        }
        let out = (0..n).map(|i| self.servo.torque(i, target[i], q[i], qd[i]));
        Ok(PyArray1::from_iter(py, out))
    }

    /// Drives `data` (its address, `MjData._address`) towards `targets` (rad) from now on:
    /// each physics step, MuJoCo's control callback ([`callback_address`]) sets `qfrc` from
    /// `qpos` and `qvel`, the joints' contiguous slices of the data's own arrays (float64;
    /// `qfrc` writable). Binding the same data again replaces its targets and slices.
    fn bind(
        &self,
        data: usize,
        qpos: &Bound<'_, PyArray1<f64>>,
        qvel: &Bound<'_, PyArray1<f64>>,
        qfrc: &Bound<'_, PyArray1<f64>>,
        targets: PyReadonlyArray1<'_, f64>,
    ) -> PyResult<()> {
        let targets = targets.as_array().to_vec();
        let n = self.servo.kp.len();
        if targets.len() != n {
            return Err(errors::invalid(format!(
                "targets has {} joints, the servo {n}",
                targets.len()
            )));
        }
        for (name, a) in [("qpos", qpos), ("qvel", qvel), ("qfrc", qfrc)] {
            if a.len() != n || !a.is_contiguous() {
                return Err(errors::invalid(format!(
                    "{name} must be a contiguous slice of {n} joints, got {} values{}",
                    a.len(),
                    if a.is_contiguous() { "" } else { ", strided" }
                )));
            }
        }
        // A read-only qfrc is refused here, before the callback could write to it.
        let writable = qfrc.try_readwrite().map_err(|e| errors::invalid(format!("qfrc: {e}")))?;
        drop(writable);
        let binding = Binding {
            data,
            servo: self.servo.clone(),
            targets,
            qpos: qpos.data(),
            qvel: qvel.data(),
            qfrc: qfrc.data(),
            _arrays: [qpos, qvel, qfrc].map(|a| a.clone().unbind()),
        };
        rebind(data, Some(binding))
    }

    /// Stops driving `data` (its address): the callback leaves its forces as they are.
    #[staticmethod]
    fn unbind(data: usize) -> PyResult<()> {
        rebind(data, None)
    }
}

/// The address of the native control callback, for `mujoco.set_mjcb_control` through a ctypes
/// function pointer (`void (*)(const mjModel*, mjData*)`).
#[pyfunction]
pub fn mujoco_servo_callback() -> usize {
    control as *const () as usize
}
