//! The integration tests of `contact-sim`, in one binary (one link for all).

mod common;
mod determinism;
mod physics;
mod random_tasks;
mod roundtrip;
