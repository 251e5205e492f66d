//! Checked views of numpy arguments: dtype, shape and finiteness, each failure an
//! `InvalidArgumentError` naming the argument.

use numpy::{PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyReadonlyArray3, PyUntypedArrayMethods};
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

/// Craft indices given from Python (each ≥ 0; the core checks them against the batch).
pub fn indices(craft: Option<Vec<i64>>, name: &str) -> PyResult<Option<Vec<usize>>> {
    craft
        .map(|c| {
            c.into_iter()
                .map(|i| usize::try_from(i).map_err(|_| argument(name, format!("craft index {i} is negative"))))
                .collect()
        })
        .transpose()
}

/// Write into a numpy array that Python sees read-only: lift the flag, fill, set it again
/// (also when filling fails).
pub fn write_readonly<T: numpy::Element, D: numpy::ndarray::Dimension, R>(
    arr: &Bound<'_, numpy::PyArray<T, D>>,
    fill: impl FnOnce(&mut [T]) -> R,
) -> PyResult<R> {
    let flags = arr.getattr("flags")?;
    flags.setattr("writeable", true)?;
    let written = arr
        .try_readwrite()
        .map_err(|e| argument("buffer", e.to_string()))
        .and_then(|mut rw| {
            rw.as_slice_mut()
                .map(fill)
                .map_err(|e| argument("buffer", e.to_string()))
        });
    flags.setattr("writeable", false)?;
    written
}

/// Per-craft seeds: a sequence of `n` entries, each None (keep the craft's stream) or an
/// integer in [0, 2**64) (Python or numpy; not a bool).
pub fn seeds(obj: &Bound<'_, PyAny>, name: &str, n: usize) -> PyResult<Vec<Option<u64>>> {
    let want = format!("a sequence of {n} seeds, each None or an integer in [0, 2**64)");
    let items: Vec<Bound<'_, PyAny>> = obj
        .try_iter()
        .map_err(|_| argument(name, format!("expected {want}, got {}", describe(obj))))?
        .collect::<PyResult<_>>()?;
    if items.len() != n {
        return Err(argument(name, format!("expected {want}, got {} entries", items.len())));
    }
    items
        .iter()
        .enumerate()
        .map(|(i, s)| {
            if s.is_none() {
                return Ok(None);
            }
            let bad = || {
                argument(
                    name,
                    format!("entry {i} is {s}, expected None or an integer in [0, 2**64)"),
                )
            };
            if s.is_instance_of::<pyo3::types::PyBool>() {
                return Err(bad());
            }
            let v: i128 = s.extract().map_err(|_| bad())?;
            u64::try_from(v).map(Some).map_err(|_| bad())
        })
        .collect()
}

/// Two finite numbers: a float32 or float64 array of two, or a sequence of two numbers.
pub fn pair(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<[f64; 2]> {
    let values: Vec<f64> = if let Ok(a) = obj.extract::<PyReadonlyArray1<'_, f32>>() {
        a.as_array().iter().map(|&x| x as f64).collect()
    } else if let Ok(a) = obj.extract::<PyReadonlyArray1<'_, f64>>() {
        a.as_array().to_vec()
    } else {
        let (x, y) = obj
            .extract::<(f64, f64)>()
            .map_err(|_| argument(name, format!("expected two numbers, got {}", describe(obj))))?;
        vec![x, y]
    };
    let v: [f64; 2] = values
        .as_slice()
        .try_into()
        .map_err(|_| argument(name, format!("expected 2 values, got {}", values.len())))?;
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(argument(name, format!("must be finite, got {x}")));
    }
    Ok(v)
}
