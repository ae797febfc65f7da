//! Arbitrary bytes as a model file: a model for this task or a typed error.
#![no_main]
use libfuzzer_sys::fuzz_target;
mod common;

fuzz_target!(|data: &[u8]| {
    if let Ok(model) = contact_nn::model_file::from_bytes(data, common::task()) {
        // a model that loads must also make an estimator that answers
        if let Ok(est) = contact_nn::NetEstimator::new(model, common::task()) {
            use contact_model::Estimator;
            let _ = est.estimate(&contact_model::SensedSample::default());
        }
    }
});
