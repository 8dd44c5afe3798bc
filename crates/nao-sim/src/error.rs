//! The crate's one error type.

/// Everything that can go wrong when reading a robot description, a terrain file or an option.
///
/// Each variant names the element at fault (a link, a joint, an obstacle index, a field).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The URDF text is not well-formed XML or not a URDF document.
    #[error("cannot parse the URDF: {message}")]
    UrdfSyntax {
        /// The parser's message.
        message: String,
    },
    /// A file could not be read.
    #[error("cannot read {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// Two links or two joints share one name.
    #[error("duplicate {kind} name `{name}`")]
    DuplicateName {
        /// "link" or "joint".
        kind: &'static str,
        /// The repeated name.
        name: String,
    },
    /// A joint refers to a link that the description does not contain.
    #[error("joint `{joint}` refers to unknown {role} link `{link}`")]
    UnknownLink {
        /// The joint.
        joint: String,
        /// "parent" or "child".
        role: &'static str,
        /// The missing link.
        link: String,
    },
    /// A link is the child of more than one joint.
    #[error("link `{link}` is the child of both `{first}` and `{second}`")]
    MultipleParents {
        /// The link.
        link: String,
        /// One joint.
        first: String,
        /// The other joint.
        second: String,
    },
    /// The joints do not form a tree: a cycle, or no single root.
    #[error("the kinematic graph is not a tree: {detail}")]
    NotATree {
        /// What was found (the links on a cycle, or the roots).
        detail: String,
    },
    /// A number is NaN, infinite, or too large for the simulation's single precision.
    #[error("{element}: `{field}` is not finite (or beyond single precision, about 3.4e38)")]
    NotFinite {
        /// The link, joint or obstacle.
        element: String,
        /// The field.
        field: &'static str,
    },
    /// A number far beyond a robot's scale (where the collision queries break down).
    #[error("{element}: `{field}` = {value} is beyond ±{limit}, far from a robot's scale")]
    OutOfScale {
        /// The link or joint.
        element: String,
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
        /// The largest magnitude accepted.
        limit: f64,
    },
    /// A link has a negative mass.
    #[error("link `{link}` has negative mass {mass}")]
    NegativeMass {
        /// The link.
        link: String,
        /// Its mass in kg.
        mass: f64,
    },
    /// A link's inertia tensor is not symmetric positive definite (or violates the triangle
    /// inequality of principal moments).
    #[error("link `{link}` has a singular or non-physical inertia tensor ({detail})")]
    BadInertia {
        /// The link.
        link: String,
        /// What is wrong.
        detail: String,
    },
    /// A simulated body (after merging fixed links) has zero mass.
    #[error("body `{link}` has no mass after merging fixed links")]
    MasslessBody {
        /// The body's root link.
        link: String,
    },
    /// A joint's limits are inverted, or its effort or velocity limit is not positive.
    #[error("joint `{joint}`: bad limits ({detail})")]
    BadLimits {
        /// The joint.
        joint: String,
        /// What is wrong.
        detail: String,
    },
    /// A joint's axis has zero length.
    #[error("joint `{joint}` has a zero axis")]
    ZeroAxis {
        /// The joint.
        joint: String,
    },
    /// A joint type that the loader does not support (prismatic, floating, planar...).
    #[error("joint `{joint}` has unsupported type `{kind}`")]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// The URDF type.
        kind: String,
    },
    /// A collision geometry that the loader does not support (meshes) or of bad size.
    #[error("link `{link}`: bad collision geometry ({detail})")]
    BadGeometry {
        /// The link.
        link: String,
        /// What is wrong.
        detail: String,
    },
    /// A joint the walking controller needs is missing (or is not revolute).
    #[error("the robot has no revolute joint `{joint}`, which walking needs")]
    MissingJoint {
        /// The NAOqi joint name.
        joint: String,
    },
    /// A link the simulation needs (a foot) is missing.
    #[error("the robot has no link `{link}`, which the simulation needs ({why})")]
    MissingLink {
        /// The link.
        link: String,
        /// What it is needed for.
        why: &'static str,
    },
    /// A name given in options or targets is not a joint of the model.
    #[error("unknown joint `{joint}`")]
    UnknownJoint {
        /// The name.
        joint: String,
    },
    /// A simulation option is out of range.
    #[error("option `{option}`: {detail}")]
    BadOption {
        /// The option.
        option: &'static str,
        /// What is wrong.
        detail: String,
    },
    /// A terrain file is not valid JSON or has an unknown field or shape.
    #[error("cannot parse the terrain: {message}")]
    TerrainSyntax {
        /// The parser's message (it names the unknown shape or field, with line and column).
        message: String,
    },
    /// An obstacle has a negative, zero or non-finite size.
    #[error("obstacle {index}: `{field}` must be positive and finite, got {value}")]
    BadObstacle {
        /// The obstacle's index in the course.
        index: usize,
        /// The field.
        field: &'static str,
        /// The value found.
        value: f64,
    },
}

/// The crate's result type.
pub type Result<T> = core::result::Result<T, Error>;
