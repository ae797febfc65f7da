//! Model files written and read back give equal models, for any shape and
//! any finite weights; a model for another task is refused.

use crate::common;

use contact_nn::{Mlp, model_file};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, .. ProptestConfig::default() })]
    #[test]
    fn model_files_round_trip(hidden in 1usize..40, softmax in any::<bool>(), seed in any::<u64>()) {
        let task = common::task();
        let shape = common::shape(&task, hidden);
        // deterministic pseudo-random finite weights, including extreme magnitudes
        let mut x = seed | 1;
        let params: Vec<f64> = (0..shape.n_params()).map(|_| {
            x ^= x << 13; x ^= x >> 7; x ^= x << 17;
            let v = f64::from_bits(x);
            if v.is_finite() { v } else { (x % 1000) as f64 - 500.0 }
        }).collect();
        let m = common::model(&task, Mlp::from_params(shape, common::output(softmax), params).unwrap());
        let bytes = model_file::to_bytes(&m).unwrap();
        prop_assert_eq!(model_file::from_bytes(&bytes, &task).unwrap(), m);
        // another task: refused by its fingerprint
        let other = task.with_uncertainty_scaled(2.0).unwrap();
        prop_assert!(model_file::from_bytes(&bytes, &other).is_err());
    }
}
