//! The neural estimator on a task that is not planar: the toy task of
//! `contact_core::toy` (a two-column sample `gap,force`, three states in
//! a chain). Training, the estimator protocol, the batch calls and the
//! model file work on it as on a planar task: nothing in the crate knows
//! the sample's width.

use contact_core::toy::{Chain, Gap};
use contact_core::{Estimator, Labelled, StateGraph, StateIndex};
use contact_nn::{ConfusionMatrix, NetEstimator, Preset, model_file, train_net};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// `per_state` samples of each state: free (gap 0.5 to 2 mm, no force),
/// touching (gap within 0.05 mm, 0.5 to 3 N), pressed (gap -0.5 to -0.2
/// mm, 5 to 10 N).
fn samples(per_state: usize, seed: u64) -> Vec<Labelled<Gap>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::new();
    for _ in 0..per_state {
        for (k, (gap, force)) in [
            ((0.5, 2.0), (0.0, 0.0)),
            ((-0.05, 0.05), (0.5, 3.0)),
            ((-0.5, -0.2), (5.0, 10.0)),
        ]
        .into_iter()
        .enumerate()
        {
            let mut draw = |(lo, hi): (f64, f64)| lo + (hi - lo) * rng.random::<f64>();
            out.push(Labelled {
                state: StateIndex(k),
                sensed: Gap {
                    gap: draw(gap),
                    force: draw(force),
                },
            });
        }
    }
    out
}

fn trained() -> (NetEstimator<Gap>, Vec<Labelled<Gap>>) {
    let train = samples(100, 1);
    let test = samples(100, 2);
    let cfg = Preset::Modern.config(&Chain, 5).expect("config");
    let sets = Preset::Modern.sample_sets(&train, Some(&test), None);
    let t = train_net(&Chain, sets, &cfg, "modern", 3, &mut |_| {}).expect("trains");
    (t.estimator, test)
}

#[test]
fn a_net_learns_the_toy_task_and_answers_through_the_protocol() {
    let (net, test) = trained();
    let m = ConfusionMatrix::of(&net, &test);
    assert!(
        m.misclassification() < 0.02,
        "{:.3} misclassified on well-separated states",
        m.misclassification()
    );
    assert_eq!(m.n_states(), Chain.n_states());
    assert_eq!(net.model().inputs, ["gap", "force"]);
    // the batch call answers as one sample at a time
    let sensed: Vec<Gap> = test.iter().map(|s| s.sensed).collect();
    let mut batch = vec![Ok(contact_core::Estimate::single(StateIndex(0))); sensed.len()];
    net.estimate_batch(&sensed, &mut batch);
    for (s, b) in sensed.iter().zip(&batch) {
        assert_eq!(&net.estimate(s), b);
    }
    // a non-finite value is refused, naming its column
    let err = net.estimate(&Gap {
        gap: f64::NAN,
        force: 1.0,
    });
    assert!(format!("{:?}", err).contains("gap"), "{err:?}");
}

#[test]
fn the_toy_net_round_trips_through_its_model_file() {
    let (net, test) = trained();
    let bytes = model_file::to_bytes(net.model()).expect("encodes");
    let model = model_file::from_bytes(&bytes, &Chain).expect("reads back for its task");
    assert_eq!(&model, net.model());
    let back = NetEstimator::new(model, &Chain).expect("fits its task");
    for s in &test {
        assert_eq!(back.decide(&s.sensed), net.decide(&s.sensed));
    }
    // a net with fewer inputs than the sample has is refused
    let mut narrow = net.model().clone();
    narrow.inputs.truncate(1);
    assert!(NetEstimator::<Gap>::new(narrow, &Chain).is_err());
}
