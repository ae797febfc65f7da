//! Orientation windows of pairs of contacts, and the exact angle
//! reductions of the on-line test.
//!
//! Two contacts that fix the orientation together hold only near one
//! orientation `phi0`; the sensed `phi_s` must be within the window's
//! half-width of it, modulo pi: with
//! `d = ((phi_s - phi0 + pi/2) mod pi) - pi/2` in `[-pi/2, pi/2)`,
//! `|d| <= half`. A necessary condition, hence sound, and tighter than the
//! two contacts' domains tested separately.
//!
//! * Two part vertices on one edge: with `u = v_1 - v_2`,
//!   `n . R(phi_s + eps - psi) (u + delta_12) = 0`, where the turn `eps`
//!   (slip minus orientation error), the edge turn `psi` and the vertex
//!   deviations are shared by both contacts: half-width
//!   `eps_max + psi_max + asin(2 r_v / |u|)`.
//! * A flush part edge (a vertex of it on an edge, that edge's end on the
//!   part edge): the part edge faces the environment edge,
//!   `R(phi) m = -n`, up to the same turns and the part edge's own turn
//!   `asin(2 r_v / L)`.
//!
//! Both add the tolerance policy's slack for an angle fixed by two points
//! ([`tolerance::pair_angle_slack`]). With contact compliance
//! (`uncertainty.penetration`, depth `p`), two vertices on one edge may sit
//! `p` apart across it: `asin((2 r_v + p) / |u|)`; a flush part edge has no
//! window, since its two points (the vertex and the edge's end) can be
//! arbitrarily close and overlaps a distance `b` apart tilt the edges by up
//! to `asin(2 p / b)`.
//!
//! **Exact reductions.** `x mod y` (`f64::rem_euclid`, `%`) is exact in
//! IEEE arithmetic but costs a software loop in the library; for
//! `|x| < 3 y`, the only case of the on-line test, [`fmod_small`] gives the
//! same bits with one or two exact subtractions (Sterbenz: `x - y` is exact
//! for `y <= x <= 2 y`, and `x - 2 y` for `2 y <= x <= 4 y`); larger `|x|`
//! take the library's path.

use contact_model::{BasicContact, Task, tolerance};

/// `x % y` (the remainder with the sign of `x`, computed exactly), for a
/// positive finite `y`: the same bits as the library's, by at most two
/// exact subtractions when `|x| < 3 y`.
#[inline]
pub fn fmod_small(x: f64, y: f64) -> f64 {
    let ax = x.abs();
    let r = if ax < y {
        ax
    } else if ax < 2.0 * y {
        ax - y
    } else if ax < 3.0 * y {
        ax - 2.0 * y
    } else {
        return x % y;
    };
    // fmod(-x, y) = -fmod(x, y), zero included
    r.copysign(x)
}

/// [`contact_model::geometry::wrap_angle`] (into `(-pi, pi]`), the same
/// bits through [`fmod_small`].
#[inline]
pub fn wrap_angle_fast(a: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let mut r = fmod_small(a, two_pi);
    if r <= -std::f64::consts::PI {
        r += two_pi;
    } else if r > std::f64::consts::PI {
        r -= two_pi;
    }
    r
}

/// The orientation window of two contacts; see the module docs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairWindow {
    /// The orientation both contacts hold, rad (modulo pi).
    pub phi0: f64,
    /// The half-width, rad.
    pub half: f64,
}

fn spread(ratio: f64) -> f64 {
    if ratio >= 1.0 {
        std::f64::consts::FRAC_PI_2
    } else {
        ratio.asin()
    }
}

impl PairWindow {
    /// The window of two contacts, if they fix the orientation together.
    pub fn new(task: &Task, a: BasicContact, b: BasicContact) -> Option<Self> {
        let u_b = task.uncertainty();
        let part = task.part();
        let env = task.environment();
        let turns = u_b.slip_turn + u_b.position_turn + u_b.edge_turn;
        match (a, b) {
            (
                BasicContact::VertexEdge {
                    vertex: va,
                    edge: ea,
                },
                BasicContact::VertexEdge {
                    vertex: vb,
                    edge: eb,
                },
            ) if ea == eb => {
                let u = part.vertices()[va] - part.vertices()[vb];
                let n = env.edges()[ea].normal.into_inner();
                let phi0 = (-n.dot(&u)).atan2(n.dot(&contact_model::geometry::perp(&u)));
                let len = u.norm();
                Some(PairWindow {
                    phi0,
                    // overlapping contacts (penetration) move the two
                    // vertices apart across the edge by up to it
                    half: turns
                        + spread((2.0 * u_b.vertex_radius + u_b.penetration) / len)
                        + tolerance::pair_angle_slack(len),
                })
            }
            (
                BasicContact::VertexEdge { vertex, edge },
                BasicContact::EdgeVertex {
                    edge: pe,
                    vertex: w,
                },
            )
            | (
                BasicContact::EdgeVertex {
                    edge: pe,
                    vertex: w,
                },
                BasicContact::VertexEdge { vertex, edge },
            ) => {
                let (ia, ib) = part.edge_ends(pe);
                let ed = &env.edges()[edge];
                if !((vertex == ia || vertex == ib) && (w == ed.start || w == ed.end)) {
                    return None;
                }
                if u_b.penetration > 0.0 {
                    // the two points that fix it can be arbitrarily close
                    // (the vertex at the edge's end): overlapping contacts
                    // a distance b apart tilt the edges by up to
                    // asin(2 penetration / b), which no bound limits
                    return None;
                }
                let n = ed.normal.into_inner();
                let m = part.normal(pe).into_inner();
                let phi0 = (-n.y).atan2(-n.x) - m.y.atan2(m.x);
                // the two points that fix it: the vertex and the edge's end
                let len = part.edge_length(pe).min(env.length(edge));
                Some(PairWindow {
                    phi0,
                    half: turns
                        + spread(2.0 * u_b.vertex_radius / part.edge_length(pe))
                        + tolerance::pair_angle_slack(len),
                })
            }
            _ => None,
        }
    }

    /// Whether the window holds `phi` (through the library's `rem_euclid`:
    /// the reference).
    #[inline]
    pub fn contains(&self, phi: f64) -> bool {
        let pi = std::f64::consts::PI;
        // distance from phi0 modulo pi, in [-pi/2, pi/2)
        let d = (phi - self.phi0 + pi / 2.0).rem_euclid(pi) - pi / 2.0;
        d.abs() <= self.half
    }

    /// [`Self::contains`], the same answer through [`fmod_small`].
    #[inline]
    pub fn contains_fast(&self, phi: f64) -> bool {
        let pi = std::f64::consts::PI;
        let x = phi - self.phi0 + pi / 2.0;
        // f64::rem_euclid: the remainder made non-negative
        let r = fmod_small(x, pi);
        let r = if r < 0.0 { r + pi } else { r };
        let d = r - pi / 2.0;
        d.abs() <= self.half
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn same_bits(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    fn peg(penetration: f64) -> Task {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../data/tasks/peg-in-hole.toml"
        );
        let mut spec: contact_model::TaskSpec =
            toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        spec.uncertainty.penetration = penetration;
        Task::from_spec(spec, "peg").unwrap()
    }

    /// Contact compliance widens the window of two vertices on one edge
    /// and removes a flush edge's (see the module docs).
    #[test]
    fn penetration_widens_pair_windows_and_drops_flush_ones() {
        let (rigid, soft) = (peg(0.0), peg(0.1));
        let c = rigid.contacts();
        let (mut pairs, mut flush) = (0, 0);
        for a in 0..c.len() {
            for b in a + 1..c.len() {
                let (ca, cb) = (
                    c.get(contact_model::ContactId(a)),
                    c.get(contact_model::ContactId(b)),
                );
                let (r, s) = (
                    PairWindow::new(&rigid, ca, cb),
                    PairWindow::new(&soft, ca, cb),
                );
                match (ca, cb, r, s) {
                    (
                        BasicContact::VertexEdge { .. },
                        BasicContact::VertexEdge { .. },
                        Some(r),
                        Some(s),
                    ) => {
                        pairs += 1;
                        assert_eq!(r.phi0, s.phi0);
                        assert!(s.half > r.half, "{ca:?} {cb:?}");
                    }
                    (_, _, Some(_), None) => flush += 1,
                    (_, _, None, None) => {}
                    other => panic!("{other:?}"),
                }
            }
        }
        assert!(pairs > 0 && flush > 0, "{pairs} pairs, {flush} flush");
    }

    proptest! {
        #[test]
        fn fmod_small_is_the_library_fmod_bit_for_bit(x in -30.0..30.0f64, k in 0u32..8) {
            for y in [std::f64::consts::PI, std::f64::consts::TAU] {
                // also the exact multiples and their neighbours
                let m = y * f64::from(k) * x.signum();
                for v in [x, m, m.next_up(), m.next_down(), -m, x * 1e-300] {
                    prop_assert!(same_bits(fmod_small(v, y), v % y), "{v} % {y}");
                }
            }
        }

        #[test]
        fn the_fast_wrap_and_window_are_the_reference_ones(
            a in -40.0..40.0f64, phi0 in -3.2..3.2f64, half in 0.0..0.2f64,
        ) {
            prop_assert!(same_bits(
                wrap_angle_fast(a),
                contact_model::geometry::wrap_angle(a)
            ));
            let w = PairWindow { phi0, half };
            let phi = contact_model::geometry::wrap_angle(a);
            prop_assert_eq!(w.contains_fast(phi), w.contains(phi));
            // on the window's edges
            let pi = std::f64::consts::PI;
            for p in [phi0 + half, phi0 - half, phi0 + half + pi, phi0 - half - pi] {
                for q in [p, p.next_up(), p.next_down()] {
                    prop_assert_eq!(w.contains_fast(q), w.contains(q));
                }
            }
        }
    }

    #[test]
    fn signed_zeros_and_exact_multiples_keep_the_library_sign() {
        let pi = std::f64::consts::PI;
        for v in [0.0, -0.0, pi, -pi, 2.0 * pi, -2.0 * pi, 3.0 * pi, -3.0 * pi] {
            assert!(same_bits(fmod_small(v, pi), v % pi), "{v}");
        }
    }
}
