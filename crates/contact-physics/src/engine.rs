//! The rapier world of one motion: the part as a dynamic convex polygon,
//! each real environment edge as a fixed segment, built from one draw of
//! the task's deviations; stepping it under a wrench the caller applies;
//! reading its contact points back.
//!
//! Units: the engine works in the task's units, millimetres and seconds,
//! with masses in tonnes, so that its forces are newtons and its torques
//! newton-millimetres (1 t mm/s^2 = 1 N). Gravity is zero: the task plane is
//! horizontal, or the wrench is gravity-compensated, as the quasi-static
//! model assumes (the coupling balances the contacts alone).

use crate::motions::EngineSettings;
use contact_model::cspace::{Geometry, Pose};
use contact_model::{Environment, Part};
use nalgebra::{Point2, Vector2};
use rapier2d_f64::prelude::*;

/// One contact point the engine reports between the part and an
/// environment edge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EngineContact {
    /// The environment edge (index into the task's environment edges).
    pub edge: usize,
    /// Contact point on the part, world frame, mm.
    pub on_part: Point2<f64>,
    /// Contact point on the edge, world frame, mm.
    pub on_edge: Point2<f64>,
    /// Signed distance along the normal, mm (negative: penetration).
    pub dist: f64,
    /// Force on the part over the last step, world frame, N (normal and
    /// friction impulses divided by the step).
    pub force: Vector2<f64>,
}

/// The engine's state of one motion.
pub struct World {
    world: PhysicsWorld,
    part: RigidBodyHandle,
    part_collider: ColliderHandle,
    /// Collider of each real environment edge, with the edge's index.
    edges: Vec<(ColliderHandle, usize)>,
    dt: f64,
}

fn v(p: Vector2<f64>) -> Vector {
    Vector::new(p.x, p.y)
}

fn na(p: Vector) -> Vector2<f64> {
    Vector2::new(p.x, p.y)
}

impl World {
    /// The world of the actual geometry `geom` (part vertices in the part
    /// frame, environment points in the world), the part at `pose`, with
    /// Coulomb coefficient `friction` on every contact and the part's mass
    /// `mass` in tonnes, stepping `dt` seconds at a time. `None` if the
    /// part polygon is degenerate.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        part: &Part,
        env: &Environment,
        geom: &Geometry,
        pose: &Pose,
        friction: f64,
        mass: f64,
        settings: &EngineSettings,
        dt: f64,
    ) -> Option<World> {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::ZERO;
        let p = &mut world.integration_parameters;
        p.dt = dt;
        p.length_unit = settings.length_unit;
        p.normalized_allowed_linear_error = settings.allowed_error / settings.length_unit;
        p.normalized_prediction_distance = settings.prediction_distance / settings.length_unit;
        p.normalized_max_corrective_velocity =
            settings.max_corrective_velocity / settings.length_unit;
        p.num_solver_iterations = settings.solver_iterations;
        p.contact_softness = SpringCoefficients::new(settings.contact_hz, settings.contact_damping);
        p.static_contact_softness =
            SpringCoefficients::new(settings.contact_hz, settings.contact_damping);
        // Labels read the contact points every step: never recycle stale ones.
        p.contact_recycling = false;
        let _ = part;

        let iso: rapier2d_f64::math::Pose = (*pose).into();
        let body = RigidBodyBuilder::dynamic()
            .pose(iso)
            .can_sleep(false)
            .build();
        let pts: Vec<Vector> = geom.part.iter().map(|q| v(*q)).collect();
        let collider = ColliderBuilder::convex_polyline(pts)?
            .mass(mass)
            .friction(friction)
            .friction_combine_rule(CoefficientCombineRule::Min)
            .restitution(0.0)
            .build();
        let (part_h, part_c) = world.insert(body, collider);

        let mut edges = Vec::new();
        for (e, ed) in env.edges().iter().enumerate() {
            if !ed.real {
                continue;
            }
            let (a, b) = (geom.points[ed.start], geom.points[ed.end]);
            let c = ColliderBuilder::segment(v(a.coords), v(b.coords))
                .friction(friction)
                .friction_combine_rule(CoefficientCombineRule::Min)
                .restitution(0.0)
                .build();
            edges.push((world.insert_collider(c, None), e));
        }
        Some(World {
            world,
            part: part_h,
            part_collider: part_c,
            edges,
            dt,
        })
    }

    /// The engine's time step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The part's pose (part frame in the world).
    pub fn pose(&self) -> Pose {
        (*self.world.bodies[self.part].position()).into()
    }

    /// The part's velocity at world point `p`, mm/s, and its angular
    /// velocity, rad/s.
    pub fn velocity_at(&self, p: &Point2<f64>) -> (Vector2<f64>, f64) {
        let b = &self.world.bodies[self.part];
        (na(b.velocity_at_point(v(p.coords))), b.angvel())
    }

    /// One engine step with the force `force` (N, world frame) applied at
    /// world point `at` and the torque `torque` (N mm) on the part.
    pub fn step(&mut self, force: Vector2<f64>, at: &Point2<f64>, torque: f64) {
        let b = &mut self.world.bodies[self.part];
        b.reset_forces(true);
        b.reset_torques(true);
        b.add_force_at_point(v(force), v(at.coords), true);
        b.add_torque(torque, true);
        self.world.step();
    }

    /// The contact points of the last step (speculative ones included:
    /// filter on [`EngineContact::dist`]).
    pub fn contacts(&self, out: &mut Vec<EngineContact>) {
        out.clear();
        let inv_dt = 1.0 / self.dt;
        for &(c, edge) in &self.edges {
            let Some(pair) = self.world.narrow_phase.contact_pair(self.part_collider, c) else {
                continue;
            };
            let part_first = pair.collider1 == self.part_collider;
            let (p1, p2) = {
                let c1 = &self.world.colliders[pair.collider1];
                let c2 = &self.world.colliders[pair.collider2];
                (*c1.position(), *c2.position())
            };
            for m in pair.manifolds() {
                let n1 = p1.transform_vector(m.local_n1);
                for pt in &m.points {
                    let w1 = p1.transform_point(pt.local_p1);
                    let w2 = p2.transform_point(pt.local_p2);
                    let tangent = Vector::new(-n1.y, n1.x);
                    // impulses act on collider 1 along -n1 (pushing it out)
                    let imp = -(n1 * pt.data.impulse + tangent * pt.data.tangent_impulse.x);
                    let (on_part, on_edge, f) = if part_first {
                        (w1, w2, imp)
                    } else {
                        (w2, w1, -imp)
                    };
                    out.push(EngineContact {
                        edge,
                        on_part: Point2::new(on_part.x, on_part.y),
                        on_edge: Point2::new(on_edge.x, on_edge.y),
                        dist: pt.dist,
                        force: na(f) * inv_dt,
                    });
                }
            }
        }
    }
}

impl World {
    /// The part's mass, t, and its moment of inertia about its centre of
    /// mass, t mm^2.
    pub fn mass_inertia(&self) -> (f64, f64) {
        let m = &self.world.bodies[self.part].mass_properties().local_mprops;
        (m.mass(), m.principal_inertia())
    }

    /// The part's centre of mass, world frame, mm.
    pub fn center_of_mass(&self) -> Point2<f64> {
        let c = self.world.bodies[self.part].mass_properties().world_com;
        Point2::new(c.x, c.y)
    }

    /// The part's linear velocity (of its centre of mass), mm/s, and
    /// angular velocity, rad/s.
    pub fn velocity(&self) -> (Vector2<f64>, f64) {
        let b = &self.world.bodies[self.part];
        (na(b.linvel()), b.angvel())
    }
}
