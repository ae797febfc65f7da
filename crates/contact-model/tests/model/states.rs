//! The derived states of the default task and of other geometries.

use contact_model::cspace::{Geometry, contacts_at};
use contact_model::{StateIndex, Task};
use nalgebra::{Isometry2, Vector2};
use rand::{RngExt, SeedableRng};

fn repo(path: &str) -> String {
    format!("{}/../../{path}", env!("CARGO_MANIFEST_DIR"))
}

/// The index of the state called `name` (its contacts, e.g. `BL-lip_l`).
fn named(states: &contact_model::States, name: &str) -> StateIndex {
    states
        .iter()
        .find(|(_, s)| s.name == name)
        .map(|(i, _)| i)
        .unwrap_or_else(|| panic!("no state {name}"))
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
        .map(|(_, x)| (x.number, x.name.clone(), x.kind.to_string()))
        .collect();
    assert_eq!(names[0], (1, "A-floor".to_string(), "C-face".to_string()));
    assert_eq!(names[8].2, "C-vertex");
    // the seated block: its four triples, and A in the corner or B and D on
    // their sides alone, which hold under deviations of the corner's angle
    let seated = s.get(StateIndex(8));
    assert_eq!(seated.realizations.len(), 6, "{:?}", seated.realizations);
    assert!(s.iter().all(|(_, x)| !x.marginal));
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
    let geom = Geometry::nominal(task.part(), task.environment());
    let scene = task.scene();
    let region = task.sampling();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut seen = std::collections::BTreeSet::new();
    for _ in 0..3000 {
        let phi = region.phi.0 + rng.random::<f64>() * (region.phi.1 - region.phi.0);
        let start = Vector2::new(20.0, 20.0);
        let a = rng.random::<f64>() * std::f64::consts::FRAC_PI_2 + std::f64::consts::PI;
        let dir = Vector2::new(a.cos(), a.sin());
        // largest step before penetration: min over vertices and edges
        let pose0 = Isometry2::new(start, phi);
        let mut step = f64::INFINITY;
        for i in 0..task.n_vertices() {
            for j in task.environment().real_edges() {
                let line = &geom.lines[j];
                let w = geom.vertex_at(&pose0, i);
                let rate = line.normal.dot(&dir);
                if rate < 0.0 {
                    step = step.min(line.signed_distance(&w) / -rate);
                }
            }
        }
        let pose = Isometry2::new(start + dir * step, phi);
        let p = nalgebra::Point2::from(pose.translation.vector);
        if !region.contains_point(&p) {
            continue;
        }
        let Some(set) = contacts_at(&scene, &geom, &pose) else {
            continue;
        };
        assert!(
            task.states()
                .iter()
                .any(|(_, s)| s.contacts == set || s.realizations.contains(&set)),
            "a drop reached contact set {}, not a derived state",
            task.contacts().set_name(&set)
        );
        seen.insert(set);
    }
    for (_, s) in task.states().iter().filter(|(_, s)| s.contacts.len() == 1) {
        assert!(seen.contains(&s.contacts), "no drop reached {}", s.name);
    }
}

fn corner_at(base: &Task, angle_deg: f64) -> Task {
    let mut spec = base.spec().clone();
    spec.labels.clear();
    let a = angle_deg.to_radians();
    spec.obstacles[0].vertices[2] = [200.0 * a.cos(), 200.0 * a.sin()];
    Task::from_spec(spec, "corner").unwrap()
}

#[test]
fn other_geometries_derive_states_consistent_with_drops() {
    let base = default_task();
    drops_reach_only_derived_states(&base, 1);

    let mut spec = base.spec().clone();
    spec.labels.clear();
    spec.part.vertices = vec![[0.0, 0.0], [60.0, 0.0], [60.0, 90.0], [0.0, 90.0]];
    spec.part.grasp = [30.0, 90.0];
    let tall = Task::from_spec(spec.clone(), "tall").unwrap();
    assert_eq!(tall.states().len(), 9);
    drops_reach_only_derived_states(&tall, 2);

    let t100 = corner_at(&base, 100.0);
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

/// A state that nominally exists only at the edge of the tilt range (the
/// left side flat on a 95-degree wall needs a tilt of exactly 5 degrees)
/// does not come and go with a tiny change of the task: under the bounds
/// the wall turns by up to 0.1 degrees, so the set is possible either way.
#[test]
fn derived_states_are_stable_under_a_tiny_change_of_the_corner() {
    let base = default_task();
    let names =
        |t: &Task| -> Vec<String> { t.states().iter().map(|(_, s)| s.name.clone()).collect() };
    let a = corner_at(&base, 95.0);
    let b = corner_at(&base, 95.001);
    assert_eq!(names(&a), names(&b));
    assert!(
        names(&b).contains(&"A-wall+D-wall".to_string()),
        "{:?}",
        names(&b)
    );
    let flat = b
        .states()
        .iter()
        .find(|(_, s)| s.name == "A-wall+D-wall")
        .map(|(_, s)| s.marginal);
    assert_eq!(
        flat,
        Some(true),
        "only the deviations make it possible at 95.001 degrees"
    );
}

#[test]
fn peg_in_hole_states_include_the_classic_contact_formations() {
    let text = std::fs::read_to_string(repo("data/tasks/peg-in-hole.toml")).unwrap();
    let t = Task::from_toml_str(&text, "peg-in-hole.toml").unwrap();
    let names: Vec<String> = t.states().iter().map(|(_, s)| s.name.clone()).collect();
    for expect in [
        // the tip on the bottom, flat
        "BL-bottom+BR-bottom",
        // the peg flush against a wall: a vertex on the wall, the wall's
        // convex end (the lip) on the peg's side
        "BL-wall_l+left-lip_l",
        // two-point contact of a tilted peg (jamming)
        "BR-wall_r+left-lip_l",
        // the tip's edge on a rim
        "tip-rim_l",
    ] {
        assert!(
            names.contains(&expect.to_string()),
            "missing {expect}: {names:?}"
        );
    }
    // both kinds of contact occur, and a part edge on an environment vertex
    // contacts only convex vertices
    let kinds = t.states().basic_contacts();
    assert!(kinds.iter().any(|c| matches!(
        t.contacts().get(*c),
        contact_model::BasicContact::EdgeVertex { .. }
    )));
    for c in kinds {
        if let contact_model::BasicContact::EdgeVertex { vertex, .. } = t.contacts().get(c) {
            assert!(t.environment().vertices()[vertex].convex);
        }
    }
    // contiguity is the proper-subset relation, symmetric, irreflexive
    let m = t.states().contiguity_matrix();
    for (a, row) in m.iter().enumerate() {
        assert!(!row[a]);
        for (b, cell) in row.iter().enumerate() {
            assert_eq!(*cell, m[b][a]);
        }
    }
}

#[test]
fn a_part_vertex_on_a_convex_corner_is_a_state_of_its_own_contiguous_with_the_contacts_that_meet_there()
 {
    let text = std::fs::read_to_string(repo("data/tasks/peg-in-hole.toml")).unwrap();
    let t = Task::from_toml_str(&text, "peg-in-hole.toml").unwrap();
    let states = t.states();
    let number = |name: &str| named(states, name);
    // the corner BL perched on the lip's corner: one contact, a cell of one
    // free coordinate (the orientation), numbered after every state of the
    // first two kinds
    let perched = number("BL-lip_l");
    let st = states.get(perched);
    assert_eq!(st.contacts.len(), 1);
    assert_eq!(st.kind, contact_model::states::CellKind::Edge);
    assert!(
        states
            .iter()
            .filter(|(_, s)| !t.contacts().has_vertex_on_vertex(&s.contacts))
            .all(|(_, s)| s.number < st.number)
    );
    // contiguous with the vertex on either edge at the corner, the corner
    // on the peg's side, and the flush peg whose vertex and side meet there
    for other in [
        "BL-chamfer_l",
        "BL-wall_l",
        "left-lip_l",
        "BL-wall_l+left-lip_l",
    ] {
        assert!(states.contiguous(perched, number(other)), "{other}");
    }
    // not with a contact elsewhere, nor the chamfer's other end
    for other in ["BR-wall_r", "BL-top_l", "BL-rim_l"] {
        assert!(!states.contiguous(perched, number(other)), "{other}");
    }
    // the corner passing over the lip: chamfer to flush on the wall through
    // the vertex on the corner (the engine's jump between non-contiguous
    // states, docs/physics.md)
    assert!(!states.contiguous(number("BR-chamfer_r"), number("BR-wall_r+right-lip_r")));
    let over = number("BR-lip_r");
    assert!(states.contiguous(number("BR-chamfer_r"), over));
    assert!(states.contiguous(over, number("BR-wall_r+right-lip_r")));
    // the blocks in a concave corner have no convex corner: no contact of
    // the third kind, and the paper's nine states
    let text = std::fs::read_to_string(repo("data/tasks/block-corner.toml")).unwrap();
    let b = Task::from_toml_str(&text, "block-corner.toml").unwrap();
    assert!(
        b.contacts()
            .iter()
            .all(|(_, c)| !matches!(c, contact_model::BasicContact::VertexVertex { .. }))
    );
    assert_eq!(b.states().len(), 9);
}

#[test]
fn a_state_between_two_non_contiguous_ones_holds_both_their_contacts() {
    let text = std::fs::read_to_string(repo("data/tasks/peg-in-hole.toml")).unwrap();
    let t = Task::from_toml_str(&text, "peg-in-hole.toml").unwrap();
    let states = t.states();
    let number = |name: &str| named(states, name);
    let name = |i| states.get(i).name.clone();
    // a convex corner crossed: chamfer to wall through the vertex on the lip
    let (chamfer, wall) = (number("BL-chamfer_l"), number("BL-wall_l"));
    assert!(!states.contiguous(chamfer, wall));
    assert_eq!(
        states.between(chamfer, wall).map(name),
        Some("BL-lip_l".into())
    );
    // a concave corner crossed: wall to bottom through a state holding the
    // vertex on both (the seated peg flush on the left wall)
    let bottom = number("BL-bottom");
    let k = states.between(wall, bottom).expect("a state between");
    for c in [&states.get(wall).contacts, &states.get(bottom).contacts] {
        assert!(c.is_subset_of(&states.get(k).contacts), "{}", name(k));
    }
    // the peg's corners on the tops either side of the hole: the peg is
    // narrower than the hole's mouth, nothing holds both
    assert_eq!(states.between(number("BL-top_l"), number("BR-top_r")), None);
}
