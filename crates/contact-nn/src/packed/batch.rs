//! The batch pass: many samples through the net together, one SIMD lane
//! per sample ([`Vector`]: eight lanes with AVX-512, four with AVX2 or
//! the portable vector), the same bits as [`PackedMlp::logits`] sample by
//! sample.
//!
//! The inputs come as columns (input `i` of rows `r0, r0 + 1, ...` side by
//! side), so that one load gives an input of a whole group of lanes; an
//! affine map `u = gain (x - lo) - one` per input (the input scaling,
//! [`crate::scaling::Scaling`]) is applied as they are loaded. Per group
//! of lanes the pass computes
//!
//! ```text
//! h_j = tanh(b1_j + w1_j0 u_0 + ... + w1_j(n_in-1) u_(n_in-1))   (in this order)
//! z_k = b2_k + w2_k0 h_0 + ... + w2_k(nh-1) h_(nh-1)              (in this order)
//! ```
//!
//! and, where the one-sample pass adds its zero-padded hidden lanes
//! (`nh` not a multiple of [`LANES_H`]), their term to every `z_k`:
//! `0 tanh(0 + 0 u_0 + ...)`, which is `+0` (it only turns a `-0` into
//! `+0`) or, when an input is infinite or NaN, NaN; no fused
//! multiply-add. Those are the sums
//! of the one-sample pass, term by term, so the bits are its bits. The
//! decision is the first largest `z_k` with NaN never winning, kept lane
//! by lane as the scalar loop keeps it.
//!
//! Cost per sample (6-15-9 net): 225 multiplications and 225 additions,
//! 15 `tanh` of about 35 operations (one division), 9 compare-and-selects:
//! about 1000 vector operations per group of lanes, which the AVX-512
//! processor issues two a cycle.

use super::{LANES_H, PackedMlp};
#[cfg(target_arch = "x86_64")]
use crate::simd::{Avx2, Avx512};
use crate::simd::{Isa, IsaKind, Portable, Vector};
use crate::tanh::tanh_v;

/// Most inputs of the batch pass (wider nets go sample by sample).
pub const MAX_IN: usize = 16;
/// Most hidden neurons the pass keeps at once; wider nets go through it
/// in slices of this many (the output sums continue in order).
const BATCH_H: usize = 64;
/// Most outputs of the batch pass (it keeps them all on the stack, a
/// vector each). Wider nets go sample by sample, through the one-sample
/// pass, which keeps none and is the faster there: a 12-30-206 net's
/// batch pass took 2.44 us a sample, the one-sample pass 2.03 us, side by
/// side at load 9 (`cargo bench --profile ci -p contact-nn --bench wide`,
/// 2026-12-24); at 64 outputs and below the batch pass is the one
/// measured faster (`benches/estimate.rs`).
pub const BATCH_MAX_OUT: usize = 64;
/// Rows per block of columns; a multiple of every vector's lanes.
pub const BLOCK_ROWS: usize = 256;

/// The affine map of each input, `u_i = gain_i (x_i - lo_i) - one_i`;
/// [`InputMap::IDENTITY`] changes no bit (`x - 0 = x`, also for `-0`;
/// `1 x = x`).
#[derive(Clone, Copy, Debug)]
pub struct InputMap<'a> {
    /// `lo_i`, one per input.
    pub lo: &'a [f64],
    /// `gain_i`.
    pub gain: &'a [f64],
    /// `one_i`.
    pub one: &'a [f64],
}

const ZEROS: [f64; MAX_IN] = [0.0; MAX_IN];
const ONES: [f64; MAX_IN] = [1.0; MAX_IN];

impl InputMap<'static> {
    /// `u = x`.
    pub const IDENTITY: InputMap<'static> = InputMap {
        lo: &ZEROS,
        gain: &ONES,
        one: &ZEROS,
    };
}

/// Where a group's logits go.
pub(crate) trait Sink {
    /// The logits `z[k]` of rows `r0..r0 + nl` (lanes past `nl` are
    /// padding).
    fn put<V: Vector>(&mut self, r0: usize, nl: usize, z: &[V]);
}

/// The decision of each row.
pub(crate) struct Decisions<'a>(pub &'a mut [usize]);

impl Sink for Decisions<'_> {
    #[inline(always)]
    fn put<V: Vector>(&mut self, r0: usize, nl: usize, z: &[V]) {
        let mut best = V::splat(0.0);
        let mut best_v = V::splat(f64::NEG_INFINITY);
        for (k, &zk) in z.iter().enumerate() {
            let m = zk.gt(best_v);
            best_v = V::select(m, zk, best_v);
            best = V::select(m, V::splat(k as f64), best);
        }
        let mut idx = [0.0; 8];
        best.store(&mut idx);
        for (o, &k) in self.0[r0..r0 + nl].iter_mut().zip(&idx) {
            // an index below BATCH_MAX_OUT, exact in f64
            *o = k as usize;
        }
    }
}

/// The logits of each row, `n_out` per row one row after the other.
pub(crate) struct Logits<'a>(pub &'a mut [f64]);

impl Sink for Logits<'_> {
    #[inline(always)]
    fn put<V: Vector>(&mut self, r0: usize, nl: usize, z: &[V]) {
        let n_out = z.len();
        let mut lanes = [0.0; 8];
        for (k, zk) in z.iter().enumerate() {
            zk.store(&mut lanes);
            for (l, &v) in lanes[..nl].iter().enumerate() {
                self.0[(r0 + l) * n_out + k] = v;
            }
        }
    }
}

/// The pass over `rows` rows of `cols` (`n_in` columns of `ld` values;
/// `ld` at least `rows` rounded up to a multiple of 8, the padding values
/// finite or not, they only reach padding lanes) on `isa`: the net's own
/// ([`PackedMlp::isa`]), or any of [`Isa::available`] in the tests.
///
/// # Panics
/// If the net has more than [`MAX_IN`] inputs or [`BATCH_MAX_OUT`]
/// outputs, or `cols` or `map` are too short (programming errors).
pub(crate) fn run<S: Sink>(
    isa: Isa,
    net: &PackedMlp,
    cols: &[f64],
    ld: usize,
    rows: usize,
    map: InputMap<'_>,
    sink: &mut S,
) {
    let n_in = net.shape.n_in;
    assert!(
        n_in <= MAX_IN,
        "the batch pass takes at most {MAX_IN} inputs"
    );
    assert!(
        net.shape.n_out <= BATCH_MAX_OUT,
        "the batch pass takes at most {BATCH_MAX_OUT} outputs"
    );
    assert!(
        ld.is_multiple_of(8) && ld >= rows && cols.len() >= n_in * ld,
        "column block too short"
    );
    assert!(map.lo.len() >= n_in && map.gain.len() >= n_in && map.one.len() >= n_in);
    match isa.kind() {
        IsaKind::Baseline => pass::<Portable, S>(net, cols, ld, rows, map, sink),
        // SAFETY: an `Isa` of kind AVX2 exists only where the processor
        // runs AVX2 (`contact_simd`'s contract).
        #[cfg(target_arch = "x86_64")]
        IsaKind::Avx2 => unsafe { pass_avx2(net, cols, ld, rows, map, sink) },
        // SAFETY: as above, for AVX-512F.
        #[cfg(target_arch = "x86_64")]
        IsaKind::Avx512 => unsafe { pass_avx512(net, cols, ld, rows, map, sink) },
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn pass_avx2<S: Sink>(
    net: &PackedMlp,
    cols: &[f64],
    ld: usize,
    rows: usize,
    map: InputMap<'_>,
    sink: &mut S,
) {
    pass::<Avx2, S>(net, cols, ld, rows, map, sink);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn pass_avx512<S: Sink>(
    net: &PackedMlp,
    cols: &[f64],
    ld: usize,
    rows: usize,
    map: InputMap<'_>,
    sink: &mut S,
) {
    pass::<Avx512, S>(net, cols, ld, rows, map, sink);
}

/// The pass, groups of `V::LANES` rows (see the module docs); compiled
/// for six inputs (the sensed sample's) and for any number.
#[inline(always)]
fn pass<V: Vector, S: Sink>(
    net: &PackedMlp,
    cols: &[f64],
    ld: usize,
    rows: usize,
    map: InputMap<'_>,
    sink: &mut S,
) {
    match net.shape.n_in {
        6 => pass_n::<V, S, 6>(net, cols, ld, rows, map, sink),
        _ => pass_n::<V, S, 0>(net, cols, ld, rows, map, sink),
    }
}

/// Outputs whose sums one pass over the hidden outputs advances.
const TILE_O: usize = 4;

/// [`pass`] for `NI` inputs (0: the net's count, known at run time only).
#[inline(always)]
fn pass_n<V: Vector, S: Sink, const NI: usize>(
    net: &PackedMlp,
    cols: &[f64],
    ld: usize,
    rows: usize,
    map: InputMap<'_>,
    sink: &mut S,
) {
    let s = net.shape;
    let n_in = if NI == 0 { s.n_in } else { NI };
    let (nh, n_out) = (s.n_hidden, s.n_out);
    let p = &net.plain;
    let (w1, rest) = p.split_at(s.b1_at());
    let (b1, rest) = rest.split_at(nh);
    let (w2, b2) = rest.split_at(nh * n_out);
    let (lo, gain, one) = (&map.lo[..n_in], &map.gain[..n_in], &map.one[..n_in]);
    let padded = nh % LANES_H != 0;
    let zero = V::splat(0.0);
    let mut u = [zero; MAX_IN];
    let mut h = [zero; BATCH_H];
    let mut z = [zero; BATCH_MAX_OUT];
    let mut r0 = 0;
    while r0 < rows {
        let u = &mut u[..n_in];
        for (i, ui) in u.iter_mut().enumerate() {
            let x = V::load(&cols[i * ld + r0..]);
            *ui = V::splat(gain[i])
                .mul(x.sub(V::splat(lo[i])))
                .sub(V::splat(one[i]));
        }
        let u = &u[..n_in];
        let z = &mut z[..n_out];
        for (zk, &b) in z.iter_mut().zip(b2) {
            *zk = V::splat(b);
        }
        let mut j0 = 0;
        while j0 < nh {
            let jn = BATCH_H.min(nh - j0);
            let h = &mut h[..jn];
            let w1 = &w1[j0 * n_in..(j0 + jn) * n_in];
            for ((hj, wj), &b) in h.iter_mut().zip(w1.chunks_exact(n_in)).zip(&b1[j0..]) {
                let mut a = V::splat(b);
                for (&w, &ui) in wj[..n_in].iter().zip(u) {
                    a = a.add(V::splat(w).mul(ui));
                }
                *hj = tanh_v(a);
            }
            let h = &h[..];
            let mut k = 0;
            while k + TILE_O <= n_out {
                let w: [&[f64]; TILE_O] =
                    std::array::from_fn(|q| &w2[(k + q) * nh + j0..(k + q) * nh + j0 + jn]);
                let mut a: [V; TILE_O] = std::array::from_fn(|q| z[k + q]);
                for (j, &hj) in h.iter().enumerate() {
                    for q in 0..TILE_O {
                        a[q] = a[q].add(V::splat(w[q][j]).mul(hj));
                    }
                }
                z[k..k + TILE_O].copy_from_slice(&a);
                k += TILE_O;
            }
            for (q, zk) in z[k..].iter_mut().enumerate() {
                let wk = &w2[(k + q) * nh + j0..(k + q) * nh + j0 + jn];
                let mut a = *zk;
                for (&w, &hj) in wk.iter().zip(h) {
                    a = a.add(V::splat(w).mul(hj));
                }
                *zk = a;
            }
            j0 += jn;
        }
        if padded {
            // the padded lanes' term: 0 tanh(0 + 0 u_0 + ...), which is
            // +0, or NaN where an input is infinite or NaN
            let mut pad = zero;
            for &ui in u {
                pad = pad.add(zero.mul(ui));
            }
            for zk in z.iter_mut() {
                *zk = zk.add(pad);
            }
        }
        let nl = V::LANES.min(rows - r0);
        sink.put(r0, nl, z);
        r0 += V::LANES;
    }
}

impl PackedMlp {
    /// The logits of many input vectors: `x` holds `rows` vectors of
    /// `n_in` one after the other, `out` receives `n_out` logits per row
    /// (the same layout). The same bits as [`PackedMlp::logits`] row by
    /// row; several rows go through the net together, one SIMD lane each
    /// (AVX-512 or AVX2 where the processor has it; see the module docs).
    /// Nets of more than [`MAX_IN`] inputs or [`BATCH_MAX_OUT`] outputs go
    /// row by row. Allocation-free.
    ///
    /// # Panics
    /// If `x.len()` is not a multiple of `n_in` or `out.len()` is not
    /// `n_out` per row (a programming error).
    pub fn logits_batch(&self, x: &[f64], out: &mut [f64]) {
        let (n_in, n_out) = (self.shape.n_in, self.shape.n_out);
        assert!(
            x.len().is_multiple_of(n_in) && out.len() == x.len() / n_in * n_out,
            "batch input/output length mismatch"
        );
        if n_in > MAX_IN || n_out > BATCH_MAX_OUT {
            for (xr, o) in x.chunks_exact(n_in).zip(out.chunks_exact_mut(n_out)) {
                self.logits(xr, o);
            }
            return;
        }
        self.by_blocks(x, |cols, r0, rows| {
            let out = &mut out[r0 * n_out..(r0 + rows) * n_out];
            run(
                self.isa,
                self,
                cols,
                BLOCK_ROWS,
                rows,
                InputMap::IDENTITY,
                &mut Logits(out),
            );
        });
    }

    /// The competitive layer's decision (index of the first largest
    /// output; NaN never wins) for many input vectors, `x` as in
    /// [`PackedMlp::logits_batch`], one index per row into `out`: the same
    /// as [`PackedMlp::argmax`] row by row. Allocation-free.
    ///
    /// # Panics
    /// If `x.len()` is not `n_in` per entry of `out` (a programming error).
    pub fn argmax_batch(&self, x: &[f64], out: &mut [usize]) {
        let n_in = self.shape.n_in;
        assert!(
            x.len() == out.len() * n_in,
            "batch input/output length mismatch"
        );
        if n_in > MAX_IN || self.shape.n_out > BATCH_MAX_OUT {
            for (xr, o) in x.chunks_exact(n_in).zip(out.iter_mut()) {
                *o = self.argmax(xr);
            }
            return;
        }
        self.by_blocks(x, |cols, r0, rows| {
            let out = &mut out[r0..r0 + rows];
            run(
                self.isa,
                self,
                cols,
                BLOCK_ROWS,
                rows,
                InputMap::IDENTITY,
                &mut Decisions(out),
            );
        });
    }

    /// The rows of `x` (row-major, `n_in <= MAX_IN` per row) as blocks of
    /// columns of [`BLOCK_ROWS`] values (padding zero), handed to
    /// `f(columns, first row, rows)`.
    fn by_blocks(&self, x: &[f64], mut f: impl FnMut(&[f64], usize, usize)) {
        let n_in = self.shape.n_in;
        let mut cols = [0.0f64; MAX_IN * BLOCK_ROWS];
        for (b, block) in x.chunks(n_in * BLOCK_ROWS).enumerate() {
            let rows = block.len() / n_in;
            for (r, xr) in block.chunks_exact(n_in).enumerate() {
                for (i, &v) in xr.iter().enumerate() {
                    cols[i * BLOCK_ROWS + r] = v;
                }
            }
            for i in 0..n_in {
                cols[i * BLOCK_ROWS + rows..(i + 1) * BLOCK_ROWS].fill(0.0);
            }
            f(&cols, b * BLOCK_ROWS, rows);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::packed::tests::random_net;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A random input: mostly in [-1.5, 1.5], sometimes a special value.
    fn value(rng: &mut ChaCha8Rng, specials: bool) -> f64 {
        if specials && rng.random::<f64>() < 0.05 {
            let s = [
                0.0,
                -0.0,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::NAN,
                1e300,
                -1e300,
                1e-310,
                40.0,
            ];
            s[rng.random_range(0..s.len())]
        } else {
            3.0 * rng.random::<f64>() - 1.5
        }
    }

    /// Equal bits, or both NaN (NaN payloads are not specified by the
    /// language, so no code promises them).
    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    /// The batch pass gives the same bits as the one-sample pass, row by
    /// row, through the public calls and on every instruction set the
    /// processor has, for batches that do and do not fill the last group
    /// of lanes or block of rows, hidden layers with and without padding
    /// and wider than the pass's slice, inputs wider than the pass takes,
    /// and special inputs (zeros of both signs, infinities, NaN, huge and
    /// subnormal values).
    #[test]
    fn batch_logits_and_decisions_are_those_of_one_sample_at_a_time() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for (n_in, n_hidden, n_out) in [
            (6, 15, 9),
            (6, 16, 4),
            (3, 70, 13),
            (1, 1, 1),
            (6, 3, 32),
            (20, 5, 3),
            (16, 17, 5),
            (6, 64, 64),
            (12, 30, 206),
            (12, 30, 300),
        ] {
            let net = random_net(n_in, n_hidden, n_out, &mut rng);
            let packed = PackedMlp::new(&net).unwrap();
            for (rows, specials) in [
                (0, false),
                (1, false),
                (3, true),
                (4, false),
                (5, false),
                (7, true),
                (8, false),
                (9, true),
                (37, false),
                (300, true),
                (513, false),
            ] {
                let x: Vec<f64> = (0..rows * n_in)
                    .map(|_| value(&mut rng, specials))
                    .collect();
                let mut want = vec![0.0; rows * n_out];
                let mut want_idx = vec![0; rows];
                for r in 0..rows {
                    let xr = &x[r * n_in..(r + 1) * n_in];
                    packed.logits(xr, &mut want[r * n_out..(r + 1) * n_out]);
                    want_idx[r] = packed.argmax(xr);
                }
                let what = format!("{n_in}-{n_hidden}-{n_out}, {rows} rows");
                let check = |got: &[f64], how: &str| {
                    for (q, (&g, &w)) in got.iter().zip(&want).enumerate() {
                        assert!(same(g, w), "{what} {how}: value {q}: {g:e} vs {w:e}");
                    }
                };
                let mut got = vec![0.0; rows * n_out];
                packed.logits_batch(&x, &mut got);
                check(&got, "logits_batch");
                let mut idx = vec![usize::MAX; rows];
                packed.argmax_batch(&x, &mut idx);
                assert_eq!(idx, want_idx, "{what}");
                if n_in > MAX_IN || n_out > BATCH_MAX_OUT {
                    continue;
                }
                // every compiled variant, not only the one dispatched to
                for isa in Isa::available() {
                    let mut got = vec![f64::NAN; rows * n_out];
                    let mut idx = vec![usize::MAX; rows];
                    packed.by_blocks(&x, |cols, r0, n| {
                        let m = InputMap::IDENTITY;
                        let o = &mut got[r0 * n_out..(r0 + n) * n_out];
                        run(isa, &packed, cols, BLOCK_ROWS, n, m, &mut Logits(o));
                        let o = &mut idx[r0..r0 + n];
                        run(isa, &packed, cols, BLOCK_ROWS, n, m, &mut Decisions(o));
                    });
                    check(&got, &format!("{isa:?}"));
                    assert_eq!(idx, want_idx, "{what} {isa:?}");
                }
            }
        }
    }

    /// The input map applied by the pass is the scaling's formula, to the
    /// bit: the pass on raw columns with a map gives the one-sample pass
    /// on inputs mapped beforehand.
    #[test]
    fn the_input_map_is_applied_as_the_scaling_formula() {
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let net = random_net(6, 15, 9, &mut rng);
        let packed = PackedMlp::new(&net).unwrap();
        let lo: Vec<f64> = (0..6).map(|_| 10.0 * rng.random::<f64>() - 5.0).collect();
        let gain: Vec<f64> = (0..6)
            .map(|i| if i == 4 { 0.0 } else { rng.random() })
            .collect();
        let one: Vec<f64> = gain
            .iter()
            .map(|&g| if g == 0.0 { 0.0 } else { 1.0 })
            .collect();
        let map = InputMap {
            lo: &lo,
            gain: &gain,
            one: &one,
        };
        let rows = 45;
        let raw: Vec<f64> = (0..rows * 6)
            .map(|_| 20.0 * rng.random::<f64>() - 10.0)
            .collect();
        let mut cols = vec![0.0; 6 * BLOCK_ROWS];
        for r in 0..rows {
            for i in 0..6 {
                cols[i * BLOCK_ROWS + r] = raw[r * 6 + i];
            }
        }
        for isa in Isa::available() {
            let mut got = vec![0.0; rows * 9];
            run(
                isa,
                &packed,
                &cols,
                BLOCK_ROWS,
                rows,
                map,
                &mut Logits(&mut got),
            );
            let mut idx = vec![0; rows];
            run(
                isa,
                &packed,
                &cols,
                BLOCK_ROWS,
                rows,
                map,
                &mut Decisions(&mut idx),
            );
            for r in 0..rows {
                let u: Vec<f64> = (0..6)
                    .map(|i| gain[i] * (raw[r * 6 + i] - lo[i]) - one[i])
                    .collect();
                let mut want = [0.0; 9];
                packed.logits(&u, &mut want);
                for k in 0..9 {
                    assert_eq!(got[r * 9 + k].to_bits(), want[k].to_bits(), "{isa:?}");
                }
                assert_eq!(idx[r], packed.argmax(&u));
            }
        }
    }
}
