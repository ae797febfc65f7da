//! The configuration test of [`crate::config`] as straight-line arithmetic
//! over precomputed constants, one sample or many at once.
//!
//! Every quantity that does not depend on the sample (the slacks, the
//! perpendiculars of the arcs' vectors, the negated offset) is computed
//! off-line by the same operations as before, and every branch of the test
//! is a selection between values computed on both sides (the closed-form
//! maximum of an arc is either the vector's length or an end of the arc),
//! so the same floating-point operations run in the same order: the
//! answers are the same bits, and a loop over samples (lanes) has no
//! branch, which the compiler turns into SIMD across samples.
//!
//! For a vertex on an edge (see [`crate::config`] for the math), with
//! `(s, c) = (sin phi, cos phi)`, `w = p + R(phi) v`, `y = w - o`:
//! the band `min_psi n_psi . y - d - H- <= 0 <= max_psi n_psi . y + d + H+`
//! (`H+- = h_W(+-R(phi)^T n) + slack`) and the contact point's projection
//! `t . w +- h_W(+-R(phi)^T t)` within the segment's. For a part edge on an
//! environment vertex: `q = R(phi)^T (w_env - p)` within four half-planes.

use crate::config::CONFIG_SLACK;
use crate::regions::{Arc, SensedVertexRegion};
use nalgebra::Vector2;

/// `max_{|s| <= b} u . R(s) c` from `a = u . c`, `b = u . perp(c)`, as
/// [`Arc::max_dot`], both candidates computed and one selected.
#[inline(always)]
fn arc_max(a: f64, b: f64, cos_b: f64, sin_b: f64) -> f64 {
    let d_lo = a * sin_b + b * cos_b;
    let d_hi = -a * sin_b + b * cos_b;
    let inner = (a * a + b * b).sqrt();
    let end = a * cos_b + b.abs() * sin_b;
    if d_lo > 0.0 && d_hi < 0.0 { inner } else { end }
}

/// An arc's constants: its vector, the vector's perpendicular, the bound's
/// cosine and sine.
#[derive(Clone, Copy, Debug, Default)]
struct ArcFlat {
    cx: f64,
    cy: f64,
    pcx: f64,
    pcy: f64,
    cos_b: f64,
    sin_b: f64,
}

impl ArcFlat {
    fn new(a: &Arc) -> Self {
        ArcFlat {
            cx: a.c.x,
            cy: a.c.y,
            // contact_model::geometry::perp(c) = (-c_y, c_x)
            pcx: -a.c.y,
            pcy: a.c.x,
            cos_b: a.cos_b,
            sin_b: a.sin_b,
        }
    }

    /// `(u . c, max_dot(u))`.
    #[inline(always)]
    fn dot_and_max(&self, ux: f64, uy: f64) -> (f64, f64) {
        let a = ux * self.cx + uy * self.cy;
        let b = ux * self.pcx + uy * self.pcy;
        (a, arc_max(a, b, self.cos_b, self.sin_b))
    }
}

/// [`SensedVertexRegion::support`], flattened.
#[derive(Clone, Copy, Debug, Default)]
struct SupportFlat {
    arc: ArcFlat,
    disc: f64,
    hx: f64,
    hy: f64,
    box_turn_slack: f64,
}

impl SupportFlat {
    fn new(r: &SensedVertexRegion) -> Self {
        debug_assert!(r.arc.c == r.c);
        SupportFlat {
            arc: ArcFlat::new(&r.arc),
            disc: r.disc,
            hx: r.half.x,
            hy: r.half.y,
            box_turn_slack: r.box_turn_slack,
        }
    }

    #[inline(always)]
    fn at(&self, ux: f64, uy: f64) -> f64 {
        let n = (ux * ux + uy * uy).sqrt();
        let (a, m) = self.arc.dot_and_max(ux, uy);
        m - a + self.disc * n + (self.hx * ux.abs() + self.hy * uy.abs()) + self.box_turn_slack * n
    }
}

/// The domain of a part vertex on an environment edge, flattened.
#[derive(Clone, Copy, Debug, Default)]
pub struct VertexEdgeFlat {
    vx: f64,
    vy: f64,
    ox: f64,
    oy: f64,
    nx: f64,
    ny: f64,
    turned: ArcFlat,
    pivot_gap: f64,
    offset: f64,
    neg_offset: f64,
    /// `radius(W) psi_max + CONFIG_SLACK`.
    slack: f64,
    tx: f64,
    ty: f64,
    lo: f64,
    hi: f64,
    region: SupportFlat,
}

/// What [`VertexEdgeFlat::new`] takes: the fields of the domain.
pub struct VertexEdgeParts<'a> {
    pub vertex: Vector2<f64>,
    pub origin: Vector2<f64>,
    pub pivot_gap: f64,
    pub normal: Vector2<f64>,
    pub turn: f64,
    pub turned_normal: &'a Arc,
    pub offset: f64,
    pub region: &'a SensedVertexRegion,
    pub along: Vector2<f64>,
    pub along_range: (f64, f64),
}

impl VertexEdgeFlat {
    /// The flat form of a vertex-on-edge domain.
    pub fn new(p: VertexEdgeParts<'_>) -> Self {
        VertexEdgeFlat {
            vx: p.vertex.x,
            vy: p.vertex.y,
            ox: p.origin.x,
            oy: p.origin.y,
            nx: p.normal.x,
            ny: p.normal.y,
            turned: ArcFlat::new(p.turned_normal),
            pivot_gap: p.pivot_gap,
            offset: p.offset,
            neg_offset: -p.offset,
            slack: p.region.radius() * p.turn + CONFIG_SLACK,
            tx: p.along.x,
            ty: p.along.y,
            lo: p.along_range.0,
            hi: p.along_range.1,
            region: SupportFlat::new(p.region),
        }
    }

    /// Whether the sensed configuration lies in the domain.
    #[inline(always)]
    pub fn contains(&self, x: f64, y: f64, sin_phi: f64, cos_phi: f64) -> bool {
        let (s, c) = (sin_phi, cos_phi);
        let rvx = c * self.vx - s * self.vy;
        let rvy = s * self.vx + c * self.vy;
        let wx = x + rvx;
        let wy = y + rvy;
        let yx = wx - self.ox;
        let yy = wy - self.oy;
        // extrema over the edge turn of the gap n_psi . y + s_0
        let m_hi = self.turned.dot_and_max(yx, yy).1 + self.pivot_gap;
        let m_lo = -self.turned.dot_and_max(-yx, -yy).1 + self.pivot_gap;
        // the edge normal seen from the sensed part frame: R(phi)^T n
        let ux = c * self.nx + s * self.ny;
        let uy = -s * self.nx + c * self.ny;
        let h_plus = self.region.at(ux, uy) + self.slack;
        let h_minus = self.region.at(-ux, -uy) + self.slack;
        let band = (m_lo <= self.offset + h_minus) & (m_hi >= self.neg_offset - h_plus);
        // the contact point projected on the nominal edge direction lies in
        // the actual segment's projection
        let tax = c * self.tx + s * self.ty;
        let tay = -s * self.tx + c * self.ty;
        let t0 = self.tx * wx + self.ty * wy;
        let along = (t0 + self.region.at(tax, tay) + CONFIG_SLACK >= self.lo)
            & (t0 - self.region.at(-tax, -tay) - CONFIG_SLACK <= self.hi);
        band & along
    }
}

/// The domain of a part edge on an environment vertex, flattened: the
/// environment vertex seen from the sensed part frame within four
/// half-planes (along and across the edge).
#[derive(Clone, Copy, Debug, Default)]
pub struct EdgeVertexFlat {
    /// The environment vertex, nominal, mm.
    pub px: f64,
    pub py: f64,
    /// The test directions in the part frame.
    pub dirs: [[f64; 2]; 4],
    /// Their bounds.
    pub bounds: [f64; 4],
}

impl EdgeVertexFlat {
    /// Whether the sensed configuration lies in the domain.
    #[inline(always)]
    pub fn contains(&self, x: f64, y: f64, sin_phi: f64, cos_phi: f64) -> bool {
        let dx = self.px - x;
        let dy = self.py - y;
        let qx = cos_phi * dx + sin_phi * dy;
        let qy = -sin_phi * dx + cos_phi * dy;
        let mut ok = true;
        for (u, b) in self.dirs.iter().zip(&self.bounds) {
            ok &= u[0] * qx + u[1] * qy <= *b;
        }
        ok
    }
}

/// Samples per block of the batch test.
pub const LANES: usize = 8;

/// The configurations of a block of samples, one lane each:
/// `(x, y, sin phi, cos phi)`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Lanes {
    pub x: [f64; LANES],
    pub y: [f64; LANES],
    pub sin: [f64; LANES],
    pub cos: [f64; LANES],
}

/// Every basic contact's domain as flat tests, with the contact's bit
/// (its index in the estimator's table, below 64).
#[derive(Clone, Debug, Default)]
pub struct FlatDomains {
    pub vertex_edge: Vec<(u32, VertexEdgeFlat)>,
    pub edge_vertex: Vec<(u32, EdgeVertexFlat)>,
}

impl FlatDomains {
    /// The contacts (bits) whose domain holds one sample.
    #[inline]
    pub fn mask(&self, x: f64, y: f64, sin_phi: f64, cos_phi: f64) -> u64 {
        let mut m = 0u64;
        for (bit, d) in &self.vertex_edge {
            m |= u64::from(d.contains(x, y, sin_phi, cos_phi)) << bit;
        }
        for (bit, d) in &self.edge_vertex {
            m |= u64::from(d.contains(x, y, sin_phi, cos_phi)) << bit;
        }
        m
    }

    /// [`Self::mask`] of every lane; the loops over lanes have no branch.
    // the lanes index four arrays and the output in step: the loop shape
    // the vectorizer takes
    #[allow(clippy::needless_range_loop)]
    #[inline(always)]
    fn masks_lanes(&self, l: &Lanes, out: &mut [u64; LANES]) {
        *out = [0; LANES];
        for (bit, d) in &self.vertex_edge {
            for k in 0..LANES {
                out[k] |= u64::from(d.contains(l.x[k], l.y[k], l.sin[k], l.cos[k])) << bit;
            }
        }
        for (bit, d) in &self.edge_vertex {
            for k in 0..LANES {
                out[k] |= u64::from(d.contains(l.x[k], l.y[k], l.sin[k], l.cos[k])) << bit;
            }
        }
    }

    /// [`Self::masks_lanes`] compiled for AVX2 (4 lanes a register).
    ///
    /// # Safety
    /// The CPU must support AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn masks_lanes_avx2(&self, l: &Lanes, out: &mut [u64; LANES]) {
        self.masks_lanes(l, out)
    }

    /// The contacts (bits) whose domain holds each lane's sample: the same
    /// bits as [`Self::mask`] lane by lane (the same operations, in SIMD
    /// registers when the CPU has AVX2; no fused multiply-add is enabled,
    /// so no rounding differs).
    pub fn masks(&self, l: &Lanes, out: &mut [u64; LANES]) {
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") {
            // SAFETY: AVX2 was just detected on this CPU, the only
            // requirement of `masks_lanes_avx2`.
            unsafe { self.masks_lanes_avx2(l, out) };
            return;
        }
        self.masks_lanes(l, out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::ConfigDomain;
    use contact_model::Task;
    use proptest::prelude::*;

    /// The flat domains of block-corner and peg-in-hole (both contact
    /// kinds), built once.
    fn flats() -> &'static [FlatDomains] {
        static FLATS: std::sync::OnceLock<Vec<FlatDomains>> = std::sync::OnceLock::new();
        FLATS.get_or_init(|| {
            ["block-corner.toml", "peg-in-hole.toml"]
                .map(flat_of)
                .to_vec()
        })
    }

    fn flat_of(file: &str) -> FlatDomains {
        let path = format!("{}/../../data/tasks/{file}", env!("CARGO_MANIFEST_DIR"));
        let task = Task::from_toml_str(&std::fs::read_to_string(path).unwrap(), file).unwrap();
        let mut flat = FlatDomains::default();
        for (i, c) in task.states().basic_contacts().into_iter().enumerate() {
            ConfigDomain::new(&task, c).push_flat(i as u32, &mut flat);
        }
        flat
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 64, .. ProptestConfig::default() })]
        /// The lanes, compiled without AVX2 and with it where the CPU has
        /// it, give each sample's mask; both contact kinds (the peg's).
        #[test]
        fn every_lane_path_gives_the_one_sample_mask(
            pts in proptest::collection::vec((-80.0..80.0f64, -20.0..120.0f64, -0.3..0.3f64), LANES),
        ) {
            for flat in flats() {
                let mut l = Lanes::default();
                for (k, &(x, y, phi)) in pts.iter().enumerate() {
                    l.x[k] = x;
                    l.y[k] = y;
                    (l.sin[k], l.cos[k]) = phi.sin_cos();
                }
                let (mut scalar, mut any) = ([0; LANES], [0; LANES]);
                flat.masks_lanes(&l, &mut scalar);
                flat.masks(&l, &mut any);
                for k in 0..LANES {
                    let one = flat.mask(l.x[k], l.y[k], l.sin[k], l.cos[k]);
                    prop_assert_eq!(scalar[k], one);
                    prop_assert_eq!(any[k], one);
                }
            }
        }
    }
}
