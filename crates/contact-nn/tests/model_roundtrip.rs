//! Model files written and read back give equal models, for any shape and
//! any finite weights; a model for another task is refused.

use contact_model::Task;
use contact_nn::{Mlp, NetModel, OutputKind, Scaling, Shape, StateLabel, model_file};
use proptest::prelude::*;

fn task() -> Task {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/tasks/block-corner.toml"
    );
    Task::from_toml_str(&std::fs::read_to_string(path).unwrap(), "block-corner.toml").unwrap()
}

fn model(task: &Task, hidden: usize, softmax: bool, params: Vec<f64>) -> NetModel {
    let shape = Shape {
        n_in: 6,
        n_hidden: hidden,
        n_out: task.states().len(),
    };
    let output = if softmax {
        OutputKind::Softmax
    } else {
        OutputKind::Linear
    };
    NetModel {
        net: Mlp::from_params(shape, output, params).unwrap(),
        scaling: Scaling::from_ranges(
            vec![-1.0, -1.0, -0.1, -30.0, -30.0, -900.0],
            vec![10.0, 10.0, 0.1, 30.0, 30.0, 900.0],
        )
        .unwrap(),
        states: task
            .states()
            .iter()
            .map(|(_, s)| StateLabel {
                number: s.number,
                name: s.name.clone(),
            })
            .collect(),
        task_name: task.name.clone(),
        task_fingerprint: task.fingerprint().to_string(),
        preset: "paper".into(),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, .. ProptestConfig::default() })]
    #[test]
    fn model_files_round_trip(hidden in 1usize..40, softmax in any::<bool>(), seed in any::<u64>()) {
        let task = task();
        let n = Shape { n_in: 6, n_hidden: hidden, n_out: task.states().len() }.n_params();
        // deterministic pseudo-random finite weights, including extreme magnitudes
        let mut x = seed | 1;
        let params: Vec<f64> = (0..n).map(|_| {
            x ^= x << 13; x ^= x >> 7; x ^= x << 17;
            let v = f64::from_bits(x);
            if v.is_finite() { v } else { (x % 1000) as f64 - 500.0 }
        }).collect();
        let m = model(&task, hidden, softmax, params);
        let bytes = model_file::to_bytes(&m).unwrap();
        prop_assert_eq!(model_file::from_bytes(&bytes, &task).unwrap(), m);
        // another task: refused by its fingerprint
        let other = task.with_uncertainty_scaled(2.0).unwrap();
        prop_assert!(model_file::from_bytes(&bytes, &other).is_err());
    }
}
