//! Placing the part on a contact set: the pose nearest a start that
//! zeroes every contact's gap, by Gauss-Newton steps of least norm.

use nalgebra::{
    DMatrix, DVector, Isometry3, Point3, Translation3, UnitQuaternion, Vector3, Vector6,
};

/// `pose` moved by `delta`: a turn by the rotation vector `delta[3..]`
/// (world frame, rad) about the posed point `centre`, then a translation by
/// `delta[..3]` (world frame, mm).
pub fn moved(pose: &Isometry3<f64>, delta: &Vector6<f64>, centre: &Point3<f64>) -> Isometry3<f64> {
    let c = Translation3::from(centre.coords);
    let turn = UnitQuaternion::from_scaled_axis(Vector3::new(delta[3], delta[4], delta[5]));
    let shift = Translation3::new(delta[0], delta[1], delta[2]);
    Isometry3::from_parts(shift, UnitQuaternion::identity())
        * Isometry3::from_parts(c, UnitQuaternion::identity())
        * Isometry3::from_parts(Translation3::identity(), turn)
        * Isometry3::from_parts(c.inverse(), UnitQuaternion::identity())
        * pose
}

/// Largest step of one iteration: mm, rad.
const MAX_STEP: (f64, f64) = (2.0, 0.02);
/// Finite-difference step of the Jacobian (mm or rad).
const H: f64 = 1e-6;

/// The pose near `start` where `residual` (one gap per contact, mm) is
/// zero within `tol` mm, turning about the part-frame point `centre`;
/// `None` when 40 steps do not get there. A turn is weighed as the arc it
/// moves a point at `radius` mm from the centre (the part's size), so that
/// the least-norm step moves the part as little as it can, neither
/// preferring a turn nor a shift.
pub fn project(
    start: &Isometry3<f64>,
    centre: &Point3<f64>,
    radius: f64,
    tol: f64,
    residual: impl Fn(&Isometry3<f64>) -> Option<Vec<f64>>,
) -> Option<Isometry3<f64>> {
    let mut pose = *start;
    for _ in 0..40 {
        let r = DVector::from_vec(residual(&pose)?);
        if r.amax() <= tol {
            return Some(pose);
        }
        let c = pose * centre;
        let k = r.len();
        let mut j = DMatrix::zeros(k, 6);
        let unit = |col: usize| if col < 3 { 1.0 } else { 1.0 / radius };
        for col in 0..6 {
            let mut d = Vector6::zeros();
            d[col] = H * unit(col);
            let rp = residual(&moved(&pose, &d, &c))?;
            for row in 0..k {
                j[(row, col)] = (rp[row] - r[row]) / H;
            }
        }
        // the least-norm least-squares step, -J^+ r (J may be rank
        // deficient: a flush face's four contacts fix three coordinates)
        let step = j.pseudo_inverse(1e-9).ok()? * (-&r);
        let mut d = Vector6::from_iterator(step.iter().enumerate().map(|(k, v)| v * unit(k)));
        let (t, w) = (d.fixed_rows::<3>(0).norm(), d.fixed_rows::<3>(3).norm());
        let scale = (MAX_STEP.0 / t.max(1e-300))
            .min(MAX_STEP.1 / w.max(1e-300))
            .min(1.0);
        d *= scale;
        pose = moved(&pose, &d, &c);
    }
    None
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
        let res = |p: &Isometry3<f64>| Some(corners[..3].iter().map(|v| (p * v).z).collect());
        let placed = project(&start, &grasp, 50.0, 1e-9, res).unwrap();
        // three on the floor put the fourth there too: the face is flush
        for v in &corners {
            assert!((placed * v).z.abs() < 1e-8, "{}", (placed * v).z);
        }
    }
}
