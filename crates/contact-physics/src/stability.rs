//! The stability limit of the wrist coupling on the engine's step, and the
//! number of engine steps per millisecond chosen under it.
//!
//! # The integrator the code uses
//! [`crate::episode::drive`] computes the coupling's wrench once per engine
//! step `h` from the state at the step's start (explicit) and holds it
//! while rapier integrates the step in `s = engine.solver_iterations`
//! substeps of `h / s`, each adding the (constant) force to the velocity
//! and then moving the position by the new velocity. Over the step, with
//! `a = M^-1 F(x_n, v_n)`:
//!
//! `v_{n+1} = v_n + h a`, `x_{n+1} = x_n + h v_n + c h^2 a`, `c = (s + 1) / (2 s)`
//!
//! (`s = 1`: symplectic Euler, `c = 1`; `s -> inf`: `c = 1/2`).
//!
//! # One mode
//! A mode of natural frequency `w` and damping ratio `z`
//! (`a = -w^2 x - 2 z w v`), with `q = w h`, steps by the matrix
//! `[[1 - c q^2, q (1 - 2 c z q)], [-q, 1 - 2 z q]]` on `(w x, v)`: trace
//! `T = 2 - c q^2 - 2 z q`, determinant `D = 1 - 2 z q + (1 - c) q^2`. Both
//! eigenvalues lie inside the unit circle (Jury) if and only if
//!
//! * `D < 1`: `q < 2 z / (1 - c) = 4 s z / (s - 1)` (no bound for `s = 1`;
//!   for `z = 0` and `s > 1` no step is stable: the amplitude grows by
//!   about `(1 - c) q^2 / 2` a step);
//! * `1 - T + D = q^2 > 0`: always;
//! * `1 + T + D = 4 - 4 z q - q^2 / s > 0`: `q < 2 s (sqrt(z^2 + 1/s) - z)`
//!   (`s = 1`: `2 (sqrt(1 + z^2) - z)`, the familiar 2 for `z = 0`).
//!
//! [`mode_limit`] is the smaller of the two bounds on `q`.
//!
//! # The part's modes
//! The translational mode has `w^2 = k / m`, the rotational one
//! `w^2 = k_r / I`, both the damping ratio `z` of the file
//! (`d = 2 z sqrt(k m)`, `d_r = 2 z sqrt(k_r I)`). The coupling acts at the
//! gripper `G`, a lever `r` from the centre of mass, so the rotational mode
//! also feels `k r^2` and the two couple: with `J = [[1, 0, -r_y], [0, 1,
//! r_x], [0, 0, 1]]` the part's stiffness and damping are `K = J^T diag(k,
//! k, k_r) J`, `C = J^T diag(d, d, d_r) J`, mass `M = diag(m, m, I)`.
//! [`step_limit`] finds the largest step `h*` at which the 6x6 step matrix
//! of `(x, v)` under the update above has spectral radius below 1 (for
//! `r = 0` it is the smaller of the two modes' `mode_limit / w`, a test
//! checks it). Contacts only remove directions of motion (rapier's soft
//! contacts are implicit and add no explicit stiffness), and the
//! preload's geometric stiffness `|F| r` is small against `k_r`, so the
//! free part's limit is the one that counts.
//!
//! # The margin
//! When `engine.steps_per_ms` is left out the engine step is chosen as
//! `h <= MARGIN h*` ([`MARGIN`] = 0.5): the limit is the linear,
//! contact-free coupling's of the nominal part; each motion draws its own
//! shape and slip (the inertia and the lever move by a percent or so);
//! near the limit the oscillation decays far slower than the file's damping
//! ratio says; and a contact that pivots the part shifts its modes.
//! Measured on the shipped files (`steps_per_ms` fixed), against the
//! limit: block-corner's 0.469 ms per step, where two steps a millisecond
//! (0.5 ms, 1.07 of the limit) blow up and three (0.71) do not; the peg's
//! 0.372 ms, where three steps (0.90) leave the wrist drifting off the hole
//! and six (0.45) do not. Half the limit is below both measured
//! boundaries with room. A step the file fixes draws an [`EngineWarning`]
//! past [`WARN_FRACTION`] = 0.8 of the limit (between the peg's 0.90 that
//! misbehaves and the 0.71-0.73 the block tasks run well at).

use contact_model::Task;
use nalgebra::{Matrix3, Matrix6, Point2, Vector2};

use crate::motions::Motions;

/// The engine step is at most this fraction of the coupling's stability
/// limit [`step_limit`] when `engine.steps_per_ms` is left out.
pub const MARGIN: f64 = 0.5;

/// A step fixed by the file past this fraction of the limit draws an
/// [`EngineWarning`] (module docs).
pub const WARN_FRACTION: f64 = 0.8;

/// Most engine steps per millisecond (`engine.steps_per_ms` allows 1-100).
pub use contact_engine::tables::MAX_STEPS_PER_MS;

/// The mass properties and the wrist of one part: what the coupling's
/// stability depends on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coupling {
    /// Part mass, t.
    pub mass: f64,
    /// Moment of inertia about the centre of mass, t mm^2.
    pub inertia: f64,
    /// From the centre of mass to the gripper origin, mm.
    pub lever: Vector2<f64>,
    /// Translational wrist stiffness, N/mm.
    pub stiffness: f64,
    /// Rotational wrist stiffness, N mm/rad.
    pub torsion: f64,
    /// Damping ratio of both modes.
    pub damping_ratio: f64,
    /// Rapier's substeps per engine step (`engine.solver_iterations`).
    pub substeps: usize,
}

/// The coupling's stability could not give a step.
#[derive(Clone, Debug, thiserror::Error, PartialEq)]
pub enum StabilityError {
    /// No engine step keeps the explicit coupling stable.
    #[error(
        "`robot.wrist_damping_ratio` is {damping_ratio}: without damping no engine step keeps the explicit wrist coupling stable (with {substeps} solver substeps it gains energy every step); give `robot.wrist_damping_ratio` > 0 or fix `engine.steps_per_ms`"
    )]
    Undamped {
        /// The file's damping ratio.
        damping_ratio: f64,
        /// `engine.solver_iterations`.
        substeps: usize,
    },
    /// The limit asks for more steps than the engine allows.
    #[error(
        "the wrist coupling's stability limit is {limit_ms:.4} ms per engine step (part mass {mass_kg} kg, inertia {inertia_kg_mm2:.4} kg mm^2); with the margin {MARGIN} it needs {needed} engine steps per ms, more than the {MAX_STEPS_PER_MS} allowed: lower `robot.wrist_stiffness` or `robot.wrist_torsion`, or raise `robot.mass_kg`"
    )]
    TooManySteps {
        /// The limit, ms.
        limit_ms: f64,
        /// The part's mass, kg.
        mass_kg: f64,
        /// Its inertia, kg mm^2.
        inertia_kg_mm2: f64,
        /// Steps per ms the margin asks for.
        needed: usize,
    },
}

/// The largest `q = w h` at which one damped mode of natural frequency `w`
/// and damping ratio `z` is stable under the step with `s` substeps
/// (module docs); `None` when no step is (`z = 0`, `s > 1`).
pub fn mode_limit(z: f64, s: usize) -> Option<f64> {
    let s = s.max(1) as f64;
    let trace = 2.0 * s * ((z * z + 1.0 / s).sqrt() - z);
    if s == 1.0 {
        return Some(trace);
    }
    let det = 4.0 * s * z / (s - 1.0);
    if det <= 0.0 {
        return None;
    }
    Some(trace.min(det))
}

impl Coupling {
    /// The coupling of the nominal part of `task` with the robot of
    /// `motions`: the part polygon at uniform density and the mass
    /// `robot.mass_kg` (as the engine builds it), the lever from its
    /// centroid to the grasp.
    pub fn nominal(task: &Task, motions: &Motions) -> Coupling {
        let part = task.part();
        let (area, centroid, second) = polygon_moments(part.vertices());
        let mass = motions.robot.mass;
        let inertia = if area > 0.0 {
            mass * second / area
        } else {
            0.0
        };
        Coupling {
            mass,
            inertia,
            lever: part.grasp() - centroid,
            stiffness: motions.robot.stiffness,
            torsion: motions.robot.torsion,
            damping_ratio: motions.robot.damping_ratio,
            substeps: motions.engine.solver_iterations,
        }
    }

    /// The step matrix of `(x, y, phi, vx, vy, w)` over one engine step `h`
    /// (s) of the linearized, contact-free coupling.
    fn step_matrix(&self, h: f64) -> Matrix6<f64> {
        let (k, kr, z) = (self.stiffness, self.torsion, self.damping_ratio);
        let d = 2.0 * z * (k * self.mass).sqrt();
        let dr = 2.0 * z * (kr * self.inertia).sqrt();
        let r = self.lever;
        let j = Matrix3::new(1.0, 0.0, -r.y, 0.0, 1.0, r.x, 0.0, 0.0, 1.0);
        let kk = j.transpose() * Matrix3::from_diagonal(&nalgebra::Vector3::new(k, k, kr)) * j;
        let cc = j.transpose() * Matrix3::from_diagonal(&nalgebra::Vector3::new(d, d, dr)) * j;
        let minv = Matrix3::from_diagonal(&nalgebra::Vector3::new(
            1.0 / self.mass,
            1.0 / self.mass,
            1.0 / self.inertia,
        ));
        // a = -M^-1 (K x + C v)
        let ax = -(minv * kk);
        let av = -(minv * cc);
        let c = (self.substeps.max(1) as f64 + 1.0) / (2.0 * self.substeps.max(1) as f64);
        let i3 = Matrix3::identity();
        let xx = i3 + ax * (c * h * h);
        let xv = i3 * h + av * (c * h * h);
        let vx = ax * h;
        let vv = i3 + av * h;
        let mut g = Matrix6::zeros();
        g.fixed_view_mut::<3, 3>(0, 0).copy_from(&xx);
        g.fixed_view_mut::<3, 3>(0, 3).copy_from(&xv);
        g.fixed_view_mut::<3, 3>(3, 0).copy_from(&vx);
        g.fixed_view_mut::<3, 3>(3, 3).copy_from(&vv);
        g
    }

    /// The spectral radius of the step matrix at step `h`, s.
    pub fn growth(&self, h: f64) -> f64 {
        self.step_matrix(h)
            .complex_eigenvalues()
            .iter()
            .map(|e| e.norm())
            .fold(0.0, f64::max)
    }

    /// The highest natural frequency of the part on its wrist, rad/s.
    pub fn top_frequency(&self) -> f64 {
        let (m, i, k, kr) = (self.mass, self.inertia, self.stiffness, self.torsion);
        let r2 = self.lever.norm_squared();
        // the translation across the lever couples with the rotation
        let a = k / m;
        let b = (k * r2 + kr) / i;
        let c2 = k * k * r2 / (m * i);
        (0.5 * (a + b) + (0.25 * (a - b) * (a - b) + c2).sqrt()).sqrt()
    }
}

/// The largest engine step, s, at which the explicit coupling `c` is
/// stable (module docs); `Err` when there is none.
pub fn step_limit(c: &Coupling) -> Result<f64, StabilityError> {
    let undamped = StabilityError::Undamped {
        damping_ratio: c.damping_ratio,
        substeps: c.substeps,
    };
    let q = mode_limit(c.damping_ratio, c.substeps).ok_or(undamped.clone())?;
    if !(c.mass > 0.0 && c.inertia > 0.0) {
        return Err(undamped);
    }
    let w = c.top_frequency();
    // the uncoupled modes' bound is within a few times of the coupled
    // one: bracket around it, then bisect on the spectral radius
    let mut lo = 0.01 * q / w;
    if c.growth(lo) >= 1.0 {
        return Err(undamped);
    }
    let mut hi = 4.0 * q / w;
    while c.growth(hi) < 1.0 {
        lo = hi;
        hi *= 2.0;
        if hi > 1.0 {
            return Ok(lo);
        }
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if c.growth(mid) < 1.0 {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-6 * lo {
            break;
        }
    }
    Ok(lo)
}

/// The engine steps of a motions file on a task, and how they were set.
#[derive(Clone, Debug, PartialEq)]
pub struct EngineSteps {
    /// Engine steps per recorded millisecond.
    pub steps_per_ms: usize,
    /// The coupling's stability limit, s per engine step (`None` when the
    /// coupling has none: undamped, with the steps fixed by the file).
    pub limit: Option<f64>,
    /// Whether the file fixed them (`engine.steps_per_ms`).
    pub fixed: bool,
    /// Set when the file's fixed step is past [`WARN_FRACTION`] of the limit.
    pub warning: Option<EngineWarning>,
}

/// The file's `engine.steps_per_ms` gives a step past [`WARN_FRACTION`] of
/// the coupling's limit: the motions may blow up (and would then stop with
/// [`crate::EpisodeError::BlowUp`]).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error(
    "`engine.steps_per_ms` = {given} gives an engine step of {step_ms:.4} ms, {ratio:.2} times the wrist coupling's stability limit of {limit_ms:.4} ms ({verdict}); {needed} or more steps per ms keep it within {MARGIN} of the limit: raise `engine.steps_per_ms` or leave it out"
)]
pub struct EngineWarning {
    /// The file's steps per ms.
    pub given: usize,
    /// Its engine step, ms.
    pub step_ms: f64,
    /// The limit, ms.
    pub limit_ms: f64,
    /// Step over limit.
    pub ratio: f64,
    /// Steps per ms under the margin.
    pub needed: usize,
    /// "unstable" or "stable, within the margin".
    pub verdict: &'static str,
}

/// Steps per ms that keep the engine step within `MARGIN` times `limit` (s).
fn needed(limit: f64) -> usize {
    let n = (1e-3 / (MARGIN * limit)).ceil();
    if n.is_finite() && n >= 1.0 {
        n.min(1e9) as usize
    } else {
        1
    }
}

/// The engine steps of `motions` on `task`: `engine.steps_per_ms` when the
/// file gives it (with a warning past [`WARN_FRACTION`] of the limit), else the fewest steps
/// per ms within `MARGIN` times the nominal part's limit.
pub fn engine_steps(task: &Task, motions: &Motions) -> Result<EngineSteps, StabilityError> {
    let coupling = Coupling::nominal(task, motions);
    let limit = step_limit(&coupling);
    match motions.engine.steps_per_ms {
        Some(given) => {
            let limit = limit.ok();
            let warning = limit.and_then(|l| {
                let step = 1e-3 / given as f64;
                (step > WARN_FRACTION * l).then(|| EngineWarning {
                    given,
                    step_ms: step * 1e3,
                    limit_ms: l * 1e3,
                    ratio: step / l,
                    needed: needed(l),
                    verdict: if step >= l {
                        "unstable"
                    } else {
                        "stable for the free part, but near the limit"
                    },
                })
            });
            Ok(EngineSteps {
                steps_per_ms: given,
                limit,
                fixed: true,
                warning,
            })
        }
        None => {
            let l = limit?;
            let n = needed(l);
            if n > MAX_STEPS_PER_MS {
                return Err(StabilityError::TooManySteps {
                    limit_ms: l * 1e3,
                    mass_kg: coupling.mass * 1e3,
                    inertia_kg_mm2: coupling.inertia * 1e3,
                    needed: n,
                });
            }
            Ok(EngineSteps {
                steps_per_ms: n,
                limit: Some(l),
                fixed: false,
                warning: None,
            })
        }
    }
}

/// Area (mm^2), centroid and second moment of area about the centroid
/// (mm^4) of a simple polygon.
fn polygon_moments(v: &[Point2<f64>]) -> (f64, Point2<f64>, f64) {
    let n = v.len();
    let (mut a2, mut cx, mut cy, mut j) = (0.0, 0.0, 0.0, 0.0);
    for i in 0..n {
        let (p, q) = (v[i], v[(i + 1) % n]);
        let cr = p.x * q.y - q.x * p.y;
        a2 += cr;
        cx += (p.x + q.x) * cr;
        cy += (p.y + q.y) * cr;
        j += cr * (p.x * p.x + p.x * q.x + q.x * q.x + p.y * p.y + p.y * q.y + q.y * q.y);
    }
    if a2 == 0.0 {
        return (0.0, Point2::origin(), 0.0);
    }
    let area = 0.5 * a2;
    let c = Point2::new(cx / (3.0 * a2), cy / (3.0 * a2));
    // about the origin, then moved to the centroid (signs cancel)
    let j_origin = j / 12.0;
    let j_c = j_origin - area * c.coords.norm_squared();
    (area.abs(), c, j_c.abs())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn block(lever: f64, z: f64) -> Coupling {
        Coupling {
            mass: 3e-4,
            inertia: 0.2225,
            lever: Vector2::new(0.0, lever),
            stiffness: 200.0,
            torsion: 2e5,
            damping_ratio: z,
            substeps: 4,
        }
    }

    /// The closed form of one mode against the step matrix's spectral
    /// radius just below and above it.
    #[test]
    fn mode_limit_is_where_the_one_mode_step_turns_unstable() {
        for s in [1, 2, 4, 8] {
            for z in [0.05, 0.2, 0.5, 1.0, 2.0] {
                let q = mode_limit(z, s).unwrap();
                let c = (s as f64 + 1.0) / (2.0 * s as f64);
                let radius = |q: f64| {
                    let m = nalgebra::Matrix2::new(
                        1.0 - c * q * q,
                        q * (1.0 - 2.0 * c * z * q),
                        -q,
                        1.0 - 2.0 * z * q,
                    );
                    m.complex_eigenvalues()
                        .iter()
                        .map(|e| e.norm())
                        .fold(0.0, f64::max)
                };
                assert!(radius(q * 0.999) < 1.0, "s {s} z {z}");
                assert!(radius(q * 1.001) > 1.0, "s {s} z {z}");
            }
        }
        assert_eq!(mode_limit(0.0, 4), None);
        assert_eq!(mode_limit(0.0, 1), Some(2.0));
    }

    /// Without a lever the coupled limit is the smaller of the two modes'.
    #[test]
    fn without_a_lever_the_limit_is_the_stiffer_modes() {
        for z in [0.3, 1.0] {
            let c = block(0.0, z);
            let q = mode_limit(z, 4).unwrap();
            let w = (c.stiffness / c.mass)
                .sqrt()
                .max((c.torsion / c.inertia).sqrt());
            let h = step_limit(&c).unwrap();
            assert!((h - q / w).abs() < 1e-5 * h, "{h} {}", q / w);
        }
        // the lever makes it stiffer
        assert!(step_limit(&block(25.0, 1.0)).unwrap() < step_limit(&block(0.0, 1.0)).unwrap());
        assert!(matches!(
            step_limit(&block(25.0, 0.0)),
            Err(StabilityError::Undamped { .. })
        ));
    }

    #[test]
    fn polygon_moments_of_a_rectangle() {
        let v = [
            Point2::new(0.0, 0.0),
            Point2::new(80.0, 0.0),
            Point2::new(80.0, 50.0),
            Point2::new(0.0, 50.0),
        ];
        let (a, c, j) = polygon_moments(&v);
        assert!((a - 4000.0).abs() < 1e-9);
        assert!((c - Point2::new(40.0, 25.0)).norm() < 1e-12);
        let want = 4000.0 * (80.0f64.powi(2) + 50.0f64.powi(2)) / 12.0;
        assert!((j - want).abs() < 1e-6 * want, "{j} {want}");
    }
}
