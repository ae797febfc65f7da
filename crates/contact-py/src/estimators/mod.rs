//! The three contact-state estimators of a task: analytical, net, hybrid.
//!
//! All three take sensed samples as rows of an `(n, width)` array (six
//! columns for a planar task: `x, y, phi, fx, fy, tau`) and answer
//! with state numbers (`predict`, [`UNDECIDED`] where there is no single
//! answer) and candidate sets as `(n, n_states)` bool arrays whose columns
//! are the task's states in index order (`Task.state_numbers`): the same
//! answers as `contact estimate` line by line.
//!
//! * [`batch`]: what the classes share (rows in, batches answered in
//!   parallel, the shared methods' macro).
//! * [`analytic`], [`net`], [`hybrid`]: one class each; [`spatial`], the
//!   analytical estimator of spatial tasks (rows of 12), and
//!   [`spatial_net`], their net and hybrid (the planar classes' helpers
//!   over the formations).

mod analytic;
mod batch;
mod hybrid;
mod net;
mod spatial;
mod spatial_net;

pub use analytic::PyAnalytic;
pub(crate) use analytic::analytic_of;
pub(crate) use batch::{numbers, one_sample};
pub use hybrid::PyHybrid;
pub use net::PyNet;
pub use spatial::PySpatialAnalytic;
pub use spatial_net::{PySpatialHybrid, PySpatialNet};

/// The decision of an estimate without a single answer (the analytical
/// method with several or no candidates, the hybrid with none).
pub const UNDECIDED: i64 = -1;
