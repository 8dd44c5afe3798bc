//! `nao_cpg._nao_cpg`: the native module of the `nao_cpg` Python package,
//! binding `cpg-core` (oscillators, the CPG network, feedback and the closed
//! loop), `ga` (the genetic algorithm with a Python fitness) and `nao-walk`
//! on `nao-sim` (the CPG walking the simulated NAO, and the GA's walk
//! fitness, evaluated in parallel without the GIL).
//!
//! Built by maturin (`pip install ./crates/py-bindings`); the Python side
//! (`python/nao_cpg`) re-exports these classes under clean names and ships
//! the `.pyi` stubs.
//!
//! # Conventions
//! - Signals are float32, the values `cpg-core` computes, unwidened; times
//!   are float64; GA genes and fitness are float64.
//! - Batch runs (`Oscillator.run`, `Network.run`, `CpgController.run`)
//!   release the GIL, taking it back between stretches of steps to check
//!   for signals (Ctrl-C); their arrays are made by numpy before the run (a
//!   failed allocation is a `MemoryError`) and filled in place.
//! - Every `CpgError` and `GaError` becomes a `NaoCpgError` subclass
//!   (see [`errors`]); nothing here unwraps or panics on input.
//!
//! # Limitations
//! - Only the paper's 13-oscillator topology is exposed.
//! - A Python fitness is evaluated serially on the calling thread (see
//!   [`ga`](mod@ga)); the built-in walk fitness in parallel (see [`walk`]).
//! - A single `walk` cannot be interrupted (at most 3600 simulated seconds).

mod arrays;
mod errors;
mod evolve;
mod feedback;
mod ga;
mod mujoco_servo;
mod network;
mod oscillator;
mod parallel;
mod pilot;
mod robustness;
mod walk;

use pyo3::prelude::*;

#[pymodule]
fn _nao_cpg(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_class::<oscillator::PyOscillatorParams>()?;
    m.add_class::<oscillator::PyOscillator>()?;
    m.add_class::<oscillator::PyOscillatorRun>()?;
    m.add_class::<network::PyCpgParams>()?;
    m.add_class::<network::PyNetwork>()?;
    m.add_class::<network::PyNetworkRun>()?;
    m.add_class::<feedback::PyPoseController>()?;
    m.add_class::<feedback::PyPoseCorrection>()?;
    m.add_class::<feedback::PyPhaseResetConfig>()?;
    m.add_class::<feedback::PyResetTriggerConfig>()?;
    m.add_class::<feedback::PySupportDetector>()?;
    m.add_class::<feedback::PyResetStep>()?;
    m.add_class::<feedback::PyPhaseResetter>()?;
    m.add_class::<feedback::PyCpgController>()?;
    m.add_class::<feedback::PyControllerRun>()?;
    m.add_class::<ga::PyGenerationStats>()?;
    m.add_class::<ga::PyGaResult>()?;
    m.add("JOINT_NAMES", network::joint_names())?;
    m.add("GENE_NAMES", network::gene_names())?;
    m.add("INTEGRAL_LIMIT_RAD", cpg_core::feedback::INTEGRAL_LIMIT_RAD)?;
    m.add("GYRO_LIMIT_RAD", cpg_core::feedback::GYRO_LIMIT_RAD)?;
    m.add("MIN_SWING_RATE_HZ", nao_walk::MIN_SWING_RATE_HZ)?;
    m.add("MAX_SLIP_SHARE", nao_walk::MAX_SLIP_SHARE)?;
    m.add("MIN_FINE_SHARE", nao_walk::MIN_FINE_SHARE)?;
    m.add_function(wrap_pyfunction!(ga::ga_run, m)?)?;
    m.add_function(wrap_pyfunction!(ga::ga_resume, m)?)?;
    m.add_function(wrap_pyfunction!(ga::ga_evaluate_population, m)?)?;
    m.add_function(wrap_pyfunction!(ga::ga_evaluation_seed, m)?)?;
    m.add_function(wrap_pyfunction!(ga::ga_evaluation_seeds, m)?)?;
    m.add_class::<walk::PyWalkResult>()?;
    m.add_function(wrap_pyfunction!(walk::walk, m)?)?;
    m.add_function(wrap_pyfunction!(walk::walk_fitness, m)?)?;
    m.add_function(wrap_pyfunction!(walk::nao_urdf, m)?)?;
    m.add_function(wrap_pyfunction!(walk::spec_canonical, m)?)?;
    m.add_function(wrap_pyfunction!(walk::spec_describe, m)?)?;
    m.add_function(wrap_pyfunction!(walk::gait_genes, m)?)?;
    m.add_function(wrap_pyfunction!(walk::replay_spec, m)?)?;
    m.add_class::<pilot::PyPilot>()?;
    m.add_function(wrap_pyfunction!(pilot::servo_model, m)?)?;
    m.add_function(wrap_pyfunction!(pilot::locked_joints, m)?)?;
    m.add_function(wrap_pyfunction!(pilot::stand_pose, m)?)?;
    m.add_function(wrap_pyfunction!(pilot::perturbations, m)?)?;
    m.add_function(wrap_pyfunction!(walk::ga_run_walk, m)?)?;
    m.add_function(wrap_pyfunction!(walk::ga_resume_walk, m)?)?;
    m.add_class::<mujoco_servo::PyMujocoServo>()?;
    m.add_function(wrap_pyfunction!(mujoco_servo::mujoco_servo_callback, m)?)?;
    m.add_class::<evolve::PyEvolveJob>()?;
    m.add_class::<evolve::PyEvolveFitness>()?;
    m.add_function(wrap_pyfunction!(evolve::evolve_help, m)?)?;
    m.add_function(wrap_pyfunction!(evolve::evolve_argv, m)?)?;
    m.add_class::<robustness::PyRobustnessJob>()?;
    m.add_function(wrap_pyfunction!(robustness::robustness_help, m)?)?;
    m.add_function(wrap_pyfunction!(network::_bench_rust_loop, m)?)?;
    Ok(())
}
