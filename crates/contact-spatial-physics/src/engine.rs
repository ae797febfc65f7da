//! The rapier world of one motion: the part as a dynamic convex collider
//! of its deviated vertices (mass and inertia from the motions file), the
//! environment as fixed convex pieces ([`crate::pieces`]); stepping it
//! under a wrench the caller applies; reading its contact points and the
//! contacts' total wrench back.
//!
//! Units: the engine works in the task's units, millimetres and seconds,
//! with masses in tonnes, so that its forces are newtons and its torques
//! newton-millimetres (1 t mm/s^2 = 1 N). Gravity is zero: the wrench is
//! gravity-compensated, as the quasi-static model assumes (the coupling
//! balances the contacts alone).

use crate::motions::{EngineSettings, Robot};
use crate::pieces::Piece;
use nalgebra::{Isometry3, Matrix3, Point3, Vector3};
use rapier3d_f64::prelude::*;

/// One contact point the engine reports between the part and a piece.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EngineContact {
    /// The piece (an index into the pieces the world was built from).
    pub piece: usize,
    /// Contact point on the part, world frame, mm.
    pub on_part: Point3<f64>,
    /// Contact point on the piece, world frame, mm.
    pub on_piece: Point3<f64>,
    /// Signed distance along the normal, mm (negative: penetration).
    pub dist: f64,
    /// The normal impulse of the last engine step, N s (positive: the
    /// contact pushed).
    pub impulse: f64,
}

/// The world cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EngineError {
    /// The part's moved vertices span no volume.
    #[error("the part's deviated vertices have no convex hull with a volume")]
    Part,
    /// A piece's corners span no volume.
    #[error("piece {0} of the environment has no convex hull with a volume")]
    Piece(usize),
}

/// The engine's state of one motion.
pub struct World {
    world: PhysicsWorld,
    part: RigidBodyHandle,
    part_collider: ColliderHandle,
    pieces: Vec<ColliderHandle>,
    dt: f64,
    mass: f64,
    /// The part's inertia tensor about its centre of mass, part frame,
    /// t mm^2.
    inertia: Matrix3<f64>,
    /// What the last step started from and applied: linear and angular
    /// velocity, the force and the torque about the centre of mass.
    last: [Vector3<f64>; 4],
}

fn v(p: Vector3<f64>) -> Vector {
    Vector::new(p.x, p.y, p.z)
}

fn na(p: Vector) -> Vector3<f64> {
    Vector3::new(p.x, p.y, p.z)
}

impl World {
    /// The world of the part with vertices `part` (part frame, moved by
    /// the deviations) at `pose`, among the fixed `pieces`, with Coulomb
    /// coefficient `friction` on every contact, the robot's part mass (the
    /// inertia the hull's, of uniform density), stepping `dt` seconds at a
    /// time.
    pub fn new(
        part: &[Point3<f64>],
        pieces: &[Piece],
        pose: &Isometry3<f64>,
        friction: f64,
        robot: &Robot,
        settings: &EngineSettings,
        dt: f64,
    ) -> Result<World, EngineError> {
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

        let pts: Vec<Vector> = part.iter().map(|q| v(q.coords)).collect();
        let shape = SharedShape::convex_hull(&pts).ok_or(EngineError::Part)?;
        let mut mass_properties = shape.mass_properties(1.0);
        mass_properties.set_mass(robot.mass, true);
        let i = mass_properties.reconstruct_inertia_matrix();
        let inertia = Matrix3::from_fn(|r, c| i.col(c)[r]);
        let iso: rapier3d_f64::math::Pose = (*pose).into();
        let body = RigidBodyBuilder::dynamic()
            .pose(iso)
            .can_sleep(false)
            .build();
        let collider = ColliderBuilder::new(shape)
            .mass_properties(mass_properties)
            .friction(friction)
            .friction_combine_rule(CoefficientCombineRule::Min)
            .restitution(0.0)
            .build();
        let (part_h, part_c) = world.insert(body, collider);

        let mut handles = Vec::with_capacity(pieces.len());
        for (k, piece) in pieces.iter().enumerate() {
            let pts: Vec<Vector> = piece.points.iter().map(|q| v(q.coords)).collect();
            let c = ColliderBuilder::convex_hull(&pts)
                .ok_or(EngineError::Piece(k))?
                .friction(friction)
                .friction_combine_rule(CoefficientCombineRule::Min)
                .restitution(0.0)
                .build();
            handles.push(world.insert_collider(c, None));
        }
        Ok(World {
            world,
            part: part_h,
            part_collider: part_c,
            pieces: handles,
            dt,
            mass: robot.mass,
            inertia,
            last: [Vector3::zeros(); 4],
        })
    }

    /// The engine's time step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The part's pose (part frame in the world).
    pub fn pose(&self) -> Isometry3<f64> {
        (*self.world.bodies[self.part].position()).into()
    }

    /// The part's velocity at world point `p`, mm/s, and its angular
    /// velocity, rad/s (world frame).
    pub fn velocity_at(&self, p: &Point3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let b = &self.world.bodies[self.part];
        (na(b.velocity_at_point(v(p.coords))), na(b.angvel()))
    }

    /// The part's centre of mass, world frame, mm.
    pub fn center_of_mass(&self) -> Point3<f64> {
        Point3::from(na(self.world.bodies[self.part].mass_properties().world_com))
    }

    /// The part's largest principal moment of inertia about its centre of
    /// mass, t mm^2.
    pub fn largest_moment(&self) -> f64 {
        self.inertia.symmetric_eigenvalues().max()
    }

    /// The part's inertia tensor about its centre of mass, world frame,
    /// t mm^2.
    fn world_inertia(&self) -> Matrix3<f64> {
        let r = self.pose().rotation.to_rotation_matrix();
        r.matrix() * self.inertia * r.matrix().transpose()
    }

    /// One engine step with the force `force` (N, world frame) applied at
    /// world point `at` and the torque `torque` (N mm, world frame) on the
    /// part.
    pub fn step(&mut self, force: Vector3<f64>, at: &Point3<f64>, torque: Vector3<f64>) {
        let com = self.center_of_mass();
        let b = &mut self.world.bodies[self.part];
        self.last = [
            na(b.linvel()),
            na(b.angvel()),
            force,
            torque + (at - com).cross(&force),
        ];
        b.reset_forces(true);
        b.reset_torques(true);
        b.add_force_at_point(v(force), v(at.coords), true);
        b.add_torque(v(torque), true);
        self.world.step();
    }

    /// The contacts' total wrench on the part over the last step: the
    /// force (N, world frame) and the torque about the world point `about`
    /// (N mm), from the change of the part's momentum less what
    /// [`World::step`] applied (no other force acts on it).
    pub fn contact_wrench(&self, about: &Point3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let b = &self.world.bodies[self.part];
        let [v0, w0, f, t] = self.last;
        let fc = (na(b.linvel()) - v0) * (self.mass / self.dt) - f;
        let tc_com = self.world_inertia() * (na(b.angvel()) - w0) / self.dt - t;
        // the torque about `about` of the force through the centre of mass
        let tc = tc_com + (self.center_of_mass() - about).cross(&fc);
        (fc, tc)
    }

    /// The contact points of the last step (speculative ones included:
    /// filter on [`EngineContact::dist`] and [`EngineContact::impulse`]).
    pub fn contacts(&self, out: &mut Vec<EngineContact>) {
        out.clear();
        for (piece, &c) in self.pieces.iter().enumerate() {
            let Some(pair) = self.world.narrow_phase.contact_pair(self.part_collider, c) else {
                continue;
            };
            let part_first = pair.collider1 == self.part_collider;
            let p1 = *self.world.colliders[pair.collider1].position();
            let p2 = *self.world.colliders[pair.collider2].position();
            for m in pair.manifolds() {
                for pt in &m.points {
                    let w1 = na(p1.transform_point(pt.local_p1));
                    let w2 = na(p2.transform_point(pt.local_p2));
                    let (on_part, on_piece) = if part_first { (w1, w2) } else { (w2, w1) };
                    out.push(EngineContact {
                        piece,
                        on_part: Point3::from(on_part),
                        on_piece: Point3::from(on_piece),
                        dist: pt.dist,
                        impulse: pt.data.impulse,
                    });
                }
            }
        }
    }

    /// Put the part at `pose`, at rest (before the first step: the
    /// start pose's tries).
    pub fn place(&mut self, pose: &Isometry3<f64>) {
        let b = &mut self.world.bodies[self.part];
        b.set_position((*pose).into(), true);
        b.set_linvel(Vector::ZERO, true);
        b.set_angvel(Vector::ZERO, true);
    }

    /// The least distance between the part at its body's pose and any
    /// piece, mm (0 when they touch or overlap: parry's distance).
    pub fn clearance(&self) -> f64 {
        let part = &self.world.colliders[self.part_collider];
        // the body's pose, which [`World::place`] set: the collider's own
        // follows it only at the next step
        let at = *self.world.bodies[self.part].position();
        self.pieces
            .iter()
            .map(|&c| {
                let piece = &self.world.colliders[c];
                rapier3d_f64::parry::query::distance(
                    &at,
                    part.shape(),
                    piece.position(),
                    piece.shape(),
                )
                .map_or(0.0, |d| d.distance)
            })
            .fold(f64::INFINITY, f64::min)
    }
}
