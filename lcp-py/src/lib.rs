//! `lcpsolve._lcpsolve`: the native half of the Python package `lcpsolve`.
//!
//! The Python half (`python/lcpsolve/__init__.py`) turns whatever the caller
//! passes (lists, any numeric dtype or memory order, scipy sparse matrices)
//! into the exact types taken here: C-contiguous or not, `float64` arrays,
//! and the CSC arrays of a sparse matrix. This file converts between numpy
//! and plain Rust data; `api` is the only module that calls the `lcp`
//! crate. Every failure becomes a Python exception: [`LcpError`] (a
//! `ValueError`) for bad input, `OSError` (or a subclass) for a file that
//! cannot be read or written; a panic inside the solver is caught in
//! `api` and raised as `LcpError` with "internal error" in its message.

mod api;

use std::path::PathBuf;

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::{
    PyFileExistsError, PyFileNotFoundError, PyIsADirectoryError, PyOSError, PyPermissionError,
    PyValueError,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use api::Failure;

pyo3::create_exception!(
    _lcpsolve,
    LcpError,
    PyValueError,
    "Bad input to lcpsolve: a malformed problem (shape, NaN or infinite \
     entry, empty), an unknown method, a setting out of range, or a file \
     that is not a valid Siconos LCP file. The message names the place."
);

fn to_py(failure: Failure) -> PyErr {
    use std::io::ErrorKind;
    match failure {
        Failure::BadInput(m) | Failure::Internal(m) => LcpError::new_err(m),
        Failure::Io { kind, message } => match kind {
            ErrorKind::NotFound => PyFileNotFoundError::new_err(message),
            ErrorKind::PermissionDenied => PyPermissionError::new_err(message),
            ErrorKind::AlreadyExists => PyFileExistsError::new_err(message),
            ErrorKind::IsADirectory => PyIsADirectoryError::new_err(message),
            _ => PyOSError::new_err(message),
        },
    }
}

fn bad(message: String) -> PyErr {
    LcpError::new_err(message)
}

/// `M` (checked square) as a row-major vector, and `q` (checked of length n).
fn problem_data(
    m: &PyReadonlyArray2<'_, f64>,
    q: &PyReadonlyArray1<'_, f64>,
) -> PyResult<(usize, Vec<f64>, Vec<f64>)> {
    let m = m.as_array();
    let q = q.as_array();
    let (rows, cols) = m.dim();
    if rows != cols {
        return Err(bad(format!("M must be square, it is {rows} x {cols}")));
    }
    if q.len() != rows {
        return Err(bad(format!(
            "q has {} entries but M is {rows} x {rows}",
            q.len()
        )));
    }
    if rows == 0 {
        return Err(bad("the problem is empty (n = 0)".into()));
    }
    fits(rows)?;
    // `iter` walks the view in logical (row-major) order whatever its strides.
    Ok((
        rows,
        m.iter().copied().collect(),
        q.iter().copied().collect(),
    ))
}

/// solve(M, q, method, tolerance, max_pivots, equilibrate, warm_start,
/// relaxation) -> dict; M a 2-D float64 array, q a 1-D one, warm_start a
/// list of bool or None. Releases the GIL while it solves.
#[pyfunction]
#[pyo3(signature = (m, q, method, tolerance, max_pivots, equilibrate, warm_start, relaxation))]
#[allow(clippy::too_many_arguments)]
fn solve<'py>(
    py: Python<'py>,
    m: PyReadonlyArray2<'py, f64>,
    q: PyReadonlyArray1<'py, f64>,
    method: &str,
    tolerance: f64,
    max_pivots: Option<usize>,
    equilibrate: bool,
    warm_start: Option<Vec<bool>>,
    relaxation: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let (n, m, q) = problem_data(&m, &q)?;
    let settings = api::Settings {
        method: method.to_owned(),
        tolerance,
        max_pivots,
        equilibrate,
        warm_start,
        relaxation,
    };
    let outcome = py
        .detach(move || api::solve(n, &m, &q, settings))
        .map_err(to_py)?;
    let d = PyDict::new(py);
    d.set_item("z", PyArray1::from_vec(py, outcome.z))?;
    d.set_item("w", PyArray1::from_vec(py, outcome.w))?;
    d.set_item("status", outcome.status)?;
    d.set_item("residual", outcome.residual)?;
    d.set_item("pivots", outcome.pivots)?;
    d.set_item("method", outcome.method)?;
    d.set_item("seconds", outcome.seconds)?;
    let attempts: Vec<Bound<'py, PyDict>> = outcome
        .attempts
        .into_iter()
        .map(|a| -> PyResult<_> {
            let e = PyDict::new(py);
            e.set_item("method", a.method)?;
            e.set_item("status", a.status)?;
            e.set_item("residual", a.residual)?;
            e.set_item("pivots", a.pivots)?;
            e.set_item("seconds", a.seconds)?;
            Ok(e)
        })
        .collect::<PyResult<_>>()?;
    d.set_item("attempts", attempts)?;
    Ok(d)
}

/// A 2-D float64 array of the given shape, row-major (an empty block may
/// be given with either dimension 0).
fn block(
    a: &PyReadonlyArray2<'_, f64>,
    rows: usize,
    cols: usize,
    name: &str,
) -> PyResult<Vec<f64>> {
    let a = a.as_array();
    let (r, c) = a.dim();
    if (r, c) != (rows, cols) && !(rows * cols == 0 && r * c == 0) {
        return Err(bad(format!(
            "{name} is {r} x {c}, expected {rows} x {cols}"
        )));
    }
    Ok(a.iter().copied().collect())
}

/// solve_mlcp(A, C, D, B, a, b, method, tolerance) -> dict; the blocks as
/// 2-D float64 arrays (A n x n, C n x m, D m x n, B m x m). Releases the
/// GIL while it solves.
#[pyfunction]
#[pyo3(signature = (a, c, d, b, a_vec, b_vec, method, tolerance))]
#[allow(clippy::too_many_arguments)]
fn solve_mlcp<'py>(
    py: Python<'py>,
    a: PyReadonlyArray2<'py, f64>,
    c: PyReadonlyArray2<'py, f64>,
    d: PyReadonlyArray2<'py, f64>,
    b: PyReadonlyArray2<'py, f64>,
    a_vec: PyReadonlyArray1<'py, f64>,
    b_vec: PyReadonlyArray1<'py, f64>,
    method: &str,
    tolerance: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let (n, m) = (a_vec.as_array().len(), b_vec.as_array().len());
    fits(n.saturating_add(m))?;
    let blocks = [
        block(&a, n, n, "A")?,
        block(&c, n, m, "C")?,
        block(&d, m, n, "D")?,
        block(&b, m, m, "B")?,
        a_vec.as_array().iter().copied().collect(),
        b_vec.as_array().iter().copied().collect(),
    ];
    let method = method.to_owned();
    let o = py
        .detach(move || {
            let [a, c, d, b, av, bv] = &blocks;
            api::solve_mlcp(n, m, [a, c, d, b, av, bv], &method, tolerance)
        })
        .map_err(to_py)?;
    let dict = PyDict::new(py);
    dict.set_item("u", PyArray1::from_vec(py, o.u))?;
    dict.set_item("v", PyArray1::from_vec(py, o.v))?;
    dict.set_item("w", PyArray1::from_vec(py, o.w))?;
    dict.set_item("status", o.status)?;
    dict.set_item("residual", o.residual)?;
    dict.set_item("residual_row_relative", o.residual_row_relative)?;
    dict.set_item("pivots", o.pivots)?;
    dict.set_item("method", o.method)?;
    dict.set_item("seconds", o.seconds)?;
    Ok(dict)
}

/// solve_boxed(M, q, lo, hi, method, tolerance) -> dict (the keys of
/// `solve`). Releases the GIL while it solves.
#[pyfunction]
#[pyo3(signature = (m, q, lo, hi, method, tolerance))]
fn solve_boxed<'py>(
    py: Python<'py>,
    m: PyReadonlyArray2<'py, f64>,
    q: PyReadonlyArray1<'py, f64>,
    lo: PyReadonlyArray1<'py, f64>,
    hi: PyReadonlyArray1<'py, f64>,
    method: &str,
    tolerance: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let (n, m, q) = problem_data(&m, &q)?;
    let lo: Vec<f64> = lo.as_array().iter().copied().collect();
    let hi: Vec<f64> = hi.as_array().iter().copied().collect();
    let method = method.to_owned();
    let o = py
        .detach(move || api::solve_boxed(n, &m, &q, (&lo, &hi), &method, tolerance))
        .map_err(to_py)?;
    let d = PyDict::new(py);
    d.set_item("z", PyArray1::from_vec(py, o.z))?;
    d.set_item("w", PyArray1::from_vec(py, o.w))?;
    d.set_item("status", o.status)?;
    d.set_item("residual", o.residual)?;
    d.set_item("pivots", o.pivots)?;
    d.set_item("method", o.method)?;
    d.set_item("seconds", o.seconds)?;
    Ok(d)
}

/// densify_csc(shape, indptr, indices, data) -> 2-D float64 array: the
/// dense copy of a CSC matrix (duplicate entries are summed, as scipy does).
#[pyfunction]
fn densify_csc<'py>(
    py: Python<'py>,
    shape: (usize, usize),
    indptr: PyReadonlyArray1<'py, i64>,
    indices: PyReadonlyArray1<'py, i64>,
    data: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (rows, cols) = shape;
    fits(rows.max(cols))?;
    let indptr = indptr.as_array();
    let indices = indices.as_array();
    let data = data.as_array();
    if indptr.len() != cols + 1 {
        return Err(bad(format!(
            "sparse M: indptr has {} entries, a CSC matrix with {cols} columns needs {}",
            indptr.len(),
            cols + 1
        )));
    }
    if indices.len() != data.len() {
        return Err(bad(format!(
            "sparse M: {} row indices but {} values",
            indices.len(),
            data.len()
        )));
    }
    let nnz = data.len() as i64;
    if indptr[0] != 0 || indptr[cols] != nnz {
        return Err(bad(format!(
            "sparse M: indptr must run from 0 to {nnz}, it runs from {} to {}",
            indptr[0], indptr[cols]
        )));
    }
    let len = rows
        .checked_mul(cols)
        .ok_or_else(|| bad(format!("sparse M: {rows} x {cols} does not fit in memory")))?;
    let mut dense: Vec<f64> = Vec::new();
    dense.try_reserve_exact(len).map_err(|_| {
        bad(format!(
            "sparse M: a dense {rows} x {cols} copy ({len} values) cannot be allocated"
        ))
    })?;
    dense.resize(len, 0.0);
    for j in 0..cols {
        let (start, end) = (indptr[j], indptr[j + 1]);
        // scipy's constructor does not check indptr by default: an entry
        // beyond the data would be read out of bounds (a panic, which
        // `except Exception` does not catch).
        if end < start || start < 0 || end > nnz {
            return Err(bad(format!(
                "sparse M: indptr at column {j} runs from {start} to {end}, not a range within 0..={nnz}"
            )));
        }
        for k in start as usize..end as usize {
            let i = indices[k];
            if i < 0 || i as usize >= rows {
                return Err(bad(format!(
                    "sparse M: row index {i} of column {j} is outside 0..{rows}"
                )));
            }
            let v = data[k];
            if !v.is_finite() {
                return Err(bad(format!(
                    "invalid LCP: M[{i}][{j}] = {v} is not finite (a stored entry of the sparse matrix)"
                )));
            }
            dense[i as usize * cols + j] += v;
        }
    }
    let array = PyArray1::from_vec(py, dense);
    array.reshape([rows, cols])
}

/// Refuses a problem of dimension `n` too large for this process's memory
/// before anything of size `n x n` is copied (a failed allocation aborts
/// the interpreter; `lcpsolve::check_dense_memory`).
fn fits(n: usize) -> PyResult<()> {
    lcp::check_dense_memory(n).map_err(|e| bad(e.to_string()))
}

/// An LCP's `(M, q)` as numpy arrays.
type MatrixAndVector<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<f64>>);

/// read_siconos(path) -> (M, q) as float64 arrays (M C-ordered n x n).
#[pyfunction]
fn read_siconos<'py>(py: Python<'py>, path: PathBuf) -> PyResult<MatrixAndVector<'py>> {
    let p = py.detach(|| api::read_siconos(&path)).map_err(to_py)?;
    let m = PyArray1::from_vec(py, p.m_row_major).reshape([p.n, p.n])?;
    Ok((m, PyArray1::from_vec(py, p.q)))
}

/// write_siconos(path, M, q): the dense Siconos format, values that
/// round-trip exactly.
#[pyfunction]
fn write_siconos(
    path: PathBuf,
    m: PyReadonlyArray2<'_, f64>,
    q: PyReadonlyArray1<'_, f64>,
) -> PyResult<()> {
    let (n, m, q) = problem_data(&m, &q)?;
    api::write_siconos(&path, n, &m, &q).map_err(to_py)
}

/// The method names `solve` accepts.
#[pyfunction]
fn method_names() -> Vec<&'static str> {
    api::method_names()
}

/// The status names `solve` returns.
#[pyfunction]
fn status_names() -> Vec<&'static str> {
    api::status_names()
}

#[pymodule]
fn _lcpsolve(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("LcpError", m.py().get_type::<LcpError>())?;
    m.add_function(wrap_pyfunction!(solve, m)?)?;
    m.add_function(wrap_pyfunction!(solve_mlcp, m)?)?;
    m.add_function(wrap_pyfunction!(solve_boxed, m)?)?;
    m.add_function(wrap_pyfunction!(densify_csc, m)?)?;
    m.add_function(wrap_pyfunction!(read_siconos, m)?)?;
    m.add_function(wrap_pyfunction!(write_siconos, m)?)?;
    m.add_function(wrap_pyfunction!(method_names, m)?)?;
    m.add_function(wrap_pyfunction!(status_names, m)?)?;
    Ok(())
}
