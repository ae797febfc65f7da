//! Configuration observation domains `DC` of the basic contacts.
//!
//! Contact `(i, j)` can occur at sensed configuration `(p, phi)` when some
//! admissible deviations put the actual vertex on the actual edge line:
//! `n_psi . (p + R(phi) (v_i + w) - o_j) = d` for some edge turn
//! `|psi| <= psi_max`, offset `|d| <= d_max` and `w` in the vertex region
//! `W_i` seen from the sensed block frame ([`SensedVertexRegion`]).
//! Every deviation set is connected and the left side is continuous in it,
//! so (intermediate values) the condition holds exactly when
//!
//! ```text
//!   min_psi n_psi . y - d_max - H-  <=  0  <=  max_psi n_psi . y + d_max + H+
//! ```
//!
//! with `y = p + R(phi) v_i - o_j` (the nominal vertex at the sensed pose)
//! and `H+-` upper bounds of `h_W(+-R(phi)^T n_psi)` over the turns. The
//! extrema over `psi` are closed forms; `H+-` take `h_W` at `psi = 0` plus
//! its Lipschitz slack `radius(W) psi_max`. So `DC` is exact in the
//! vertex's own deviations and an outer bound only by that slack, by the
//! turned positioning box (see [`crate::regions`]) and by ignoring the
//! other vertices (which cannot penetrate) and the edge's finite length.
//! The boundary of the section `phi = phi_o` is two curves parametrized in
//! `phi_o`: testing a sensed `(x, y)` takes a few operations in the plane.

use crate::regions::{Arc, SensedVertexRegion};
use contact_model::geometry::rotate;
use contact_model::{BasicContact, Task};
use nalgebra::{Point2, Vector2};

/// Numerical slack (mm) added to every configuration test, far below any
/// tolerance of the model, so that rounding never excludes a true state.
pub const CONFIG_SLACK: f64 = 1e-9;

/// The configuration observation domain of one basic contact.
#[derive(Clone, Debug)]
pub struct ConfigDomain {
    /// The contact.
    pub contact: BasicContact,
    vertex: Vector2<f64>,
    origin: Point2<f64>,
    normal: Vector2<f64>,
    turn: f64,
    /// The edge normal turned by up to the edge turn (for the extrema).
    turned_normal: Arc,
    offset: f64,
    region: SensedVertexRegion,
}

impl ConfigDomain {
    /// The domain of `contact` in `task`.
    pub fn new(task: &Task, contact: BasicContact) -> Self {
        let u = &task.uncertainty;
        let v = task.block.vertices[contact.vertex].coords;
        let edge = &task.edges[contact.edge];
        ConfigDomain {
            contact,
            vertex: v,
            origin: edge.origin,
            normal: edge.normal.into_inner(),
            turn: u.edge_turn,
            turned_normal: Arc::new(edge.normal.into_inner(), u.edge_turn),
            offset: u.edge_offset,
            region: SensedVertexRegion::new(
                v - task.block.grasp.coords,
                u.vertex_radius,
                u.slip_turn + u.position_turn,
                u.slip + u.position,
                u.position_turn,
            ),
        }
    }

    /// Whether the sensed configuration `(x, y, phi)` lies in the domain,
    /// given `(sin phi, cos phi)`.
    #[inline]
    pub fn contains(&self, x: f64, y: f64, sin_phi: f64, cos_phi: f64) -> bool {
        let rv = Vector2::new(
            cos_phi * self.vertex.x - sin_phi * self.vertex.y,
            sin_phi * self.vertex.x + cos_phi * self.vertex.y,
        );
        let yv = Vector2::new(x, y) + rv - self.origin.coords;
        // extrema over the edge turn of n_psi . y
        let m_hi = self.turned_normal.max_dot(&yv);
        let m_lo = -self.turned_normal.max_dot(&-yv);
        // the edge normal seen from the sensed block frame: R(phi)^T n
        let u = Vector2::new(
            cos_phi * self.normal.x + sin_phi * self.normal.y,
            -sin_phi * self.normal.x + cos_phi * self.normal.y,
        );
        let slack = self.region.radius() * self.turn + CONFIG_SLACK;
        let h_plus = self.region.support(&u) + slack;
        let h_minus = self.region.support(&-u) + slack;
        m_lo <= self.offset + h_minus && m_hi >= -self.offset - h_plus
    }

    /// [`Self::contains`] for an angle.
    pub fn contains_at(&self, x: f64, y: f64, phi: f64) -> bool {
        let (s, c) = phi.sin_cos();
        self.contains(x, y, s, c)
    }

    /// The section `phi = phi_o` as the band between two offsets along the
    /// edge normal, at turn `psi = 0`, for drawing: the reference points
    /// `p` with `lo <= n . (p + R(phi) v - o) <= hi`.
    pub fn band_at(&self, phi: f64) -> (f64, f64) {
        let u = rotate(&self.normal, -phi);
        let slack = self.region.radius() * self.turn;
        (
            -self.offset - self.region.support(&u) - slack,
            self.offset + self.region.support(&-u) + slack,
        )
    }
}
