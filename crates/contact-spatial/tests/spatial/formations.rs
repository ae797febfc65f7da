//! The formations derived by placing the part, on the shipped tasks.

use contact_spatial::formations::TOUCH;
use contact_spatial::scene::Scene;
use contact_spatial::{Formations, Search, SpatialContact, SpatialTask};

use crate::common;

/// The contact `c` seen in the mirror `x <-> y` (part and world frames).
fn mirrored(task: &SpatialTask, c: usize) -> usize {
    let part = task.part();
    let env = task.environment();
    let swap = |p: nalgebra::Point3<f64>| nalgebra::Point3::new(p.y, p.x, p.z);
    match task.contacts().contacts()[c] {
        SpatialContact::VertexFace { vertex, face } => {
            let v = swap(part.vertex(vertex));
            let n = env.face(face).plane.normal;
            let n = nalgebra::Vector3::new(n.y, n.x, n.z);
            (0..task.contacts().len())
                .find(|&k| match task.contacts().contacts()[k] {
                    SpatialContact::VertexFace { vertex, face } => {
                        (part.vertex(vertex) - v).norm() < 1e-9
                            && (env.face(face).plane.normal.into_inner() - n).norm() < 1e-9
                    }
                    _ => false,
                })
                .expect("the mirror image of a contact")
        }
        _ => unreachable!("the corner has vertex-face contacts only"),
    }
}

#[test]
fn every_formation_of_the_cube_in_the_corner_has_its_mirror_image() {
    // the deviated scenes are drawn at random, not mirrored: the nominal
    // formations alone
    let (t, f) = common::cube();
    let nominal: Vec<&contact_spatial::Formation> =
        f.list.iter().filter(|x| !x.marginal()).collect();
    let sets: std::collections::BTreeSet<&Vec<usize>> =
        nominal.iter().map(|x| &x.contacts).collect();
    let missing: Vec<Vec<&str>> = nominal
        .iter()
        .filter_map(|x| {
            let mut m: Vec<usize> = x.contacts.iter().map(|&c| mirrored(t, c)).collect();
            m.sort_unstable();
            (!sets.contains(&m)).then(|| m.iter().map(|&c| t.contacts().name(c)).collect())
        })
        .collect();
    let n = nominal.len();
    let mut by = std::collections::BTreeMap::new();
    for x in &nominal {
        *by.entry(x.contacts.len()).or_insert(0) += 1;
    }
    println!(
        "cube-corner: {n} nominal formations {by:?} (contacts: formations), {} contiguous pairs among them; {} marginal, {} pairs in all",
        f.contiguous.iter().filter(|&&(_, b)| b < n).count(),
        f.list.len() - n,
        f.contiguous.len()
    );
    assert!(missing.is_empty(), "mirror images not found: {missing:?}");
    // the seated cube: three faces flush, 12 vertex-face contacts, the
    // last nominal formation
    assert_eq!(nominal.last().map(|x| x.contacts.len()), Some(12));
    // every vertex of the three faces near the planes touches alone
    assert_eq!(by.get(&1), Some(&12));
}

/// Each formation's witnesses, every one checked again from the gaps:
/// inside the region, no penetration, exactly its contacts touching (a
/// marginal formation's in the deviated scene of its draw). The marginal
/// formations come after every nominal one.
pub fn witnesses_touch_exactly_their_formations(
    name: &str,
    t: &SpatialTask,
    f: &Formations,
    search: Search,
) {
    let nominal = Scene::new(t);
    let draws = contact_spatial::marginal::deviation_draws(t, search.deviations);
    assert!(!f.list.is_empty(), "{name}: no formation");
    let first_marginal = f
        .list
        .iter()
        .position(|x| x.marginal())
        .unwrap_or(f.list.len());
    assert!(
        f.list[first_marginal..].iter().all(|x| x.marginal()),
        "{name}"
    );
    for x in &f.list {
        assert!(!x.witnesses.is_empty() && x.witnesses.len() <= search.witnesses);
        assert_eq!(
            x.draws.len(),
            if x.marginal() { x.witnesses.len() } else { 0 }
        );
        for (i, w) in x.witnesses.iter().enumerate() {
            let deviated;
            let scene = match x.draws.get(i) {
                Some(&d) => {
                    deviated = Scene::deviated(t, &draws[d]);
                    &deviated
                }
                None => &nominal,
            };
            assert!(scene.in_region(w), "{name}: outside the region");
            assert!(!scene.penetrates(w, 1e-5), "{name}: penetrates");
            let touching: Vec<usize> = (0..scene.len())
                .filter(|&c| {
                    scene
                        .gap(c, w, -TOUCH)
                        .is_some_and(|g| g.on_features && g.distance.abs() <= TOUCH)
                })
                .collect();
            assert_eq!(touching, x.contacts, "{name}");
        }
        assert_eq!(x.witness(), &x.witnesses[0]);
    }
    println!("{name}: {} formations {:?}", f.list.len(), f.by_count());
}

#[test]
fn every_witness_of_the_cube_touches_exactly_its_formation_inside_the_region() {
    let (t, f) = common::cube();
    witnesses_touch_exactly_their_formations("cube-corner", t, f, Search::default());
}

/// The placement's analytic gradients (`Scene::distance_gradient`) are
/// the derivatives of the gaps along `project::moved`, by central
/// differences, for every contact of the cube and of the square peg (all
/// three kinds) at a spread of poses.
#[test]
fn the_gaps_gradients_are_their_derivatives_along_a_rigid_motion() {
    use contact_spatial::project::moved;
    use nalgebra::Vector6;
    for file in ["cube-corner.toml", "square-peg.toml"] {
        let t = common::task(file);
        let scene = Scene::new(&t);
        let mut checked = 0;
        for k in 0..8 {
            let pose = scene.region_pose(k);
            let c = pose * scene.grasp();
            for contact in 0..scene.len() {
                let Some((g, grad)) = scene.distance_gradient(contact, &pose, &c) else {
                    continue;
                };
                assert_eq!(Some(g), scene.distance(contact, &pose));
                for col in 0..6 {
                    let h = 1e-6;
                    let mut d = Vector6::zeros();
                    d[col] = h;
                    let plus = scene.distance(contact, &moved(&pose, &d, &c));
                    let minus = scene.distance(contact, &moved(&pose, &(-d), &c));
                    let (Some(p), Some(m)) = (plus, minus) else {
                        continue;
                    };
                    let fd = (p - m) / (2.0 * h);
                    let tol = 1e-5 * (1.0 + scene.radius());
                    assert!(
                        (fd - grad[col]).abs() <= tol,
                        "{file} {contact} {col}: {fd} {grad}"
                    );
                    checked += 1;
                }
            }
        }
        assert!(checked > 0, "{file}");
    }
}
