//! Which features of a spatial task touch in each formation, and the
//! colour of each environment feature: the key that pairs a marked part
//! feature with the environment feature it touches in every panel.

use crate::error::ReportError;
use crate::figures::{PALETTE, state_color};
use contact_spatial::{
    EdgeId, EnvEdgeId, EnvFaceId, EnvVertexId, FaceId, SpatialContact, SpatialTask, VertexId,
};
use plotters::style::RGBColor;
use std::collections::BTreeMap;

/// A contact feature of the environment.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum EnvFeature {
    /// A face.
    Face(EnvFaceId),
    /// A convex edge.
    Edge(EnvEdgeId),
    /// A convex vertex.
    Vertex(EnvVertexId),
}

/// A contact feature of the part.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum PartFeature {
    /// A vertex.
    Vertex(VertexId),
    /// An edge.
    Edge(EdgeId),
    /// A face.
    Face(FaceId),
}

/// The two features of basic contact `c`.
pub fn features(c: &SpatialContact) -> (PartFeature, EnvFeature) {
    match *c {
        SpatialContact::VertexFace { vertex, face } => {
            (PartFeature::Vertex(vertex), EnvFeature::Face(face))
        }
        SpatialContact::EdgeEdge { edge, env_edge } => {
            (PartFeature::Edge(edge), EnvFeature::Edge(env_edge))
        }
        SpatialContact::FaceVertex { face, env_vertex } => {
            (PartFeature::Face(face), EnvFeature::Vertex(env_vertex))
        }
    }
}

/// The colour of the `k`-th environment feature (0 first): the
/// colour-blind-safe [`PALETTE`] without its black and yellow (black is
/// the outlines' colour, yellow is faint on white), then the state
/// colours' hues a golden angle apart, so no two features of a large task
/// share one.
pub fn feature_color(k: usize) -> RGBColor {
    if k < 6 {
        PALETTE[k]
    } else {
        state_color(u32::try_from(k + 2).unwrap_or(u32::MAX))
    }
}

/// The environment features a task's contacts can touch, in table order
/// of their first contact, each with its colour and name.
pub struct Key {
    order: BTreeMap<EnvFeature, usize>,
    names: Vec<String>,
}

impl Key {
    /// The key of `task`.
    pub fn new(task: &SpatialTask) -> Key {
        let env = task.environment();
        let mut order = BTreeMap::new();
        let mut names = Vec::new();
        for c in task.contacts().contacts() {
            let (_, e) = features(c);
            if let std::collections::btree_map::Entry::Vacant(slot) = order.entry(e) {
                slot.insert(names.len());
                names.push(match e {
                    EnvFeature::Face(f) => env.face(f).name.clone(),
                    EnvFeature::Edge(x) => env.edge(x).name.clone(),
                    EnvFeature::Vertex(v) => env.vertex(v).name.clone(),
                });
            }
        }
        Key { order, names }
    }

    /// The feature's place in the key.
    pub fn index(&self, e: &EnvFeature) -> usize {
        self.order.get(e).copied().unwrap_or(self.names.len())
    }

    /// The feature's colour.
    pub fn color(&self, e: &EnvFeature) -> RGBColor {
        feature_color(self.index(e))
    }

    /// The feature's name.
    pub fn name(&self, e: &EnvFeature) -> &str {
        self.names.get(self.index(e)).map_or("?", String::as_str)
    }

    /// How many features.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// Every feature in key order.
    pub fn features(&self) -> Vec<EnvFeature> {
        let mut v: Vec<(usize, EnvFeature)> = self.order.iter().map(|(e, &k)| (k, *e)).collect();
        v.sort();
        v.into_iter().map(|(_, e)| e).collect()
    }
}

/// One basic contact of a formation, resolved: its features and its name.
#[derive(Clone, Debug, PartialEq)]
pub struct Touch {
    /// The part's feature.
    pub part: PartFeature,
    /// The environment's feature.
    pub env: EnvFeature,
    /// The contact's name (`A-floor`).
    pub name: String,
}

/// The contacts `contacts` (indices into the task's contact table),
/// resolved; an index outside the table is an error of figure `figure`.
pub fn touches(
    task: &SpatialTask,
    contacts: &[usize],
    figure: &str,
) -> Result<Vec<Touch>, ReportError> {
    let table = task.contacts();
    contacts
        .iter()
        .map(|&c| {
            let contact = table.contacts().get(c).ok_or_else(|| ReportError::Plot {
                figure: figure.to_string(),
                message: format!(
                    "contact {c} is not in the task's table of {} contacts",
                    table.len()
                ),
            })?;
            let (part, env) = features(contact);
            Ok(Touch {
                part,
                env,
                name: table.name(c).to_string(),
            })
        })
        .collect()
}

/// A part feature's name (`A`, `AB`, `bottom`).
pub fn part_name(task: &SpatialTask, f: &PartFeature) -> String {
    let part = task.part();
    match *f {
        PartFeature::Vertex(v) => part.names().get(v.0).cloned(),
        PartFeature::Edge(e) => part.edges().get(e.0).map(|e| e.name.clone()),
        PartFeature::Face(x) => part.faces().get(x.0).map(|f| f.name.clone()),
    }
    .unwrap_or_else(|| "?".to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_forty_feature_colours_are_apart() {
        let c: Vec<RGBColor> = (0..40).map(feature_color).collect();
        for (i, a) in c.iter().enumerate() {
            for (j, b) in c.iter().enumerate().skip(i + 1) {
                let d = (i32::from(a.0) - i32::from(b.0)).abs()
                    + (i32::from(a.1) - i32::from(b.1)).abs()
                    + (i32::from(a.2) - i32::from(b.2)).abs();
                assert!(d > 24, "features {i} and {j} share a colour: {a:?} {b:?}");
            }
        }
    }
}
