//! Golden answers: the analytical estimator's every answer (candidates,
//! decision, configuration candidates, the contacts whose domain holds the
//! sample) on a fixed, seeded set of samples of every shipped task, pinned
//! as a hash computed by the code before its on-line test was rewritten
//! for speed. Any change of a single bit of any answer changes the hash.
//!
//! The samples are the simulator's (every drawn state of every task in
//! `data/tasks/`) and perturbations of them: moved in configuration, in
//! wrench, both, with another sample's wrench, turned by a full turn, and
//! a non-finite one, so that empty, single and multi-state answers and
//! errors all occur. The hash of the inputs is pinned separately: if it
//! fails, the simulator changed (not the estimator), and both pins need
//! recomputing from the estimator's code before the change under test.
//!
//! Also: `estimate_batch` equals `estimate` one at a time, the batch
//! form of the detailed answer equals `estimate_detailed`, and
//! `decision_batch` equals the estimates' decisions, on every shipped
//! task.

use contact_domains::{AnalyticEstimate, AnalyticEstimator};
use contact_model::{Estimate, EstimateError, Estimator, SensedSample, Task};
use contact_sim::Simulator;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const TASKS: [&str; 4] = [
    "big-block.toml",
    "block-corner.toml",
    "block-step.toml",
    "peg-in-hole.toml",
];

fn shipped(file: &str) -> Task {
    let path = format!("{}/../../data/tasks/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    Task::from_toml_str(&text, file).unwrap_or_else(|e| panic!("{file}: {e}"))
}

/// FNV-1a, 64 bits: stable across platforms and Rust versions.
struct Fnv(u64);

impl Fnv {
    fn new() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }

    fn u64(&mut self, v: u64) {
        for b in v.to_le_bytes() {
            self.0 ^= b as u64;
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }

    fn set(&mut self, members: impl Iterator<Item = usize>) {
        let mut n = 0;
        for m in members {
            self.u64(m as u64);
            n += 1;
        }
        // the length ends the list, so that consecutive sets cannot alias
        self.u64(u64::MAX - n);
    }
}

/// The simulator's samples of every drawn state, each followed by its
/// perturbations; a fixed seed per task.
fn samples(task: &Task, seed: u64, per_state: usize) -> Vec<SensedSample> {
    let sim = Simulator::new(task);
    let mut base = Vec::new();
    for (j, &k) in sim.drawn_states().iter().enumerate() {
        // a state the simulator cannot reach (marginal slivers) adds none;
        // deterministic in the seed
        if let Ok(v) = sim.of_state(k, per_state, seed ^ ((j as u64 + 1) << 32)) {
            base.extend(v.into_iter().map(|s| s.sensed));
        }
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::with_capacity(base.len() * 7 + 4);
    let n = base.len();
    for (i, s) in base.iter().enumerate() {
        out.push(*s);
        // small moves in configuration: near the domains' boundaries
        let mut a = *s;
        a.x += rng.random_range(-0.6..0.6);
        a.y += rng.random_range(-0.6..0.6);
        a.phi += rng.random_range(-0.01..0.01);
        out.push(a);
        // the wrench perturbed
        let mut b = *s;
        b.fx += rng.random_range(-4.0..4.0);
        b.fy += rng.random_range(-4.0..4.0);
        b.tau += rng.random_range(-150.0..150.0);
        out.push(b);
        // both, far: mostly outside every domain
        let mut c = *s;
        c.x += rng.random_range(-6.0..6.0);
        c.y += rng.random_range(-6.0..6.0);
        c.phi += rng.random_range(-0.15..0.15);
        c.fx = rng.random_range(-40.0..40.0);
        c.fy = rng.random_range(-40.0..40.0);
        c.tau = rng.random_range(-2000.0..2000.0);
        out.push(c);
        // another state's wrench at this configuration
        let o = &base[(i * 7 + 3) % n];
        out.push(SensedSample {
            fx: o.fx,
            fy: o.fy,
            tau: o.tau,
            ..*s
        });
        // the same orientation a turn away, and no wrench at all
        out.push(SensedSample {
            phi: s.phi + std::f64::consts::TAU,
            ..*s
        });
        out.push(SensedSample {
            fx: 0.0,
            fy: 0.0,
            tau: 0.0,
            ..*s
        });
    }
    out.push(SensedSample::default());
    out.push(SensedSample {
        phi: f64::NAN,
        ..SensedSample::default()
    });
    out.push(SensedSample {
        tau: f64::INFINITY,
        ..base[0]
    });
    out.push(SensedSample {
        phi: 1e6,
        ..base[0]
    });
    out
}

/// An answer as text, errors included (a NaN in an error is not equal to
/// itself).
fn key<T: std::fmt::Debug>(r: &Result<T, EstimateError>) -> String {
    format!("{r:?}")
}

fn hash_inputs(ss: &[SensedSample]) -> u64 {
    let mut h = Fnv::new();
    for s in ss {
        for v in s.to_array() {
            h.u64(v.to_bits());
        }
    }
    h.0
}

/// What the answers look like: how many errors, empty, single and
/// several-state answers (to show the set exercises all of them).
#[derive(Debug, Default, PartialEq, Eq)]
struct Shape {
    errors: usize,
    empty: usize,
    single: usize,
    several: usize,
    config_several: usize,
}

fn hash_detailed(h: &mut Fnv, shape: &mut Shape, d: &Result<AnalyticEstimate, EstimateError>) {
    match d {
        Err(e) => {
            shape.errors += 1;
            h.u64(1);
            h.u64(format!("{e}").len() as u64);
        }
        Ok(d) => {
            h.u64(0);
            h.set(d.contacts_in_config.iter());
            h.set(d.config_candidates.iter().map(|k| k.0));
            h.set(d.estimate.candidates.iter().map(|k| k.0));
            h.u64(d.estimate.decision.map_or(u64::MAX, |k| k.0 as u64));
            match d.estimate.candidates.len() {
                0 => shape.empty += 1,
                1 => shape.single += 1,
                _ => shape.several += 1,
            }
            shape.config_several += (d.config_candidates.len() > 1) as usize;
        }
    }
}

/// Inputs' hash, answers' hash, number of samples, per task.
type Pins = [(&'static str, u64, u64, usize); 4];

/// Hash every answer on `per_state` simulated samples of every drawn state
/// of every shipped task (and their perturbations) and compare with `pinned`.
fn check_pinned(per_state: usize, pinned: &Pins) {
    let mut report = Vec::new();
    for (t, file) in TASKS.iter().enumerate() {
        let task = shipped(file);
        let est = AnalyticEstimator::new(&task);
        let ss = samples(&task, 0x601d_e400 + t as u64, per_state);
        let mut h = Fnv::new();
        let mut shape = Shape::default();
        for s in &ss {
            let d = est.estimate_detailed(s);
            hash_detailed(&mut h, &mut shape, &d);
            // the protocol's answers are the detailed one's
            assert_eq!(
                key(&est.estimate(s)),
                key(&d.clone().map(|d| d.estimate)),
                "{file}: {s:?}"
            );
            assert_eq!(
                key(&est.config_candidates(s).expect("a configuration stage")),
                key(&d.map(|d| d.config_candidates)),
                "{file}: {s:?}"
            );
        }
        // the decisions alone (a force stage that stops at the second
        // holding state) are the full answers' decisions
        let mut decided = vec![Ok(None); ss.len()];
        est.decision_batch(&ss, &mut decided);
        for (s, d) in ss.iter().zip(&decided) {
            assert_eq!(
                key(d),
                key(&est.estimate(s).map(|e| e.decision)),
                "{file}: {s:?}"
            );
        }
        eprintln!("{file}: {} samples, {shape:?}", ss.len());
        assert!(
            shape.errors > 0 && shape.empty > 0 && shape.single > 0 && shape.several > 0,
            "{file}: the set must hold every kind of answer: {shape:?}"
        );
        report.push((*file, hash_inputs(&ss), h.0, ss.len()));
    }
    let text: Vec<String> = report
        .iter()
        .map(|(f, i, a, n)| format!("    ({f:?}, {i:#018x}, {a:#018x}, {n}),"))
        .collect();
    for (got, want) in report.iter().zip(pinned) {
        assert_eq!(
            (got.0, got.1, got.3),
            (want.0, want.1, want.3),
            "the inputs changed (the simulator?): re-pin from the estimator before the change under test:\n{}",
            text.join("\n")
        );
    }
    assert_eq!(
        report,
        pinned.to_vec(),
        "an answer changed; the answers now:\n{}",
        text.join("\n")
    );
}

/// Computed by the estimator before its on-line test was rewritten for
/// speed (commit d4c3a33); block-step's and peg-in-hole's re-pinned, by
/// the same estimator code, when their sampling regions' floors moved
/// 0.5 mm down (new inputs, not new answers to the old ones), and again
/// when the model gained its third contact kind, a part vertex on a convex
/// corner (new states: 30 to 38 on the peg, 15 to 19 on the step, so new
/// samples; the blocks' tasks have no convex corner and kept their pins).
#[test]
fn every_answer_on_every_shipped_task_is_the_pinned_one() {
    check_pinned(
        120,
        &[
            (
                "big-block.toml",
                0x19a2f77cceb69dcc,
                0x8f0e66976242e167,
                7564,
            ),
            (
                "block-corner.toml",
                0x34ca101f6c42fc04,
                0xfa63440039f52e43,
                7564,
            ),
            (
                "block-step.toml",
                0x265a7b8e928bb5b8,
                0xe9a4d80e435ccacb,
                15964,
            ),
            (
                "peg-in-hole.toml",
                0x52c18227af2cae62,
                0xd61e77a77bdbceac,
                26044,
            ),
        ],
    );
}

/// The same on 50 times as many samples (some 2.5 million); in release
/// about 20 s on two cores.
#[test]
#[ignore = "heavy: run with --release --ignored"]
fn every_answer_on_many_samples_of_every_shipped_task_is_the_pinned_one() {
    check_pinned(
        6000,
        &[
            (
                "big-block.toml",
                0xaccb060478349783,
                0x00801562ff1df84d,
                378004,
            ),
            (
                "block-corner.toml",
                0x1dec51fb2205b230,
                0x24c0cceaf61e0133,
                378004,
            ),
            (
                "block-step.toml",
                0x0ccee652225c6b7f,
                0xfd238af96f77b071,
                798004,
            ),
            (
                "peg-in-hole.toml",
                0x8c846d814efc09d1,
                0x24349cf7693f2a1d,
                1302004,
            ),
        ],
    );
}

#[test]
fn the_batch_answers_are_the_one_at_a_time_answers_on_every_shipped_task() {
    for (t, file) in TASKS.iter().enumerate() {
        let task = shipped(file);
        let est = AnalyticEstimator::new(&task);
        let ss = samples(&task, 0xba7c_4000 + t as u64, 60);
        let one: Vec<Result<Estimate, EstimateError>> =
            ss.iter().map(|s| est.estimate(s)).collect();
        // whole, and in odd lengths (the tails of any chunking)
        for len in [ss.len(), 1, 3, 17, 64, 65, 1000] {
            for (k, chunk) in ss.chunks(len).enumerate() {
                let mut out = vec![Ok(Estimate::single(contact_model::StateIndex(0))); chunk.len()];
                est.estimate_batch(chunk, &mut out);
                let mut both =
                    vec![Ok((Estimate::single(contact_model::StateIndex(0)), None)); chunk.len()];
                est.estimate_with_config_batch(chunk, true, &mut both);
                for (j, (a, b)) in out.iter().zip(&one[k * len..]).enumerate() {
                    assert_eq!(
                        key(a),
                        key(b),
                        "{file}: batch of {len}, sample {}",
                        k * len + j
                    );
                    let s = &chunk[j];
                    let want = est
                        .estimate(s)
                        .map(|e| (e, est.config_candidates(s).map(|c| c.unwrap())));
                    assert_eq!(
                        key(&both[j]),
                        key(&want),
                        "{file}: both stages in a batch of {len}, sample {}",
                        k * len + j
                    );
                }
            }
        }
    }
}

/// The compiled tables answer as the set-based reference (on the portable
/// code), detailed answers included, one at a time and in batches, on
/// every shipped task and every instruction set the processor has.
#[test]
fn the_compiled_test_answers_as_the_general_one_on_every_shipped_task() {
    for ((t, file), isa) in TASKS.iter().enumerate().flat_map(|tf| {
        contact_simd::Isa::available()
            .into_iter()
            .map(move |i| (tf, i))
    }) {
        let task = shipped(file);
        let fast = AnalyticEstimator::new(&task).on(isa);
        let reference = AnalyticEstimator::general(&task).on(contact_simd::Isa::baseline());
        assert!(fast.is_compiled() && !reference.is_compiled(), "{file}");
        let file = format!("{file} on {isa:?}");
        let ss = samples(&task, 0xc0de_0000 + t as u64, 60);
        let mut both = vec![Ok((Estimate::single(contact_model::StateIndex(0)), None)); ss.len()];
        fast.estimate_with_config_batch(&ss, true, &mut both);
        for (j, s) in ss.iter().enumerate() {
            let want = reference.estimate_detailed(s);
            assert_eq!(key(&fast.estimate_detailed(s)), key(&want), "{file}: {s:?}");
            let want_both = want
                .as_ref()
                .map(|d| (d.estimate.clone(), Some(d.config_candidates.clone())))
                .map_err(Clone::clone);
            assert_eq!(key(&both[j]), key(&want_both), "{file}: batch, {s:?}");
            let want_config = want.map(|d| d.config_candidates);
            assert_eq!(
                key(&fast.config_candidates(s).expect("a configuration stage")),
                key(&want_config),
                "{file}: config, {s:?}"
            );
        }
    }
}
