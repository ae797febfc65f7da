//! The paper's numbers, in one place, each with where it comes from.
//!
//! The paper: "Learning versus analytical approach to contact estimation
//! in assembly tasks with robots" (text in `shared/paper`; Figure 6 as CSV
//! in `data/paper/`, compiled in here so the report needs no file).

use crate::error::EvalError;
use serde::{Deserialize, Serialize};

/// Section 3.2: "the misclassification rate on an independent test set
/// accounts for 8%" (15 tanh hidden neurons, linear outputs).
pub const TEST_MISCLASSIFICATION: f64 = 0.08;
/// Section 3.2: "The best results were obtained by using 15 hidden neurons".
pub const BEST_HIDDEN: usize = 15;
/// Section 3.2: "a training set of 1000 examples was appropriate".
pub const TRAINING_SET_APPROPRIATE: usize = 1000;
/// Section 3.2: "Using fewer than 300 examples produced poor results".
pub const TRAINING_SET_POOR_BELOW: usize = 300;
/// Figure 6's percentages are multiples of 1/30 and 1/29: about 30 test
/// samples per state (`shared/paper/README.md`).
pub const TEST_PER_STATE: usize = 30;
/// Section 4.1: "The estimated state is always correct provided that the
/// classification is unambiguous": soundness violations expected of the
/// analytical method.
pub const ANALYTIC_SOUNDNESS_VIOLATIONS: u64 = 0;

/// `data/paper/figure6-confusion.csv`: Figure 6 (right), columns the true
/// state, rows the decision, percent of each column.
pub const FIGURE6_CONFUSION_CSV: &str = include_str!("../../../data/paper/figure6-confusion.csv");
/// `data/paper/figure6-contiguity.csv`: Figure 6 (left), `c` contiguous,
/// `n` not, `.` the diagonal.
pub const FIGURE6_CONTIGUITY_CSV: &str = include_str!("../../../data/paper/figure6-contiguity.csv");

/// Figure 6 of the paper, parsed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PaperFigure6 {
    /// State numbers, in column order (1..9).
    pub states: Vec<u32>,
    /// `confusion[decision][truth]`, percent of each column.
    pub confusion: Vec<Vec<f64>>,
    /// `contiguity[a][b]`: `Some(true)` contiguous, `Some(false)` not,
    /// `None` on the diagonal.
    pub contiguity: Vec<Vec<Option<bool>>>,
}

/// The paper's numbers as they go into `results.json` (`paper.*`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PaperNumbers {
    /// Test misclassification of the 15-hidden net, fraction (8%).
    pub test_misclassification: f64,
    /// Mean over states of Figure 6's off-diagonal percentages, fraction
    /// (7.9%: the same number read from the matrix).
    pub figure6_mean_misclassification: f64,
    /// Figure 6's per-state misclassification, fractions.
    pub figure6_per_state: Vec<f64>,
    /// Mean over states of Figure 6's confusions between non-contiguous
    /// states, fraction.
    pub figure6_non_contiguous: f64,
    /// Figure 6's per-state confusions with non-contiguous states, fractions.
    pub figure6_non_contiguous_per_state: Vec<f64>,
    /// Best number of hidden neurons (15).
    pub best_hidden: usize,
    /// A training set of this size was appropriate (1000).
    pub training_set_appropriate: usize,
    /// Fewer training samples than this gave poor results (300).
    pub training_set_poor_below: usize,
    /// Test samples per state (about 30).
    pub test_per_state: usize,
    /// Soundness violations of the analytical method (none: its claim).
    pub analytic_soundness_violations: u64,
}

fn rows(text: &str) -> impl Iterator<Item = (usize, Vec<&str>)> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| (i + 1, l.split(',').map(str::trim).collect()))
}

/// Parse both Figure 6 CSVs (text as in `data/paper/`).
pub fn parse_figure6(confusion_csv: &str, contiguity_csv: &str) -> Result<PaperFigure6, EvalError> {
    let bad = |file: &'static str, line: usize, m: String| EvalError::PaperData {
        file,
        message: format!("line {line}: {m}"),
    };
    let cf = "figure6-confusion.csv";
    let mut it = rows(confusion_csv);
    let (_, header) = it.next().ok_or_else(|| bad(cf, 1, "empty".into()))?;
    let states: Vec<u32> = header[1..]
        .iter()
        .map(|h| {
            h.parse::<u32>()
                .map_err(|_| bad(cf, 1, format!("state number {h:?}")))
        })
        .collect::<Result<_, _>>()?;
    let n = states.len();
    let mut confusion = Vec::new();
    for (line, r) in it {
        if r.len() != n + 1 {
            return Err(bad(
                cf,
                line,
                format!("{} fields, expected {}", r.len(), n + 1),
            ));
        }
        let vals: Vec<f64> = r[1..]
            .iter()
            .map(|v| {
                v.parse::<f64>()
                    .map_err(|_| bad(cf, line, format!("value {v:?}")))
            })
            .collect::<Result<_, _>>()?;
        confusion.push(vals);
    }
    if confusion.len() != n {
        return Err(bad(
            cf,
            0,
            format!("{} rows for {n} states", confusion.len()),
        ));
    }
    let gf = "figure6-contiguity.csv";
    let mut contiguity = Vec::new();
    for (line, r) in rows(contiguity_csv).skip(1) {
        if r.len() != n + 1 {
            return Err(bad(
                gf,
                line,
                format!("{} fields, expected {}", r.len(), n + 1),
            ));
        }
        let row: Vec<Option<bool>> = r[1..]
            .iter()
            .map(|v| match *v {
                "c" => Ok(Some(true)),
                "n" => Ok(Some(false)),
                "." => Ok(None),
                other => Err(bad(gf, line, format!("cell {other:?} (c, n or .)"))),
            })
            .collect::<Result<_, _>>()?;
        contiguity.push(row);
    }
    if contiguity.len() != n {
        return Err(bad(
            gf,
            0,
            format!("{} rows for {n} states", contiguity.len()),
        ));
    }
    Ok(PaperFigure6 {
        states,
        confusion,
        contiguity,
    })
}

/// The compiled-in Figure 6.
pub fn figure6() -> Result<PaperFigure6, EvalError> {
    parse_figure6(FIGURE6_CONFUSION_CSV, FIGURE6_CONTIGUITY_CSV)
}

impl PaperFigure6 {
    /// Per-state misclassification (100% minus the diagonal), fractions.
    pub fn per_state_misclassification(&self) -> Vec<f64> {
        (0..self.states.len())
            .map(|t| 1.0 - self.confusion[t][t] / 100.0)
            .collect()
    }

    /// Per-state rate of decisions in a state not contiguous with the truth
    /// (by the paper's own contiguity matrix), fractions.
    pub fn per_state_non_contiguous(&self) -> Vec<f64> {
        let n = self.states.len();
        (0..n)
            .map(|t| {
                (0..n)
                    .filter(|&d| self.contiguity[d][t] == Some(false))
                    .map(|d| self.confusion[d][t] / 100.0)
                    .sum()
            })
            .collect()
    }

    /// The numbers for `results.json`.
    pub fn numbers(&self) -> PaperNumbers {
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
        let per_state = self.per_state_misclassification();
        let non_contiguous = self.per_state_non_contiguous();
        PaperNumbers {
            test_misclassification: TEST_MISCLASSIFICATION,
            figure6_mean_misclassification: mean(&per_state),
            figure6_per_state: per_state,
            figure6_non_contiguous: mean(&non_contiguous),
            figure6_non_contiguous_per_state: non_contiguous,
            best_hidden: BEST_HIDDEN,
            training_set_appropriate: TRAINING_SET_APPROPRIATE,
            training_set_poor_below: TRAINING_SET_POOR_BELOW,
            test_per_state: TEST_PER_STATE,
            analytic_soundness_violations: ANALYTIC_SOUNDNESS_VIOLATIONS,
        }
    }

    /// `contiguity` as booleans (the diagonal false), for figures.
    pub fn contiguity_bool(&self) -> Vec<Vec<bool>> {
        self.contiguity
            .iter()
            .map(|r| r.iter().map(|c| c.unwrap_or(false)).collect())
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figure6_reads_and_its_mean_error_is_the_papers_7_9_percent() {
        let f = figure6().unwrap();
        assert_eq!(f.states, (1..=9).collect::<Vec<u32>>());
        assert_eq!(f.confusion[3][8], 13.7); // decision 4, true state 9
        let n = f.numbers();
        assert!(
            (n.figure6_mean_misclassification - 0.079).abs() < 0.0005,
            "{}",
            n.figure6_mean_misclassification
        );
        // non-contiguous confusions in the paper: 6.7% of state 4 called 6 and
        // 6.7% of state 8 called 2
        assert!((n.figure6_non_contiguous - (0.067 + 0.067) / 9.0).abs() < 1e-9);
        // every column sums to 100% (within the paper's rounding)
        for t in 0..9 {
            let s: f64 = (0..9).map(|d| f.confusion[d][t]).sum();
            assert!((s - 100.0).abs() < 0.15, "column {} sums to {s}", t + 1);
        }
        assert_eq!(f.contiguity[0][0], None);
        assert_eq!(f.contiguity[0][1], Some(true));
    }

    #[test]
    fn malformed_csv_names_file_and_line() {
        let e = parse_figure6(
            "decision\\true,1,2\n1,90,x\n2,10,100\n",
            FIGURE6_CONTIGUITY_CSV,
        )
        .unwrap_err();
        let m = e.to_string();
        assert!(
            m.contains("figure6-confusion.csv") && m.contains("line 2"),
            "{m}"
        );
        assert!(parse_figure6("", "").is_err());
    }
}
