//! The paper's model selection, measured: test error against hidden
//! neurons and training-set size over several seeds, the
//! one-standard-error rule's pick, and error against uncertainty size.

use serde::{Deserialize, Serialize};

/// One point of a sweep: a setting and the test misclassification over
/// several seeds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepPoint {
    /// The setting (hidden neurons, or training-set size in samples).
    pub x: f64,
    /// Mean over seeds.
    pub mean: f64,
    /// Sample standard deviation over seeds.
    pub sd: f64,
    /// Smallest.
    pub min: f64,
    /// Largest.
    pub max: f64,
    /// Every seed's value.
    pub values: Vec<f64>,
}

impl SweepPoint {
    /// Summarize the values of one setting.
    pub fn from_values(x: f64, values: Vec<f64>) -> SweepPoint {
        let n = values.len().max(1) as f64;
        let mean = values.iter().sum::<f64>() / n;
        let sd = if values.len() > 1 {
            (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
        } else {
            0.0
        };
        SweepPoint {
            x,
            mean,
            sd,
            min: values.iter().copied().fold(f64::INFINITY, f64::min),
            max: values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            values,
        }
    }
}

/// The paper's model selection, measured.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sweeps {
    /// Seeds per setting.
    pub seeds: usize,
    /// Preset used.
    pub preset: String,
    /// Test misclassification against hidden neurons (training set of the
    /// paper's size).
    pub hidden: Vec<SweepPoint>,
    /// Test misclassification against training-set size (15 hidden).
    pub train_size: Vec<SweepPoint>,
    /// Hidden neurons of least mean error (0 for an empty sweep).
    pub best_hidden: usize,
    /// Hidden counts whose mean is within one standard error of the best.
    pub hidden_near_best: Vec<usize>,
}

impl Sweeps {
    /// The sweeps, with [`Sweeps::best_hidden`] and
    /// [`Sweeps::hidden_near_best`] chosen from `hidden` by
    /// [`one_standard_error`] over `seeds` seeds per point.
    pub fn new(
        seeds: usize,
        preset: &str,
        hidden: Vec<SweepPoint>,
        train_size: Vec<SweepPoint>,
    ) -> Sweeps {
        let choice = one_standard_error(&hidden, seeds);
        let as_count = |x: f64| x as usize;
        Sweeps {
            seeds,
            preset: preset.to_string(),
            best_hidden: choice.as_ref().map_or(0, |c| as_count(c.least_error)),
            hidden_near_best: choice
                .map(|c| c.within_one_se.into_iter().map(as_count).collect())
                .unwrap_or_default(),
            hidden,
            train_size,
        }
    }

    /// The one-standard-error rule's pick: the smallest hidden count whose
    /// mean is within one standard error of the best; `None` for an empty
    /// sweep.
    pub fn hidden_by_one_se_rule(&self) -> Option<usize> {
        self.hidden_near_best.iter().copied().min()
    }
}

/// The one-standard-error rule over the points of a sweep, each the mean
/// of `seeds` runs.
#[derive(Clone, Debug, PartialEq)]
pub struct OneSeChoice {
    /// Setting of least mean error (the first one on a tie).
    pub least_error: f64,
    /// Standard error of that mean: its sample standard deviation over
    /// `sqrt(seeds)`.
    pub standard_error: f64,
    /// Settings whose mean is at most the least mean plus one standard
    /// error, in the sweep's order (the least one among them).
    pub within_one_se: Vec<f64>,
    /// The rule's pick: the smallest setting within one standard error
    /// (the simplest model as good as the best within its noise).
    pub chosen: f64,
}

/// Apply the one-standard-error rule to `points` (means over `seeds`
/// seeds); `None` when there are no points.
pub fn one_standard_error(points: &[SweepPoint], seeds: usize) -> Option<OneSeChoice> {
    let best = points.iter().min_by(|a, b| a.mean.total_cmp(&b.mean))?;
    let standard_error = best.sd / (seeds.max(1) as f64).sqrt();
    let within_one_se: Vec<f64> = points
        .iter()
        .filter(|p| p.mean <= best.mean + standard_error)
        .map(|p| p.x)
        .collect();
    let chosen = within_one_se.iter().copied().fold(best.x, f64::min);
    Some(OneSeChoice {
        least_error: best.x,
        standard_error,
        within_one_se,
        chosen,
    })
}

/// One uncertainty scale: every bound multiplied by `factor`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScalingPoint {
    /// Scale factor of all uncertainty bounds.
    pub factor: f64,
    /// Analytical: candidates exactly `{truth}`.
    pub analytic_unambiguous: f64,
    /// Analytical: soundness violations (count).
    pub analytic_soundness_violations: u64,
    /// Analytical: mean number of candidates.
    pub analytic_mean_set_size: f64,
    /// Paper-preset net retrained at this scale: misclassification.
    pub net_misclassification: f64,
    /// Hybrid at this scale: misclassification.
    pub hybrid_misclassification: f64,
    /// Test samples.
    pub samples: usize,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A point of mean `m` over two seeds with standard error `se`: the
    /// values `m - se`, `m + se` have sample standard deviation
    /// `se * sqrt(2)`, so over two seeds the standard error is `se`.
    fn point(x: f64, m: f64, se: f64) -> SweepPoint {
        SweepPoint::from_values(x, vec![m - se, m + se])
    }

    #[test]
    fn the_rule_picks_a_smaller_net_within_one_standard_error_of_the_least_error() {
        // least mean error at 20 hidden (9.0% +- 1.0%); 10 hidden (9.5%) is
        // within one standard error of it, 5 hidden (12%) is not
        let pts = [
            point(5.0, 0.12, 0.0),
            point(10.0, 0.095, 0.001),
            point(20.0, 0.09, 0.01),
        ];
        let c = one_standard_error(&pts, 2).expect("points");
        assert_eq!(c.least_error, 20.0);
        assert!((c.standard_error - 0.01).abs() < 1e-12);
        assert_eq!(c.within_one_se, vec![10.0, 20.0]);
        assert_eq!(c.chosen, 10.0);
        let s = Sweeps::new(2, "paper", pts.to_vec(), vec![]);
        assert_eq!(s.best_hidden, 20);
        assert_eq!(s.hidden_near_best, vec![10, 20]);
        assert_eq!(s.hidden_by_one_se_rule(), Some(10));
    }

    #[test]
    fn the_rule_picks_the_least_error_when_no_smaller_net_is_that_close() {
        // the same sweep with a tight best point (+- 0.1%): 10 hidden is
        // now 0.5 points, five standard errors, worse
        let pts = [
            point(5.0, 0.12, 0.0),
            point(10.0, 0.095, 0.001),
            point(20.0, 0.09, 0.001),
            point(40.0, 0.0905, 0.004),
        ];
        let c = one_standard_error(&pts, 2).expect("points");
        assert_eq!(c.least_error, 20.0);
        assert_eq!(c.within_one_se, vec![20.0, 40.0]);
        assert_eq!(c.chosen, 20.0);
        let s = Sweeps::new(2, "paper", pts.to_vec(), vec![]);
        assert_eq!(s.hidden_by_one_se_rule(), Some(20));
    }

    #[test]
    fn an_empty_sweep_chooses_nothing() {
        assert_eq!(one_standard_error(&[], 3), None);
        let s = Sweeps::new(3, "paper", vec![], vec![]);
        assert_eq!((s.best_hidden, s.hidden_near_best.len()), (0, 0));
        assert_eq!(s.hidden_by_one_se_rule(), None);
    }
}
