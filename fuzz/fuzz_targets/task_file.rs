//! Arbitrary text as a task file: an error or a task, never a panic or a hang.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = contact_model::Task::from_toml_str(text, "fuzz.toml");
    }
});
