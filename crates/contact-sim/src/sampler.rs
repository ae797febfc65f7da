//! The sampler: one sample drawn (deviations, configuration, forces,
//! sensed values).
//!
//! This is the hot loop of the simulator. It follows the procedure written
//! in the crate docs step by step; the only shortcut is for cells without a
//! free coordinate (states whose every realization has three contacts or
//! more: C-vertices), where every configuration try of one draw of the
//! deviations places the part at the same pose: there each realization is checked
//! once, and the outcome of the `config_tries` tries is drawn directly from
//! its exact law (see [`Simulator::sample_fixed`]).

use crate::sample::{ContactTruth, Sample, Truth};
use crate::{SimError, Simulator};
use contact_model::BasicContact;
use contact_model::cspace::{Geometry, Pose, place, realizes};
use contact_model::geometry::{cross, rotate};
use contact_model::kinematics::{gripper_pose, sensed_pose, wrench_in_gripper};
use contact_model::task::Task;
use contact_model::{ContactSet, Deviations, SensedSample, StateIndex};
use nalgebra::Vector2;
use rand::{Rng, RngExt};

/// Most realizations of one state the fixed-cell shortcut handles at once;
/// states with more take the general loop (as do states with a realization
/// of fewer than three contacts, such as block-corner's seated state, two of
/// whose six realizations are pairs with a free orientation).
const MAX_FIXED: usize = 8;
/// Most contacts of one realization whose weights live on the stack.
const MAX_WEIGHTS: usize = 8;

/// Whether every realization of every state is a cell without a free
/// coordinate (three or more contacts, which fix the pose under any
/// deviation), per state.
pub(crate) fn fixed_cells(task: &Task) -> Vec<bool> {
    task.states()
        .iter()
        .map(|(_, s)| {
            s.realizations.len() <= MAX_FIXED && s.realizations.iter().all(|r| r.len() >= 3)
        })
        .collect()
}

/// Overwrite `geom` with the actual geometry under `dev`; the same as
/// [`Geometry::actual`] without allocating.
pub(crate) fn set_actual(geom: &mut Geometry, task: &Task, dev: &Deviations) {
    geom.set(task.part(), task.environment(), Some(dev));
}

impl Simulator<'_> {
    /// Draw one sample of `state`, using `geom` as scratch space for the
    /// actual geometry.
    pub(crate) fn sample_with<R: Rng + ?Sized>(
        &self,
        state: StateIndex,
        rng: &mut R,
        geom: &mut Geometry,
    ) -> Result<Sample, SimError> {
        let task = self.task;
        if state.0 >= task.states().len() {
            return Err(SimError::NoSuchState(state.0));
        }
        if self.fixed[state.0] {
            return self.sample_fixed(state, rng, geom);
        }
        let st = task.states().get(state);
        let u = task.uncertainty();
        let scene = task.scene();
        for _ in 0..self.deviation_tries {
            let dev = Deviations::draw(u, task.n_vertices(), task.environment(), rng);
            set_actual(geom, task, &dev);
            for _ in 0..self.config_tries {
                let k = if st.realizations.len() == 1 {
                    0
                } else {
                    rng.random_range(0..st.realizations.len())
                };
                let set = &st.realizations[k];
                let (u_phi, u_along) = (rng.random::<f64>(), rng.random::<f64>());
                let Some(pose) = place(&scene, geom, set, u_phi, u_along) else {
                    continue;
                };
                if !realizes(&scene, geom, set, &pose) {
                    continue;
                }
                return Ok(self.finish(state, set.clone(), pose, geom, dev, rng));
            }
        }
        Err(self.unreachable(state))
    }

    /// [`Self::sample_with`] for a state whose realizations are all cells
    /// without a free coordinate. A try picks a realization uniformly (of
    /// `m`) and places the block at the one pose that realization has; so
    /// with `v` of them valid under this draw of the deviations, all
    /// `config_tries` tries fail with probability `(1 - v/m)^config_tries`,
    /// and otherwise the accepted realization is uniform among the valid
    /// ones. Drawing exactly that is the same distribution as the general
    /// loop, without repeating the same placement up to `config_tries`
    /// times.
    fn sample_fixed<R: Rng + ?Sized>(
        &self,
        state: StateIndex,
        rng: &mut R,
        geom: &mut Geometry,
    ) -> Result<Sample, SimError> {
        let task = self.task;
        let st = task.states().get(state);
        let m = st.realizations.len();
        if self.config_tries == 0 || m == 0 {
            return Err(self.unreachable(state));
        }
        let u = task.uncertainty();
        let scene = task.scene();
        let mut valid: [(usize, Pose); MAX_FIXED] = [(0, Pose::identity()); MAX_FIXED];
        for _ in 0..self.deviation_tries {
            let dev = Deviations::draw(u, task.n_vertices(), task.environment(), rng);
            set_actual(geom, task, &dev);
            let mut v = 0;
            for (r, set) in st.realizations.iter().enumerate() {
                // no free place along a line; where the contacts fix the
                // orientation at several values, the first is taken
                if let Some(pose) = place(&scene, geom, set, 0.0, 0.5)
                    && realizes(&scene, geom, set, &pose)
                {
                    valid[v] = (r, pose);
                    v += 1;
                }
            }
            if v == 0 {
                continue;
            }
            if v < m {
                let p_all_fail = (1.0 - v as f64 / m as f64).powf(self.config_tries as f64);
                if rng.random::<f64>() < p_all_fail {
                    continue;
                }
            }
            let k = if v == 1 { 0 } else { rng.random_range(0..v) };
            let (r, pose) = valid[k];
            return Ok(self.finish(state, st.realizations[r].clone(), pose, geom, dev, rng));
        }
        Err(self.unreachable(state))
    }

    fn unreachable(&self, state: StateIndex) -> SimError {
        let st = self.task.states().get(state);
        SimError::Unreachable {
            number: st.number,
            name: st.name.clone(),
            tries: self.config_tries * self.deviation_tries,
        }
    }

    /// A sample of `state` at a configuration given from outside (such as
    /// a physics engine's pose and contact set): forces drawn from the
    /// model's law at the contacts of `set` in the geometry of `dev`, and
    /// sensed with `dev`'s positioning and sensor errors. Nothing about
    /// `pose` is checked: the caller vouches that it realizes `set`.
    pub fn sample_at<R: Rng + ?Sized>(
        &self,
        state: StateIndex,
        set: &ContactSet,
        pose: &Pose,
        dev: &Deviations,
        rng: &mut R,
    ) -> Sample {
        let geom = Geometry::actual(self.task.part(), self.task.environment(), dev);
        self.finish(state, set.clone(), *pose, &geom, dev.clone(), rng)
    }

    /// Forces and sensed values of a placed configuration.
    fn finish<R: Rng + ?Sized>(
        &self,
        state: StateIndex,
        set: ContactSet,
        pose: Pose,
        geom: &Geometry,
        dev: Deviations,
        rng: &mut R,
    ) -> Sample {
        let task = self.task;
        let u = task.uncertainty();
        let half_cone = dev.friction.atan();
        let mut contacts: Vec<ContactTruth> = Vec::with_capacity(set.len());
        contacts.extend(set.iter().map(|c| {
            // the force pushes along the normal of the flat feature: the
            // environment edge's, or the part edge's (into the part), or for
            // a vertex on a corner one drawn uniformly between the normals
            // both corners admit
            let contact = task.contacts().get(c);
            let (point, mut n) = geom.contact_frame(&pose, contact);
            if let BasicContact::VertexVertex { .. } = contact {
                // a vertex on a corner: any normal both corners admit
                let (lo, hi) = geom.normal_arc(&pose, contact);
                n = rotate(
                    &lo,
                    cross(&lo, &hi).atan2(lo.dot(&hi)) * rng.random::<f64>(),
                );
            }
            let beta = half_cone * (2.0 * rng.random::<f64>() - 1.0);
            ContactTruth {
                contact: c,
                point,
                force: rotate(&n, beta),
            }
        }));
        // random non-negative weights; redraw in the (measure-zero) case of
        // a vanishing sum
        if contacts.len() <= MAX_WEIGHTS {
            let mut w = [0.0; MAX_WEIGHTS];
            let w = &mut w[..contacts.len()];
            weigh(&mut contacts, w, u.force_magnitude, rng);
        } else {
            let mut w = vec![0.0; contacts.len()];
            weigh(&mut contacts, &mut w, u.force_magnitude, rng);
        }
        let grasp = task.part().grasp();
        let gripper = gripper_pose(&pose, &grasp, &dev);
        let wrench = wrench_in_gripper(&gripper, contacts.iter().map(|c| (&c.point, &c.force)));
        let sensed_pose = sensed_pose(&gripper, &grasp, &dev);
        let sensed = SensedSample {
            x: sensed_pose.translation.vector.x,
            y: sensed_pose.translation.vector.y,
            phi: sensed_pose.rotation.angle(),
            fx: wrench[0] + dev.sensor[0],
            fy: wrench[1] + dev.sensor[1],
            tau: wrench[2] + dev.sensor[2],
        };
        Sample {
            state,
            sensed,
            truth: Truth {
                pose,
                gripper,
                realization: set,
                contacts,
                wrench,
                deviations: dev,
            },
        }
    }
}

/// Combine the unit contact forces of `contacts` with random non-negative
/// weights (one contact: weight 1) and scale the total to a magnitude drawn
/// uniformly in `magnitude` (N). `w` is scratch space, one per contact.
fn weigh<R: Rng + ?Sized>(
    contacts: &mut [ContactTruth],
    w: &mut [f64],
    magnitude: (f64, f64),
    rng: &mut R,
) {
    for _ in 0..100 {
        if contacts.len() == 1 {
            w[0] = 1.0;
        } else {
            for x in w.iter_mut() {
                *x = rng.random::<f64>();
            }
        }
        let total: Vector2<f64> = contacts
            .iter()
            .zip(w.iter())
            .map(|(c, w)| c.force * *w)
            .sum();
        if total.norm() > 1e-9 {
            let m = magnitude.0 + (magnitude.1 - magnitude.0) * rng.random::<f64>();
            let scale = m / total.norm();
            for (c, w) in contacts.iter_mut().zip(w.iter()) {
                c.force *= w * scale;
            }
            return;
        }
    }
    debug_assert!(false, "contact forces that always cancel");
}

#[cfg(test)]
mod tests {
    use super::*;

    fn task() -> Task {
        let text = include_str!("../../../data/tasks/block-corner.toml");
        Task::from_toml_str(text, "block-corner.toml").expect("default task")
    }

    #[test]
    fn set_actual_equals_geometry_actual() {
        let t = task();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let mut g = Geometry::nominal(t.part(), t.environment());
        for _ in 0..20 {
            let d = Deviations::draw(t.uncertainty(), t.n_vertices(), t.environment(), &mut rng);
            set_actual(&mut g, &t, &d);
            assert_eq!(g, Geometry::actual(t.part(), t.environment(), &d));
        }
    }

    #[test]
    fn no_state_of_the_default_task_is_all_fixed_cells() {
        // the seated state is also realized by two pairs (A in the corner
        // under an obtuse corner, B and D under an acute one)
        let t = task();
        assert!(fixed_cells(&t).iter().all(|f| !f));
    }

    #[test]
    fn fixed_cell_states_exist_on_the_peg_in_hole_task() {
        let text = include_str!("../../../data/tasks/peg-in-hole.toml");
        let t = Task::from_toml_str(text, "peg-in-hole.toml").expect("peg task");
        assert!(fixed_cells(&t).iter().any(|f| *f));
    }

    /// The fixed-cell shortcut draws the same distribution as the general
    /// loop: compare the frequency of each realization of the seated state
    /// and the means of a few deviations and sensed values (within 5
    /// standard errors; the seeds are fixed, so the test is deterministic).
    #[test]
    fn fixed_cell_shortcut_has_the_distribution_of_the_general_loop() {
        let text = include_str!("../../../data/tasks/peg-in-hole.toml");
        let t = Task::from_toml_str(text, "peg-in-hole.toml").expect("peg task");
        let f = fixed_cells(&t);
        // the first fixed-cell state that a balanced set draws (one found
        // only at the extremes of the bounds is too rare for the loop)
        let seated = StateIndex(
            (0..f.len())
                .find(|&i| {
                    f[i] && t.states().get(StateIndex(i)).occurrence
                        != contact_model::Occurrence::AtExtremes
                })
                .expect("a fixed-cell state"),
        );
        let fast = Simulator::new(&t);
        let mut slow = Simulator::new(&t);
        slow.fixed = vec![false; t.states().len()];
        let n = 3000;
        let a = fast.of_state(seated, n, 21).expect("fast");
        let b = slow.of_state(seated, n, 22).expect("slow");
        let st = t.states().get(seated);
        for r in &st.realizations {
            let pa = a.iter().filter(|s| s.truth.realization == *r).count() as f64 / n as f64;
            let pb = b.iter().filter(|s| s.truth.realization == *r).count() as f64 / n as f64;
            let _ = &st;
            let se = ((pa * (1.0 - pa) + pb * (1.0 - pb)) / n as f64)
                .sqrt()
                .max(1e-3);
            assert!(
                (pa - pb).abs() < 5.0 * se,
                "realization {r:?}: {pa} vs {pb}"
            );
        }
        type Stat = (&'static str, fn(&Sample) -> f64);
        let stats: [Stat; 5] = [
            ("first edge offset", |s| s.truth.deviations.edge_offset[0]),
            ("second edge turn", |s| s.truth.deviations.edge_turn[1]),
            ("x", |s| s.sensed.x),
            ("phi", |s| s.sensed.phi),
            ("tau", |s| s.sensed.tau),
        ];
        for (name, f) in stats {
            let mean_var = |v: &[Sample]| {
                let m = v.iter().map(f).sum::<f64>() / v.len() as f64;
                let var = v.iter().map(|s| (f(s) - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64;
                (m, var)
            };
            let ((ma, va), (mb, vb)) = (mean_var(&a), mean_var(&b));
            let se = ((va + vb) / n as f64).sqrt();
            assert!(
                (ma - mb).abs() < 5.0 * se + 1e-12,
                "{name}: {ma} vs {mb} (se {se})"
            );
        }
    }

    use rand::SeedableRng;
}
