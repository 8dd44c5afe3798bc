//! The `/scene` message: the links' collision primitives, the ground and the obstacles.

use foxglove::messages::{
    Color, CubePrimitive, CylinderPrimitive, Point3, Pose as FgPose, Quaternion, SceneEntity,
    SceneUpdate, SpherePrimitive, Timestamp, TriangleListPrimitive, Vector3,
};
use nao_sim::{ObstacleShape, RobotModel, Shape, SimOptions};
use rapier3d::math::{Pose, Vector};

/// The frame of the ground and the obstacles, and the root link's parent.
pub(crate) const WORLD: &str = "world";

const LINK: Color = Color {
    r: 0.78,
    g: 0.80,
    b: 0.84,
    a: 1.0,
};
const FOOT: Color = Color {
    r: 0.25,
    g: 0.45,
    b: 0.85,
    a: 1.0,
};
const GROUND: Color = Color {
    r: 0.35,
    g: 0.37,
    b: 0.40,
    a: 1.0,
};
const OBSTACLE: Color = Color {
    r: 0.95,
    g: 0.55,
    b: 0.15,
    a: 1.0,
};

/// A rapier pose as a Foxglove pose.
pub(crate) fn fg_pose(p: &Pose) -> FgPose {
    FgPose {
        position: Some(vec3(p.translation)),
        orientation: Some(quat(p)),
    }
}

pub(crate) fn vec3(v: Vector) -> Vector3 {
    Vector3 {
        x: f64::from(v.x),
        y: f64::from(v.y),
        z: f64::from(v.z),
    }
}

pub(crate) fn quat(p: &Pose) -> Quaternion {
    let q = p.rotation;
    Quaternion {
        x: f64::from(q.x),
        y: f64::from(q.y),
        z: f64::from(q.z),
        w: f64::from(q.w),
    }
}

fn size(x: f64, y: f64, z: f64) -> Option<Vector3> {
    Some(Vector3 { x, y, z })
}

fn entity(frame_id: &str, id: String, frame_locked: bool) -> SceneEntity {
    SceneEntity {
        timestamp: Some(Timestamp::new(0, 0)),
        frame_id: frame_id.to_owned(),
        id,
        // No lifetime: the entity stays until replaced or deleted.
        lifetime: None,
        frame_locked,
        ..SceneEntity::default()
    }
}

fn sphere(at: &Pose, radius: f64, color: Color) -> SpherePrimitive {
    let d = 2.0 * radius;
    SpherePrimitive {
        pose: Some(fg_pose(at)),
        size: size(d, d, d),
        color: Some(color),
    }
}

/// A capsule along the local z axis of `at`: a cylinder and the two end spheres.
fn capsule(e: &mut SceneEntity, at: &Pose, half_length: f32, radius: f32, color: Color) {
    let d = 2.0 * f64::from(radius);
    e.cylinders.push(CylinderPrimitive {
        pose: Some(fg_pose(at)),
        size: size(d, d, 2.0 * f64::from(half_length)),
        bottom_scale: 1.0,
        top_scale: 1.0,
        color: Some(color),
    });
    for sign in [-1.0, 1.0] {
        let end = *at * Pose::from_translation(Vector::new(0.0, 0.0, sign * half_length));
        e.spheres.push(sphere(&end, f64::from(radius), color));
    }
}

/// The whole scene: one entity per link with collision shapes, the ground and every obstacle.
pub(crate) fn scene(model: &RobotModel, options: &SimOptions) -> SceneUpdate {
    let mut entities = Vec::new();
    for link in &model.links {
        if link.collisions.is_empty() {
            continue;
        }
        let color = if options.feet.contains(&link.name) {
            FOOT
        } else {
            LINK
        };
        let mut e = entity(&link.name, format!("link/{}", link.name), true);
        for c in &link.collisions {
            match c.shape {
                Shape::Box { half_extents: h } => e.cubes.push(CubePrimitive {
                    pose: Some(fg_pose(&c.origin)),
                    size: size(
                        2.0 * f64::from(h.x),
                        2.0 * f64::from(h.y),
                        2.0 * f64::from(h.z),
                    ),
                    color: Some(color),
                }),
                Shape::Sphere { radius } => {
                    e.spheres.push(sphere(&c.origin, f64::from(radius), color));
                }
                Shape::Capsule {
                    half_length,
                    radius,
                } => capsule(&mut e, &c.origin, half_length, radius, color),
            }
        }
        entities.push(e);
    }

    let mut ground = entity(WORLD, "ground".to_owned(), false);
    ground.cubes.push(CubePrimitive {
        pose: Some(fg_pose(&Pose::from_translation(Vector::new(
            0.0, 0.0, -0.0055,
        )))),
        size: size(100.0, 100.0, 0.01),
        color: Some(GROUND),
    });
    entities.push(ground);

    for (i, o) in options.terrain.obstacles.iter().enumerate() {
        let mut e = entity(WORLD, format!("obstacle/{i}"), false);
        let (h, w, len) = (o.height as f32, o.effective_width() as f32, o.length as f32);
        let centre = Vector::new(o.x as f32, o.y as f32, 0.0);
        match o.shape {
            ObstacleShape::Rectangular => e.cubes.push(CubePrimitive {
                pose: Some(fg_pose(&Pose::from_translation(
                    centre + Vector::Z * h * 0.5,
                ))),
                size: size(f64::from(w), f64::from(len), f64::from(h)),
                color: Some(OBSTACLE),
            }),
            ObstacleShape::Round => {
                // The simulation's capsule along y: turn the local z axis onto y.
                let at = Pose::from_translation(centre + Vector::Z * h * 0.5)
                    * Pose::from_rotation(rapier3d::math::Rotation::from_axis_angle(
                        Vector::X,
                        -std::f32::consts::FRAC_PI_2,
                    ));
                capsule(&mut e, &at, len * 0.5, h * 0.5, OBSTACLE);
            }
            ObstacleShape::Triangular => e.triangles.push(prism(centre, w, h, len)),
        }
        entities.push(e);
    }
    SceneUpdate {
        deletions: Vec::new(),
        entities,
    }
}

/// The triangular prism of the simulation's convex hull (base `w` along x on the ground, apex
/// `h` up, `len` along y), as a triangle list with outward faces.
fn prism(centre: Vector, w: f32, h: f32, len: f32) -> TriangleListPrimitive {
    let (hw, hl) = (f64::from(w) * 0.5, f64::from(len) * 0.5);
    let h = f64::from(h);
    let p = |x, y, z| Point3 { x, y, z };
    // 0-2: the end at -y; 3-5: the end at +y. Base-left, base-right, apex.
    let points = vec![
        p(-hw, -hl, 0.0),
        p(hw, -hl, 0.0),
        p(0.0, -hl, h),
        p(-hw, hl, 0.0),
        p(hw, hl, 0.0),
        p(0.0, hl, h),
    ];
    let indices = vec![
        0, 1, 2, // -y end
        3, 5, 4, // +y end
        0, 3, 4, 0, 4, 1, // bottom
        1, 4, 5, 1, 5, 2, // +x slope
        0, 2, 5, 0, 5, 3, // -x slope
    ];
    TriangleListPrimitive {
        pose: Some(fg_pose(&Pose::from_translation(centre))),
        points,
        color: Some(OBSTACLE),
        colors: Vec::new(),
        indices,
    }
}
