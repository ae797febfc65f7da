//! Arrays in, batch work over rows, arguments checked.
//!
//! A float64 numpy array is read where it lies, whatever its strides (a
//! C-contiguous one as one slice); any other array-like goes through
//! `numpy.asarray(x, dtype=float64)` first, which copies only when it must.
//! Batch work releases the GIL and, from [`PARALLEL_FROM`] rows on, runs
//! chunks of [`CHUNK`] rows on rayon's threads; every row's answer is its
//! own, so the results do not depend on the thread count.

use contact_model::{Record, Sensed};
use numpy::ndarray::ArrayView2;
use numpy::{PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rayon::prelude::*;

/// Rows from which batch work runs on rayon's threads.
pub const PARALLEL_FROM: usize = 4096;
/// Rows from which batch work releases the GIL (below, releasing and
/// taking it back costs more than the work).
pub const DETACH_FROM: usize = 64;
/// Rows per parallel chunk.
pub const CHUNK: usize = 2048;
/// Most columns of a record read from an array.
pub const MAX_WIDTH: usize = 32;

/// A record's columns with their units, consecutive columns of one unit
/// grouped: `x, y (mm), phi (rad), fx, fy (N), tau (N mm)` for a planar
/// sensed sample.
pub fn columns<R: Record>() -> String {
    let mut out = String::new();
    for (i, (c, u)) in R::COLUMNS.iter().zip(R::UNITS).enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        out.push_str(c);
        if R::UNITS.get(i + 1) != Some(u) {
            out.push_str(&format!(" ({u})"));
        }
    }
    out
}

/// A float64 2-D array from `x`: itself when it is one (no copy), else
/// `numpy.asarray(x, dtype=float64)`. `what` names the argument in errors.
pub fn float_rows<'py>(x: &Bound<'py, PyAny>, what: &str) -> PyResult<PyReadonlyArray2<'py, f64>> {
    if let Ok(a) = x.extract::<PyReadonlyArray2<'py, f64>>() {
        return Ok(a);
    }
    let np = x.py().import("numpy")?;
    let a = np.call_method1("asarray", (x, np.getattr("float64")?))?;
    let ndim: usize = a.getattr("ndim")?.extract()?;
    if ndim != 2 {
        return Err(PyValueError::new_err(format!(
            "{what} must be a 2-D array, one sample per row; got {ndim} dimension(s)"
        )));
    }
    a.extract::<PyReadonlyArray2<'py, f64>>()
        .map_err(|e| PyValueError::new_err(format!("{what}: {e}")))
}

/// An int64 1-D array of integer labels from `y` (any integer dtype, or an
/// array-like of integers); floats are refused rather than truncated.
pub fn int_labels<'py>(y: &Bound<'py, PyAny>, what: &str) -> PyResult<PyReadonlyArray1<'py, i64>> {
    if let Ok(a) = y.extract::<PyReadonlyArray1<'py, i64>>() {
        return Ok(a);
    }
    let np = y.py().import("numpy")?;
    let a = np.call_method1("asarray", (y,))?;
    let ndim: usize = a.getattr("ndim")?.extract()?;
    if ndim != 1 {
        return Err(PyValueError::new_err(format!(
            "{what} must be a 1-D array of labels; got {ndim} dimension(s)"
        )));
    }
    let kind: String = a.getattr("dtype")?.getattr("kind")?.extract()?;
    let size: usize = a.getattr("size")?.extract()?;
    if kind != "i" && kind != "u" && size > 0 {
        let dtype = a.getattr("dtype")?.str()?.to_string();
        return Err(PyValueError::new_err(format!(
            "{what} must hold integers (state numbers or class indices); got dtype {dtype}"
        )));
    }
    let a = a.call_method1("astype", (np.getattr("int64")?,))?;
    a.extract::<PyReadonlyArray1<'py, i64>>()
        .map_err(|e| PyValueError::new_err(format!("{what}: {e}")))
}

/// The rows of a 2-D float64 array, read in place.
#[derive(Clone, Copy)]
pub struct Rows<'a> {
    view: ArrayView2<'a, f64>,
    /// The whole array as one row-major slice, when it is C-contiguous.
    slice: Option<&'a [f64]>,
}

impl<'a> Rows<'a> {
    /// Rows of any width (at least one column).
    pub fn any(view: ArrayView2<'a, f64>, what: &str) -> PyResult<Rows<'a>> {
        if view.ncols() == 0 {
            return Err(PyValueError::new_err(format!(
                "{what} has no columns; at least one feature is needed"
            )));
        }
        Ok(Rows {
            slice: view.to_slice(),
            view,
        })
    }

    /// Sensed samples of type `S`: its columns in the files' order.
    pub fn sensed<S: Sensed>(view: ArrayView2<'a, f64>, what: &str) -> PyResult<Rows<'a>> {
        Rows::records::<S>(view, what, "sensed samples")
    }

    /// Records of type `R` (`kind` names them in the error): its
    /// columns in the files' order.
    pub fn records<R: Record>(
        view: ArrayView2<'a, f64>,
        what: &str,
        kind: &str,
    ) -> PyResult<Rows<'a>> {
        if view.ncols() != R::width() {
            return Err(PyValueError::new_err(format!(
                "{what} has {} columns; {kind} have {}: {}",
                view.ncols(),
                R::width(),
                columns::<R>()
            )));
        }
        Rows::any(view, what)
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.view.nrows()
    }

    /// Values per row.
    pub fn width(&self) -> usize {
        self.view.ncols()
    }

    /// Row `i` into `out` (of length [`Rows::width`]).
    #[inline]
    pub fn row_into(&self, i: usize, out: &mut [f64]) {
        let w = self.width();
        match self.slice {
            Some(s) => out.copy_from_slice(&s[i * w..(i + 1) * w]),
            None => {
                for (o, v) in out.iter_mut().zip(self.view.row(i)) {
                    *o = *v;
                }
            }
        }
    }

    /// Row `i` as a record (the array has its columns: [`Rows::records`]).
    #[inline]
    pub fn record<R: Record>(&self, i: usize) -> R {
        let mut a = [0.0; MAX_WIDTH];
        let w = R::width();
        self.row_into(i, &mut a[..w]);
        R::from_values(&a[..w])
    }

    /// Rows `start..start + out.len()` as records.
    #[inline]
    pub fn records_into<R: Record>(&self, start: usize, out: &mut [R]) {
        for (k, o) in out.iter_mut().enumerate() {
            *o = self.record(start + k);
        }
    }

    /// The first row with a NaN or infinite value, read as a record `R`,
    /// as the error the estimators give (naming the row and the field).
    pub fn check_finite<R: Record>(&self, what: &str) -> PyResult<()> {
        for i in 0..self.len() {
            if let Err(e) = self.record::<R>(i).check_finite() {
                return Err(PyValueError::new_err(format!("{what} row {i}: {e}")));
            }
        }
        Ok(())
    }
}

/// Fill `out`, `width` values per row for `n` rows, by `f(first row,
/// chunk of out)`: serial with the GIL held for few rows, else with the GIL
/// released, in parallel chunks of [`CHUNK`] rows from [`PARALLEL_FROM`]
/// rows on.
pub fn for_rows<T, F>(py: Python<'_>, n: usize, width: usize, out: &mut [T], f: F)
where
    T: Send,
    F: Fn(usize, &mut [T]) + Sync,
{
    debug_assert_eq!(out.len(), n * width);
    if n < DETACH_FROM {
        f(0, out);
    } else if n < PARALLEL_FROM || width == 0 {
        py.detach(|| f(0, out));
    } else {
        py.detach(|| {
            out.par_chunks_mut(CHUNK * width)
                .enumerate()
                .for_each(|(c, o)| f(c * CHUNK, o));
        });
    }
}

/// As [`for_rows`] for two outputs of `wa` and `wb` values per row.
pub fn for_rows2<A, B, F>(
    py: Python<'_>,
    n: usize,
    (a, wa): (&mut [A], usize),
    (b, wb): (&mut [B], usize),
    f: F,
) where
    A: Send,
    B: Send,
    F: Fn(usize, &mut [A], &mut [B]) + Sync,
{
    debug_assert!(a.len() == n * wa && b.len() == n * wb && wa > 0 && wb > 0);
    if n < DETACH_FROM {
        f(0, a, b);
    } else if n < PARALLEL_FROM {
        py.detach(|| f(0, a, b));
    } else {
        py.detach(|| {
            a.par_chunks_mut(CHUNK * wa)
                .zip(b.par_chunks_mut(CHUNK * wb))
                .enumerate()
                .for_each(|(c, (a, b))| f(c * CHUNK, a, b));
        });
    }
}

/// A seed as the command line takes it: an integer in `0 ..= 2^64 - 1`.
pub fn seed(v: i128, what: &str) -> PyResult<u64> {
    u64::try_from(v).map_err(|_| {
        PyValueError::new_err(format!(
            "{what} = {v} is out of range: an integer in 0..=18446744073709551615"
        ))
    })
}

/// A count in `min ..= max`.
pub fn count(v: i128, what: &str, min: usize, max: usize) -> PyResult<usize> {
    usize::try_from(v)
        .ok()
        .filter(|v| (min..=max).contains(v))
        .ok_or_else(|| {
            PyValueError::new_err(format!(
                "{what} = {v} is out of range: an integer in {min}..={max}"
            ))
        })
}

/// A file's name as given (`os.fspath`) and its bytes, read through
/// Python's own I/O (`pathlib.Path.read_bytes`: a file that cannot be read
/// raises Python's `OSError`), so the crate itself opens no file.
pub(crate) fn read_path(py: Python<'_>, path: &Bound<'_, PyAny>) -> PyResult<(String, Vec<u8>)> {
    let name: String = py
        .import("os")?
        .call_method1("fspath", (path,))?
        .str()?
        .extract()?;
    let bytes: Vec<u8> = py
        .import("pathlib")?
        .getattr("Path")?
        .call1((path,))?
        .call_method0("read_bytes")?
        .extract()?;
    Ok((name, bytes))
}
