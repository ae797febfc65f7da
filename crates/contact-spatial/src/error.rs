//! What is wrong with a shape: a typed fault, the field it is about and a
//! message saying what is allowed. The geometry constructors return it
//! with a field path relative to the shape (`faces[3]`); the task layer
//! prefixes the table (`part.faces[3]`, `obstacle[0].faces[1]`) and the file.

/// The kind of fault a shape has; tests match on it, messages explain it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShapeFault {
    /// Too few or too many vertices or faces, or a list whose length does
    /// not match another's.
    Count,
    /// A coordinate that is not a finite number.
    NotFinite,
    /// A name that is empty, too long, has a character outside
    /// `[A-Za-z0-9_]`, or repeats another feature's.
    Name,
    /// A face with fewer than three vertices, a vertex index out of range or
    /// repeated, or a vertex on no face.
    Index,
    /// Two vertices at one place, or a face of zero area.
    Degenerate,
    /// A face whose vertices are not on one plane.
    NonPlanar,
    /// A face that is not a strictly convex polygon.
    NonConvexFace,
    /// A part face whose normal points into the part.
    Clockwise,
    /// Two faces that run along their shared edge in the same direction.
    InconsistentWinding,
    /// An edge in more than two faces, or faces around a vertex that do not
    /// form one fan.
    NonManifold,
    /// A part edge in one face only: the part's surface has a hole.
    NotClosed,
    /// A surface made of pieces that share no edge.
    Disconnected,
    /// A part vertex outside the plane of one of its faces.
    NotConvex,
    /// Two adjacent faces on one plane (or faces of one name on two planes).
    Coplanar,
    /// The part's vertices, edges and faces break Euler's `V - E + F = 2`.
    Euler,
    /// The grasp point is outside the part.
    GraspOutside,
    /// Two obstacles that touch or overlap.
    Touching,
}

/// A fault of a shape: which field, what kind, what is wrong and allowed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("`{field}` {message}")]
pub struct ShapeError {
    /// Field path relative to the shape, e.g. `faces[3]`, `names[1]`.
    pub field: String,
    /// The kind of fault.
    pub fault: ShapeFault,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl ShapeError {
    pub(crate) fn new(
        field: impl Into<String>,
        fault: ShapeFault,
        message: impl Into<String>,
    ) -> Self {
        ShapeError {
            field: field.into(),
            fault,
            message: message.into(),
        }
    }
}
