//! Input scaling to [-1, 1] from the training set's per-input ranges, as
//! MATLAB's `premnmx` does; stored in the model so that estimation scales
//! exactly as training did.

use serde::{Deserialize, Serialize};

/// Per-input affine map `u = gain * (x - min) - 1`, taking the training
/// range `[min, max]` to `[-1, 1]`. An input that is constant in the
/// training set (zero-width range) maps to 0 whatever its value: it carried
/// no information there, and must not blow up elsewhere.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Scaling {
    min: Vec<f64>,
    max: Vec<f64>,
    /// `2 / (max - min)`, or 0 for a zero-width range.
    gain: Vec<f64>,
    /// 1, or 0 for a zero-width range (so that the map is branch-free).
    one: Vec<f64>,
}

/// Why a scaling could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScalingError {
    /// No rows to take ranges from.
    #[error("no training rows to take input ranges from")]
    Empty,
    /// A row has the wrong number of values.
    #[error("row {row} has {got} inputs, expected {expected}")]
    RowLength {
        /// Row index.
        row: usize,
        /// Values in the row.
        got: usize,
        /// Inputs expected.
        expected: usize,
    },
    /// A value is NaN or infinite.
    #[error("input {input} of row {row} is not finite ({value})")]
    NotFinite {
        /// Row index.
        row: usize,
        /// Input index.
        input: usize,
        /// The value.
        value: f64,
    },
    /// Stored ranges are inconsistent (different lengths, `min > max`, not
    /// finite).
    #[error("invalid stored input range {input}: [{min}, {max}]")]
    BadRange {
        /// Input index.
        input: usize,
        /// Stored minimum.
        min: f64,
        /// Stored maximum.
        max: f64,
    },
}

/// Relative width under which a range counts as zero.
const ZERO_WIDTH: f64 = 1e-12;

impl Scaling {
    /// Ranges of `n_in` inputs from rows stored back to back in `data`
    /// (row-major, `data.len() = rows * n_in`).
    pub fn fit(data: &[f64], n_in: usize) -> Result<Scaling, ScalingError> {
        if n_in == 0 || data.is_empty() {
            return Err(ScalingError::Empty);
        }
        if !data.len().is_multiple_of(n_in) {
            return Err(ScalingError::RowLength {
                row: data.len() / n_in,
                got: data.len() % n_in,
                expected: n_in,
            });
        }
        let mut min = vec![f64::INFINITY; n_in];
        let mut max = vec![f64::NEG_INFINITY; n_in];
        for (row, x) in data.chunks_exact(n_in).enumerate() {
            for (input, &v) in x.iter().enumerate() {
                if !v.is_finite() {
                    return Err(ScalingError::NotFinite {
                        row,
                        input,
                        value: v,
                    });
                }
                min[input] = min[input].min(v);
                max[input] = max[input].max(v);
            }
        }
        Scaling::from_ranges(min, max)
    }

    /// A scaling from stored ranges (as read from a model file); checks them.
    pub fn from_ranges(min: Vec<f64>, max: Vec<f64>) -> Result<Scaling, ScalingError> {
        if min.len() != max.len() || min.is_empty() {
            return Err(ScalingError::BadRange {
                input: min.len().min(max.len()),
                min: f64::NAN,
                max: f64::NAN,
            });
        }
        let mut gain = Vec::with_capacity(min.len());
        for (input, (&lo, &hi)) in min.iter().zip(&max).enumerate() {
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return Err(ScalingError::BadRange {
                    input,
                    min: lo,
                    max: hi,
                });
            }
            let width = hi - lo;
            // both ends are finite, so the width is a number
            let zero = width <= ZERO_WIDTH * lo.abs().max(hi.abs()).max(f64::MIN_POSITIVE);
            gain.push(if zero { 0.0 } else { 2.0 / width });
        }
        let one = gain
            .iter()
            .map(|&g| if g == 0.0 { 0.0 } else { 1.0 })
            .collect();
        Ok(Scaling {
            min,
            max,
            gain,
            one,
        })
    }

    /// Number of inputs.
    pub fn len(&self) -> usize {
        self.min.len()
    }

    /// Whether there are no inputs (never, for a valid scaling).
    pub fn is_empty(&self) -> bool {
        self.min.is_empty()
    }

    /// Training minimum per input.
    pub fn min(&self) -> &[f64] {
        &self.min
    }

    /// Training maximum per input.
    pub fn max(&self) -> &[f64] {
        &self.max
    }

    /// Which inputs vary in the training set (a constant one carries no
    /// information and is left out of the Nguyen-Widrow spread).
    pub fn active(&self) -> Vec<bool> {
        self.gain.iter().map(|&g| g != 0.0).collect()
    }

    /// Scale one row into `out` (both of length [`Scaling::len`]).
    /// Allocation-free. Values outside the training range map outside
    /// [-1, 1], linearly.
    #[inline]
    pub fn apply(&self, x: &[f64], out: &mut [f64]) {
        for ((((o, &v), &lo), &g), &one) in out
            .iter_mut()
            .zip(x)
            .zip(&self.min)
            .zip(&self.gain)
            .zip(&self.one)
        {
            // 0 * (v - lo) - 0 = 0 for a constant input with finite v
            *o = g * (v - lo) - one;
        }
    }

    /// `(min, gain, one)` per input: `apply` computes
    /// `gain * (x - min) - one`.
    pub(crate) fn coefficients(&self) -> (&[f64], &[f64], &[f64]) {
        (&self.min, &self.gain, &self.one)
    }

    /// Scale rows stored back to back.
    pub fn apply_rows(&self, data: &[f64]) -> Vec<f64> {
        let n = self.len();
        let mut out = vec![0.0; data.len()];
        for (x, o) in data.chunks_exact(n).zip(out.chunks_exact_mut(n)) {
            self.apply(x, o);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn training_ranges_map_to_minus_one_one() {
        let data = [0.0, 10.0, 5.0, 4.0, 20.0, 5.0, 2.0, 15.0, 5.0];
        let s = Scaling::fit(&data, 3).unwrap();
        let mut o = [0.0; 3];
        s.apply(&[0.0, 10.0, 5.0], &mut o);
        assert_eq!(o, [-1.0, -1.0, 0.0]);
        s.apply(&[4.0, 20.0, 7.0], &mut o);
        assert_eq!(o, [1.0, 1.0, 0.0]);
        s.apply(&[2.0, 15.0, -3.0], &mut o);
        assert_eq!(o, [0.0, 0.0, 0.0]);
        assert_eq!(s.active(), vec![true, true, false]);
    }

    #[test]
    fn zero_width_and_bad_ranges_are_guarded() {
        assert!(matches!(Scaling::fit(&[], 3), Err(ScalingError::Empty)));
        assert!(matches!(
            Scaling::fit(&[1.0, 2.0], 3),
            Err(ScalingError::RowLength { .. })
        ));
        assert!(matches!(
            Scaling::fit(&[1.0, f64::NAN, 3.0], 3),
            Err(ScalingError::NotFinite {
                row: 0,
                input: 1,
                ..
            })
        ));
        assert!(matches!(
            Scaling::from_ranges(vec![1.0], vec![0.0]),
            Err(ScalingError::BadRange { .. })
        ));
        assert!(matches!(
            Scaling::from_ranges(vec![1.0], vec![]),
            Err(ScalingError::BadRange { .. })
        ));
        // a range of 1e-10 at 1e3 (relative 1e-13) is numerically constant
        let s = Scaling::from_ranges(vec![1e3], vec![1e3 + 1e-10]).unwrap();
        assert_eq!(s.active(), vec![false]);
    }
}
