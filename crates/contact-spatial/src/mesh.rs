//! The topology of a polygonal surface given as faces of vertex indices:
//! index checks, the edges derived from the faces, consistent winding,
//! manifoldness and connectivity. Shared by the part (a closed surface)
//! and the obstacles (surfaces that may be open at their boundary).

use crate::error::{ShapeError, ShapeFault};
use crate::plane::MAX_COORDINATE;
use nalgebra::Point3;
use std::collections::BTreeMap;

/// An edge of a surface: the unordered pair of consecutive vertices of
/// its faces, with the face that runs along it from `a` to `b` and the one
/// that runs from `b` to `a` (consistent winding: at most one each).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MeshEdge {
    /// The lower vertex index.
    pub a: usize,
    /// The higher vertex index.
    pub b: usize,
    /// The face running from `a` to `b`, if any.
    pub forward: Option<usize>,
    /// The face running from `b` to `a`, if any.
    pub backward: Option<usize>,
}

/// Check that every vertex is finite and within [`MAX_COORDINATE`] mm.
pub fn check_coordinates(vertices: &[Point3<f64>]) -> Result<(), ShapeError> {
    match vertices.iter().position(|p| {
        !p.coords
            .iter()
            .all(|c| c.is_finite() && c.abs() <= MAX_COORDINATE)
    }) {
        Some(i) => Err(ShapeError::new(
            format!("vertices[{i}]"),
            ShapeFault::NotFinite,
            format!(
                "is {:?}; allowed: finite coordinates within +-{MAX_COORDINATE} mm",
                vertices[i].coords.as_slice()
            ),
        )),
        None => Ok(()),
    }
}

/// Check that no two vertices are within `tolerance` mm (1e-6 of the
/// diameter of `whose`, "the part's" or "the obstacle's").
pub fn check_distinct(
    vertices: &[Point3<f64>],
    tolerance: f64,
    whose: &str,
) -> Result<(), ShapeError> {
    for (j, q) in vertices.iter().enumerate() {
        if let Some(i) = vertices[..j]
            .iter()
            .position(|p| (q - p).norm() <= tolerance)
        {
            return Err(ShapeError::new(
                format!("vertices[{j}]"),
                ShapeFault::Degenerate,
                format!(
                    "coincides with vertices[{i}] (within {tolerance:.1e} mm, 1e-6 of {whose} diameter); vertices must be distinct"
                ),
            ));
        }
    }
    Ok(())
}

/// Check every face's indices: at least three, in range, distinct; every
/// vertex on some face.
pub fn check_indices(faces: &[Vec<usize>], n_vertices: usize) -> Result<(), ShapeError> {
    let mut used = vec![false; n_vertices];
    for (f, face) in faces.iter().enumerate() {
        let field = format!("faces[{f}]");
        if face.len() < 3 {
            return Err(ShapeError::new(
                field,
                ShapeFault::Index,
                format!(
                    "has {} vertex indices; a face needs at least 3 distinct indices",
                    face.len()
                ),
            ));
        }
        for (k, &i) in face.iter().enumerate() {
            if i >= n_vertices {
                return Err(ShapeError::new(
                    format!("{field}[{k}]"),
                    ShapeFault::Index,
                    format!(
                        "is {i}; allowed: a vertex index from 0 to {}",
                        n_vertices.saturating_sub(1)
                    ),
                ));
            }
            if face[..k].contains(&i) {
                return Err(ShapeError::new(
                    format!("{field}[{k}]"),
                    ShapeFault::Index,
                    format!("repeats vertex {i}; a face lists each vertex once"),
                ));
            }
            used[i] = true;
        }
    }
    if let Some(v) = used.iter().position(|u| !u) {
        return Err(ShapeError::new(
            format!("vertices[{v}]"),
            ShapeFault::Index,
            "is on no face; every vertex must be a corner of some face",
        ));
    }
    Ok(())
}

/// The edges of `faces` (checked by [`check_indices`]), in the order they
/// first appear (face by face, along each face), refused where an edge is
/// in more than two faces or two faces run along it in one direction.
/// `names` names the vertices in messages.
pub fn edges(faces: &[Vec<usize>], names: &[String]) -> Result<Vec<MeshEdge>, ShapeError> {
    let mut edges: Vec<MeshEdge> = Vec::new();
    let mut index: BTreeMap<(usize, usize), usize> = BTreeMap::new();
    for (f, face) in faces.iter().enumerate() {
        for k in 0..face.len() {
            let (from, to) = (face[k], face[(k + 1) % face.len()]);
            let (a, b) = (from.min(to), from.max(to));
            let e = *index.entry((a, b)).or_insert_with(|| {
                edges.push(MeshEdge {
                    a,
                    b,
                    forward: None,
                    backward: None,
                });
                edges.len() - 1
            });
            let edge = &mut edges[e];
            let both = edge.forward.is_some() && edge.backward.is_some();
            let slot = if from == a {
                &mut edge.forward
            } else {
                &mut edge.backward
            };
            let named = format!("{}-{}", names[from], names[to]);
            if both {
                return Err(ShapeError::new(
                    format!("faces[{f}]"),
                    ShapeFault::NonManifold,
                    format!(
                        "runs along edge {named}, which two other faces share already; an edge belongs to at most two faces"
                    ),
                ));
            }
            if let Some(g) = *slot {
                return Err(ShapeError::new(
                    format!("faces[{f}]"),
                    ShapeFault::InconsistentWinding,
                    format!(
                        "runs along edge {named} in the same direction as faces[{g}]: inconsistently wound; faces that share an edge must run along it in opposite directions (each counter-clockwise seen from outside, or from free space)"
                    ),
                ));
            }
            *slot = Some(f);
        }
    }
    Ok(edges)
}

/// Check that the faces around every vertex form one fan (connected
/// through the edges at that vertex), so that the surface is a manifold
/// there, and that the whole surface is connected.
pub fn check_fans_and_connected(
    faces: &[Vec<usize>],
    edges: &[MeshEdge],
    n_vertices: usize,
    names: &[String],
) -> Result<(), ShapeError> {
    let mut faces_at: Vec<Vec<usize>> = vec![Vec::new(); n_vertices];
    for (f, face) in faces.iter().enumerate() {
        for &v in face {
            faces_at[v].push(f);
        }
    }
    let mut edges_at: Vec<Vec<&MeshEdge>> = vec![Vec::new(); n_vertices];
    for e in edges {
        edges_at[e.a].push(e);
        edges_at[e.b].push(e);
    }
    for v in 0..n_vertices {
        // the faces at v reached from the first through edges at v
        let Some(&first) = faces_at[v].first() else {
            continue;
        };
        let mut reached = vec![first];
        let mut k = 0;
        while k < reached.len() {
            let f = reached[k];
            for e in &edges_at[v] {
                if let (Some(p), Some(q)) = (e.forward, e.backward) {
                    for (x, y) in [(p, q), (q, p)] {
                        if x == f && !reached.contains(&y) {
                            reached.push(y);
                        }
                    }
                }
            }
            k += 1;
        }
        if reached.len() < faces_at[v].len() {
            return Err(ShapeError::new(
                format!("vertices[{v}]"),
                ShapeFault::NonManifold,
                format!(
                    "(`{}`) is where separate fans of faces meet; the faces around a vertex must form one fan, joined by edges",
                    names[v]
                ),
            ));
        }
    }
    let find = |parent: &mut Vec<usize>, mut x: usize| {
        while parent[x] != x {
            parent[x] = parent[parent[x]];
            x = parent[x];
        }
        x
    };
    let mut parent: Vec<usize> = (0..faces.len()).collect();
    for e in edges {
        if let (Some(p), Some(q)) = (e.forward, e.backward) {
            let (rp, rq) = (find(&mut parent, p), find(&mut parent, q));
            parent[rp] = rq;
        }
    }
    let root = find(&mut parent, 0);
    if let Some(f) = (0..faces.len()).find(|&f| find(&mut parent, f) != root) {
        return Err(ShapeError::new(
            format!("faces[{f}]"),
            ShapeFault::Disconnected,
            "shares no chain of edges with faces[0]; a surface must be one connected piece (give separate pieces as separate shapes)",
        ));
    }
    Ok(())
}

/// Check a list of names: `n` of them, each 1 to 32 letters, digits or
/// `_`, none in `taken` (the names of the shape's other features); the
/// names are added to `taken`. With `repeat_ok`, a name may repeat
/// within the list (faces of one name are one feature).
pub fn check_names(
    field: &str,
    given: &[String],
    n: usize,
    what: &str,
    taken: &mut Vec<String>,
    repeat_ok: bool,
) -> Result<(), ShapeError> {
    if given.len() != n {
        return Err(ShapeError::new(
            field,
            ShapeFault::Count,
            format!(
                "has {} names for {n} {what}s; one name per {what} is required",
                given.len()
            ),
        ));
    }
    let before = taken.len();
    for (i, name) in given.iter().enumerate() {
        let key = format!("{field}[{i}]");
        if !valid_name(name) {
            return Err(ShapeError::new(
                key,
                ShapeFault::Name,
                format!("is {name:?}; a name of 1 to 32 letters, digits or '_' is required"),
            ));
        }
        let here = taken[before..].contains(name);
        if (here && !repeat_ok) || taken[..before].contains(name) {
            return Err(ShapeError::new(
                key,
                ShapeFault::Name,
                format!(
                    "repeats {name:?}; feature names must be unique (vertices, edges and faces alike)"
                ),
            ));
        }
        if !here {
            taken.push(name.clone());
        }
    }
    Ok(())
}

/// A feature name: 1 to 32 ASCII letters, digits or `_` (contact names
/// join feature names with `-` and sets of contacts with `+`).
pub fn valid_name(s: &str) -> bool {
    !s.is_empty() && s.len() <= 32 && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(n: usize) -> Vec<String> {
        (0..n).map(|i| format!("v{i}")).collect()
    }

    /// A tetrahedron, counter-clockwise seen from outside.
    fn tetra() -> Vec<Vec<usize>> {
        vec![vec![0, 2, 1], vec![0, 1, 3], vec![1, 2, 3], vec![2, 0, 3]]
    }

    #[test]
    fn a_tetrahedron_has_six_closed_edges() {
        let e = edges(&tetra(), &names(4)).expect("consistent");
        assert_eq!(e.len(), 6);
        assert!(
            e.iter()
                .all(|e| e.forward.is_some() && e.backward.is_some())
        );
        check_fans_and_connected(&tetra(), &e, 4, &names(4)).expect("one piece");
    }

    #[test]
    fn a_flipped_face_and_a_third_face_on_an_edge_are_refused() {
        let mut f = tetra();
        f[1].reverse();
        let err = edges(&f, &names(4)).expect_err("inconsistent");
        assert_eq!(err.fault, ShapeFault::InconsistentWinding);
        let mut f = tetra();
        f.push(vec![0, 2, 3]);
        f.push(vec![2, 0, 3]);
        assert_eq!(
            edges(&f, &names(4)).expect_err("three on an edge").fault,
            ShapeFault::NonManifold
        );
    }

    #[test]
    fn two_squares_meeting_at_a_corner_are_two_fans() {
        let faces = vec![vec![0, 1, 2, 3], vec![2, 4, 5, 6]];
        let e = edges(&faces, &names(7)).expect("consistent");
        let err = check_fans_and_connected(&faces, &e, 7, &names(7)).expect_err("a bow tie");
        assert_eq!(err.fault, ShapeFault::NonManifold);
        assert_eq!(err.field, "vertices[2]");
        let faces = vec![vec![0, 1, 2], vec![3, 4, 5]];
        let e = edges(&faces, &names(6)).expect("consistent");
        let err = check_fans_and_connected(&faces, &e, 6, &names(6)).expect_err("two pieces");
        assert_eq!(err.fault, ShapeFault::Disconnected);
    }

    #[test]
    fn indices_and_names_are_checked() {
        assert_eq!(
            check_indices(&[vec![0, 1]], 3).expect_err("short").field,
            "faces[0]"
        );
        assert_eq!(
            check_indices(&[vec![0, 1, 5]], 3).expect_err("range").field,
            "faces[0][2]"
        );
        assert_eq!(
            check_indices(&[vec![0, 1, 2]], 4)
                .expect_err("unused")
                .field,
            "vertices[3]"
        );
        let mut taken = vec!["A".to_string()];
        let err = check_names(
            "names",
            &["B".into(), "A".into()],
            2,
            "vertex",
            &mut taken,
            false,
        )
        .expect_err("repeat");
        assert_eq!(err.field, "names[1]");
        let mut taken = Vec::new();
        check_names(
            "face_names",
            &["top".into(), "top".into()],
            2,
            "face",
            &mut taken,
            true,
        )
        .expect("one face of two pieces");
        assert_eq!(taken, ["top"]);
        assert!(!valid_name("a-b") && !valid_name("") && valid_name("x_1"));
    }
}
