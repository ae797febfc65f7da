//! Soundness on random tasks (proptest): a random convex part (a box or
//! a prism over a regular polygon, random dimensions) in a random corner
//! (three planes whose normals are the axes each tilted by up to 20
//! degrees about a random axis: not orthogonal) or a random chamfered
//! rectangular hole (random clearance, chamfer width and depth, depth),
//! with random uncertainty bounds (each zero now and then); the
//! formations derived (a quick search), a few samples of each drawn, and
//! the true formation never excluded. A few cases by default (seconds);
//! many more `-- --ignored`. The test can fail: the estimator of the
//! same task with its bounds shrunk excludes true formations
//! (`shrunk_bounds_make_exclusions`).

use crate::run::{Outcome, check};
use contact_spatial::task::{
    ObstacleSpec, PartSpec, SamplingSpec, SpatialTaskSpec, TaskKind, UncertaintySpec,
};
use contact_spatial::{Formations, Search, SpatialTask};
use contact_spatial_domains::SpatialAnalytic;
use nalgebra::{Matrix3, Point3, Unit, UnitQuaternion, Vector3};
use proptest::prelude::*;

/// The part: a prism over a regular `n`-gon of circumradius `r` (x and y
/// scaled by `scale`; `n = 4` is a box), height `h`, base centre at the
/// part frame's origin, gripped at the middle of its top.
#[derive(Clone, Debug)]
pub struct Part {
    n: usize,
    r: f64,
    scale: (f64, f64),
    h: f64,
}

impl Part {
    fn vertices(&self) -> Vec<Point3<f64>> {
        let ring = |z: f64| {
            (0..self.n).map(move |k| {
                let a = std::f64::consts::TAU * (k as f64 + 0.5) / self.n as f64;
                Point3::new(
                    self.scale.0 * self.r * a.cos(),
                    self.scale.1 * self.r * a.sin(),
                    z,
                )
            })
        };
        ring(0.0).chain(ring(self.h)).collect()
    }

    fn spec(&self) -> PartSpec {
        let n = self.n;
        let mut faces = vec![(0..n).rev().collect::<Vec<_>>(), (n..2 * n).collect()];
        for k in 0..n {
            faces.push(vec![k, (k + 1) % n, (k + 1) % n + n, k + n]);
        }
        PartSpec {
            vertices: self.vertices().iter().map(|p| [p.x, p.y, p.z]).collect(),
            faces,
            names: (0..2 * n).map(|i| format!("V{i}")).collect(),
            face_names: (0..n + 2).map(|i| format!("f{i}")).collect(),
            grasp: [0.0, 0.0, self.h],
        }
    }

    /// The largest |x| and |y| of its vertices, mm.
    fn half_extent(&self) -> (f64, f64) {
        self.vertices().iter().fold((0.0f64, 0.0f64), |(x, y), p| {
            (x.max(p.x.abs()), y.max(p.y.abs()))
        })
    }
}

/// Where the part is: a corner of three planes through the origin, the
/// floor's, `wall_x`'s and `wall_y`'s normals (unit, into free space), or
/// a hole.
#[derive(Clone, Debug)]
pub enum Place {
    /// Three planes; free space where `n_i . x >= 0` for each.
    Corner([Vector3<f64>; 3]),
    /// A rectangular hole of half-widths `clearance` wider than the part,
    /// with chamfers `chamfer` (horizontal, vertical, mm) and `depth` mm
    /// deep; the grasp within `offset` mm of its axis.
    Hole {
        clearance: f64,
        chamfer: (f64, f64),
        depth: f64,
        offset: f64,
    },
}

/// A random task: the part, its place, its bounds (the spec's
/// uncertainty) and the region's tilt, degrees.
#[derive(Clone, Debug)]
pub struct Case {
    part: Part,
    place: Place,
    bounds: UncertaintySpec,
    tilt_deg: f64,
}

fn obstacle(name: &str, vertices: Vec<Point3<f64>>, faces: Vec<Vec<usize>>) -> ObstacleSpec {
    ObstacleSpec {
        name: name.into(),
        names: (0..vertices.len()).map(|i| format!("w{i}")).collect(),
        vertices: vertices.iter().map(|p| [p.x, p.y, p.z]).collect(),
        face_names: Vec::new(),
        faces,
    }
}

/// The corner's surface (its three faces, each a 200 mm parallelogram
/// between two seams, counter-clockwise seen from free space) and the
/// part's seated grasp point (touching all three planes, untilted).
fn corner(normals: &[Vector3<f64>; 3], part: &Part) -> (ObstacleSpec, Point3<f64>) {
    const L: f64 = 200.0;
    // the seam of faces i and j, pointing into the third's free side
    let seam = |i: usize, j: usize| {
        let k = 3 - i - j;
        let s = normals[i].cross(&normals[j]).normalize();
        if s.dot(&normals[k]) < 0.0 { -s } else { s }
    };
    let o = Point3::origin();
    let (s01, s02, s12) = (seam(0, 1), seam(0, 2), seam(1, 2));
    // O, the seams' ends (01, 02, 12), the faces' far corners
    let vertices = vec![
        o,
        o + L * s01,
        o + L * s02,
        o + L * s12,
        o + L * (s01 + s02),
        o + L * (s01 + s12),
        o + L * (s02 + s12),
    ];
    let mut faces = vec![vec![0, 1, 4, 2], vec![0, 1, 5, 3], vec![0, 2, 6, 3]];
    for (f, n) in faces.iter_mut().zip(normals) {
        let p: Vec<Point3<f64>> = f.iter().map(|&i| vertices[i]).collect();
        if contact_spatial::plane::newell(&p).dot(n) < 0.0 {
            f.reverse();
        }
    }
    let mut spec = obstacle("corner", vertices, faces);
    spec.face_names = vec!["floor".into(), "wall_x".into(), "wall_y".into()];
    // seated: min over the vertices of n_i . (v + t) = 0 for each plane
    let v = part.vertices();
    let lowest = |n: &Vector3<f64>| {
        v.iter()
            .map(|p| n.dot(&p.coords))
            .fold(f64::INFINITY, f64::min)
    };
    let m = Matrix3::from_rows(&[
        normals[0].transpose(),
        normals[1].transpose(),
        normals[2].transpose(),
    ]);
    let rhs = -Vector3::new(
        lowest(&normals[0]),
        lowest(&normals[1]),
        lowest(&normals[2]),
    );
    let t = m.try_inverse().expect("independent normals") * rhs;
    (spec, Point3::new(0.0, 0.0, part.h) + t)
}

/// The hole's surface, as `data/tasks/square-peg.toml` builds it: a top
/// ring of four trapezoids (one face), four chamfers, four walls, the
/// bottom; the world origin on its axis at the top's level.
fn hole(half: (f64, f64), chamfer: (f64, f64), depth: f64) -> ObstacleSpec {
    let (hx, hy) = half;
    let (cw, cd) = chamfer;
    let square = |x: f64, y: f64, z: f64| {
        [
            Point3::new(-x, -y, z),
            Point3::new(x, -y, z),
            Point3::new(x, y, z),
            Point3::new(-x, y, z),
        ]
    };
    let mut vertices = Vec::new();
    vertices.extend(square(hx + cw + 40.0, hy + cw + 40.0, 0.0));
    vertices.extend(square(hx + cw, hy + cw, 0.0));
    vertices.extend(square(hx, hy, -cd));
    vertices.extend(square(hx, hy, -depth));
    let ring = |a: usize, b: usize| {
        (0..4)
            .map(|k| vec![a + k, a + (k + 1) % 4, b + (k + 1) % 4, b + k])
            .collect::<Vec<_>>()
    };
    let mut faces = ring(0, 4);
    faces.extend(ring(4, 8));
    faces.extend(ring(8, 12));
    faces.push(vec![12, 13, 14, 15]);
    let mut spec = obstacle("hole", vertices, faces);
    spec.face_names = ["top"; 4]
        .iter()
        .map(|s| s.to_string())
        .chain((0..4).map(|k| format!("chamfer{k}")))
        .chain((0..4).map(|k| format!("wall{k}")))
        .chain(["bottom".to_string()])
        .collect();
    spec
}

impl Case {
    /// The task file's contents (`bounds` its uncertainty).
    pub fn spec(&self, bounds: &UncertaintySpec) -> SpatialTaskSpec {
        let part = self.part.spec();
        let (obstacle, sampling) = match &self.place {
            Place::Corner(normals) => {
                let (o, g) = corner(normals, &self.part);
                // from just below touching to 12 mm off each plane
                let range = |c: f64| [c - 1.0, c + 12.0];
                let s = SamplingSpec {
                    x: range(g.x),
                    y: range(g.y),
                    z: range(g.z),
                    tilt_deg: self.tilt_deg,
                };
                (o, s)
            }
            Place::Hole {
                clearance,
                chamfer,
                depth,
                offset,
            } => {
                let (ex, ey) = self.part.half_extent();
                let o = hole((ex + clearance, ey + clearance), *chamfer, *depth);
                // the tip from 5 mm above the entrance to the bottom
                let s = SamplingSpec {
                    x: [-offset, *offset],
                    y: [-offset, *offset],
                    z: [self.part.h - depth - 0.5, self.part.h + 5.0],
                    tilt_deg: self.tilt_deg,
                };
                (o, s)
            }
        };
        SpatialTaskSpec {
            kind: TaskKind::Spatial,
            name: "random".into(),
            part,
            obstacles: vec![obstacle],
            uncertainty: bounds.clone(),
            sampling,
        }
    }

    /// The task with bounds `bounds`.
    pub fn task(&self, bounds: &UncertaintySpec) -> SpatialTask {
        SpatialTask::from_spec(self.spec(bounds), "random.toml")
            .unwrap_or_else(|e| panic!("{e}\n{self:?}"))
    }
}

/// Derive the case's formations (a quick search), draw `per` samples of
/// each (seed `seed`) and estimate them with the estimator of the task
/// with bounds `seen` (the case's own when `None`).
pub fn run(case: &Case, per: usize, seed: u64, seen: Option<&UncertaintySpec>) -> Outcome {
    let t = case.task(&case.bounds);
    // the corners' few formations by a fuller search, the holes' many
    // by a quick one
    let search = match case.place {
        Place::Corner(_) => Search::nominal(16, 8),
        Place::Hole { .. } => Search::nominal(4, 2),
    };
    let f = Formations::derive(&t, search);
    let est = SpatialAnalytic::new(&seen.map_or_else(|| t.clone(), |b| case.task(b)), &f);
    check(&t, &f, &est, per * f.list.len(), seed, 500)
}

/// A bound uniform in `[0, hi)`, zero one time in eight.
fn bound(hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![1 => Just(0.0), 7 => 0.0..hi]
}

fn triple(hi: f64) -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(bound(hi))
}

/// Random bounds around the shipped tasks' (up to twice them).
fn bounds() -> impl Strategy<Value = UncertaintySpec> {
    (
        (bound(0.2), bound(0.2), bound(0.2)),
        (triple(0.2), triple(0.2), triple(0.4), triple(0.4)),
        (0.0..0.3f64, 0.0..0.3f64, 1.0..10.0f64, 0.0..40.0f64),
        (triple(1.0), triple(30.0)),
    )
        .prop_map(
            |(
                (vertex_radius, face_offset, face_tilt_deg),
                (position, orientation_deg, slip, slip_turn_deg),
                (mu, dmu, f0, df),
                (sensor_force, sensor_torque),
            )| UncertaintySpec {
                vertex_radius,
                face_offset,
                face_tilt_deg,
                position,
                orientation_deg,
                slip,
                slip_turn_deg,
                friction: [mu, mu + dmu],
                force_magnitude: [f0, f0 + df],
                sensor_force,
                sensor_torque,
            },
        )
}

/// A box (10 to 60 mm a side) or a prism over a 3- to 8-gon.
fn part() -> impl Strategy<Value = Part> {
    let boxes =
        (5.0..30.0f64, 0.5..1.0f64, 0.5..1.0f64, 10.0..60.0f64).prop_map(|(r, sx, sy, h)| Part {
            n: 4,
            r,
            scale: (sx, sy),
            h,
        });
    let prisms = (3usize..=8, 8.0..25.0f64, 10.0..60.0f64).prop_map(|(n, r, h)| Part {
        n,
        r,
        scale: (1.0, 1.0),
        h,
    });
    prop_oneof![boxes, prisms]
}

/// The axes, each tilted by up to 20 degrees about a random axis.
fn normals() -> impl Strategy<Value = [Vector3<f64>; 3]> {
    let tilt = (0.0..20.0f64, 0.0..std::f64::consts::TAU);
    prop::array::uniform3(tilt).prop_map(|t| {
        let axes = [Vector3::z(), Vector3::x(), Vector3::y()];
        std::array::from_fn(|i| {
            let (deg, az) = t[i];
            // an axis in the plane normal to the face's own
            let (a, b) = (axes[(i + 1) % 3], axes[(i + 2) % 3]);
            let about = Unit::new_normalize(a * az.cos() + b * az.sin());
            UnitQuaternion::from_axis_angle(&about, deg.to_radians()) * axes[i]
        })
    })
}

fn corners() -> impl Strategy<Value = Place> {
    normals().prop_map(Place::Corner)
}

fn holes() -> impl Strategy<Value = Place> {
    (
        0.1..1.0f64,
        0.5..3.0f64,
        0.5..3.0f64,
        10.0..40.0f64,
        1.0..5.0f64,
    )
        .prop_map(|(clearance, cw, cd, depth, offset)| Place::Hole {
            clearance,
            chamfer: (cw, cd),
            depth,
            offset,
        })
}

fn case(place: impl Strategy<Value = Place>) -> impl Strategy<Value = Case> {
    (part(), place, bounds(), 1.0..6.0f64).prop_map(|(part, place, bounds, tilt_deg)| Case {
        part,
        place,
        bounds,
        tilt_deg,
    })
}

fn sound(case: &Case, seed: u64) -> Result<(), TestCaseError> {
    let o = run(case, 5, seed, None);
    prop_assert!(o.excluded.is_empty(), "{}\n{case:?}", o.line("random"));
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4))]

    #[test]
    fn the_true_formation_is_never_excluded_in_random_corners(c in case(corners()), seed in any::<u64>()) {
        sound(&c, seed)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]

    #[test]
    #[ignore]
    fn the_true_formation_is_never_excluded_in_many_random_corners(c in case(corners()), seed in any::<u64>()) {
        sound(&c, seed)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4))]

    #[test]
    #[ignore]
    fn the_true_formation_is_never_excluded_in_random_holes(c in case(holes()), seed in any::<u64>()) {
        sound(&c, seed)?;
    }
}

/// A fixed case: a 30 x 40 x 50 mm box in a corner of planes tilted by 10
/// degrees, the cube's bounds.
fn fixed() -> Case {
    let tilt = |axis: Vector3<f64>, about: Vector3<f64>| {
        UnitQuaternion::from_axis_angle(&Unit::new_normalize(about), 10f64.to_radians()) * axis
    };
    Case {
        part: Part {
            n: 4,
            r: 25.0,
            scale: (0.6, 0.8),
            h: 50.0,
        },
        place: Place::Corner([
            tilt(Vector3::z(), Vector3::x()),
            tilt(Vector3::x(), Vector3::y()),
            tilt(Vector3::y(), Vector3::z()),
        ]),
        bounds: UncertaintySpec {
            vertex_radius: 0.1,
            face_offset: 0.1,
            face_tilt_deg: 0.1,
            position: [0.1; 3],
            orientation_deg: [0.1; 3],
            slip: [0.2; 3],
            slip_turn_deg: [0.2; 3],
            friction: [0.15, 0.25],
            force_magnitude: [5.0, 30.0],
            sensor_force: [0.5; 3],
            sensor_torque: [15.0; 3],
        },
        tilt_deg: 5.0,
    }
}

/// The property can fail: the estimator of the same task with its bounds
/// shrunk tenfold (the simulator keeps the true ones) excludes true
/// formations, where the true bounds' estimator excludes none.
#[test]
fn shrunk_bounds_make_exclusions() {
    let case = fixed();
    let own = run(&case, 2, 5, None);
    assert!(own.excluded.is_empty(), "{}", own.line("fixed"));
    let b = &case.bounds;
    let tenth = |v: [f64; 3]| v.map(|x| x / 10.0);
    let shrunk = UncertaintySpec {
        vertex_radius: b.vertex_radius / 10.0,
        face_offset: b.face_offset / 10.0,
        face_tilt_deg: b.face_tilt_deg / 10.0,
        position: tenth(b.position),
        orientation_deg: tenth(b.orientation_deg),
        slip: tenth(b.slip),
        slip_turn_deg: tenth(b.slip_turn_deg),
        friction: [b.friction[0], b.friction[0]],
        force_magnitude: b.force_magnitude,
        sensor_force: tenth(b.sensor_force),
        sensor_torque: tenth(b.sensor_torque),
    };
    let o = run(&case, 2, 5, Some(&shrunk));
    eprintln!("{}\n{}", own.line("fixed"), o.line("fixed, bounds shrunk"));
    assert!(o.excluded.len() * 20 > o.samples, "{}", o.line("shrunk"));
}

/// The exclusion the random holes found, reduced to its formation: a box
/// peg (26.1 x 33.6 x 46.8 mm) in a hole 0.58 mm wider with chamfers 2.22
/// mm wide and 1.28 mm deep, its vertex `V1` on the lip edge `w8_w11`
/// (`V1-chamfer3 + V1-wall3 + V3-wall1 + V1V5-w8_w11`, as the quick search
/// placed it), alone in its list. `V1-wall3 + V3-wall1 + V1V5-w8_w11` has
/// the formation's rank but does not hold the vertex on the lip: the peg
/// slides down the wall. Taken for a realization, it gave samples labelled
/// with the whole formation whose `V1` was millimetres below the chamfer,
/// out of the estimator's reach (9 of 1,000 excluded); the simulator now
/// checks a realization by nominal placements (`realize::CHECKS`).
#[test]
fn a_subset_that_slides_off_its_formation_is_not_a_realization() {
    let mut case = fixed();
    case.part = Part {
        n: 4,
        r: 17.817853828933824,
        scale: (0.6698206654262238, 0.8535126030020742),
        h: 46.78170066998031,
    };
    case.place = Place::Hole {
        clearance: 0.5798703330182182,
        chamfer: (2.218332741436754, 1.280529350921904),
        depth: 30.76430100501701,
        offset: 3.797515678577867,
    };
    case.tilt_deg = 3.9514014307689074;
    let t = case.task(&case.bounds);
    let names = ["V1-chamfer3", "V1-wall3", "V3-wall1", "V1V5-w8_w11"];
    let contacts: Vec<usize> = names
        .iter()
        .map(|n| {
            (0..t.contacts().contacts().len())
                .find(|&c| t.contacts().name(c) == *n)
                .unwrap()
        })
        .collect();
    let witness = nalgebra::Isometry3::from_parts(
        nalgebra::Translation3::new(
            6.620197757502798e-18,
            -0.010800501200448676,
            -1.365378930820565,
        ),
        UnitQuaternion::new_normalize(nalgebra::Quaternion::new(
            0.9996102698159229,
            0.004379058739019469,
            -0.00041550875576524014,
            0.027567366134108744,
        )),
    );
    let f = Formations {
        list: vec![contact_spatial::Formation::nominal(
            contacts.clone(),
            vec![witness],
        )],
        contiguous: Default::default(),
    };
    let sampler = contact_spatial_sim::Sampler::new(&t, &f);
    let slides = vec![contacts[1], contacts[2], contacts[3]];
    let o = check(&t, &f, &SpatialAnalytic::new(&t, &f), 200, 1, 5000);
    eprintln!("{}", o.line("lip"));
    assert!(
        !sampler
            .realizations(contact_core::StateIndex(0))
            .contains(&slides)
    );
    assert!(
        o.excluded.is_empty() && o.samples == 200,
        "{}",
        o.line("lip")
    );
}
