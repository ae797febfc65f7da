//! The derived states of the default task and of other geometries.

use contact_model::cspace::{Geometry, contacts_at};
use contact_model::{StateIndex, Task};
use nalgebra::{Isometry2, Vector2};
use rand::{RngExt, SeedableRng};

fn repo(path: &str) -> String {
    format!("{}/../../{path}", env!("CARGO_MANIFEST_DIR"))
}

fn default_task() -> Task {
    let text = std::fs::read_to_string(repo("data/tasks/block-corner.toml")).unwrap();
    Task::from_toml_str(&text, "block-corner.toml").unwrap()
}

#[test]
fn default_task_has_the_nine_states_of_the_paper() {
    let t = default_task();
    let s = t.states();
    assert_eq!(
        s.len(),
        9,
        "states: {:?}",
        s.iter().map(|(_, x)| x.name.clone()).collect::<Vec<_>>()
    );
    let names: Vec<_> = s
        .iter()
        .map(|(_, x)| (x.number, x.name.clone(), x.kind().to_string()))
        .collect();
    assert_eq!(names[0], (1, "A-floor".to_string(), "C-face".to_string()));
    assert_eq!(names[8].2, "C-vertex");
    assert_eq!(s.get(StateIndex(8)).realizations.len(), 4);
}

#[test]
fn contiguity_matrix_equals_figure_6_left() {
    let t = default_task();
    let text = std::fs::read_to_string(repo("data/paper/figure6-contiguity.csv")).unwrap();
    let mut rows = text.lines();
    let header: Vec<u32> = rows
        .next()
        .unwrap()
        .split(',')
        .skip(1)
        .map(|x| x.parse().unwrap())
        .collect();
    let m = t.states().contiguity_matrix();
    let mut checked = 0;
    for line in rows.filter(|l| !l.trim().is_empty()) {
        let cells: Vec<&str> = line.split(',').collect();
        let a = t
            .states()
            .index_of_number(cells[0].parse().unwrap())
            .unwrap();
        for (k, cell) in cells[1..].iter().enumerate() {
            let b = t.states().index_of_number(header[k]).unwrap();
            let expect = match *cell {
                "c" => true,
                "n" | "." => false,
                other => panic!("unexpected cell {other}"),
            };
            assert_eq!(m[a.0][b.0], expect, "states {} and {}", cells[0], header[k]);
            checked += 1;
        }
    }
    assert_eq!(checked, 81);
}

/// Drop the block from random configurations of the region onto the corner
/// (translate it until the first contact): the contact set reached must be
/// a derived state, and over many drops each single-contact state is hit.
fn drops_reach_only_derived_states(task: &Task, seed: u64) {
    let geom = Geometry::nominal(&task.block, &task.edges);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut seen = std::collections::BTreeSet::new();
    for _ in 0..3000 {
        let phi =
            task.sampling.phi.0 + rng.random::<f64>() * (task.sampling.phi.1 - task.sampling.phi.0);
        let start = Vector2::new(20.0, 20.0);
        let a = rng.random::<f64>() * std::f64::consts::FRAC_PI_2 + std::f64::consts::PI;
        let dir = Vector2::new(a.cos(), a.sin());
        // largest step before penetration: min over vertices and edges
        let pose0 = Isometry2::new(start, phi);
        let mut step = f64::INFINITY;
        for i in 0..task.n_vertices() {
            for j in 0..2 {
                let line = &geom.lines[j];
                let w = geom.vertex_at(&pose0, i);
                let rate = line.normal.dot(&dir);
                if rate < 0.0 {
                    step = step.min(line.signed_distance(&w) / -rate);
                }
            }
        }
        let pose = Isometry2::new(start + dir * step, phi);
        let p = pose.translation.vector;
        if task.edges.iter().any(|e| {
            e.line().signed_distance(&nalgebra::Point2::from(p)).abs() > task.sampling.max_distance
        }) {
            continue;
        }
        let set = contacts_at(&geom, &pose, 1e-9).unwrap();
        assert!(
            task.states().iter().any(|(_, s)| s.contacts == set),
            "a drop reached contact set {set:?}, not a derived state"
        );
        seen.insert(set);
    }
    for (_, s) in task.states().iter().filter(|(_, s)| s.contacts.len() == 1) {
        assert!(seen.contains(&s.contacts), "no drop reached {}", s.name);
    }
}

#[test]
fn other_geometries_derive_states_consistent_with_drops() {
    let base = default_task();
    drops_reach_only_derived_states(&base, 1);

    let mut spec = base.spec().clone();
    spec.labels.clear();
    spec.block.vertices = vec![[0.0, 0.0], [60.0, 0.0], [60.0, 90.0], [0.0, 90.0]];
    spec.block.grasp = [30.0, 90.0];
    let tall = Task::from_spec(spec.clone(), "tall").unwrap();
    assert_eq!(tall.states().len(), 9);
    drops_reach_only_derived_states(&tall, 2);

    let mut wide = base.spec().clone();
    wide.labels.clear();
    wide.corner.angle_deg = 100.0;
    let t100 = Task::from_spec(wide, "corner100").unwrap();
    let names: Vec<String> = t100.states().iter().map(|(_, s)| s.name.clone()).collect();
    // the left side can no longer lie flat on the wall within 5 degrees of tilt,
    // and A can sit in the corner with the block tilted: different states
    assert!(!names.contains(&"A-wall+D-wall".to_string()), "{names:?}");
    assert!(names.contains(&"A-floor+A-wall".to_string()), "{names:?}");
    assert!(
        names.contains(&"A-floor+A-wall+B-floor".to_string()),
        "{names:?}"
    );
    drops_reach_only_derived_states(&t100, 3);
}
