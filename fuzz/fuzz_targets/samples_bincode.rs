//! Arbitrary bytes as a binary sample file: samples or a typed error, with
//! every length capped before allocation.
#![no_main]
use libfuzzer_sys::fuzz_target;
mod common;

fuzz_target!(|data: &[u8]| {
    let _ = contact_sim::codec::decode_samples(data, common::task());
});
