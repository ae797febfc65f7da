//! The on-line analytical estimate: configuration first, force when more
//! than one state remains (the order of the paper).

use crate::config::ConfigDomain;
use crate::force::{ConeAt, ContactForce, MAX_CONTACTS, WrenchBox, compatible_cones};
use contact_model::geometry::wrap_angle;
use contact_model::{
    BasicContact, ContactSet, Estimate, EstimateError, Estimator, SensedSample, StateIndex,
    StateSet, Task,
};
use nalgebra::Vector2;

/// One realization of a state: its contacts as indices into the
/// estimator's basic-contact table, and as a bit mask over that table.
#[derive(Clone, Debug)]
struct Realization {
    contacts: Vec<usize>,
    mask: u64,
    /// Orientation windows of its pairs of contacts on one edge.
    pairs: Vec<PairWindow>,
}

/// Two contacts on one edge hold together only near one orientation: with
/// `u = v_1 - v_2`, `n . R(phi_s + eps - psi) (u + delta_12) = 0`, where the
/// turn `eps` (slip minus orientation error), the edge turn `psi` and the
/// vertex deviations are shared by both contacts. So the sensed `phi_s` is
/// within `eps_max + psi_max + asin(2 r_v / |u|)` of the nominal pair angle
/// (modulo pi). A necessary condition, hence sound, and tighter than the
/// two contacts' domains tested separately.
#[derive(Clone, Copy, Debug)]
struct PairWindow {
    phi0: f64,
    half: f64,
}

impl PairWindow {
    fn new(task: &Task, a: BasicContact, b: BasicContact) -> Self {
        let u_b = &task.uncertainty;
        let u = task.block.vertices[a.vertex] - task.block.vertices[b.vertex];
        let n = task.edges[a.edge].normal.into_inner();
        let phi0 = (-n.dot(&u)).atan2(n.dot(&contact_model::geometry::perp(&u)));
        let ratio = 2.0 * u_b.vertex_radius / u.norm();
        let spread = if ratio >= 1.0 {
            std::f64::consts::FRAC_PI_2
        } else {
            ratio.asin()
        };
        PairWindow {
            phi0,
            half: u_b.slip_turn + u_b.position_turn + u_b.edge_turn + spread + 1e-12,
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
    fn admits(&self, mask: u64, phi: f64) -> bool {
        self.mask & mask == self.mask && self.pairs.iter().all(|w| w.contains(phi))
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
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AnalyticEstimate {
    /// Basic contacts (bits over [`AnalyticEstimator::basic_contacts`])
    /// whose configuration domain holds the sample.
    pub contacts_in_config: u64,
    /// The estimate.
    pub estimate: Estimate,
}

impl AnalyticEstimator {
    /// Build the domains of `task` (off-line phase).
    pub fn new(task: &Task) -> Self {
        let basic: Vec<BasicContact> = task.states().basic_contacts();
        let index = |c: BasicContact| basic.iter().position(|b| *b == c).unwrap_or(0);
        let states = task
            .states()
            .iter()
            .map(|(_, s)| {
                s.realizations
                    .iter()
                    .map(|r: &ContactSet| {
                        let contacts: Vec<usize> = r.iter().map(index).collect();
                        let mask = contacts.iter().fold(0u64, |m, &i| m | (1 << i));
                        let mut pairs = Vec::new();
                        for e in 0..contact_model::contacts::N_EDGES {
                            let on: Vec<BasicContact> = r.on_edge(e).collect();
                            for (k, a) in on.iter().enumerate() {
                                for b in &on[k + 1..] {
                                    pairs.push(PairWindow::new(task, *a, *b));
                                }
                            }
                        }
                        Realization {
                            contacts,
                            mask,
                            pairs,
                        }
                    })
                    .collect()
            })
            .collect();
        AnalyticEstimator {
            config: basic.iter().map(|&c| ConfigDomain::new(task, c)).collect(),
            force: basic.iter().map(|&c| ContactForce::new(task, c)).collect(),
            states,
            force_err: task.uncertainty.sensor_force,
            torque_err: task.uncertainty.sensor_torque,
            zero_cone: ConeAt::default(),
        }
    }

    /// The basic contacts the estimator tests, in table order.
    pub fn basic_contacts(&self) -> Vec<BasicContact> {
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
    fn config_states(&self, s: &SensedSample, phi: f64, sin: f64, cos: f64) -> (StateSet, u64) {
        let mut mask = 0u64;
        for (i, d) in self.config.iter().enumerate() {
            if d.contains(s.x, s.y, sin, cos) {
                mask |= 1 << i;
            }
        }
        let mut set = StateSet::EMPTY;
        for (k, rs) in self.states.iter().enumerate() {
            if rs.iter().any(|r| r.admits(mask, phi)) {
                set.insert(StateIndex(k));
            }
        }
        (set, mask)
    }

    /// The cones of the contacts in `mask` at the sensed orientation.
    fn cones_at(&self, mask: u64, sin: f64, cos: f64) -> Vec<Option<ConeAt>> {
        self.force
            .iter()
            .enumerate()
            .map(|(i, f)| (mask & (1 << i) != 0).then(|| f.at(sin, cos)))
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
        self.states[k].iter().filter(|r| admit(r)).any(|r| {
            if r.contacts.len() > MAX_CONTACTS {
                return true; // beyond the exact test: stay sound
            }
            // every contact of r is in mask, so its cone was evaluated
            let mut list: [&ConeAt; MAX_CONTACTS] = [&self.zero_cone; MAX_CONTACTS];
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
            config_candidates
        } else {
            let b = WrenchBox {
                force: Vector2::new(s.fx, s.fy),
                torque: s.tau,
                force_err: self.force_err,
                torque_err: self.torque_err,
            };
            let cones = self.cones_at(mask, sin, cos);
            let mut out = StateSet::EMPTY;
            for k in config_candidates.iter() {
                if self.force_state(k.0, |r| r.admits(mask, phi), &b, &cones) {
                    out.insert(k);
                }
            }
            out
        };
        Ok(AnalyticEstimate {
            contacts_in_config: mask,
            estimate: Estimate {
                candidates,
                config_candidates,
                decision: candidates.single_state(),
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
        let cones = self.cones_at(u64::MAX, sin, cos);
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
}
