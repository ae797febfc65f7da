//! Placing the part on a contact set: the pose nearest a start that
//! zeroes every contact's gap, by Gauss-Newton steps of least norm.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3, Vector6};

/// `pose` moved by `delta`: a turn by the rotation vector `delta[3..]`
/// (world frame, rad) about the posed point `centre`, then a translation by
/// `delta[..3]` (world frame, mm): with `T` the turn, the part point `x`
/// goes from `R x + t` to `T (R x + t - c) + c + s`.
pub fn moved(pose: &Isometry3<f64>, delta: &Vector6<f64>, centre: &Point3<f64>) -> Isometry3<f64> {
    let turn = UnitQuaternion::from_scaled_axis(Vector3::new(delta[3], delta[4], delta[5]));
    let shift = Vector3::new(delta[0], delta[1], delta[2]);
    let t = turn * (pose.translation.vector - centre.coords) + centre.coords + shift;
    Isometry3::from_parts(Translation3::from(t), turn * pose.rotation)
}

/// A step this short (mm, a turn as its arc at the radius) with gaps left
/// above the tolerance: the gaps' least-squares point, where they cannot
/// all close.
const STALL: f64 = 1e-10;
/// Largest step of one iteration: mm, rad.
const MAX_STEP: (f64, f64) = (2.0, 0.02);
/// Singular values of the weighed Jacobian at most this are taken as zero
/// (its entries are mm per mm, about 1).
const SINGULAR: f64 = 1e-9;
/// Smallest pivot of the Gram matrix's Cholesky factorization, as a
/// fraction of its largest diagonal entry, for the normal-equation path
/// of [`least_norm`] (the rows' singular values within a factor 1e4 of
/// each other, so the squared condition costs at most 8 of 16 digits).
const PIVOT: f64 = 1e-8;
/// Rows [`least_norm`] keeps on the stack.
const STACK_ROWS: usize = 16;

/// One contact's row of a placement: its gap (mm) and the gap's gradient
/// along a small rigid motion turning about the posed centre
/// (`[dg/ds; dg/dw]`, [`crate::gap`]'s module docs).
pub type Row = (f64, Vector6<f64>);

/// The pose near `start` where `rows` (per contact, its gap, mm, and
/// gradient, for the pose and the posed `centre` given, written into the
/// buffer after clearing it) are zero within `tol` mm, turning about the
/// part-frame point `centre`; `None` when 40 steps do not get there or
/// `rows` gives `None`.
///
/// Each step is Gauss-Newton's of least norm, `d = -J^+ r`, with `r` the
/// gaps and `J` their gradients, a turn weighed as the arc it moves a
/// point at `radius` mm from the centre (the part's size), so that the
/// step moves the part as little as it can, neither preferring a turn nor
/// a shift; the step is scaled down to at most [`MAX_STEP`]. A step
/// shorter than [`STALL`] while gaps stay open ends the search: the gaps'
/// least-squares point, where they cannot all close (the next steps would
/// not move the part either). `J` may be
/// rank deficient (a flush face's four contacts fix three coordinates):
/// the pseudo-inverse drops singular values up to [`SINGULAR`].
pub fn project(
    start: &Isometry3<f64>,
    centre: &Point3<f64>,
    radius: f64,
    tol: f64,
    rows: impl FnMut(&Isometry3<f64>, &Point3<f64>, &mut Vec<Row>) -> Option<()>,
) -> Option<Isometry3<f64>> {
    project_with(start, centre, radius, tol, false, rows)
}

/// [`project`]; with `independent`, `None` as soon as the rows are
/// dependent (`J`'s rank below their number): gaps that generic geometry
/// cannot all close (in a deviated scene, four vertices of a part face
/// on one plane: their rows have rank three, the vertices are no longer
/// coplanar), which [`project`] would chase for up to 40 steps.
pub fn project_with(
    start: &Isometry3<f64>,
    centre: &Point3<f64>,
    radius: f64,
    tol: f64,
    independent: bool,
    rows: impl FnMut(&Isometry3<f64>, &Point3<f64>, &mut Vec<Row>) -> Option<()>,
) -> Option<Isometry3<f64>> {
    project_why(start, centre, radius, tol, independent, rows).ok()
}

/// Why [`project_with`] found no pose.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Unprojected {
    /// `rows` gave `None` (a gap undefined: parallel edges).
    Undefined,
    /// The rows were dependent (with `independent` only).
    Dependent,
    /// A step shorter than [`STALL`] with gaps open: they cannot all close.
    Stalled,
    /// 40 steps did not close the gaps.
    Steps,
}

/// [`project_with`], saying why it failed.
pub fn project_why(
    start: &Isometry3<f64>,
    centre: &Point3<f64>,
    radius: f64,
    tol: f64,
    independent: bool,
    mut rows: impl FnMut(&Isometry3<f64>, &Point3<f64>, &mut Vec<Row>) -> Option<()>,
) -> Result<Isometry3<f64>, Unprojected> {
    let mut pose = *start;
    let mut buf: Vec<Row> = Vec::with_capacity(8);
    let weigh = Vector6::new(1.0, 1.0, 1.0, 1.0 / radius, 1.0 / radius, 1.0 / radius);
    for _ in 0..40 {
        let c = pose * centre;
        buf.clear();
        rows(&pose, &c, &mut buf).ok_or(Unprojected::Undefined)?;
        if buf.iter().all(|(g, _)| g.abs() <= tol) {
            return Ok(pose);
        }
        let (step, rank) = least_norm(&buf, &weigh);
        if independent && rank < buf.len() {
            return Err(Unprojected::Dependent);
        }
        let mut d = step.component_mul(&weigh);
        if step.norm() <= STALL {
            return Err(Unprojected::Stalled);
        }
        let (t, w) = (d.fixed_rows::<3>(0).norm(), d.fixed_rows::<3>(3).norm());
        let scale = (MAX_STEP.0 / t.max(1e-300))
            .min(MAX_STEP.1 / w.max(1e-300))
            .min(1.0);
        d *= scale;
        pose = moved(&pose, &d, &c);
    }
    Err(Unprojected::Steps)
}

/// `-J^+ r` for the rows `(r_i, J_i)`, `J`'s columns multiplied by
/// `weigh`: from the normal equations of the rows when they are well
/// independent ([`least_norm_cholesky`]), more than six by SVD
/// ([`least_norm_svd`]), otherwise by one-sided Jacobi (Hestenes) on
/// `J^T`, on the stack for up to [`STACK_ROWS`] rows:
///
/// Plane rotations `V` (`k x k`, orthogonal) applied to the columns of
/// `J^T` (6 x k) until they are mutually orthogonal give
/// `W = J^T V = U S`, the columns `w_i = s_i u_i`; so `J = V S U^T` and
/// `J^+ = U S^+ V^T`, and with `r' = V^T r` (the same rotations applied to
/// `r`), `-J^+ r = -sum_i r'_i w_i / s_i^2` over the `s_i` above
/// [`SINGULAR`]: the pseudo-inverse of the SVD, without forming it.
/// With the step, `J`'s rank (the singular values kept).
fn least_norm(rows: &[Row], weigh: &Vector6<f64>) -> (Vector6<f64>, usize) {
    if rows.len() > 6 {
        return least_norm_svd(rows, weigh);
    }
    match least_norm_cholesky(rows, weigh) {
        Some(d) => (d, rows.len()),
        None => least_norm_jacobi(rows, weigh),
    }
}

/// `-J^+ r` by nalgebra's SVD of `J` (more than six rows: Jacobi on
/// `J^T` would turn every pair of its many columns), with `J`'s rank.
fn least_norm_svd(rows: &[Row], weigh: &Vector6<f64>) -> (Vector6<f64>, usize) {
    let j = nalgebra::DMatrix::from_fn(rows.len(), 6, |k, col| rows[k].1[col] * weigh[col]);
    let r = nalgebra::DVector::from_iterator(rows.len(), rows.iter().map(|(g, _)| -g));
    let svd = j.svd(true, true);
    let rank = svd
        .singular_values
        .iter()
        .filter(|&&s| s > SINGULAR)
        .count();
    match svd.pseudo_inverse(SINGULAR) {
        Ok(p) => (Vector6::from_iterator((p * r).iter().copied()), rank),
        Err(_) => (Vector6::zeros(), 0),
    }
}

/// `-J^+ r = -J^T (J J^T)^-1 r` by Cholesky of the Gram matrix `J J^T`
/// (up to six rows), when `J`'s rows are well independent: every pivot
/// at least [`PIVOT`] of the largest diagonal entry (a condition number of
/// `J` under `1 / sqrt(PIVOT)`); otherwise `None` and the Jacobi path.
#[allow(clippy::needless_range_loop)] // triangular algebra reads best indexed
fn least_norm_cholesky(rows: &[Row], weigh: &Vector6<f64>) -> Option<Vector6<f64>> {
    let k = rows.len();
    if k > 6 {
        return None;
    }
    let mut j = [Vector6::zeros(); 6];
    for (i, (_, grad)) in rows.iter().enumerate() {
        j[i] = grad.component_mul(weigh);
    }
    // the lower triangle of G = J J^T, factored in place: G = L L^T
    let mut l = [[0.0; 6]; 6];
    let mut top: f64 = 0.0;
    for i in 0..k {
        for c in 0..=i {
            l[i][c] = j[i].dot(&j[c]);
        }
        top = top.max(l[i][i]);
    }
    for i in 0..k {
        for c in 0..=i {
            let mut v = l[i][c];
            for m in 0..c {
                v -= l[i][m] * l[c][m];
            }
            if c == i {
                if v.is_nan() || v <= PIVOT * top {
                    return None;
                }
                l[i][i] = v.sqrt();
            } else {
                l[i][c] = v / l[c][c];
            }
        }
    }
    // L L^T y = r, then d = -J^T y
    let mut y = [0.0; 6];
    for i in 0..k {
        let mut v = rows[i].0;
        for m in 0..i {
            v -= l[i][m] * y[m];
        }
        y[i] = v / l[i][i];
    }
    for i in (0..k).rev() {
        let mut v = y[i];
        for m in i + 1..k {
            v -= l[m][i] * y[m];
        }
        y[i] = v / l[i][i];
    }
    let mut d = Vector6::zeros();
    for i in 0..k {
        d -= j[i] * y[i];
    }
    Some(d)
}

/// `-J^+ r` by one-sided Jacobi, for any rows (see [`least_norm`]).
fn least_norm_jacobi(rows: &[Row], weigh: &Vector6<f64>) -> (Vector6<f64>, usize) {
    let k = rows.len();
    let mut w_stack = [Vector6::zeros(); STACK_ROWS];
    let mut r_stack = [0.0; STACK_ROWS];
    let (mut w_heap, mut r_heap);
    let (w, r): (&mut [Vector6<f64>], &mut [f64]) = if k <= STACK_ROWS {
        (&mut w_stack[..k], &mut r_stack[..k])
    } else {
        w_heap = vec![Vector6::zeros(); k];
        r_heap = vec![0.0; k];
        (&mut w_heap[..], &mut r_heap[..])
    };
    for (i, (g, grad)) in rows.iter().enumerate() {
        w[i] = grad.component_mul(weigh);
        r[i] = *g;
    }
    // a column this short is a dependent row's remainder: left alone
    let zero = (SINGULAR * 1e-3).powi(2);
    for _ in 0..60 {
        let mut turned = false;
        for i in 0..k {
            for j in i + 1..k {
                let (a, b, c) = (w[i].norm_squared(), w[j].norm_squared(), w[i].dot(&w[j]));
                if a <= zero || b <= zero || c.abs() <= 1e-15 * (a * b).sqrt() {
                    continue;
                }
                turned = true;
                let zeta = (b - a) / (2.0 * c);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let cs = 1.0 / (1.0 + t * t).sqrt();
                let sn = cs * t;
                let (wi, wj) = (w[i], w[j]);
                w[i] = wi * cs - wj * sn;
                w[j] = wi * sn + wj * cs;
                let (ri, rj) = (r[i], r[j]);
                r[i] = ri * cs - rj * sn;
                r[j] = ri * sn + rj * cs;
            }
        }
        if !turned {
            break;
        }
    }
    let mut d = Vector6::zeros();
    let mut rank = 0;
    for (wi, ri) in w.iter().zip(r.iter()) {
        let s2 = wi.norm_squared();
        if s2 > SINGULAR * SINGULAR {
            d -= wi * (ri / s2);
            rank += 1;
        }
    }
    (d, rank)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn a_turn_about_a_centre_keeps_the_centre() {
        let pose = Isometry3::translation(1.0, 2.0, 3.0);
        let c = Point3::new(1.0, 2.0, 53.0);
        let d = Vector6::new(0.0, 0.0, 0.0, 0.1, -0.2, 0.05);
        let m = moved(&pose, &d, &c);
        assert_relative_eq!(m * Point3::new(0.0, 0.0, 50.0), c, epsilon = 1e-12);
    }

    #[test]
    fn the_least_norm_step_is_the_pseudo_inverses_even_rank_deficient() {
        // four rows of rank three (a flush face), and three rows of rank 3
        let rows: Vec<Row> = [
            (0.3, [0.0, 0.0, 1.0, 0.5, -0.5, 0.0]),
            (0.1, [0.0, 0.0, 1.0, 0.5, 0.5, 0.0]),
            (-0.2, [0.0, 0.0, 1.0, -0.5, 0.5, 0.0]),
            (0.0, [0.0, 0.0, 1.0, -0.5, -0.5, 0.0]),
            (0.4, [1.0, 0.0, 0.0, 0.0, 0.3, 0.2]),
        ]
        .iter()
        .map(|(g, j)| (*g, Vector6::from_row_slice(j)))
        .collect();
        let weigh = Vector6::new(1.0, 1.0, 1.0, 0.5, 0.5, 0.5);
        // 1 and 3 rows take the normal equations, 4 and 5 (rank 3, 4) Jacobi
        assert!(least_norm_cholesky(&rows[..3], &weigh).is_some());
        assert!(least_norm_cholesky(&rows[..4], &weigh).is_none());
        for k in [1, 3, 4, 5] {
            let j = nalgebra::DMatrix::from_fn(k, 6, |r, c| rows[r].1[c] * weigh[c]);
            let r = nalgebra::DVector::from_iterator(k, rows[..k].iter().map(|x| -x.0));
            let want = j.pseudo_inverse(SINGULAR).unwrap() * r;
            let (got, rank) = least_norm(&rows[..k], &weigh);
            assert_eq!(rank, k.min(3) + usize::from(k == 5));
            let (jacobi, _) = least_norm_jacobi(&rows[..k], &weigh);
            for i in 0..6 {
                assert_relative_eq!(got[i], want[i], epsilon = 1e-12);
                assert_relative_eq!(jacobi[i], want[i], epsilon = 1e-12);
            }
        }
    }

    #[test]
    fn three_vertices_of_a_tilted_cube_land_on_the_floor() {
        // a 50 mm cube's bottom corners, tilted 3 degrees, lifted 2 mm
        let corners = [
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(50.0, 0.0, 0.0),
            Point3::new(50.0, 50.0, 0.0),
            Point3::new(0.0, 50.0, 0.0),
        ];
        let start = Isometry3::new(Vector3::new(0.0, 0.0, 2.0), Vector3::new(0.05, 0.02, 0.0));
        let grasp = Point3::new(25.0, 25.0, 50.0);
        let res = |p: &Isometry3<f64>, c: &Point3<f64>, out: &mut Vec<Row>| {
            let up = Vector3::z_axis();
            for v in &corners[..3] {
                let q = p * v;
                out.push((q.z, crate::gap::vertex_face_gradient(&q, &up, c)));
            }
            Some(())
        };
        let placed = project(&start, &grasp, 50.0, 1e-9, res).unwrap();
        // three on the floor put the fourth there too: the face is flush
        for v in &corners {
            assert!((placed * v).z.abs() < 1e-8, "{}", (placed * v).z);
        }
    }
}
