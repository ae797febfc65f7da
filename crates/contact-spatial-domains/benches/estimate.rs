//! Cost of one analytical estimate on cube-corner, on samples the
//! simulator draws: `cargo bench -p contact-spatial-domains --profile ci`.
//! Beside the whole estimate (criterion: the mean over one sample per
//! formation), its configuration stage alone, and the spread over the
//! samples: each sample's own time (its best of a few rounds of
//! estimates), printed as median, 90th percentile and
//! largest, since the wrench stage's cost varies with the sample (a
//! certificate, or a cone program). Then the same spread on the square
//! peg (its quick search, 333 formations; one sample of each formation
//! the sampler realizes within 1000 draws), where answers hold tens of
//! formations.

use contact_core::{Estimator, StateIndex};
use contact_spatial::{Formations, Search, SpatialSample, SpatialTask};
use contact_spatial_domains::SpatialAnalytic;
use contact_spatial_sim::Sampler;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Instant;

/// Rounds per sample and estimates per round on the cube; a sample's
/// time is its best round's.
const CUBE_ROUNDS: (usize, u32) = (5, 20);
/// The same on the square peg, whose estimates cost milliseconds.
const PEG_ROUNDS: (usize, u32) = (3, 2);

const CUBE: &str = include_str!("../../../data/tasks/cube-corner.toml");
const PEG: &str = include_str!("../../../data/tasks/square-peg.toml");

fn estimate(c: &mut Criterion) {
    let task = SpatialTask::from_toml_str(CUBE, "cube-corner.toml").expect("the task is valid");
    let formations = Formations::derive(&task, Search::default());
    let est = SpatialAnalytic::new(&task, &formations);
    let samples: Vec<_> = contact_spatial_sim::simulate(&task, &formations, 1, 5)
        .expect("samples")
        .into_iter()
        .map(|s| s.sensed)
        .collect();
    let grasp = task.grasp();
    let mut g = c.benchmark_group("spatial_analytic");
    g.sample_size(10);
    g.throughput(Throughput::Elements(samples.len() as u64));
    g.bench_function("cube_one_sample_per_formation", |b| {
        b.iter(|| {
            for s in &samples {
                black_box(est.estimate(black_box(s)).expect("finite"));
            }
        })
    });
    g.bench_function("cube_configuration_stage", |b| {
        b.iter(|| {
            for s in &samples {
                black_box(est.config_candidates(&s.pose(&grasp)));
            }
        })
    });
    g.finish();
    spread("cube", &est, &samples, CUBE_ROUNDS);
    let peg = SpatialTask::from_toml_str(PEG, "square-peg.toml").expect("the task is valid");
    let quick = Search::nominal(4, 4);
    let formations = Formations::derive(&peg, quick);
    let est = SpatialAnalytic::new(&peg, &formations);
    let mut sampler = Sampler::new(&peg, &formations);
    sampler.max_draws = 1000;
    let samples: Vec<_> = (0..formations.list.len())
        .filter_map(|k| {
            let mut rng = contact_spatial_sim::stream(5, k);
            sampler.sample(StateIndex(k), &mut rng).ok()
        })
        .map(|s| s.sensed)
        .collect();
    spread("square peg", &est, &samples, PEG_ROUNDS);
}

/// Each sample's own estimate time (the best of `rounds` rounds of
/// `repeats` estimates: the least disturbed by the load), printed as
/// median, 90th percentile and largest.
fn spread(
    name: &str,
    est: &SpatialAnalytic,
    samples: &[SpatialSample],
    (rounds, repeats): (usize, u32),
) {
    let mut per: Vec<f64> = samples
        .iter()
        .map(|s| {
            (0..rounds)
                .map(|_| {
                    let t0 = Instant::now();
                    for _ in 0..repeats {
                        black_box(est.estimate(black_box(s)).expect("finite"));
                    }
                    t0.elapsed().as_secs_f64() / f64::from(repeats)
                })
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    per.sort_by(f64::total_cmp);
    let at = |q: f64| per[((per.len() - 1) as f64 * q).round() as usize] * 1e6;
    eprintln!(
        "spatial_analytic/{name} per sample ({} samples, best of {rounds} rounds of {repeats}): \
         median {:.1} us, 90th percentile {:.1} us, largest {:.1} us",
        per.len(),
        at(0.5),
        at(0.9),
        at(1.0)
    );
}

criterion_group!(benches, estimate);
criterion_main!(benches);
