//! The integration tests of `contact-report`, in one binary (one link for all).

mod any_task;
mod common;
mod figure3;
mod report;
