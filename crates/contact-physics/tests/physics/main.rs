//! The integration tests of `contact-physics`, in one binary (one link for all).

mod common;
mod motions;
mod perturb;
mod soundness;
mod stable_engine;
