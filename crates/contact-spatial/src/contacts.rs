//! The basic contacts of a spatial task, features as ids: a part vertex on
//! an environment face, a part edge across a convex environment edge, a
//! convex environment vertex on a part face. Edge-on-face and face-on-face
//! contacts are sets of these, not kinds of their own.

use crate::environment::Environment;
use crate::ids::{EdgeId, EnvEdgeId, EnvFaceId, EnvVertexId, FaceId, VertexId};
use crate::polyhedron::Polyhedron;

/// A basic contact: which feature of the part touches which of the environment.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum SpatialContact {
    /// A part vertex on an environment face (`A-floor`).
    VertexFace {
        /// The part's vertex.
        vertex: VertexId,
        /// The environment's face.
        face: EnvFaceId,
    },
    /// A part edge crossing a convex environment edge (`AB-lip_a_lip_b`).
    EdgeEdge {
        /// The part's edge.
        edge: EdgeId,
        /// The environment's convex edge.
        env_edge: EnvEdgeId,
    },
    /// A convex environment vertex on a part face (`bottom-apex`).
    FaceVertex {
        /// The part's face.
        face: FaceId,
        /// The environment's convex vertex.
        env_vertex: EnvVertexId,
    },
}

/// Every candidate basic contact of a part and an environment, once: the
/// vertex-face contacts (part vertex by part vertex, each on every
/// environment face), then the edge-edge ones, then the face-vertex ones.
/// Names join the part feature's and the environment feature's with `-`.
#[derive(Clone, Debug, PartialEq)]
pub struct SpatialContactTable {
    contacts: Vec<SpatialContact>,
    names: Vec<String>,
}

impl SpatialContactTable {
    /// The table of `part` against `env`.
    pub fn new(part: &Polyhedron, env: &Environment) -> SpatialContactTable {
        let mut contacts = Vec::new();
        for v in 0..part.vertices().len() {
            for face in env.face_ids() {
                contacts.push(SpatialContact::VertexFace {
                    vertex: VertexId(v),
                    face,
                });
            }
        }
        for e in 0..part.edges().len() {
            for env_edge in env.convex_edge_ids() {
                contacts.push(SpatialContact::EdgeEdge {
                    edge: EdgeId(e),
                    env_edge,
                });
            }
        }
        for f in 0..part.faces().len() {
            for env_vertex in env.convex_vertex_ids() {
                contacts.push(SpatialContact::FaceVertex {
                    face: FaceId(f),
                    env_vertex,
                });
            }
        }
        let names = contacts
            .iter()
            .map(|c| match *c {
                SpatialContact::VertexFace { vertex, face } => {
                    format!("{}-{}", part.names()[vertex.0], env.face(face).name)
                }
                SpatialContact::EdgeEdge { edge, env_edge } => {
                    format!("{}-{}", part.edges()[edge.0].name, env.edge(env_edge).name)
                }
                SpatialContact::FaceVertex { face, env_vertex } => {
                    format!(
                        "{}-{}",
                        part.faces()[face.0].name,
                        env.vertex(env_vertex).name
                    )
                }
            })
            .collect();
        SpatialContactTable { contacts, names }
    }

    /// How many candidates.
    pub fn len(&self) -> usize {
        self.contacts.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.contacts.is_empty()
    }

    /// Every candidate, in table order.
    pub fn contacts(&self) -> &[SpatialContact] {
        &self.contacts
    }

    /// Contact `i`'s name (`A-floor`).
    pub fn name(&self, i: usize) -> &str {
        &self.names[i]
    }

    /// Every name, in table order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The index of the contact named `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// How many of each kind: (vertex-face, edge-edge, face-vertex).
    pub fn counts(&self) -> (usize, usize, usize) {
        self.contacts
            .iter()
            .fold((0, 0, 0), |(a, b, c), k| match k {
                SpatialContact::VertexFace { .. } => (a + 1, b, c),
                SpatialContact::EdgeEdge { .. } => (a, b + 1, c),
                SpatialContact::FaceVertex { .. } => (a, b, c + 1),
            })
    }
}
