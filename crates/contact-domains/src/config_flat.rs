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
//! branch, which the compiler turns into SIMD across samples. One sample
//! alone runs its vertex-on-edge domains four at a time the same way, a
//! domain per lane (their constants stored lane by lane). The two
//! supports at `u` and `-u` that every test takes share their work
//! (negation commutes with rounding: the same bits as two calls).
//!
//! For a vertex on an edge (see [`crate::config`] for the math), with
//! `(s, c) = (sin phi, cos phi)`, `w = p + R(phi) v`, `y = w - o`:
//! the band `min_psi n_psi . y - d - H- <= 0 <= max_psi n_psi . y + d + H+`
//! (`H+- = h_W(+-R(phi)^T n) + slack`) and the contact point's projection
//! `t . w +- h_W(+-R(phi)^T t)` within the segment's. For a part edge on an
//! environment vertex: `q = R(phi)^T (w_env - p)` within four half-planes.

use crate::config::CONFIG_SLACK;
use crate::regions::{Arc, SensedVertexRegion};
use contact_simd::Isa;
use nalgebra::Vector2;

/// `(arc_max(a, b), arc_max(-a, -b))`, sharing their work: the same bits
/// as two calls (negation commutes with rounding, and at `-u` the
/// derivatives change sign).
#[inline(always)]
fn arc_max_both(a: f64, b: f64, cos_b: f64, sin_b: f64) -> (f64, f64) {
    let d_lo = a * sin_b + b * cos_b;
    let d_hi = -a * sin_b + b * cos_b;
    let inner = (a * a + b * b).sqrt();
    let side = b.abs() * sin_b;
    let plus = if d_lo > 0.0 && d_hi < 0.0 {
        inner
    } else {
        a * cos_b + side
    };
    let minus = if d_lo < 0.0 && d_hi > 0.0 {
        inner
    } else {
        -a * cos_b + side
    };
    (plus, minus)
}

/// Four values, one from each of four items (a lane each).
fn gather<T>(items: &[T; 4], f: impl Fn(&T) -> f64) -> [f64; 4] {
    std::array::from_fn(|k| f(&items[k]))
}

/// An arc's constants: its vector, the vector's perpendicular, the bound's
/// cosine and sine.
#[derive(Clone, Copy, Debug, Default)]
struct ArcFlat<T = f64> {
    cx: T,
    cy: T,
    pcx: T,
    pcy: T,
    cos_b: T,
    sin_b: T,
}

impl ArcFlat<[f64; 4]> {
    /// Four arcs side by side.
    fn lanes(a: [&ArcFlat; 4]) -> Self {
        ArcFlat {
            cx: gather(&a, |a| a.cx),
            cy: gather(&a, |a| a.cy),
            pcx: gather(&a, |a| a.pcx),
            pcy: gather(&a, |a| a.pcy),
            cos_b: gather(&a, |a| a.cos_b),
            sin_b: gather(&a, |a| a.sin_b),
        }
    }
}

impl ArcFlat {
    /// `(u . c, max_dot(u), max_dot(-u))`.
    #[inline(always)]
    fn dot_and_max_both(&self, ux: f64, uy: f64) -> (f64, f64, f64) {
        let a = ux * self.cx + uy * self.cy;
        let b = ux * self.pcx + uy * self.pcy;
        let (plus, minus) = arc_max_both(a, b, self.cos_b, self.sin_b);
        (a, plus, minus)
    }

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
}

/// [`SensedVertexRegion::support`], flattened.
#[derive(Clone, Copy, Debug, Default)]
struct SupportFlat<T = f64> {
    arc: ArcFlat<T>,
    disc: T,
    hx: T,
    hy: T,
    box_turn_slack: T,
}

impl SupportFlat<[f64; 4]> {
    /// Four supports side by side.
    fn lanes(r: [&SupportFlat; 4]) -> Self {
        SupportFlat {
            arc: ArcFlat::lanes(r.map(|r| &r.arc)),
            disc: gather(&r, |r| r.disc),
            hx: gather(&r, |r| r.hx),
            hy: gather(&r, |r| r.hy),
            box_turn_slack: gather(&r, |r| r.box_turn_slack),
        }
    }
}

impl SupportFlat {
    /// `(at(u), at(-u))`: the same bits as two calls.
    #[inline(always)]
    fn at_both(&self, ux: f64, uy: f64) -> (f64, f64) {
        let n = (ux * ux + uy * uy).sqrt();
        let (a, plus, minus) = self.arc.dot_and_max_both(ux, uy);
        let disc = self.disc * n;
        let bx = self.hx * ux.abs() + self.hy * uy.abs();
        let turn = self.box_turn_slack * n;
        // at -u the dot is -a, and m - (-a) is m + a
        (plus - a + disc + bx + turn, minus + a + disc + bx + turn)
    }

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
}

/// The domain of a part vertex on an environment edge, flattened (or, with
/// `T = [f64; 4]`, four such domains side by side, a lane each).
#[derive(Clone, Copy, Debug, Default)]
pub struct VertexEdgeFlat<T = f64> {
    vx: T,
    vy: T,
    ox: T,
    oy: T,
    nx: T,
    ny: T,
    turned: ArcFlat<T>,
    pivot_gap: T,
    offset: T,
    neg_offset: T,
    /// `radius(W) psi_max + CONFIG_SLACK`.
    slack: T,
    tx: T,
    ty: T,
    lo: T,
    hi: T,
    region: SupportFlat<T>,
}

impl VertexEdgeFlat<[f64; 4]> {
    /// The domain of lane `k`.
    #[inline(always)]
    fn lane(&self, k: usize) -> VertexEdgeFlat {
        let a = |a: &ArcFlat<[f64; 4]>| ArcFlat {
            cx: a.cx[k],
            cy: a.cy[k],
            pcx: a.pcx[k],
            pcy: a.pcy[k],
            cos_b: a.cos_b[k],
            sin_b: a.sin_b[k],
        };
        let r = &self.region;
        VertexEdgeFlat {
            vx: self.vx[k],
            vy: self.vy[k],
            ox: self.ox[k],
            oy: self.oy[k],
            nx: self.nx[k],
            ny: self.ny[k],
            turned: a(&self.turned),
            pivot_gap: self.pivot_gap[k],
            offset: self.offset[k],
            neg_offset: self.neg_offset[k],
            slack: self.slack[k],
            tx: self.tx[k],
            ty: self.ty[k],
            lo: self.lo[k],
            hi: self.hi[k],
            region: SupportFlat {
                arc: a(&r.arc),
                disc: r.disc[k],
                hx: r.hx[k],
                hy: r.hy[k],
                box_turn_slack: r.box_turn_slack[k],
            },
        }
    }

    /// Four domains side by side.
    pub fn lanes(d: [&VertexEdgeFlat; 4]) -> Self {
        let g = |f: fn(&&VertexEdgeFlat) -> f64| gather(&d, f);
        VertexEdgeFlat {
            vx: g(|d| d.vx),
            vy: g(|d| d.vy),
            ox: g(|d| d.ox),
            oy: g(|d| d.oy),
            nx: g(|d| d.nx),
            ny: g(|d| d.ny),
            turned: ArcFlat::lanes(d.map(|d| &d.turned)),
            pivot_gap: g(|d| d.pivot_gap),
            offset: g(|d| d.offset),
            neg_offset: g(|d| d.neg_offset),
            slack: g(|d| d.slack),
            tx: g(|d| d.tx),
            ty: g(|d| d.ty),
            lo: g(|d| d.lo),
            hi: g(|d| d.hi),
            region: SupportFlat::lanes(d.map(|d| &d.region)),
        }
    }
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
        let (_, up, down) = self.turned.dot_and_max_both(yx, yy);
        let m_hi = up + self.pivot_gap;
        let m_lo = -down + self.pivot_gap;
        // the edge normal seen from the sensed part frame: R(phi)^T n
        let ux = c * self.nx + s * self.ny;
        let uy = -s * self.nx + c * self.ny;
        let (at_plus, at_minus) = self.region.at_both(ux, uy);
        let h_plus = at_plus + self.slack;
        let h_minus = at_minus + self.slack;
        let band = (m_lo <= self.offset + h_minus) & (m_hi >= self.neg_offset - h_plus);
        // the contact point projected on the nominal edge direction lies in
        // the actual segment's projection
        let tax = c * self.tx + s * self.ty;
        let tay = -s * self.tx + c * self.ty;
        let t0 = self.tx * wx + self.ty * wy;
        let (ahead, behind) = self.region.at_both(tax, tay);
        let along =
            (t0 + ahead + CONFIG_SLACK >= self.lo) & (t0 - behind - CONFIG_SLACK <= self.hi);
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

/// Four vertex-on-edge domains side by side, for one sample, and their
/// contacts' bits (as masks: lanes past the last domain repeat it, with
/// mask 0).
#[derive(Clone, Debug)]
pub struct VertexEdgeGroup {
    bits: [u64; 4],
    domains: VertexEdgeFlat<[f64; 4]>,
}

/// Every basic contact's domain as flat tests, with the contact's bit
/// (its index in the estimator's table, below 64).
#[derive(Clone, Debug, Default)]
pub struct FlatDomains {
    vertex_edge: Vec<(u32, VertexEdgeFlat)>,
    edge_vertex: Vec<(u32, EdgeVertexFlat)>,
    /// `vertex_edge` four by four, for one sample at a time.
    groups: Vec<VertexEdgeGroup>,
}

impl FlatDomains {
    /// Add a vertex-on-edge domain under contact bit `bit`.
    pub fn push_vertex_edge(&mut self, bit: u32, d: VertexEdgeFlat) {
        self.vertex_edge.push((bit, d));
        self.groups = self
            .vertex_edge
            .chunks(4)
            .map(|c| {
                let at = |k: usize| &c[k.min(c.len() - 1)];
                VertexEdgeGroup {
                    bits: std::array::from_fn(|k| u64::from(k < c.len()) << at(k).0),
                    domains: VertexEdgeFlat::lanes(std::array::from_fn(|k| &at(k).1)),
                }
            })
            .collect();
    }

    /// Add an edge-on-vertex domain under contact bit `bit`.
    pub fn push_edge_vertex(&mut self, bit: u32, d: EdgeVertexFlat) {
        self.edge_vertex.push((bit, d));
    }

    /// The contacts (bits) whose domain holds one sample: the vertex-on-edge
    /// domains four at a time (one per lane, in AVX2 where `isa` has it),
    /// the same bits as each alone.
    #[inline]
    pub fn mask(&self, isa: Isa, x: f64, y: f64, sin_phi: f64, cos_phi: f64) -> u64 {
        #[cfg(target_arch = "x86_64")]
        if isa.has_avx2() {
            // SAFETY: the CPU runs AVX2, the only requirement of
            // `mask_groups_avx2`: an `Isa` that has AVX2 exists only where
            // it does (`contact_simd`'s contract).
            return unsafe { self.mask_groups_avx2(x, y, sin_phi, cos_phi) };
        }
        self.mask_groups(x, y, sin_phi, cos_phi)
    }

    /// [`Self::mask_groups`] compiled for AVX2.
    ///
    /// # Safety
    /// The CPU must support AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn mask_groups_avx2(&self, x: f64, y: f64, sin_phi: f64, cos_phi: f64) -> u64 {
        self.mask_groups(x, y, sin_phi, cos_phi)
    }

    #[inline(always)]
    fn mask_groups(&self, x: f64, y: f64, sin_phi: f64, cos_phi: f64) -> u64 {
        let mut m = 0u64;
        for g in &self.groups {
            // a loop over the lanes, each lane's domain read from the
            // group's arrays: the shape the vectorizer takes
            let mut hit = [false; 4];
            for (k, h) in hit.iter_mut().enumerate() {
                *h = g.domains.lane(k).contains(x, y, sin_phi, cos_phi);
            }
            for (&h, &bit) in hit.iter().zip(&g.bits) {
                m |= u64::from(h) * bit;
            }
        }
        for (bit, d) in &self.edge_vertex {
            m |= u64::from(d.contains(x, y, sin_phi, cos_phi)) << bit;
        }
        m
    }

    /// [`Self::mask`] one domain at a time (the reference).
    pub fn mask_each(&self, x: f64, y: f64, sin_phi: f64, cos_phi: f64) -> u64 {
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
    /// registers when `isa` has AVX2; no fused multiply-add is enabled, so
    /// no rounding differs).
    pub fn masks(&self, isa: Isa, l: &Lanes, out: &mut [u64; LANES]) {
        #[cfg(target_arch = "x86_64")]
        if isa.has_avx2() {
            // SAFETY: the CPU runs AVX2, the only requirement of
            // `masks_lanes_avx2`: an `Isa` that has AVX2 exists only where
            // it does (`contact_simd`'s contract).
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

    /// `max_{|s| <= b} u . R(s) c` from `a = u . c`, `b = u . perp(c)`,
    /// one side alone (the reference of the shared forms).
    fn arc_max(a: f64, b: f64, cos_b: f64, sin_b: f64) -> f64 {
        let d_lo = a * sin_b + b * cos_b;
        let d_hi = -a * sin_b + b * cos_b;
        let inner = (a * a + b * b).sqrt();
        let end = a * cos_b + b.abs() * sin_b;
        if d_lo > 0.0 && d_hi < 0.0 { inner } else { end }
    }

    /// [`SupportFlat::at_both`]'s first half alone.
    fn support_at(r: &SupportFlat, ux: f64, uy: f64) -> f64 {
        let n = (ux * ux + uy * uy).sqrt();
        let a = ux * r.arc.cx + uy * r.arc.cy;
        let b = ux * r.arc.pcx + uy * r.arc.pcy;
        let m = arc_max(a, b, r.arc.cos_b, r.arc.sin_b);
        m - a + r.disc * n + (r.hx * ux.abs() + r.hy * uy.abs()) + r.box_turn_slack * n
    }

    proptest! {
        /// Both supports at once are the bits of two calls, and both arc
        /// maxima those of [`Arc::max_dot`].
        #[test]
        fn both_supports_are_the_bits_of_two_calls(
            cx in -80.0..80.0f64, cy in -80.0..80.0f64, ua in 0.0..6.3f64, m in 0.0..40.0f64, b in 0.0..0.3f64,
        ) {
            let c = Vector2::new(cx, cy);
            let r = SupportFlat::new(&SensedVertexRegion::new(c, 0.1, b, Vector2::new(0.3, 0.3), 0.002));
            let (ux, uy) = (m * ua.cos(), m * ua.sin());
            let (plus, minus) = r.at_both(ux, uy);
            prop_assert_eq!(plus.to_bits(), support_at(&r, ux, uy).to_bits());
            prop_assert_eq!(minus.to_bits(), support_at(&r, -ux, -uy).to_bits());
            let arc = Arc::new(c, b);
            let (_, up, down) = ArcFlat::new(&arc).dot_and_max_both(ux, uy);
            prop_assert_eq!(up.to_bits(), arc.max_dot(&Vector2::new(ux, uy)).to_bits());
            prop_assert_eq!(down.to_bits(), arc.max_dot(&Vector2::new(-ux, -uy)).to_bits());
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 64, .. ProptestConfig::default() })]
        /// The lanes, on every instruction set the CPU has, give each
        /// sample's mask; both contact kinds (the peg's).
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
                let mut scalar = [0; LANES];
                flat.masks_lanes(&l, &mut scalar);
                for isa in Isa::available() {
                    let mut any = [0; LANES];
                    flat.masks(isa, &l, &mut any);
                    for k in 0..LANES {
                        let one = flat.mask_each(l.x[k], l.y[k], l.sin[k], l.cos[k]);
                        prop_assert_eq!(scalar[k], one);
                        prop_assert_eq!(any[k], one, "{:?}", isa);
                        // one sample, four domains a lane each
                        prop_assert_eq!(flat.mask(isa, l.x[k], l.y[k], l.sin[k], l.cos[k]), one);
                        prop_assert_eq!(flat.mask_groups(l.x[k], l.y[k], l.sin[k], l.cos[k]), one);
                    }
                }
            }
        }
    }
}
