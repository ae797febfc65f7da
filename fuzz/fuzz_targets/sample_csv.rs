//! Arbitrary bytes as a sample CSV file: records or line-numbered errors.
#![no_main]
use libfuzzer_sys::fuzz_target;
mod common;

fuzz_target!(|data: &[u8]| {
    let _ = contact_sim::format::read_samples(data, common::task());
});
