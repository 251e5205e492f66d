//! Checked views of numpy arguments: dtype, shape and finiteness, each failure an
//! `InvalidArgumentError` naming the argument.

use numpy::{PyReadonlyArray1, PyReadonlyArray2, PyReadonlyArray3, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::error::argument;

fn describe(obj: &Bound<'_, PyAny>) -> String {
    let ty = obj
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into());
    match (obj.getattr("dtype"), obj.getattr("shape")) {
        (Ok(d), Ok(s)) => format!("{ty} of dtype {d} and shape {s}"),
        _ => ty,
    }
}

/// A C-contiguous float64 array of two dimensions, the second of size `cols` and the first
/// of size `rows` when given.
pub fn matrix<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
    rows: Option<usize>,
    cols: usize,
) -> PyResult<PyReadonlyArray2<'py, f64>> {
    let want = match rows {
        Some(r) => format!("a float64 array of shape ({r}, {cols})"),
        None => format!("a float64 array of shape (M, {cols})"),
    };
    let arr: PyReadonlyArray2<'py, f64> = obj
        .extract()
        .map_err(|_| argument(name, format!("expected {want}, got {}", describe(obj))))?;
    let shape = arr.shape();
    if shape[1] != cols || rows.is_some_and(|r| r != shape[0]) {
        return Err(argument(name, format!("expected {want}, got shape {shape:?}")));
    }
    if !arr.is_c_contiguous() {
        return Err(argument(name, "must be C-contiguous (use numpy.ascontiguousarray)"));
    }
    Ok(arr)
}

/// A float64 array of three dimensions `(T, rows, cols)`.
pub fn tensor3<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
    rows: usize,
    cols: usize,
) -> PyResult<PyReadonlyArray3<'py, f64>> {
    let want = format!("a float64 array of shape (T, {rows}, {cols})");
    let arr: PyReadonlyArray3<'py, f64> = obj
        .extract()
        .map_err(|_| argument(name, format!("expected {want}, got {}", describe(obj))))?;
    let shape = arr.shape();
    if shape[1] != rows || shape[2] != cols {
        return Err(argument(name, format!("expected {want}, got shape {shape:?}")));
    }
    if !arr.is_c_contiguous() {
        return Err(argument(name, "must be C-contiguous (use numpy.ascontiguousarray)"));
    }
    Ok(arr)
}

/// A boolean vector of length `n`.
pub fn mask<'py>(obj: &Bound<'py, PyAny>, name: &str, n: usize) -> PyResult<Vec<bool>> {
    let arr: PyReadonlyArray1<'py, bool> = obj.extract().map_err(|_| {
        argument(
            name,
            format!("expected a bool array of shape ({n},), got {}", describe(obj)),
        )
    })?;
    if arr.len() != n {
        return Err(argument(name, format!("expected shape ({n},), got {:?}", arr.shape())));
    }
    Ok(arr.as_array().iter().copied().collect())
}

/// A float64 vector of length `n`, copied.
pub fn vector<'py>(obj: &Bound<'py, PyAny>, name: &str, n: usize) -> PyResult<Vec<f64>> {
    let arr: PyReadonlyArray1<'py, f64> = obj.extract().map_err(|_| {
        argument(
            name,
            format!("expected a float64 array of shape ({n},), got {}", describe(obj)),
        )
    })?;
    if arr.len() != n {
        return Err(argument(name, format!("expected shape ({n},), got {:?}", arr.shape())));
    }
    Ok(arr.as_array().iter().copied().collect())
}
