//! The integration tests of `contact-spatial-sim`, in one binary (one
//! link, and the cube's formations derived once for all of them).

mod common;
mod determinism;
mod truth;
