//! The integration tests of `contact-track`, in one binary (one link for all).

mod toy;
mod track;
