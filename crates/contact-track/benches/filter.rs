//! One step of the hidden-Markov filter on block-corner's 9 states
//! (`cargo bench -p contact-track --bench filter`): the filter's own
//! arithmetic (a scorer that costs nothing, no mask), and the whole step
//! with a modern net's posterior and the analytical mask.

use contact_domains::AnalyticEstimator;
use contact_model::{Command, EstimateError, Estimator, Scorer, SensedSample, Task};
use contact_nn::{Preset, estimator::SampleSets, train_net};
use contact_sim::Simulator;
use contact_track::{HmmFilter, Observer, Tracker, Transitions};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

/// A posterior that costs nothing to compute.
struct Flat(usize);
impl Scorer for Flat {
    type Sample = SensedSample;

    fn scores(&self, s: &SensedSample, out: &mut [f64]) -> Result<(), EstimateError> {
        let k = (s.x.abs() as usize) % self.0;
        for (i, o) in out.iter_mut().enumerate() {
            *o = if i == k { 0.6 } else { 0.05 };
        }
        Ok(())
    }
}

fn bench(c: &mut Criterion) {
    let p = format!(
        "{}/../../data/tasks/block-corner.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let task = Task::from_toml_str(&std::fs::read_to_string(&p).unwrap(), "block-corner").unwrap();
    let n = task.states().len();
    let samples = Simulator::new(&task).balanced(100, 1).unwrap();
    let sensed: Vec<SensedSample> = samples.iter().map(|s| s.sensed).collect();
    let cmd = Command {
        fy: 10.0,
        ..Default::default()
    };
    let trans = Transitions::from_dwell(task.states(), 200.0);
    let prior = vec![1.0 / n as f64; n];

    let obs = Observer::<_, AnalyticEstimator>::new(Flat(n), None, 1.0, prior.clone());
    let mut f = HmmFilter::new(trans.clone(), obs, true, "filter");
    let mut post = vec![0.0; n];
    let mut k = 0;
    c.bench_function("filter step, 9 states (filter arithmetic only)", |b| {
        b.iter(|| {
            k = (k + 1) % sensed.len();
            black_box(
                f.step(black_box(&sensed[k]), Some(&cmd), &mut post)
                    .unwrap(),
            )
        })
    });

    let train: Vec<_> = samples.iter().map(|s| s.labelled()).collect();
    let cfg = Preset::Modern.config(&task, 15).unwrap();
    let sets = SampleSets {
        train: &train,
        validation: None,
        test: None,
    };
    let net = train_net(&task, sets, &cfg, "modern", 1, &mut |_| {})
        .unwrap()
        .estimator;
    let analytic = AnalyticEstimator::new(&task);
    let _ = analytic.name();
    let obs = Observer::new(net, Some(analytic), 1.0, prior);
    let mut f = HmmFilter::new(trans, obs, true, "filter");
    c.bench_function(
        "filter step, 9 states (with the net and the analytical mask)",
        |b| {
            b.iter(|| {
                k = (k + 1) % sensed.len();
                black_box(
                    f.step(black_box(&sensed[k]), Some(&cmd), &mut post)
                        .unwrap(),
                )
            })
        },
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
