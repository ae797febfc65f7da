//! Formations found only under deviations (`contact_spatial::marginal`).

use contact_spatial::{Formations, Occurrence, Search, SpatialTask};

use crate::common;
use crate::formations::witnesses_touch_exactly_their_formations;

/// The cube in the corner with only its walls' and floor's tilt
/// deviating (by up to `face_tilt_deg`): the vertices and offsets exact.
fn tilting_corner(face_tilt_deg: f64) -> SpatialTask {
    let mut text = common::text("cube-corner.toml");
    for (from, to) in [
        ("vertex_radius = 0.1 ", "vertex_radius = 0.0 "),
        ("face_offset = 0.1 ", "face_offset = 0.0 "),
        (
            "face_tilt_deg = 0.1 ",
            &format!("face_tilt_deg = {face_tilt_deg:?} "),
        ),
    ] {
        text = common::edited(&text, from, to);
    }
    SpatialTask::from_toml_str(&text, "tilting-corner.toml").unwrap_or_else(|e| panic!("{e}"))
}

/// Whether formation `k` is one vertex on two faces alone (in a seam of
/// the corner: `A-floor+A-wall_x`).
fn in_a_seam(t: &SpatialTask, f: &Formations, k: usize) -> bool {
    let vertex = |c: usize| {
        t.contacts()
            .name(c)
            .split('-')
            .next()
            .unwrap_or("")
            .to_owned()
    };
    matches!(f.list[k].contacts[..], [a, b] if vertex(a) == vertex(b))
}

/// A cube vertex fits in a seam of the corner only when the seam's faces
/// are tilted apart (its three right angles cannot all clear two faces
/// at a right angle): the search under deviations finds such formations
/// when the faces tilt within their bound, and nothing without the tilt.
#[test]
fn a_vertex_fits_in_a_seam_only_when_the_faces_tilt_within_their_bound() {
    let search = Search {
        starts: 8,
        witnesses: 4,
        deviations: 48,
    };
    let t = tilting_corner(0.1);
    let nominal = Formations::derive(
        &t,
        Search {
            deviations: 0,
            ..search
        },
    );
    let f = Formations::derive(&t, search);
    assert!((0..nominal.list.len()).all(|k| !in_a_seam(&t, &nominal, k)));
    // the nominal formations keep their numbers (and witnesses), the
    // marginal come after
    let n = nominal.list.len();
    assert!(
        f.list[..n]
            .iter()
            .zip(&nominal.list)
            .all(|(a, b)| a.contacts == b.contacts && a.witnesses == b.witnesses)
    );
    let marginal: Vec<usize> = (0..f.list.len())
        .filter(|&k| f.list[k].marginal())
        .collect();
    let seams: Vec<String> = marginal
        .iter()
        .filter(|&&k| in_a_seam(&t, &f, k))
        .map(|&k| f.name(&t, k))
        .collect();
    println!(
        "tilting corner: {} nominal formations, {} marginal, in a seam: {seams:?}",
        nominal.list.len(),
        marginal.len()
    );
    assert!(
        !seams.is_empty(),
        "no vertex in a seam under the deviations"
    );
    assert_eq!(marginal.first(), Some(&nominal.list.len()));
    for &k in &marginal {
        // reached from a nominal formation
        assert!(
            f.contiguous
                .iter()
                .any(|&(a, b)| b == k && a < nominal.list.len()),
            "{}",
            f.name(&t, k)
        );
    }
    witnesses_touch_exactly_their_formations("tilting-corner", &t, &f, search);
    // the same again: the draws are fixed
    assert_eq!(Formations::derive(&t, search), f);
    // without the tilt, the deviated scenes are the nominal one: the same
    // search finds nothing more
    let exact = Formations::derive(&tilting_corner(0.0), search);
    let more: Vec<String> = (n..exact.list.len()).map(|k| exact.name(&t, k)).collect();
    let deviated: usize = exact
        .list
        .iter()
        .map(|x| x.deviated_realizations.len())
        .sum();
    assert!(
        more.is_empty() && deviated == 0,
        "without deviations: {more:?}, {deviated} realizations"
    );
}

/// The cube in the corner's formations under the deviations: the nominal
/// ones keep their numbers, the marginal ones follow, each reached from a
/// nominal one; the flush bottom face is realized under deviations by
/// its diagonals (the cube rocking on `A-floor+C-floor`).
#[test]
fn the_cubes_marginal_formations_follow_the_nominal_ones() {
    let (t, f) = common::cube();
    let n = f.list.len() - f.marginal_count();
    let mut by: std::collections::BTreeMap<(usize, Occurrence), usize> = Default::default();
    for x in &f.list[n..] {
        *by.entry((x.contacts.len(), x.occurrence)).or_default() += 1;
    }
    let deviated: usize = f.list.iter().map(|x| x.deviated_realizations.len()).sum();
    println!(
        "cube-corner: {n} nominal formations, {} marginal {by:?}, {deviated} deviated realizations",
        f.marginal_count()
    );
    assert!(f.list[n..].iter().all(|x| x.marginal()));
    for k in n..f.list.len() {
        assert!(
            f.contiguous.iter().any(|&(a, b)| b == k && a < n),
            "{}",
            f.name(t, k)
        );
    }
    let id = |name: &str| {
        (0..t.contacts().len())
            .find(|&c| t.contacts().name(c) == name)
            .expect("a contact of the cube")
    };
    let flush: Vec<usize> = ["A-floor", "B-floor", "C-floor", "D-floor"]
        .map(id)
        .to_vec();
    let bottom = f
        .list
        .iter()
        .find(|x| x.contacts == flush)
        .expect("the flush bottom face");
    for diagonal in [["A-floor", "C-floor"], ["B-floor", "D-floor"]] {
        let d: Vec<usize> = diagonal.map(id).to_vec();
        assert!(
            bottom.deviated_realizations.iter().any(|(r, _)| *r == d),
            "{diagonal:?}"
        );
    }
}
