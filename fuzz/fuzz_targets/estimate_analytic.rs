//! The analytical estimator on arbitrary six-tuples of f64 (NaN, infinities,
//! subnormals, huge values, any angle): an estimate or a typed error.
#![no_main]
use contact_model::{SensedSample, Task};
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

static EST: OnceLock<contact_domains::AnalyticEstimator> = OnceLock::new();

fuzz_target!(|data: [u8; 48]| {
    let est = EST.get_or_init(|| {
        let text = include_str!("../../data/tasks/block-corner.toml");
        let task = Task::from_toml_str(text, "block-corner.toml").expect("default task is valid");
        contact_domains::AnalyticEstimator::new(&task)
    });
    let mut v = [0f64; 6];
    for (k, chunk) in data.chunks_exact(8).enumerate() {
        v[k] = f64::from_le_bytes(chunk.try_into().expect("8 bytes"));
    }
    let s = SensedSample::from_array(v);
    match est.estimate_detailed(&s) {
        Ok(d) => assert!(
            s.check_finite().is_ok()
                && d.estimate.candidates.iter().all(|k| d.config_candidates.contains(k))
        ),
        Err(_) => assert!(s.check_finite().is_err()),
    }
});
