//! Model reduction: links joined by fixed joints, or by joints the options lock at an angle,
//! become one rigid body with the combined mass, centre of mass and inertia, and all the links'
//! collision shapes. Only the remaining (actuated) joints are simulated.

use std::collections::HashMap;

use rapier3d::math::{Matrix, Pose, Vector};

use crate::model::{Collision, JointKind, RobotModel, joint_motion};
use crate::{Error, Result};

/// One simulated rigid body: a link and everything welded to it.
#[derive(Clone, Debug)]
pub(crate) struct Body {
    /// The link whose frame is the body frame.
    pub link: usize,
    /// Combined mass, kg.
    pub mass: f32,
    /// Combined centre of mass in the body frame.
    pub com: Vector,
    /// Combined inertia about `com`, in the body frame.
    pub inertia: Matrix,
    /// Collision shapes in the body frame, with the link each came from.
    pub collisions: Vec<(usize, Collision)>,
}

/// One simulated joint between two bodies.
#[derive(Clone, Debug)]
pub(crate) struct BodyJoint {
    /// The model joint.
    pub joint: usize,
    /// Parent body index.
    pub parent: usize,
    /// Child body index.
    pub child: usize,
    /// The joint frame (child frame at zero angle) in the parent body frame.
    pub frame: Pose,
}

/// The reduced model.
#[derive(Clone, Debug)]
pub(crate) struct Reduced {
    /// Bodies; `bodies[0]` holds the root link.
    pub bodies: Vec<Body>,
    /// Actuated joints, parents first.
    pub joints: Vec<BodyJoint>,
    /// For each model link: its body and its pose in that body's frame.
    pub link_body: Vec<(usize, Pose)>,
}

/// Merges fixed joints, and the movable joints in `locked` held at their angle (rad).
pub(crate) fn reduce(model: &RobotModel, locked: &HashMap<&str, f32>) -> Result<Reduced> {
    let mut link_body = vec![(usize::MAX, Pose::IDENTITY); model.links.len()];
    let mut bodies = vec![Body::empty(model.root)];
    link_body[model.root] = (0, Pose::IDENTITY);
    let mut joints = Vec::new();
    for j in model.joint_order() {
        let joint = &model.joints[j];
        let (parent_body, parent_pose) = link_body[joint.parent];
        let lock = match joint.kind {
            JointKind::Fixed => Some(0.0),
            _ => locked.get(joint.name.as_str()).copied(),
        };
        match lock {
            Some(angle) => {
                link_body[joint.child] = (
                    parent_body,
                    parent_pose * joint.origin * joint_motion(joint, angle),
                )
            }
            None => {
                bodies.push(Body::empty(joint.child));
                let child = bodies.len() - 1;
                link_body[joint.child] = (child, Pose::IDENTITY);
                joints.push(BodyJoint {
                    joint: j,
                    parent: parent_body,
                    child,
                    frame: parent_pose * joint.origin,
                });
            }
        }
    }
    for (l, link) in model.links.iter().enumerate() {
        let (b, pose) = link_body[l];
        let body = &mut bodies[b];
        body.collisions.extend(link.collisions.iter().map(|c| {
            (
                l,
                Collision {
                    origin: pose * c.origin,
                    ..*c
                },
            )
        }));
        if link.mass > 0.0 {
            let r = Matrix::from_quat(pose.rotation);
            body.add_mass(link.mass, pose * link.com, r * link.inertia * r.transpose());
        }
    }
    for body in &bodies {
        if body.mass.is_nan() || body.mass <= 0.0 {
            return Err(Error::MasslessBody {
                link: model.links[body.link].name.clone(),
            });
        }
    }
    Ok(Reduced {
        bodies,
        joints,
        link_body,
    })
}

impl Body {
    fn empty(link: usize) -> Self {
        Body {
            link,
            mass: 0.0,
            com: Vector::ZERO,
            inertia: Matrix::ZERO,
            collisions: Vec::new(),
        }
    }

    /// Adds a point mass `m` at `c` with inertia `i` about `c` (all in the body frame), keeping
    /// the inertia about the combined centre of mass (parallel-axis theorem).
    fn add_mass(&mut self, m: f32, c: Vector, i: Matrix) {
        let total = self.mass + m;
        let com = (self.com * self.mass + c * m) / total;
        let shift =
            |mass: f32, d: Vector| (Matrix::IDENTITY * d.length_squared() - outer(d, d)) * mass;
        self.inertia = self.inertia + shift(self.mass, self.com - com) + i + shift(m, c - com);
        self.mass = total;
        self.com = com;
    }
}

fn outer(a: Vector, b: Vector) -> Matrix {
    Matrix::from_cols(a * b.x, a * b.y, a * b.z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merging_two_point_masses_gives_the_parallel_axis_inertia() {
        let mut b = Body::empty(0);
        b.add_mass(1.0, Vector::new(0.0, 0.0, 1.0), Matrix::ZERO);
        b.add_mass(1.0, Vector::new(0.0, 0.0, -1.0), Matrix::ZERO);
        assert!((b.mass - 2.0).abs() < 1e-6);
        assert!(b.com.length() < 1e-6);
        // Two unit masses at z = ±1: Ixx = Iyy = 2, Izz = 0.
        assert!((b.inertia.x_axis.x - 2.0).abs() < 1e-5);
        assert!((b.inertia.y_axis.y - 2.0).abs() < 1e-5);
        assert!(b.inertia.z_axis.z.abs() < 1e-5);
    }
}
