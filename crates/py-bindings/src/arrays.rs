//! Output arrays for batch runs: made by `numpy.zeros` before the run (so a
//! failed allocation is numpy's `MemoryError`, and large arrays get numpy's
//! huge-page hint), filled through mutable slices without the GIL.

use numpy::ndarray::Dimension;
use numpy::{
    AllowTypeChange, Element, IntoPyArray, PyArray, PyArray1, PyArray2, PyArrayLike2,
    PyArrayMethods,
};
use pyo3::exceptions::{PyMemoryError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::errors;

/// How many steps a batch run was asked for, checked: a negative count is an
/// `InvalidParameterError`.
pub fn steps(steps: i64) -> PyResult<usize> {
    usize::try_from(steps).map_err(|_| errors::invalid(format!("steps = {steps} must be >= 0")))
}

/// `value` as a 2-D float64 array: anything `numpy.asarray(value, float)`
/// makes a 2-D array of; a `TypeError` naming `what` for anything else (a
/// `MemoryError` stays one).
pub fn float_matrix<'py>(
    value: &Bound<'py, PyAny>,
    what: &str,
) -> PyResult<PyArrayLike2<'py, f64, AllowTypeChange>> {
    value.extract().map_err(|e: PyErr| {
        if e.is_instance_of::<PyMemoryError>(value.py()) {
            return e;
        }
        let ty = value
            .get_type()
            .name()
            .map_or_else(|_| "?".to_owned(), |n| n.to_string());
        PyTypeError::new_err(format!(
            "{what} must be a 2-D array-like of floats, got {ty} ({})",
            e.value(value.py())
        ))
    })
}

/// An empty vector with room for `len` values; `MemoryError` if there is none.
pub fn buffer<T>(len: usize) -> PyResult<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| {
        PyMemoryError::new_err(format!(
            "cannot allocate {len} values of {} bytes",
            size_of::<T>()
        ))
    })?;
    Ok(v)
}

/// `numpy.zeros(shape, dtype=T)`.
pub fn zeros<'py, T: Element, D: Dimension>(
    py: Python<'py>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyArray<T, D>>> {
    let array = py
        .import("numpy")?
        .getattr("zeros")?
        .call1((PyTuple::new(py, shape)?, numpy::dtype::<T>(py)))?;
    Ok(array.cast_into::<PyArray<T, D>>()?)
}

/// The time of every sample, `(i + 1) dt` after step `i`, as float64.
pub fn times(py: Python<'_>, steps: usize, dt: f32) -> PyResult<Bound<'_, PyArray1<f64>>> {
    let t = zeros::<f64, _>(py, &[steps])?;
    {
        let mut w = t.readwrite();
        let dt = f64::from(dt);
        for (i, v) in w.as_slice_mut()?.iter_mut().enumerate() {
            *v = (i + 1) as f64 * dt;
        }
    }
    Ok(t)
}

/// A row-major vector as a `rows × cols` array, without a copy.
pub fn matrix<T: Element>(
    py: Python<'_>,
    v: Vec<T>,
    cols: usize,
) -> PyResult<Bound<'_, PyArray2<T>>> {
    let rows = v.len().checked_div(cols).unwrap_or(0);
    v.into_pyarray(py).reshape([rows, cols])
}

/// Steps per stretch of a batch run without the GIL; between stretches the
/// run takes the GIL back and checks for signals, so Ctrl-C stops it.
const STRETCH: usize = 1 << 16;

/// Calls `step(i)` for `i` in `0..steps`, without the GIL, in stretches of
/// [`STRETCH`]; a pending signal (`KeyboardInterrupt`) stops the run
/// between stretches and is raised.
pub fn without_gil(
    py: Python<'_>,
    steps: usize,
    mut step: impl FnMut(usize) + Send,
) -> PyResult<()> {
    let mut start = 0;
    while start < steps {
        let end = steps.min(start.saturating_add(STRETCH));
        py.detach(|| (start..end).for_each(&mut step));
        py.check_signals()?;
        start = end;
    }
    Ok(())
}
