//! The integration tests of `contact-spatial`, in one binary (one link,
//! and the cube's formations derived once for all of them).

mod bad_files;
mod common;
mod formations;
mod marginal;
mod props;
mod shipped;
