//! The integration tests of `contact-eval`, in one binary (one link for all).

mod bayes_toy;
mod claim;
mod closed_loop;
mod closed_loop_blowup;
mod common;
mod filter;
mod metrics_task;
mod robustness;
