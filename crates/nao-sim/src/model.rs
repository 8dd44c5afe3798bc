//! The validated robot description: links with mass properties and primitive collision shapes,
//! joints with frames, axes and limits. Built by [`RobotModel::from_str`] and friends
//! (see [`crate::urdf`]); every value in it has passed validation.

use rapier3d::math::{Matrix, Pose, Rotation, Vector};

/// A validated robot: a tree of links joined by revolute and fixed joints.
#[derive(Clone, Debug)]
pub struct RobotModel {
    /// The robot's name (the URDF `<robot name>`).
    pub name: String,
    /// The links; `links[root]` is the root of the tree.
    pub links: Vec<Link>,
    /// The joints, in document order.
    pub joints: Vec<Joint>,
    /// Index of the root link (the one that is nobody's child).
    pub root: usize,
}

/// A rigid link.
#[derive(Clone, Debug)]
pub struct Link {
    /// The URDF link name.
    pub name: String,
    /// Mass in kg (0 for a pure frame).
    pub mass: f32,
    /// Centre of mass in the link frame, m.
    pub com: Vector,
    /// Inertia tensor about the centre of mass, expressed in the link frame, kg m².
    pub inertia: Matrix,
    /// Primitive collision shapes, in the link frame.
    pub collisions: Vec<Collision>,
}

/// One collision primitive placed in its link's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Collision {
    /// The shape's pose in the link frame.
    pub origin: Pose,
    /// The shape.
    pub shape: Shape,
}

/// A collision primitive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// A box of these half extents, m.
    Box {
        /// Half sizes along x, y, z.
        half_extents: Vector,
    },
    /// A sphere.
    Sphere {
        /// Radius, m.
        radius: f32,
    },
    /// A capsule along the local z axis (a URDF `<cylinder>` or `<capsule>` is read as one:
    /// rounded ends make contacts smoother and cheaper than flat cylinder caps).
    Capsule {
        /// Half the length of the segment between the two sphere centres, m.
        half_length: f32,
        /// Radius, m.
        radius: f32,
    },
}

/// What a joint lets its child do.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis, within the limits.
    Revolute,
    /// Rotation about the axis without position limits.
    Continuous,
    /// No relative motion.
    Fixed,
}

/// Position, effort and velocity limits of a joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Lowest angle, rad.
    pub lower: f32,
    /// Highest angle, rad.
    pub upper: f32,
    /// Largest torque the motor gives, N m.
    pub effort: f32,
    /// Largest speed, rad/s.
    pub velocity: f32,
}

/// `q_this = multiplier * q_joint + offset`, as in URDF `<mimic>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Mimic {
    /// The joint mimicked.
    pub joint: String,
    /// Gain.
    pub multiplier: f32,
    /// Offset, rad.
    pub offset: f32,
}

/// A joint between two links.
#[derive(Clone, Debug)]
pub struct Joint {
    /// The URDF joint name (NAOqi names on the NAO).
    pub name: String,
    /// Revolute, continuous or fixed.
    pub kind: JointKind,
    /// Index of the parent link.
    pub parent: usize,
    /// Index of the child link.
    pub child: usize,
    /// The child frame in the parent frame at zero angle.
    pub origin: Pose,
    /// Unit rotation axis in the child (= joint) frame.
    pub axis: Vector,
    /// Limits (for a continuous joint, `lower`/`upper` are infinite).
    pub limits: Limits,
    /// Set when the joint mimics another (RHipYawPitch mimics LHipYawPitch on the NAO).
    pub mimic: Option<Mimic>,
}

impl RobotModel {
    /// Index of the link called `name`.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// Index of the joint called `name`.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// The joint called `name`.
    pub fn joint(&self, name: &str) -> Option<&Joint> {
        self.joints.iter().find(|j| j.name == name)
    }

    /// Total mass, kg.
    pub fn total_mass(&self) -> f32 {
        self.links.iter().map(|l| l.mass).sum()
    }

    /// Index of the joint whose child is `link`, if any (none for the root).
    pub fn parent_joint(&self, link: usize) -> Option<usize> {
        self.joints.iter().position(|j| j.child == link)
    }

    /// Pose of every link in the root frame for the given joint angles (`angle(joint)` returns
    /// the angle of a movable joint, rad).
    pub fn forward_kinematics(&self, angle: impl Fn(&Joint) -> f32) -> Vec<Pose> {
        let mut poses = vec![Pose::IDENTITY; self.links.len()];
        for &j in &self.joint_order() {
            let joint = &self.joints[j];
            poses[joint.child] =
                poses[joint.parent] * joint.origin * joint_motion(joint, angle(joint));
        }
        poses
    }

    /// Joints ordered parents-first (a breadth-first walk from the root).
    pub fn joint_order(&self) -> Vec<usize> {
        let mut order = Vec::with_capacity(self.joints.len());
        let mut frontier = vec![self.root];
        while let Some(link) = frontier.pop() {
            for (j, joint) in self.joints.iter().enumerate() {
                if joint.parent == link {
                    order.push(j);
                    frontier.push(joint.child);
                }
            }
        }
        order
    }
}

/// The child's displacement relative to the joint frame at angle `q`.
pub(crate) fn joint_motion(joint: &Joint, q: f32) -> Pose {
    match joint.kind {
        JointKind::Fixed => Pose::IDENTITY,
        JointKind::Revolute | JointKind::Continuous => {
            Pose::from_rotation(Rotation::from_axis_angle(joint.axis, q))
        }
    }
}
