//! The analytical contact-state estimator of spatial (6-DOF) tasks: for a
//! sensed pose and wrench, every formation the task's bounds cannot rule
//! out (the paper's method, in 6-D; sound: the true formation is never
//! excluded on data of the model).
//!
//! 1. **Configuration** ([`SpatialAnalytic::config_candidates`]): a
//!    formation is kept when, for one of its realizations (itself, or for
//!    a formation that over-constrains the part the subsets that hold
//!    under deviations, [`contact_spatial::realize`]: the sets the
//!    simulator places the part on), each contact's two features, placed
//!    at the sensed pose with nominal geometry, are within that contact's
//!    reach: the largest distance the bounds can open between two features
//!    that touch ([`contacts`] derives it; the Euclidean distances of
//!    [`distance`] are 1-Lipschitz in the features, so the test is an
//!    outer one). The contacts a realization leaves out may be open by
//!    any amount: nothing is assumed of them.
//! 2. **Wrench** ([`wrench`]): a kept formation stays when its contacts,
//!    each pushing within its friction cone widened by the bounds, can
//!    give the sensed wrench within the sensor's error: a second-order
//!    cone program (Clarabel), exact for circular cones, with each
//!    contact's torque bounded by its force (sound: the program's set
//!    contains every true combination), asked only when no certificate
//!    decides: a separating direction of the force rows alone
//!    ([`certify`]), else a feasible point or a separating direction of
//!    the whole wrench ([`certify_wrench`]), each checked exactly.
//!
//! The answer's decision is the single compatible formation, if there is
//! one.

pub mod certify;
pub mod certify_wrench;
pub mod contacts;
pub mod distance;
pub mod wrench;

use certify::{ConeSet, Verdict};
use contact_core::{Estimate, EstimateError, Estimator, Record, StateIndex, StateSet};
use contact_spatial::realize::realizations;
use contact_spatial::scene::Scene;
use contact_spatial::{Formations, SpatialSample, SpatialTask};
use contacts::{Contact, EnvFeature, PartFeature};
use nalgebra::{Isometry3, Point3};
use wrench::{Generator, LAMBDA_TOLERANCE};

/// The configuration test's slack beyond each reach, mm: the touch
/// tolerance of the derivation and the simulator (`contact_spatial::formations::TOUCH`)
/// and rounding.
pub const REACH_SLACK: f64 = 1e-5;

/// Crossing angles whose sine is below this leave an edge-edge contact's
/// force unconstrained (its normal is then ill-defined).
pub const PARALLEL_SINE: f64 = 1e-3;

/// The analytical estimator of a spatial task over its formations.
#[derive(Clone, Debug)]
pub struct SpatialAnalytic {
    contacts: Vec<Contact>,
    formations: Vec<Vec<usize>>,
    /// Per formation, its realizations (never empty: the formation itself
    /// where none is found).
    realizations: Vec<Vec<Vec<usize>>>,
    grasp: Point3<f64>,
    friction_angle: f64,
    sensor: [f64; 6],
    vertex_radius: f64,
    face_tilt: f64,
    turn_bound: f64,
}

impl SpatialAnalytic {
    /// The estimator of `task` over `formations` (state `k` is formation
    /// `k`), each realized as [`contact_spatial::realize::realizations`]
    /// says.
    pub fn new(task: &SpatialTask, formations: &Formations) -> SpatialAnalytic {
        let u = task.uncertainty();
        let scene = Scene::new(task);
        SpatialAnalytic {
            contacts: contacts::contacts(task),
            formations: formations.list.iter().map(|f| f.contacts.clone()).collect(),
            realizations: formations
                .list
                .iter()
                .map(|f| match realizations(&scene, formations, f) {
                    r if r.is_empty() => vec![f.contacts.clone()],
                    r => r,
                })
                .collect(),
            grasp: task.grasp(),
            friction_angle: u.friction.1.atan(),
            sensor: [
                u.sensor_force.x,
                u.sensor_force.y,
                u.sensor_force.z,
                u.sensor_torque.x,
                u.sensor_torque.y,
                u.sensor_torque.z,
            ],
            vertex_radius: u.vertex_radius,
            face_tilt: u.face_tilt,
            turn_bound: contacts::sensing_bounds(task).1,
        }
    }

    /// The realizations formation `k`'s configuration test takes (contact
    /// ids; the formation itself where it does not over-constrain the
    /// part); empty for no such formation.
    pub fn realizations(&self, k: usize) -> &[Vec<usize>] {
        self.realizations.get(k).map_or(&[], Vec::as_slice)
    }

    /// Number of formations.
    pub fn len(&self) -> usize {
        self.formations.len()
    }

    /// True without formations.
    pub fn is_empty(&self) -> bool {
        self.formations.is_empty()
    }

    /// Whether contact `c`'s features, placed at the sensed `pose`, are
    /// within its reach.
    fn within_reach(&self, c: usize, pose: &Isometry3<f64>) -> bool {
        let k = &self.contacts[c];
        let mut reach = k.reach;
        let d = match (&k.part, &k.env) {
            (PartFeature::Vertex(p), EnvFeature::Face(polys, _)) => {
                let q = pose * p;
                reach = k.reach_at(&q);
                polys
                    .iter()
                    .map(|poly| distance::point_polygon(&q, poly))
                    .fold(f64::INFINITY, f64::min)
            }
            (PartFeature::Edge(e), EnvFeature::Edge(f, _)) => {
                distance::segment_segment(&(pose * e[0]), &(pose * e[1]), &f[0], &f[1])
            }
            (PartFeature::Face(poly), EnvFeature::Vertex(w)) => {
                let posed: Vec<Point3<f64>> = poly.iter().map(|p| pose * p).collect();
                distance::point_polygon(w, &posed)
            }
            _ => unreachable!("contacts pair these features only"),
        };
        d <= reach + REACH_SLACK
    }

    /// The formations one of whose realizations has all its contacts
    /// within reach at the sensed pose `pose`.
    pub fn config_candidates(&self, pose: &Isometry3<f64>) -> StateSet {
        let near: Vec<bool> = (0..self.contacts.len())
            .map(|c| self.within_reach(c, pose))
            .collect();
        self.realizations
            .iter()
            .enumerate()
            .filter(|(_, rs)| rs.iter().any(|r| r.iter().all(|&c| near[c])))
            .map(|(k, _)| StateIndex(k))
            .collect()
    }

    /// The forces formation `k`'s contacts can exert, at the sensed `pose`.
    pub fn generators(&self, k: usize, pose: &Isometry3<f64>) -> Vec<Generator> {
        let r = pose.rotation;
        let g = self.grasp;
        let mut out = Vec::new();
        for &c in &self.formations[k] {
            let k = &self.contacts[c];
            let half = self.friction_angle + k.turn;
            match (&k.part, &k.env) {
                (PartFeature::Vertex(p), EnvFeature::Face(_, n)) => out.push(Generator {
                    point: p - g,
                    cone: Some((r.inverse() * n, half)),
                    slack: k.point_slack,
                }),
                (PartFeature::Edge(e), EnvFeature::Edge(f, [n1, n2])) => {
                    let u = e[1] - e[0];
                    let v = r.inverse() * (f[1] - f[0]);
                    let c = u.cross(&v);
                    let sine = c.norm() / (u.norm() * v.norm());
                    let cone = (sine >= PARALLEL_SINE).then(|| {
                        let mut m = c.normalize();
                        if m.dot(&(r.inverse() * (n1 + n2))) < 0.0 {
                            m = -m;
                        }
                        // the common normal turns with both edges'
                        // directions, by their turns over the crossing's sine
                        let a =
                            self.turn_bound + (2.0 * self.vertex_radius / u.norm()).min(1.0).asin();
                        let phi = n1.cross(n2).norm();
                        let b = if phi > 1e-9 {
                            2.0 * self.face_tilt / phi
                        } else {
                            std::f64::consts::PI
                        };
                        (m, half + (a + b) / sine)
                    });
                    for end in e {
                        out.push(Generator {
                            point: end - g,
                            cone,
                            slack: k.point_slack,
                        });
                    }
                }
                (PartFeature::Face(poly), EnvFeature::Vertex(w)) => {
                    let n = contact_spatial::plane::newell(poly).normalize();
                    out.push(Generator {
                        point: pose.inverse_transform_point(w) - g,
                        cone: Some((-n, half)),
                        slack: k.point_slack,
                    });
                }
                _ => unreachable!("contacts pair these features only"),
            }
        }
        out
    }

    /// Whether formation `k` can give the sensed wrench of `s` at its
    /// sensed pose: a certificate ([`certify`]) when one decides, else the
    /// cone program ([`wrench`]; a solver failure keeps it: the sound side).
    pub fn wrench_compatible(&self, k: usize, s: &SpatialSample) -> bool {
        self.wrench_test(k, s, &mut Vec::new(), &mut Tally::default())
    }

    /// [`SpatialAnalytic::wrench_compatible`], the force rows' verdicts
    /// kept in `memo` by cone set (on the cube, formations share seven;
    /// the force rows' verdict depends on the cones only, the wrench's on
    /// the points too, so only the former is kept).
    fn wrench_test(
        &self,
        k: usize,
        s: &SpatialSample,
        memo: &mut Vec<(ConeSet, Verdict, Vec<nalgebra::Vector3<f64>>)>,
        tally: &mut Tally,
    ) -> bool {
        let pose = s.pose(&self.grasp);
        let generators = self.generators(k, &pose);
        let cones = ConeSet::of(&generators);
        let at = match memo.iter().position(|m| m.0 == cones) {
            Some(i) => i,
            None => {
                let bound = [self.sensor[0], self.sensor[1], self.sensor[2]];
                let (v, forces) = cones.certify_with_forces(&s.force(), &bound);
                memo.push((cones, v, forces));
                memo.len() - 1
            }
        };
        let (cones, force_rows, forces) = &memo[at];
        if *force_rows == Verdict::Incompatible {
            tally.incompatible += 1;
            return false;
        }
        // the wrench's descent starts from the force rows' forces
        let start = cones.share(&generators, forces);
        let (f, t) = (s.force(), s.torque());
        match certify_wrench::certify_wrench(&generators, &f, &t, &self.sensor, start.as_deref()) {
            Verdict::Compatible => {
                tally.compatible += 1;
                return true;
            }
            Verdict::Incompatible => {
                tally.by_torque += 1;
                return false;
            }
            Verdict::Undecided => tally.program += 1,
        }
        wrench::lambda(&generators, &s.force(), &s.torque(), &self.sensor)
            .is_none_or(|l| l <= 1.0 + LAMBDA_TOLERANCE)
    }

    /// How the wrench stage decides the formations within reach of `s`.
    pub fn tally(&self, s: &SpatialSample) -> Result<Tally, EstimateError> {
        let mut tally = Tally::default();
        self.candidates(s, &mut tally)?;
        Ok(tally)
    }

    fn candidates(&self, s: &SpatialSample, tally: &mut Tally) -> Result<StateSet, EstimateError> {
        s.check_finite()?;
        let pose = s.pose(&self.grasp);
        // A formation's generators include those of each of its subsets,
        // so a subset that can give the wrench makes it compatible, and
        // one that cannot makes its subsets incompatible. The smallest
        // are tested first. On the bench's 206 cube-corner samples: 6,807
        // tests against 7,706 without the rule (4,500 when the torque was
        // left free: more formations passed, and answered their supersets).
        let mut open: Vec<usize> = self.config_candidates(&pose).iter().map(|k| k.0).collect();
        open.sort_by_key(|&k| self.formations[k].len());
        let (mut yes, mut no): (Vec<usize>, Vec<usize>) = (Vec::new(), Vec::new());
        let mut memo = Vec::new();
        for k in open {
            let f = &self.formations[k];
            let within = |a: &[usize], b: &[usize]| a.iter().all(|c| b.contains(c));
            if no.iter().any(|&n| within(f, &self.formations[n])) {
                tally.subset += 1;
                no.push(k);
            } else if yes.iter().any(|&y| within(&self.formations[y], f)) {
                tally.subset += 1;
                yes.push(k);
            } else if self.wrench_test(k, s, &mut memo, tally) {
                yes.push(k);
            } else {
                no.push(k);
            }
        }
        Ok(yes.into_iter().map(StateIndex).collect())
    }
}

/// How an estimate's wrench stage decided the formations within reach.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Tally {
    /// By the subset rule (a subset's yes, a superset's no).
    pub subset: usize,
    /// By a feasible point of the wrench ([`certify_wrench`]).
    pub compatible: usize,
    /// By a separating direction of the force rows ([`certify`]).
    pub incompatible: usize,
    /// By a separating direction of the wrench ([`certify_wrench`]), the
    /// force rows undecided or balanced.
    pub by_torque: usize,
    /// By the cone program (no certificate decided).
    pub program: usize,
}

impl std::ops::AddAssign for Tally {
    fn add_assign(&mut self, o: Tally) {
        self.subset += o.subset;
        self.compatible += o.compatible;
        self.incompatible += o.incompatible;
        self.by_torque += o.by_torque;
        self.program += o.program;
    }
}

impl Estimator for SpatialAnalytic {
    type Sample = SpatialSample;

    fn name(&self) -> &str {
        "analytic"
    }

    fn estimate(&self, s: &SpatialSample) -> Result<Estimate, EstimateError> {
        let candidates = self.candidates(s, &mut Tally::default())?;
        let decision = candidates.single_state();
        Ok(Estimate {
            candidates,
            decision,
        })
    }
}
