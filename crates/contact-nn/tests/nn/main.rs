//! The integration tests of `contact-nn`, in one binary (one link for all).

mod angles;
mod batch;
mod common;
mod model_roundtrip;
mod paper_net;
mod screen;
mod sweep;
mod toy;
