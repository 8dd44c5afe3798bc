//! Building the Rapier sets from a reduced model: bodies, colliders, multibody joints with
//! servos and limits, the HipYawPitch coupling, the initial pose and the terrain.

use std::collections::HashMap;

use rapier3d::dynamics::MultibodyDofCoupling;
use rapier3d::prelude::*;

use super::{SimJoint, SimOptions, Simulation, sensors::Foot};
use crate::model::{JointKind, RobotModel, Shape};
use crate::reduce::reduce;
use crate::terrain::{ObstacleCourse, ObstacleShape};
use crate::{Error, Result};

/// Robot colliders touch only the terrain: self-collisions are off.
const ROBOT: InteractionGroups =
    InteractionGroups::new(Group::GROUP_1, Group::GROUP_2, InteractionTestMode::And);
const TERRAIN: InteractionGroups =
    InteractionGroups::new(Group::GROUP_2, Group::GROUP_1, InteractionTestMode::And);

pub(super) fn build(model: &RobotModel, options: SimOptions) -> Result<Simulation> {
    for name in &options.required_joints {
        match model.joint(name) {
            Some(j) if j.kind != JointKind::Fixed => {}
            _ => {
                return Err(Error::MissingJoint {
                    joint: name.clone(),
                });
            }
        }
    }
    let feet_links = [0, 1].map(|i| model.link_index(&options.feet[i]));
    let feet_links = match feet_links {
        [Some(l), Some(r)] => [l, r],
        [None, _] => {
            return Err(Error::MissingLink {
                link: options.feet[0].clone(),
                why: "left foot",
            });
        }
        [_, None] => {
            return Err(Error::MissingLink {
                link: options.feet[1].clone(),
                why: "right foot",
            });
        }
    };
    let locked: HashMap<&str, f32> = options
        .locked_joints
        .iter()
        .map(|(n, q)| (n.as_str(), *q))
        .collect();
    let reduced = reduce(model, &locked)?;

    // Initial angles of every movable joint (locked ones at their lock angle).
    let pose: HashMap<&str, f32> = options
        .initial_pose
        .iter()
        .map(|(n, q)| (n.as_str(), *q))
        .collect();
    let initial = |j: &crate::model::Joint| {
        let q = locked
            .get(j.name.as_str())
            .or(pose.get(j.name.as_str()))
            .copied()
            .unwrap_or(0.0);
        q.clamp(j.limits.lower, j.limits.upper)
    };
    // Place the root so that the lowest point of the feet touches z = 0.
    let link_poses = model.forward_kinematics(initial);
    let mut lowest = f32::INFINITY;
    for &foot in &feet_links {
        for c in &model.links[foot].collisions {
            lowest = lowest.min(lowest_point(&(link_poses[foot] * c.origin), &c.shape));
        }
    }
    if !lowest.is_finite() {
        lowest = link_poses[feet_links[0]].translation.z;
    }
    let root_pose = Pose::from_translation(Vector::new(0.0, 0.0, -lowest));

    let mut bodies = RigidBodySet::new();
    let mut colliders = ColliderSet::new();
    let mut handles = Vec::with_capacity(reduced.bodies.len());
    let mut collider_links = Vec::new();
    for body in &reduced.bodies {
        let world = root_pose * link_poses[body.link];
        let mprops = MassProperties::with_inertia_matrix(body.com, body.mass, body.inertia);
        let rb = RigidBodyBuilder::dynamic()
            .pose(world)
            .additional_mass_properties(mprops)
            .can_sleep(false)
            .build();
        let handle = bodies.insert(rb);
        for (link, c) in &body.collisions {
            let collider = shape_builder(&c.shape)
                .position(c.origin)
                .density(0.0)
                .friction(options.physics.friction)
                .collision_groups(ROBOT)
                .build();
            let ch = colliders.insert_with_parent(collider, handle, &mut bodies);
            collider_links.push((*link, ch));
        }
        // Mass properties now, not at the first step: forward kinematics needs the centres of mass.
        bodies[handle].recompute_mass_properties_from_colliders(&colliders);
        handles.push(handle);
    }

    let mut multibody_joints = MultibodyJointSet::new();
    let mut joints = Vec::with_capacity(reduced.joints.len());
    for bj in &reduced.joints {
        let joint = &model.joints[bj.joint];
        let frame_rot = GenericJoint::complete_ang_frame(joint.axis);
        let mut builder = GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
            .local_frame1(Pose::from_parts(
                bj.frame.translation,
                bj.frame.rotation * frame_rot,
            ))
            .local_frame2(Pose::from_rotation(frame_rot))
            .contacts_enabled(false);
        let actuated = joint.mimic.is_none()
            || !model_has_movable(
                model,
                &reduced,
                joint.mimic.as_ref().map(|m| m.joint.as_str()),
            );
        if joint.kind == JointKind::Revolute {
            builder = builder.limits(JointAxis::AngX, [joint.limits.lower, joint.limits.upper]);
        }
        multibody_joints
            .insert(handles[bj.parent], handles[bj.child], builder.build(), true)
            .ok_or_else(|| Error::NotATree {
                detail: format!("joint `{}` closes a loop", joint.name),
            })?;
        joints.push((bj.joint, bj.child, actuated));
    }

    let root_link = multibody_joints.rigid_body_link(handles[0]).copied();
    let multibody = match root_link {
        Some(l) => l.multibody,
        None => {
            return Err(Error::BadOption {
                option: "locked_joints",
                detail: "no movable joint left to simulate".into(),
            });
        }
    };
    let stall: HashMap<&str, f32> = options
        .stall_torques
        .iter()
        .map(|(n, t)| (n.as_str(), *t))
        .collect();
    let mut sim_joints: Vec<SimJoint> = joints
        .iter()
        .map(|&(j, child, actuated)| {
            let joint = &model.joints[j];
            SimJoint {
                name: joint.name.clone(),
                link_id: multibody_joints
                    .rigid_body_link(handles[child])
                    .map_or(0, |l| l.id),
                dof: 0,
                lower: joint.limits.lower,
                upper: joint.limits.upper,
                effort: joint.limits.effort,
                stall: stall
                    .get(joint.name.as_str())
                    .copied()
                    .unwrap_or(joint.limits.effort),
                velocity: joint.limits.velocity,
                limited: joint.kind == JointKind::Revolute,
                actuated,
            }
        })
        .collect();
    let names: HashMap<String, usize> = sim_joints
        .iter()
        .enumerate()
        .map(|(i, j)| (j.name.clone(), i))
        .collect();

    // Initial angles, mimic couplings, then forward kinematics from the root body's pose.
    if let Some(mb) = multibody_joints.get_multibody_mut(multibody) {
        for (sj, &(j, _, _)) in sim_joints.iter().zip(&joints) {
            if let Some(link) = mb.link_mut(sj.link_id) {
                link.joint.apply_displacement(&[initial(&model.joints[j])]);
            }
        }
        for (sj, &(j, _, _)) in sim_joints.iter().zip(&joints) {
            let Some(mimic) = &model.joints[j].mimic else {
                continue;
            };
            let Some(&master) = names.get(&mimic.joint) else {
                continue;
            };
            mb.add_dof_coupling(MultibodyDofCoupling {
                link1: sim_joints[master].link_id,
                dof1: 0,
                axis1: 3,
                link2: sj.link_id,
                dof2: 0,
                axis2: 3,
                coeff: mimic.multiplier,
                offset: mimic.offset,
            });
        }
        // No damping on the free base (Rapier's default damps its rotation); joint damping is
        // the servos' (set every step), none on passive joints.
        mb.damping_mut().fill(0.0);
        for sj in &mut sim_joints {
            sj.dof = mb.link(sj.link_id).map_or(0, |l| l.assembly_id());
            if sj.actuated {
                mb.armature_mut()[sj.dof] = options.physics.armature;
            }
        }
        mb.forward_kinematics(&bodies, true);
        mb.update_rigid_bodies(&mut bodies, true);
    }

    add_terrain(&mut colliders, &options.terrain, options.physics.friction);

    let feet = [0, 1].map(|side| {
        let link = feet_links[side];
        let (body, link_in_body) = reduced.link_body[link];
        let colliders_of_foot: Vec<ColliderHandle> = collider_links
            .iter()
            .filter(|(l, _)| *l == link)
            .map(|&(_, h)| h)
            .collect();
        Foot {
            body: handles[body],
            link_in_body,
            colliders: colliders_of_foot,
            fsr: options.fsr_positions[side],
        }
    });

    // The terrain is fixed and self-collisions are off: only the softness against fixed bodies
    // is felt.
    let contact = SpringCoefficients {
        natural_frequency: options.physics.contact_frequency_hz,
        damping_ratio: options.physics.contact_damping_ratio,
    };
    let params = IntegrationParameters {
        dt: options.physics.dt,
        num_solver_iterations: options.physics.substeps,
        num_internal_pgs_iterations: options.physics.pgs_iterations,
        normalized_allowed_linear_error: 0.001,
        num_internal_stabilization_iterations: options.physics.stabilization_iterations,
        friction_in_bias_pass: options.physics.friction_in_bias_pass,
        static_contact_softness: contact,
        ..IntegrationParameters::default()
    };
    let targets = joints
        .iter()
        .map(|&(j, _, _)| initial(&model.joints[j]))
        .collect();
    let body_count = handles.len();
    Ok(Simulation {
        pipeline: PhysicsPipeline::new(),
        params,
        islands: IslandManager::new(),
        broad_phase: BroadPhaseBvh::new(),
        narrow_phase: NarrowPhase::new(),
        bodies,
        colliders,
        impulse_joints: ImpulseJointSet::new(),
        multibody_joints,
        soft_bodies: SoftBodySet::new(),
        ccd: CCDSolver::new(),
        multibody,
        joints: sim_joints,
        names,
        targets,
        torso: handles[0],
        feet,
        options,
        steps: 0,
        body_count,
        pending_push: Vector::ZERO,
    })
}

/// Whether the joint `name` is simulated (movable and not locked).
fn model_has_movable(
    model: &RobotModel,
    reduced: &crate::reduce::Reduced,
    name: Option<&str>,
) -> bool {
    let Some(j) = name.and_then(|n| model.joint_index(n)) else {
        return false;
    };
    reduced.joints.iter().any(|bj| bj.joint == j)
}

fn shape_builder(shape: &Shape) -> ColliderBuilder {
    match *shape {
        Shape::Box { half_extents: h } => ColliderBuilder::cuboid(h.x, h.y, h.z),
        Shape::Sphere { radius } => ColliderBuilder::ball(radius),
        Shape::Capsule {
            half_length,
            radius,
        } => ColliderBuilder::capsule_z(half_length, radius),
    }
}

/// Lowest world z of a shape at `pose`.
fn lowest_point(pose: &Pose, shape: &Shape) -> f32 {
    match *shape {
        Shape::Box { half_extents: h } => {
            let mut z = f32::INFINITY;
            for sx in [-1.0, 1.0] {
                for sy in [-1.0, 1.0] {
                    for sz in [-1.0, 1.0] {
                        z = z.min((*pose * Vector::new(sx * h.x, sy * h.y, sz * h.z)).z);
                    }
                }
            }
            z
        }
        Shape::Sphere { radius } => pose.translation.z - radius,
        Shape::Capsule {
            half_length,
            radius,
        } => {
            let a = *pose * Vector::new(0.0, 0.0, half_length);
            let b = *pose * Vector::new(0.0, 0.0, -half_length);
            a.z.min(b.z) - radius
        }
    }
}

/// The ground (a thick box whose top face is z = 0) and the obstacles, as fixed colliders.
fn add_terrain(colliders: &mut ColliderSet, course: &ObstacleCourse, friction: f32) {
    let ground = ColliderBuilder::cuboid(50.0, 50.0, 0.5)
        .translation(Vector::new(0.0, 0.0, -0.5))
        .friction(friction)
        .collision_groups(TERRAIN)
        .build();
    colliders.insert(ground);
    for o in &course.obstacles {
        let (h, w, len) = (o.height as f32, o.effective_width() as f32, o.length as f32);
        let centre = Vector::new(o.x as f32, o.y as f32, 0.0);
        let builder = match o.shape {
            ObstacleShape::Round => ColliderBuilder::capsule_y(len * 0.5, h * 0.5)
                .translation(centre + Vector::Z * h * 0.5),
            ObstacleShape::Rectangular => ColliderBuilder::cuboid(w * 0.5, len * 0.5, h * 0.5)
                .translation(centre + Vector::Z * h * 0.5),
            ObstacleShape::Triangular => {
                let (hw, hl) = (w * 0.5, len * 0.5);
                let points = [
                    Vector::new(-hw, -hl, 0.0),
                    Vector::new(hw, -hl, 0.0),
                    Vector::new(0.0, -hl, h),
                    Vector::new(-hw, hl, 0.0),
                    Vector::new(hw, hl, 0.0),
                    Vector::new(0.0, hl, h),
                ];
                match ColliderBuilder::convex_hull(&points) {
                    Some(b) => b.translation(centre),
                    None => continue,
                }
            }
        };
        colliders.insert(builder.friction(friction).collision_groups(TERRAIN).build());
    }
}
