//! Conversion of a validated `urdf_rs::Robot` into a [`RobotModel`].

use rapier3d::glamx::EulerRot;
use rapier3d::math::{Matrix, Pose, Rotation, Vector};

use crate::model::{Collision, Joint, JointKind, Limits, Link, Mimic, RobotModel, Shape};
use crate::{Error, Result};

fn vec3(v: &urdf_rs::Vec3) -> Vector {
    Vector::new(v.0[0] as f32, v.0[1] as f32, v.0[2] as f32)
}

/// URDF `rpy` is roll about x, then pitch about y, then yaw about z, all in the fixed frame:
/// R = Rz(yaw) Ry(pitch) Rx(roll).
fn pose(p: &urdf_rs::Pose) -> Pose {
    let [r, pi, y] = p.rpy.0;
    Pose::from_parts(
        vec3(&p.xyz),
        Rotation::from_euler(EulerRot::ZYX, y as f32, pi as f32, r as f32),
    )
}

pub(super) fn build(robot: &urdf_rs::Robot) -> Result<RobotModel> {
    let links: Vec<Link> = robot.links.iter().map(link).collect::<Result<_>>()?;
    let index = |name: &str| links.iter().position(|l| l.name == name);
    let mut joints = Vec::with_capacity(robot.joints.len());
    for j in &robot.joints {
        let (Some(parent), Some(child)) = (index(&j.parent.link), index(&j.child.link)) else {
            return Err(Error::UnknownLink {
                joint: j.name.clone(),
                role: "parent",
                link: j.parent.link.clone(),
            });
        };
        let kind = match j.joint_type {
            urdf_rs::JointType::Revolute => JointKind::Revolute,
            urdf_rs::JointType::Continuous => JointKind::Continuous,
            _ => JointKind::Fixed,
        };
        let (lower, upper) = match kind {
            JointKind::Revolute => (j.limit.lower as f32, j.limit.upper as f32),
            _ => (f32::NEG_INFINITY, f32::INFINITY),
        };
        joints.push(Joint {
            name: j.name.clone(),
            kind,
            parent,
            child,
            origin: pose(&j.origin),
            axis: vec3(&j.axis.xyz).normalize(),
            limits: Limits {
                lower,
                upper,
                effort: j.limit.effort as f32,
                velocity: j.limit.velocity as f32,
            },
            mimic: j.mimic.as_ref().map(|m| Mimic {
                joint: m.joint.clone(),
                multiplier: m.multiplier.unwrap_or(1.0) as f32,
                offset: m.offset.unwrap_or(0.0) as f32,
            }),
        });
    }
    let root = (0..links.len())
        .find(|&l| joints.iter().all(|j| j.child != l))
        .ok_or_else(|| Error::NotATree {
            detail: "no root link".into(),
        })?;
    Ok(RobotModel {
        name: robot.name.clone(),
        links,
        joints,
        root,
    })
}

fn link(l: &urdf_rs::Link) -> Result<Link> {
    let inertial = &l.inertial;
    let frame = pose(&inertial.origin);
    let i = &inertial.inertia;
    let local = Matrix::from_cols_array(&[
        i.ixx as f32,
        i.ixy as f32,
        i.ixz as f32, //
        i.ixy as f32,
        i.iyy as f32,
        i.iyz as f32, //
        i.ixz as f32,
        i.iyz as f32,
        i.izz as f32,
    ]);
    // The URDF inertia is expressed in the inertial frame; rotate it into the link frame.
    let r = Matrix::from_quat(frame.rotation);
    let inertia = r * local * r.transpose();
    let collisions = l
        .collision
        .iter()
        .map(|c| collision(&l.name, c))
        .collect::<Result<_>>()?;
    Ok(Link {
        name: l.name.clone(),
        mass: inertial.mass.value as f32,
        com: frame.translation,
        inertia,
        collisions,
    })
}

fn collision(link: &str, c: &urdf_rs::Collision) -> Result<Collision> {
    let shape = match &c.geometry {
        urdf_rs::Geometry::Box { size } => Shape::Box {
            half_extents: vec3(size) * 0.5,
        },
        urdf_rs::Geometry::Sphere { radius } => Shape::Sphere {
            radius: *radius as f32,
        },
        urdf_rs::Geometry::Cylinder { radius, length }
        | urdf_rs::Geometry::Capsule { radius, length } => Shape::Capsule {
            half_length: *length as f32 * 0.5,
            radius: *radius as f32,
        },
        urdf_rs::Geometry::Mesh { filename, .. } => {
            return Err(Error::BadGeometry {
                link: link.to_owned(),
                detail: format!("mesh `{filename}`"),
            });
        }
    };
    Ok(Collision {
        origin: pose(&c.origin),
        shape,
    })
}
