//! Features as ids (parry's style): a part vertex, edge or face is an
//! index into the part's lists; an environment feature is an obstacle's
//! index and an index into that obstacle's surface.

macro_rules! part_id {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
        pub struct $name(pub usize);
    };
}

macro_rules! env_id {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
        pub struct $name {
            /// The obstacle, an index into [`crate::Environment::surfaces`].
            pub obstacle: usize,
            /// The feature's index in that obstacle's surface.
            pub index: usize,
        }
    };
}

part_id!(
    /// A vertex of the part: an index into [`crate::Polyhedron::vertices`].
    VertexId
);
part_id!(
    /// An edge of the part: an index into [`crate::Polyhedron::edges`].
    EdgeId
);
part_id!(
    /// A face of the part: an index into [`crate::Polyhedron::faces`].
    FaceId
);
env_id!(
    /// A face of the environment (a flat contact face, one or more polygons).
    EnvFaceId
);
env_id!(
    /// An edge of the environment.
    EnvEdgeId
);
env_id!(
    /// A vertex of the environment.
    EnvVertexId
);
