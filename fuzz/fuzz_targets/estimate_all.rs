//! Every estimator (analytic, net, hybrid) on arbitrary six-tuples of f64:
//! an estimate or a typed error for non-finite input, never a panic; the
//! hybrid never answers outside the analytical set.
#![no_main]
use contact_model::{Estimator, SensedSample};
use contact_nn::{NetEstimator, NetModel, OutputKind, Scaling, Shape, StateLabel};
use libfuzzer_sys::fuzz_target;
use rand::SeedableRng;
use std::sync::OnceLock;
mod common;

type Hybrid = contact_eval::HybridEstimator<contact_domains::AnalyticEstimator, NetEstimator>;

struct All {
    analytic: contact_domains::AnalyticEstimator,
    net: NetEstimator,
    hybrid: Hybrid,
}

static ALL: OnceLock<All> = OnceLock::new();

fn net() -> NetEstimator {
    let task = common::task();
    let shape = Shape { n_in: 6, n_hidden: 15, n_out: task.states().len() };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let mlp = contact_nn::init::init_net(shape, OutputKind::Linear, &[true; 6], &Default::default(), &mut rng)
        .expect("a valid shape");
    let model = NetModel {
        net: mlp,
        scaling: Scaling::from_ranges(vec![-1.0, -1.0, -0.1, -30.0, -30.0, -900.0], vec![10.0, 10.0, 0.1, 30.0, 30.0, 900.0])
            .expect("ordered ranges"),
        states: task.states().iter().map(|(_, s)| StateLabel { number: s.number, name: s.name.clone() }).collect(),
        task_name: task.name().to_string(),
        task_fingerprint: task.fingerprint().to_string(),
        preset: "paper".into(),
    };
    NetEstimator::new(model, task).expect("a model of this task")
}

fuzz_target!(|data: [u8; 48]| {
    let all = ALL.get_or_init(|| {
        let task = common::task();
        All {
            analytic: contact_domains::AnalyticEstimator::new(task),
            net: net(),
            hybrid: Hybrid::new(contact_domains::AnalyticEstimator::new(task), net(), task.states().len())
                .expect("nine states"),
        }
    });
    let mut v = [0f64; 6];
    for (k, chunk) in data.chunks_exact(8).enumerate() {
        v[k] = f64::from_le_bytes(chunk.try_into().expect("8 bytes"));
    }
    let s = SensedSample::from_array(v);
    let finite = s.check_finite().is_ok();
    let a = all.analytic.estimate(&s);
    assert_eq!(a.is_ok(), finite);
    assert_eq!(all.net.estimate(&s).is_ok(), finite);
    let h = all.hybrid.estimate(&s);
    assert_eq!(h.is_ok(), finite);
    if let (Ok(a), Ok(h)) = (a, h) {
        if let Some(d) = h.decision {
            assert!(a.candidates.contains(d), "hybrid answered outside the analytical set");
        }
    }
});
