//! Checks on a parsed URDF, each failure a typed [`Error`] naming the element.

use std::collections::HashMap;

use crate::{Error, Result};

/// Every check the loader relies on: unique names, finite numbers, non-negative masses,
/// positive-definite inertias, sane limits, supported joints and shapes, and a single tree.
pub(super) fn check(robot: &urdf_rs::Robot) -> Result<()> {
    let mut links = HashMap::new();
    for link in &robot.links {
        if links.insert(link.name.as_str(), ()).is_some() {
            return Err(Error::DuplicateName {
                kind: "link",
                name: link.name.clone(),
            });
        }
        check_link(link)?;
    }
    let mut joint_names = HashMap::new();
    let mut parent_of: HashMap<&str, (&str, &str)> = HashMap::new(); // child -> (parent, joint)
    for joint in &robot.joints {
        if joint_names.insert(joint.name.as_str(), ()).is_some() {
            return Err(Error::DuplicateName {
                kind: "joint",
                name: joint.name.clone(),
            });
        }
        for (role, link) in [("parent", &joint.parent.link), ("child", &joint.child.link)] {
            if !links.contains_key(link.as_str()) {
                return Err(Error::UnknownLink {
                    joint: joint.name.clone(),
                    role,
                    link: link.clone(),
                });
            }
        }
        if let Some((_, first)) =
            parent_of.insert(&joint.child.link, (&joint.parent.link, &joint.name))
        {
            return Err(Error::MultipleParents {
                link: joint.child.link.clone(),
                first: first.to_owned(),
                second: joint.name.clone(),
            });
        }
        check_joint(joint)?;
    }
    // Walk up from every link: reaching a link twice is a cycle.
    for link in &robot.links {
        let mut seen = vec![link.name.as_str()];
        let mut at = link.name.as_str();
        while let Some(&(parent, _)) = parent_of.get(at) {
            if seen.contains(&parent) {
                return Err(Error::NotATree {
                    detail: format!("cycle through links {}", seen.join(" -> ")),
                });
            }
            seen.push(parent);
            at = parent;
        }
    }
    let roots: Vec<&str> = robot
        .links
        .iter()
        .map(|l| l.name.as_str())
        .filter(|n| !parent_of.contains_key(n))
        .collect();
    if roots.len() != 1 {
        return Err(Error::NotATree {
            detail: format!("{} root links ({})", roots.len(), roots.join(", ")),
        });
    }
    Ok(())
}

/// Finite in `f32`, which the simulation computes in.
fn finite(element: &str, field: &'static str, values: &[f64]) -> Result<()> {
    if values.iter().all(|&v| (v as f32).is_finite()) {
        Ok(())
    } else {
        Err(Error::NotFinite {
            element: element.to_owned(),
            field,
        })
    }
}

/// Lengths, m: the ground is 100 m across.
const MOST_M: f64 = 100.0;
/// Masses, kg, and inertias, kg m².
const MOST_KG: f64 = 1e5;
const MOST_KG_M2: f64 = 1e6;

/// Within `limit` in magnitude.
fn scale(element: &str, field: &'static str, values: &[f64], limit: f64) -> Result<()> {
    match values.iter().find(|v| v.abs() > limit) {
        None => Ok(()),
        Some(&value) => Err(Error::OutOfScale {
            element: element.to_owned(),
            field,
            value,
            limit,
        }),
    }
}

fn check_pose(element: &str, pose: &urdf_rs::Pose) -> Result<()> {
    finite(element, "origin xyz", &pose.xyz.0)?;
    scale(element, "origin xyz", &pose.xyz.0, MOST_M)?;
    finite(element, "origin rpy", &pose.rpy.0)
}

fn check_link(link: &urdf_rs::Link) -> Result<()> {
    let name = format!("link `{}`", link.name);
    let inertial = &link.inertial;
    check_pose(&name, &inertial.origin)?;
    finite(&name, "mass", &[inertial.mass.value])?;
    let i = &inertial.inertia;
    finite(
        &name,
        "inertia",
        &[i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz],
    )?;
    scale(&name, "mass", &[inertial.mass.value], MOST_KG)?;
    scale(
        &name,
        "inertia",
        &[i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz],
        MOST_KG_M2,
    )?;
    if inertial.mass.value < 0.0 {
        return Err(Error::NegativeMass {
            link: link.name.clone(),
            mass: inertial.mass.value,
        });
    }
    if inertial.mass.value > 0.0 {
        // Sylvester's criterion: all leading principal minors positive.
        let m1 = i.ixx;
        let m2 = i.ixx * i.iyy - i.ixy * i.ixy;
        let m3 = i.ixx * (i.iyy * i.izz - i.iyz * i.iyz) - i.ixy * (i.ixy * i.izz - i.iyz * i.ixz)
            + i.ixz * (i.ixy * i.iyz - i.iyy * i.ixz);
        if !(m1 > 0.0 && m2 > 0.0 && m3 > 0.0) {
            return Err(Error::BadInertia {
                link: link.name.clone(),
                detail: format!("not positive definite: leading minors {m1:e}, {m2:e}, {m3:e}"),
            });
        }
    }
    for collision in &link.collision {
        check_pose(&name, &collision.origin)?;
        let bad = |detail: String| {
            Err(Error::BadGeometry {
                link: link.name.clone(),
                detail,
            })
        };
        let positive = |v: f64| v.is_finite() && v > 0.0 && v <= MOST_M;
        match &collision.geometry {
            urdf_rs::Geometry::Box { size } if size.0.iter().all(|&v| positive(v)) => {}
            urdf_rs::Geometry::Box { size } => return bad(format!("box size {:?}", size.0)),
            urdf_rs::Geometry::Sphere { radius } if positive(*radius) => {}
            urdf_rs::Geometry::Sphere { radius } => return bad(format!("sphere radius {radius}")),
            urdf_rs::Geometry::Cylinder { radius, length }
            | urdf_rs::Geometry::Capsule { radius, length }
                if positive(*radius) && (0.0..=MOST_M).contains(length) => {}
            urdf_rs::Geometry::Cylinder { radius, length }
            | urdf_rs::Geometry::Capsule { radius, length } => {
                return bad(format!("radius {radius}, length {length}"));
            }
            urdf_rs::Geometry::Mesh { filename, .. } => {
                return bad(format!(
                    "mesh `{filename}`: only primitive shapes are supported"
                ));
            }
        }
    }
    Ok(())
}

fn check_joint(joint: &urdf_rs::Joint) -> Result<()> {
    let name = format!("joint `{}`", joint.name);
    check_pose(&name, &joint.origin)?;
    let bad = |detail: String| {
        Err(Error::BadLimits {
            joint: joint.name.clone(),
            detail,
        })
    };
    match joint.joint_type {
        urdf_rs::JointType::Fixed => return Ok(()),
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {}
        ref other => {
            return Err(Error::UnsupportedJoint {
                joint: joint.name.clone(),
                kind: format!("{other:?}").to_lowercase(),
            });
        }
    }
    finite(&name, "axis", &joint.axis.xyz.0)?;
    if joint.axis.xyz.0.iter().map(|v| v * v).sum::<f64>() < 1e-12 {
        return Err(Error::ZeroAxis {
            joint: joint.name.clone(),
        });
    }
    let l = &joint.limit;
    if l.effort.is_nan() || l.velocity.is_nan() {
        return Err(Error::NotFinite {
            element: name,
            field: "limit",
        });
    }
    if l.effort <= 0.0 {
        return bad(format!("effort {} must be positive", l.effort));
    }
    if l.velocity <= 0.0 {
        return bad(format!("velocity {} must be positive", l.velocity));
    }
    if joint.joint_type == urdf_rs::JointType::Revolute {
        finite(&name, "limit lower/upper", &[l.lower, l.upper])?;
        // Beyond this their span overflows in the servos' arithmetic.
        if l.lower.abs().max(l.upper.abs()) > 1e6 {
            return bad(format!(
                "limits {} to {} rad are beyond ±1e6 rad",
                l.lower, l.upper
            ));
        }
        if l.lower > l.upper {
            return bad(format!("lower {} above upper {}", l.lower, l.upper));
        }
    }
    if let Some(m) = &joint.mimic {
        finite(
            &name,
            "mimic",
            &[m.multiplier.unwrap_or(1.0), m.offset.unwrap_or(0.0)],
        )?;
    }
    Ok(())
}
