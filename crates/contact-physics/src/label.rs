//! Labels from the engine's contact points: each point that touches is
//! mapped to one of the task's basic contacts by the nearest feature, the
//! set to a derived state.
//!
//! A point on environment edge `e` touches when its gap is at most
//! `touch_distance` or it carried force over the step. It is part vertex
//! `i` on `e` when `i` is the nearest part vertex and lies within
//! `feature_radius` of the point (nearer than any feature vertex of the
//! environment); otherwise it is the nearest part edge on environment
//! vertex `w` when the feature vertex `w` lies within `feature_radius`.
//! When the point is within `feature_radius` of both, and so are the part
//! vertex and the corner of each other, it is the part vertex on the corner
//! (the third kind, [`BasicContact::VertexVertex`]), and the set keeps that
//! one contact for the engine's points there (the vertex on either edge at
//! the corner, the corner on either part edge at the vertex).
//! A point near neither is unmapped (a contact the task's feature model
//! has no name for, such as a part edge on a non-feature vertex).

use crate::engine::EngineContact;
use crate::motions::LabelRules;
use contact_model::cspace::{Geometry, Pose};
use contact_model::{BasicContact, ContactSet, StateIndex, Task};
use nalgebra::Point2;

pub use contact_engine::Mark;

/// The label of one step.
#[derive(Clone, Debug, PartialEq)]
pub struct Label {
    /// The touching contacts that map to the task's features.
    pub contacts: ContactSet,
    /// Touching points that map to no feature.
    pub unmapped_points: usize,
    /// The derived state of `contacts`, when it is one and every point
    /// mapped.
    pub state: Option<StateIndex>,
    /// Deepest penetration of a touching point, mm (0 when none).
    pub penetration: f64,
}

/// Label the engine contacts `points` of the part at `pose` in the
/// actual geometry `geom`.
pub fn label(
    task: &Task,
    geom: &Geometry,
    pose: &Pose,
    points: &[EngineContact],
    rules: &LabelRules,
) -> Label {
    let env = task.environment();
    let table = task.contacts();
    let part = task.part();
    let n = geom.part.len();
    let mut contacts = ContactSet::new();
    let mut unmapped = 0;
    let mut penetration: f64 = 0.0;
    for c in points {
        if c.dist > rules.touch_distance && c.force.norm_squared() == 0.0 {
            continue;
        }
        penetration = penetration.max(-c.dist);
        let p = Point2::from((c.on_part.coords + c.on_edge.coords) * 0.5);
        let (vi, dv) = (0..n)
            .map(|i| (i, (geom.vertex_at(pose, i) - p).norm()))
            .fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
        let ed = &env.edges()[c.edge];
        let (w, dw) = [ed.start, ed.end]
            .into_iter()
            .filter(|&w| env.vertices()[w].feature)
            .map(|w| (w, (geom.points[w] - p).norm()))
            .fold(
                (usize::MAX, f64::INFINITY),
                |a, b| if b.1 < a.1 { b } else { a },
            );
        let at_corner = dv <= rules.feature_radius
            && dw <= rules.feature_radius
            && (geom.vertex_at(pose, vi) - geom.points[w]).norm() <= rules.feature_radius;
        let basic = if at_corner {
            Some(BasicContact::VertexVertex {
                vertex: vi,
                env_vertex: w,
            })
        } else if dv <= rules.feature_radius && dv <= dw {
            Some(BasicContact::VertexEdge {
                vertex: vi,
                edge: c.edge,
            })
        } else if dw <= rules.feature_radius {
            // the part edge nearest to the point
            let inv = pose.inverse();
            let q = inv * p;
            let e = (0..n)
                .map(|i| {
                    let (a, b) = part.edge_ends(i);
                    let d = contact_model::environment::segment_distance(
                        &Point2::from(geom.part[a]),
                        &Point2::from(geom.part[b]),
                        &q,
                    );
                    (i, d)
                })
                .fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a })
                .0;
            Some(BasicContact::EdgeVertex { edge: e, vertex: w })
        } else {
            None
        };
        match basic.and_then(|b| table.id_of(b)) {
            Some(id) => contacts.insert(id),
            None => unmapped += 1,
        }
    }
    // a vertex on a corner is that one contact: the engine's other points
    // there (the vertex on either edge, the corner on either part edge)
    // are the same contact
    let at_corners = table.closure(&contacts);
    if at_corners != contacts {
        let coincident: Vec<_> = contacts
            .iter()
            .flat_map(|c| table.coincident(c).iter().collect::<Vec<_>>())
            .collect();
        contacts = ContactSet::from_ids(contacts.iter().filter(|c| !coincident.contains(c)));
    }
    let state = if unmapped == 0 && !contacts.is_empty() {
        task.states().of_set(&contacts)
    } else {
        None
    };
    Label {
        contacts,
        unmapped_points: unmapped,
        state,
        penetration,
    }
}
