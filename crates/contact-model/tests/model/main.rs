//! The integration tests of `contact-model`, in one binary (one link for all).

mod roundtrip;
mod states;
mod task_errors;
