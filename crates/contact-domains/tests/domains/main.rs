//! The integration tests of `contact-domains`, in one binary (one link for all).

mod golden;
mod soundness;
mod tightness;
