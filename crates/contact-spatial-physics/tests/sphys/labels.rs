//! The cube resting on the floor is labelled as the formation of the
//! vertices that touch it: flush (four vertices, or three or a diagonal
//! under deviations: the flush formation's realizations), and on an edge.

use crate::common::{formation_named, labeller, motions, task};
use contact_spatial::deviation::Deviations;
use contact_spatial_physics::episode::{Control, Setup, SpatialCommand, drive};
use contact_spatial_physics::{Mark, Step};
use nalgebra::{Isometry3, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Press the cube of `setup` down on the floor with 15 N for 300 ms, its
/// orientation held by the wrist (`turn`: or free to turn about x and y,
/// torque 0); the last step.
fn press(setup: &mut Setup, seed: u64, turn: bool) -> Step {
    let down = Control {
        steps: 300,
        cmd: SpatialCommand {
            force: Vector3::new(0.0, 0.0, 15.0),
            ..SpatialCommand::default()
        },
        comply: [false, false, true, turn, turn, false],
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let steps = drive(task(), motions(), labeller(), setup, 300, &mut rng, |_| {
        Some(down)
    })
    .expect("no blow-up");
    steps.last().cloned().expect("300 steps")
}

/// The bottom vertices' contacts with the floor, by name, whose gap in
/// the setup's scene at the step's pose is at most `within` mm.
fn touching(setup: &Setup, step: &Step, within: f64) -> Vec<usize> {
    let c = task().contacts();
    ["A", "B", "C", "D"]
        .iter()
        .map(|v| c.index_of(&format!("{v}-floor")).expect("a contact"))
        .filter(|&k| setup.scene.distance(k, &step.pose).expect("a gap") <= within)
        .collect()
}

/// The cube with corner A at (5, 5, 0), turned by `turn` (rad, rotation
/// vector) about A.
fn at_floor(turn: Vector3<f64>) -> Isometry3<f64> {
    Isometry3::new(Vector3::new(5.0, 5.0, 0.0), turn)
}

#[test]
fn the_nominal_cube_flush_on_the_floor_is_its_four_vertices() {
    let dev = Deviations::zero(8, 3, 0.2);
    let mut s = Setup::at(task(), motions(), dev, &at_floor(Vector3::zeros())).unwrap();
    let step = press(&mut s, 1, false);
    let flush = formation_named("A-floor+B-floor+C-floor+D-floor");
    assert_eq!(step.formation, Some(flush), "{:?}", step.contacts);
    assert_eq!(step.contacts, touching(&s, &step, 0.0));
    assert_eq!(step.mark, Mark::Contact);
}

#[test]
fn the_cube_tilted_onto_an_edge_is_the_edge_s_two_vertices() {
    // turned about x by 2 degrees: the y = 0 edge AB stays down
    let dev = Deviations::zero(8, 3, 0.2);
    let turn = Vector3::new(2f64.to_radians(), 0.0, 0.0);
    let mut s = Setup::at(task(), motions(), dev, &at_floor(turn)).unwrap();
    let step = press(&mut s, 2, false);
    assert_eq!(step.formation, Some(formation_named("A-floor+B-floor")));
    assert_eq!(step.contacts, touching(&s, &step, 0.0));
}

#[test]
fn under_deviations_the_flush_cube_is_the_flush_formation_on_its_touching_vertices() {
    // the deviations move the vertices off one plane: the cube rests on
    // three of them, or rocks on a diagonal held by the wrist
    let flush = formation_named("A-floor+B-floor+C-floor+D-floor");
    let t = task();
    let normals = t.environment().face_normals();
    let mut sizes = Vec::new();
    for seed in 0..6 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut dev = Deviations::draw(t.uncertainty(), 8, &normals, &mut rng);
        dev.position = Vector3::zeros();
        dev.orientation = Vector3::zeros();
        dev.sensor = [0.0; 6];
        // lifted by the vertices' largest deviation, so that it starts clear
        let start = Isometry3::new(Vector3::new(5.0, 5.0, 0.6), Vector3::zeros());
        let mut s = Setup::at(t, motions(), dev, &start).unwrap();
        let step = press(&mut s, seed, true);
        assert_eq!(
            step.formation,
            Some(flush),
            "seed {seed}: {:?}",
            step.contacts
        );
        // the labelled vertices are the ones down (the engine's overlap
        // is a few micrometres); the others are clear of the floor
        assert_eq!(step.contacts, touching(&s, &step, 0.0), "seed {seed}");
        assert_eq!(
            touching(&s, &step, 1e-3),
            step.contacts,
            "seed {seed}: a vertex within a micrometre of the floor is not labelled"
        );
        sizes.push(step.contacts.len());
    }
    assert!(sizes.iter().all(|&n| (2..=3).contains(&n)), "{sizes:?}");
}
