//! The on-line analytical estimate: configuration first, force when more
//! than one state remains (the order of the paper).

use crate::config::ConfigDomain;
use crate::force::{ConeAt, ContactForce, STACK_CONTACTS, WrenchBox, compatible_cones};
use contact_model::bitset::BitSet;
use contact_model::geometry::wrap_angle;
use contact_model::{
    BasicContact, ContactId, Estimate, EstimateError, Estimator, SensedSample, StateIndex,
    StateSet, Task, tolerance,
};
use nalgebra::Vector2;

/// One realization of a state: its contacts as indices into the
/// estimator's basic-contact table, and as a set over that table.
#[derive(Clone, Debug)]
struct Realization {
    contacts: Vec<usize>,
    mask: BitSet,
    /// Orientation windows of its pairs of contacts that fix `phi`.
    pairs: Vec<PairWindow>,
    /// The state's other realizations that hold all of its contacts and
    /// more (indices into the state's list). With non-negative weights a
    /// superset's wrench set contains this one's, so when a superset is
    /// admitted too, its force test decides for both.
    supersets: Vec<usize>,
}

/// Two contacts that fix the orientation together hold only near one
/// orientation; the sensed `phi_s` must be within the window's half-width
/// of it (modulo pi). A necessary condition, hence sound, and tighter than
/// the two contacts' domains tested separately.
///
/// * Two part vertices on one edge: with `u = v_1 - v_2`,
///   `n . R(phi_s + eps - psi) (u + delta_12) = 0`, where the turn `eps`
///   (slip minus orientation error), the edge turn `psi` and the vertex
///   deviations are shared by both contacts: half-width
///   `eps_max + psi_max + asin(2 r_v / |u|)`.
/// * A flush part edge (a vertex of it on an edge, that edge's end on the
///   part edge): the part edge faces the environment edge,
///   `R(phi) m = -n`, up to the same turns and the part edge's own turn
///   `asin(2 r_v / L)`.
///
/// Both add the tolerance policy's slack for an angle fixed by two points
/// ([`tolerance::pair_angle_slack`]).
#[derive(Clone, Copy, Debug)]
struct PairWindow {
    phi0: f64,
    half: f64,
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
    fn new(task: &Task, a: BasicContact, b: BasicContact) -> Option<Self> {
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
                    half: turns
                        + spread(2.0 * u_b.vertex_radius / len)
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

    #[inline]
    fn contains(&self, phi: f64) -> bool {
        let pi = std::f64::consts::PI;
        // distance from phi0 modulo pi, in [-pi/2, pi/2)
        let d = (phi - self.phi0 + pi / 2.0).rem_euclid(pi) - pi / 2.0;
        d.abs() <= self.half
    }
}

impl Realization {
    /// Whether the configuration test admits this realization: all its
    /// contacts' domains hold the sample and its pairs' windows its angle.
    #[inline]
    fn admits(&self, mask: &BitSet, phi: f64) -> bool {
        self.mask.is_subset(mask) && self.pairs.iter().all(|w| w.contains(phi))
    }
}

/// The analytical estimator: the domains of every basic contact of a task,
/// computed off-line in closed form from the task's bounds.
#[derive(Clone, Debug)]
pub struct AnalyticEstimator {
    config: Vec<ConfigDomain>,
    force: Vec<ContactForce>,
    states: Vec<Vec<Realization>>,
    force_err: Vector2<f64>,
    torque_err: f64,
    /// Placeholder for unused slots of a realization's cone list.
    zero_cone: ConeAt,
}

/// The analytical answer for one sample, with the intermediate sets.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AnalyticEstimate {
    /// Basic contacts (indices into [`AnalyticEstimator::basic_contacts`])
    /// whose configuration domain holds the sample.
    pub contacts_in_config: BitSet,
    /// States compatible with the configuration alone.
    pub config_candidates: StateSet,
    /// The estimate: states compatible with configuration and force.
    pub estimate: Estimate,
}

impl AnalyticEstimator {
    /// Build the domains of `task` (off-line phase).
    pub fn new(task: &Task) -> Self {
        let basic: Vec<ContactId> = task.states().basic_contacts();
        let index = |c: ContactId| basic.iter().position(|b| *b == c).unwrap_or(0);
        let states = task
            .states()
            .iter()
            .map(|(_, s)| {
                s.realizations
                    .iter()
                    .map(|r| {
                        let contacts: Vec<usize> = r.iter().map(index).collect();
                        let mask: BitSet = contacts.iter().copied().collect();
                        let ids: Vec<ContactId> = r.iter().collect();
                        let mut pairs = Vec::new();
                        for (k, a) in ids.iter().enumerate() {
                            for b in &ids[k + 1..] {
                                let (ca, cb) = (task.contacts().get(*a), task.contacts().get(*b));
                                pairs.extend(PairWindow::new(task, ca, cb));
                            }
                        }
                        Realization {
                            contacts,
                            mask,
                            pairs,
                            supersets: Vec::new(),
                        }
                    })
                    .collect::<Vec<Realization>>()
            })
            .map(|mut rs: Vec<Realization>| {
                for a in 0..rs.len() {
                    let sup: Vec<usize> = (0..rs.len())
                        .filter(|&b| b != a && rs[a].mask.is_proper_subset(&rs[b].mask))
                        .collect();
                    rs[a].supersets = sup;
                }
                rs
            })
            .collect();
        AnalyticEstimator {
            config: basic.iter().map(|&c| ConfigDomain::new(task, c)).collect(),
            force: basic.iter().map(|&c| ContactForce::new(task, c)).collect(),
            states,
            // the sensor's error plus the unbalanced wrench's bound
            force_err: {
                let e = task.uncertainty().wrench_error();
                nalgebra::Vector2::new(e[0], e[1])
            },
            torque_err: task.uncertainty().wrench_error()[2],
            zero_cone: ConeAt::default(),
        }
    }

    /// The basic contacts the estimator tests, in table order.
    pub fn basic_contacts(&self) -> Vec<ContactId> {
        self.config.iter().map(|d| d.contact).collect()
    }

    /// The configuration domain of table entry `i`.
    pub fn config_domain(&self, i: usize) -> &ConfigDomain {
        &self.config[i]
    }

    /// The realizations of state `k`, as lists of table entries.
    pub fn realizations(&self, k: StateIndex) -> Vec<Vec<usize>> {
        self.states[k.0]
            .iter()
            .map(|r| r.contacts.clone())
            .collect()
    }

    /// The force model of table entry `i`.
    pub fn contact_force(&self, i: usize) -> &ContactForce {
        &self.force[i]
    }

    /// States compatible with the configuration alone, and the contact
    /// mask behind them.
    #[inline]
    fn config_states(&self, s: &SensedSample, phi: f64, sin: f64, cos: f64) -> (StateSet, BitSet) {
        let mut mask = BitSet::new();
        for (i, d) in self.config.iter().enumerate() {
            if d.contains(s.x, s.y, sin, cos) {
                mask.insert(i);
            }
        }
        let mut set = StateSet::EMPTY;
        for (k, rs) in self.states.iter().enumerate() {
            if rs.iter().any(|r| r.admits(&mask, phi)) {
                set.insert(StateIndex(k));
            }
        }
        (set, mask)
    }

    /// The cones of the contacts in `mask` (all for `None`) at the sensed
    /// orientation.
    fn cones_at(&self, mask: Option<&BitSet>, sin: f64, cos: f64) -> Vec<Option<ConeAt>> {
        self.force
            .iter()
            .enumerate()
            .map(|(i, f)| mask.is_none_or(|m| m.contains(i)).then(|| f.at(sin, cos)))
            .collect()
    }

    /// Whether the wrench box is compatible with state `k` through one of
    /// its realizations that `admit` lets through.
    fn force_state(
        &self,
        k: usize,
        admit: impl Fn(&Realization) -> bool,
        b: &WrenchBox,
        cones: &[Option<ConeAt>],
    ) -> bool {
        let rs = &self.states[k];
        rs.iter()
            .filter(|r| admit(r))
            // a realization whose admitted superset is tested anyway
            .filter(|r| !r.supersets.iter().any(|&s| admit(&rs[s])))
            .any(|r| {
                // every contact of r is in mask, so its cone was evaluated
                if r.contacts.len() > STACK_CONTACTS {
                    let mut list: Vec<&ConeAt> = Vec::with_capacity(r.contacts.len());
                    for &i in &r.contacts {
                        let Some(c) = &cones[i] else { return true };
                        list.push(c);
                    }
                    return compatible_cones(&list, b);
                }
                let mut list: [&ConeAt; STACK_CONTACTS] = [&self.zero_cone; STACK_CONTACTS];
                for (slot, &i) in list.iter_mut().zip(&r.contacts) {
                    let Some(c) = &cones[i] else { return true };
                    *slot = c;
                }
                compatible_cones(&list[..r.contacts.len()], b)
            })
    }

    /// The full analytical answer for a sample whose values are finite.
    pub fn estimate_detailed(&self, s: &SensedSample) -> Result<AnalyticEstimate, EstimateError> {
        s.check_finite()?;
        let phi = wrap_angle(s.phi);
        let (sin, cos) = phi.sin_cos();
        let (config_candidates, mask) = self.config_states(s, phi, sin, cos);
        let candidates = if config_candidates.len() <= 1 {
            config_candidates.clone()
        } else {
            let b = WrenchBox {
                force: Vector2::new(s.fx, s.fy),
                torque: s.tau,
                force_err: self.force_err,
                torque_err: self.torque_err,
            };
            // cones only of the contacts of the admitted realizations
            let mut needed = BitSet::new();
            for k in config_candidates.iter() {
                for r in self.states[k.0].iter().filter(|r| r.admits(&mask, phi)) {
                    for &i in &r.contacts {
                        needed.insert(i);
                    }
                }
            }
            let cones = self.cones_at(Some(&needed), sin, cos);
            let mut out = StateSet::EMPTY;
            for k in config_candidates.iter() {
                if self.force_state(k.0, |r| r.admits(&mask, phi), &b, &cones) {
                    out.insert(k);
                }
            }
            out
        };
        let decision = candidates.single_state();
        Ok(AnalyticEstimate {
            contacts_in_config: mask,
            config_candidates,
            estimate: Estimate {
                candidates,
                decision,
            },
        })
    }

    /// Whether the wrench of `s` is compatible with state `k` (through any
    /// realization), ignoring the configuration: the force test alone.
    pub fn force_compatible(&self, k: StateIndex, s: &SensedSample) -> bool {
        let (sin, cos) = s.phi.sin_cos();
        let b = WrenchBox {
            force: Vector2::new(s.fx, s.fy),
            torque: s.tau,
            force_err: self.force_err,
            torque_err: self.torque_err,
        };
        let cones = self.cones_at(None, sin, cos);
        self.force_state(k.0, |_| true, &b, &cones)
    }
}

impl Estimator for AnalyticEstimator {
    fn name(&self) -> &str {
        "analytic"
    }

    fn estimate(&self, s: &SensedSample) -> Result<Estimate, EstimateError> {
        Ok(self.estimate_detailed(s)?.estimate)
    }

    fn config_candidates(&self, s: &SensedSample) -> Option<Result<StateSet, EstimateError>> {
        Some(self.estimate_detailed(s).map(|e| e.config_candidates))
    }
}
