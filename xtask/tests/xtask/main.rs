//! The integration tests of `xtask` (the tidy checks of the repository, the documented
//! architecture, the reference of every key, the README's table), in one binary.

mod architecture;
mod common;
mod readme_table;
mod reference;
mod tidy;
