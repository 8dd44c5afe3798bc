//! The package's exceptions, and the mapping of `CpgError` and `GaError`
//! onto them.
//!
//! ```text
//! NaoCpgError(Exception)
//! ├── InvalidParameterError(NaoCpgError, ValueError)
//! │   ├── GeneError            a gene is NaN, infinite, out of bounds or unknown
//! │   ├── NoOscillationError   oscillator parameters with no limit cycle
//! │   ├── RobotModelError      a URDF is malformed or describes no walkable robot
//! │   └── TerrainError         a terrain (obstacle course) file is malformed
//! ├── CheckpointError          a GA checkpoint is corrupt, foreign or unreadable
//! ├── FitnessError             a fitness function reported a failure
//! └── InputFileError(NaoCpgError, OSError)   a URDF or terrain file cannot be read
//!     └── InputFileNotFoundError(InputFileError, FileNotFoundError)
//! ```
//!
//! The classes are made at import with `type(name, bases, dict)`, because
//! `InvalidParameterError` has two bases (so `except ValueError` catches
//! bad input too), which `create_exception!` cannot express.

use std::path::Path;

use cpg_core::CpgError;
use ga::GaError;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};

/// The exception classes, made once per interpreter.
struct Classes {
    base: Py<PyType>,
    invalid: Py<PyType>,
    gene: Py<PyType>,
    no_oscillation: Py<PyType>,
    checkpoint: Py<PyType>,
    fitness: Py<PyType>,
    robot_model: Py<PyType>,
    terrain: Py<PyType>,
    input_file: Py<PyType>,
    input_file_not_found: Py<PyType>,
}

static CLASSES: PyOnceLock<Classes> = PyOnceLock::new();

fn make(py: Python<'_>, name: &str, bases: &[&Py<PyType>], doc: &str) -> PyResult<Py<PyType>> {
    let dict = PyDict::new(py);
    dict.set_item("__doc__", doc)?;
    dict.set_item("__module__", "nao_cpg")?;
    let bases = PyTuple::new(py, bases.iter().map(|b| b.bind(py)))?;
    let ty = py
        .get_type::<PyType>()
        .call1((name, bases, dict))?
        .cast_into::<PyType>()?;
    Ok(ty.unbind())
}

fn classes(py: Python<'_>) -> PyResult<&'static Classes> {
    CLASSES.get_or_try_init(py, || {
        let exception = py.get_type::<pyo3::exceptions::PyException>().unbind();
        let value_error = py.get_type::<PyValueError>().unbind();
        let base = make(
            py,
            "NaoCpgError",
            &[&exception],
            "The base class of every error nao_cpg raises for a reason of its own.",
        )?;
        let invalid = make(
            py,
            "InvalidParameterError",
            &[&base, &value_error],
            "A parameter, setting or input is NaN, infinite or out of its range.",
        )?;
        let gene = make(
            py,
            "GeneError",
            &[&invalid],
            "A CPG gene is NaN, infinite, outside its bounds (Table 3) or unknown. \
             Its `gene` attribute is the gene's name.",
        )?;
        let no_oscillation = make(
            py,
            "NoOscillationError",
            &[&invalid],
            "The oscillator parameters give no sustained oscillation.",
        )?;
        let checkpoint = make(
            py,
            "CheckpointError",
            &[&base],
            "A GA checkpoint cannot be read or written, is corrupt, or belongs to another run.",
        )?;
        let fitness = make(
            py,
            "FitnessError",
            &[&base],
            "A fitness function reported a failure.",
        )?;
        let robot_model = make(
            py,
            "RobotModelError",
            &[&invalid],
            "A robot description (URDF) is malformed, invalid, or lacks what walking needs. \
             Its `path` attribute is the file (None for the built-in NAO).",
        )?;
        let terrain = make(
            py,
            "TerrainError",
            &[&invalid],
            "A terrain (obstacle course, JSON) is malformed or has an invalid obstacle. \
             Its `path` attribute is the file.",
        )?;
        let os_error = py.get_type::<pyo3::exceptions::PyOSError>().unbind();
        let not_found = py
            .get_type::<pyo3::exceptions::PyFileNotFoundError>()
            .unbind();
        let input_file = make(
            py,
            "InputFileError",
            &[&base, &os_error],
            "A URDF or terrain file cannot be read. `filename` is the file, `errno` the \
             operating system's error number (None if it has none).",
        )?;
        let input_file_not_found = make(
            py,
            "InputFileNotFoundError",
            &[&input_file, &not_found],
            "A URDF or terrain file does not exist.",
        )?;
        Ok::<_, PyErr>(Classes {
            base,
            invalid,
            gene,
            no_oscillation,
            checkpoint,
            fitness,
            robot_model,
            terrain,
            input_file,
            input_file_not_found,
        })
    })
}

/// Adds the classes to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    let c = classes(py)?;
    for ty in [
        &c.base,
        &c.invalid,
        &c.gene,
        &c.no_oscillation,
        &c.checkpoint,
        &c.fitness,
        &c.robot_model,
        &c.terrain,
        &c.input_file,
        &c.input_file_not_found,
    ] {
        let ty = ty.bind(py);
        m.add(ty.name()?, ty)?;
    }
    Ok(())
}

/// Which class an error belongs to.
#[derive(Debug, Clone, Copy)]
pub enum Kind {
    Invalid,
    Gene,
    NoOscillation,
    Checkpoint,
    Fitness,
    RobotModel,
    Terrain,
}

/// An exception of one of the package's classes; `gene` sets its `gene`
/// attribute.
pub fn raise(py: Python<'_>, kind: Kind, message: String, gene: Option<&str>) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let c = classes(py)?;
        let ty = match kind {
            Kind::Invalid => &c.invalid,
            Kind::Gene => &c.gene,
            Kind::NoOscillation => &c.no_oscillation,
            Kind::Checkpoint => &c.checkpoint,
            Kind::Fitness => &c.fitness,
            Kind::RobotModel => &c.robot_model,
            Kind::Terrain => &c.terrain,
        };
        let value = ty.bind(py).call1((message.clone(),))?;
        if let Some(gene) = gene {
            value.setattr("gene", gene)?;
        }
        Ok(PyErr::from_value(value))
    };
    // Making the classes cannot fail in practice; if it did, the message
    // still reaches the caller as a ValueError.
    build().unwrap_or_else(|_| PyValueError::new_err(message))
}

/// A `RobotModelError` or `TerrainError` whose `path` attribute is the
/// file at fault (None when there is none).
pub fn with_path(py: Python<'_>, kind: Kind, message: String, path: Option<&Path>) -> PyErr {
    let err = raise(py, kind, message, None);
    let path = path.map(|p| p.display().to_string());
    // Setting an attribute of a fresh exception cannot fail in practice.
    let _ = err.value(py).setattr("path", path);
    err
}

/// An `InputFileError` (an `InputFileNotFoundError` if the file does not
/// exist) for `path`, which could not be read as `what`: its `errno`,
/// `strerror` and `filename` are those of `OSError`.
pub fn input_file(py: Python<'_>, what: &str, path: &Path, err: &std::io::Error) -> PyErr {
    let filename = path.display().to_string();
    // The OS's message, without io::Error's " (os error N)".
    let reason = err.to_string();
    let reason = match reason.find(" (os error ") {
        Some(i) => &reason[..i],
        None => &reason,
    };
    let strerror = format!("cannot read the {what}: {reason}");
    let build = || -> PyResult<PyErr> {
        let c = classes(py)?;
        let ty = if err.kind() == std::io::ErrorKind::NotFound {
            &c.input_file_not_found
        } else {
            &c.input_file
        };
        let value = ty
            .bind(py)
            .call1((err.raw_os_error(), strerror.clone(), filename.clone()))?;
        Ok(PyErr::from_value(value))
    };
    build()
        .unwrap_or_else(|_| pyo3::exceptions::PyOSError::new_err(format!("{strerror}: {filename}")))
}

/// An `InvalidParameterError`.
pub fn invalid(message: impl Into<String>) -> PyErr {
    Python::attach(|py| raise(py, Kind::Invalid, message.into(), None))
}

/// The Python exception for a `cpg-core` error.
pub fn cpg(err: CpgError) -> PyErr {
    Python::attach(|py| {
        let message = err.to_string();
        match err {
            CpgError::GeneNotFinite { gene, .. } | CpgError::GeneOutOfBounds { gene, .. } => {
                raise(py, Kind::Gene, message, Some(gene.name()))
            }
            CpgError::UnknownGene => raise(py, Kind::Gene, message, None),
            CpgError::NoOscillation => raise(py, Kind::NoOscillation, message, None),
            _ => raise(py, Kind::Invalid, message, None),
        }
    })
}

/// The Python exception for a `ga` error.
pub fn ga(err: GaError) -> PyErr {
    Python::attach(|py| {
        let message = err.to_string();
        match err {
            GaError::Io { .. }
            | GaError::CorruptCheckpoint { .. }
            | GaError::ForeignCheckpoint { .. } => raise(py, Kind::Checkpoint, message, None),
            GaError::Fitness(_) => raise(py, Kind::Fitness, message, None),
            _ => raise(py, Kind::Invalid, message, None),
        }
    })
}
