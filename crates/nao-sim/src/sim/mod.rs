//! The simulation: a Rapier multibody built from a [`RobotModel`], standing on the terrain.

mod build;
mod motors;
mod physics;
mod sensors;

use std::collections::HashMap;

use rapier3d::prelude::*;

pub use physics::Physics;
pub use sensors::{FootContact, Sensors};

use crate::model::RobotModel;
use crate::terrain::ObstacleCourse;
use crate::{Error, Result, nao};

/// The physics settings, the model reduction, the body's motors, pose and sensors, and the
/// terrain.
///
/// The default robot is the whole model, every joint simulated and none required: which
/// joints to drive and which to hold still is the controller's choice
/// ([`SimOptions::reduced`]).
#[derive(Clone, Debug)]
pub struct SimOptions {
    /// Time step, solver, servo and contact settings. Default [`Physics::default`].
    pub physics: Physics,
    /// Stall torque of each joint's geared motor, N m; joints not listed stall at their effort
    /// limit. Default [`nao::STALL_TORQUES`].
    pub stall_torques: Vec<(String, f32)>,
    /// Joints held still at the given angle (rad) and merged into their parent body: the model
    /// reduction. Default empty: every revolute joint is simulated and actuated, and a
    /// `<mimic>` joint (the NAO's RHipYawPitch) is coupled to the joint it mimics. Names absent
    /// from the model are ignored.
    pub locked_joints: Vec<(String, f32)>,
    /// Initial joint angles, rad (also the initial servo targets). Default [`nao::STAND_POSE`];
    /// joints not listed start at 0 (clamped into their limits). The robot is placed so that its
    /// lowest foot point touches the ground.
    pub initial_pose: Vec<(String, f32)>,
    /// Joints that must exist as revolute joints in the model (those a controller drives).
    /// Default none.
    pub required_joints: Vec<String>,
    /// The two foot links, left then right: their contacts feed the force sensors.
    /// Default [`nao::FOOT_LINKS`].
    pub feet: [String; 2],
    /// FSR positions in each foot frame (x, y), m: front-left, front-right, rear-left,
    /// rear-right. Default [`nao::FSR_POSITIONS`].
    pub fsr_positions: [[[f32; 2]; 4]; 2],
    /// Obstacles on the ground. Default none.
    pub terrain: ObstacleCourse,
}

impl Default for SimOptions {
    fn default() -> Self {
        let owned = |list: &[(&str, f32)]| list.iter().map(|&(n, q)| (n.to_owned(), q)).collect();
        SimOptions {
            physics: Physics::default(),
            stall_torques: owned(&nao::STALL_TORQUES),
            locked_joints: Vec::new(),
            initial_pose: owned(&nao::STAND_POSE),
            required_joints: Vec::new(),
            feet: nao::FOOT_LINKS.map(str::to_owned),
            fsr_positions: nao::FSR_POSITIONS,
            terrain: ObstacleCourse::flat(),
        }
    }
}

impl SimOptions {
    /// The defaults reduced for a controller: the `driven` joints required, the `held` ones
    /// locked at their angles (rad). The NAO walking with the paper's CPG holds 12 of its 24
    /// joints: 13 bodies, 12 actuated joints and the free base.
    pub fn reduced(driven: &[&str], held: &[(&str, f32)]) -> Self {
        SimOptions {
            locked_joints: held.iter().map(|&(n, q)| (n.to_owned(), q)).collect(),
            required_joints: driven.iter().map(|&n| n.to_owned()).collect(),
            ..Self::default()
        }
    }

    /// Checks the settings that do not need the model; the first bad one is named.
    pub fn validate(&self) -> Result<()> {
        self.physics.validate()?;
        let bad = |option, detail: String| Err(Error::BadOption { option, detail });
        for (name, stall) in &self.stall_torques {
            if !(stall.is_finite() && *stall > 0.0) {
                return bad(
                    "stall_torques",
                    format!("joint `{name}`: {stall} N m must be finite and positive"),
                );
            }
        }
        for (name, q) in self.locked_joints.iter().chain(&self.initial_pose) {
            if !q.is_finite() {
                return Err(Error::NotFinite {
                    element: format!("joint `{name}`"),
                    field: "angle",
                });
            }
        }
        self.terrain.validate()
    }
}

/// A simulated joint.
#[derive(Clone, Debug)]
pub(crate) struct SimJoint {
    name: String,
    link_id: usize,
    /// Index of the joint's coordinate in the multibody's generalized vectors.
    dof: usize,
    lower: f32,
    upper: f32,
    effort: f32,
    /// Stall torque of its motor, N m.
    stall: f32,
    /// No-load speed of its motor (the URDF's velocity limit), rad/s.
    velocity: f32,
    /// Has position limits (revolute, not continuous).
    limited: bool,
    /// Driven by its own servo (false for a joint coupled to another by `<mimic>`).
    actuated: bool,
}

/// Index of a simulated joint, from [`Simulation::joint_index`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct JointId(pub usize);

/// A NAO (or another biped) on the terrain, stepped at a fixed time step.
pub struct Simulation {
    pipeline: PhysicsPipeline,
    params: IntegrationParameters,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
    multibody: MultibodyIndex,
    joints: Vec<SimJoint>,
    names: HashMap<String, usize>,
    targets: Vec<f32>,
    torso: RigidBodyHandle,
    feet: [sensors::Foot; 2],
    options: SimOptions,
    steps: u64,
    body_count: usize,
    /// Impulse on the torso's centre of mass for the next step, N s ([`Simulation::push`]).
    pending_push: Vector,
}

impl std::fmt::Debug for Simulation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Simulation")
            .field("time", &self.time())
            .field("bodies", &self.body_count)
            .field("joints", &self.joints.len())
            .finish_non_exhaustive()
    }
}

impl Simulation {
    /// Builds the robot in its initial pose on the terrain. Fails on bad options, on a missing
    /// required joint or foot, or on a body left massless by the reduction.
    pub fn new(model: &RobotModel, options: SimOptions) -> Result<Self> {
        options.validate()?;
        build::build(model, options)
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.steps as f64 * f64::from(self.options.physics.dt)
    }

    /// The options this simulation was built with.
    pub fn options(&self) -> &SimOptions {
        &self.options
    }

    /// Number of rigid bodies simulated (after the model reduction).
    pub fn body_count(&self) -> usize {
        self.body_count
    }

    /// Names of the simulated joints, in [`JointId`] order.
    pub fn joint_names(&self) -> impl Iterator<Item = &str> {
        self.joints.iter().map(|j| j.name.as_str())
    }

    /// The id of the simulated joint `name` (look it up once, then use the id every step).
    pub fn joint_index(&self, name: &str) -> Option<JointId> {
        self.names.get(name).map(|&i| JointId(i))
    }

    /// Ids of `names`, in order; fails on the first name that is not a simulated joint.
    pub fn joint_ids(&self, names: &[&str]) -> Result<Vec<JointId>> {
        names
            .iter()
            .map(|n| {
                self.joint_index(n).ok_or_else(|| Error::UnknownJoint {
                    joint: (*n).to_owned(),
                })
            })
            .collect()
    }

    /// Sets a servo target, rad. Fails if the angle is not finite or outside the joint's limits.
    pub fn set_target(&mut self, joint: JointId, angle: f32) -> Result<()> {
        let j = self
            .joints
            .get(joint.0)
            .ok_or_else(|| Error::UnknownJoint {
                joint: format!("#{}", joint.0),
            })?;
        if !angle.is_finite() {
            return Err(Error::NotFinite {
                element: format!("joint `{}`", j.name),
                field: "target",
            });
        }
        if angle < j.lower || angle > j.upper {
            return Err(Error::BadLimits {
                joint: j.name.clone(),
                detail: format!("target {angle} outside [{}, {}]", j.lower, j.upper),
            });
        }
        self.targets[joint.0] = angle;
        Ok(())
    }

    /// Sets a servo target, rad, clamped into the joint's limits (a NaN leaves it unchanged).
    pub fn set_target_clamped(&mut self, joint: JointId, angle: f32) {
        if let (Some(j), true) = (self.joints.get(joint.0), angle.is_finite()) {
            self.targets[joint.0] = angle.clamp(j.lower, j.upper);
        }
    }

    /// Sets servo targets by joint name, clamped into limits; fails on an unknown name.
    pub fn set_joint_targets(&mut self, targets: &[(&str, f32)]) -> Result<()> {
        for &(name, angle) in targets {
            let id = self.joint_index(name).ok_or_else(|| Error::UnknownJoint {
                joint: name.to_owned(),
            })?;
            self.set_target_clamped(id, angle);
        }
        Ok(())
    }

    /// The current servo targets, rad, in [`JointId`] order.
    pub fn targets(&self) -> &[f32] {
        &self.targets
    }

    /// Physics steps per control period ([`Physics::steps_per_control`]).
    pub fn steps_per_control(&self) -> usize {
        self.options.physics.steps_per_control()
    }

    /// Advances the simulation by one control period: the targets are held for its physics
    /// steps, as the motion board holds them between two commands.
    pub fn step_control(&mut self) {
        for _ in 0..self.steps_per_control() {
            self.step();
        }
    }

    /// Advances the simulation by one physics time step.
    pub fn step(&mut self) {
        let physics = &self.options.physics;
        let gains = motors::Gains {
            kp: physics.motor_stiffness,
            kd: physics.motor_damping,
            substep_s: physics.dt / physics.substeps as f32,
            speed_limited: physics.speed_limited,
        };
        if let Some(mb) = self.multibody_joints.get_multibody_mut(self.multibody) {
            motors::apply(mb, &self.joints, &self.targets, gains);
        }
        // A push is the force that delivers its impulse within one step. Rapier keeps user
        // forces until they are reset, and feeds a multibody link's force into the
        // generalised forces, so it acts on the whole articulated body as a real push does.
        let pushed = self.pending_push != Vector::ZERO;
        if pushed {
            let force = self.pending_push / self.options.physics.dt;
            self.bodies[self.torso].add_force(force, true);
            self.pending_push = Vector::ZERO;
        }
        self.pipeline.step(
            Vector::new(0.0, 0.0, -9.81),
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            &(),
        );
        if pushed {
            self.bodies[self.torso].reset_forces(true);
        }
        self.steps += 1;
    }

    /// Pushes the torso at its centre of mass with `impulse` (world frame, N s) during the
    /// next step: a horizontal impulse is the robustness benchmark's push. Impulses given
    /// before the same step add up. Fails if a component is not finite.
    pub fn push(&mut self, impulse: Vector) -> Result<()> {
        if !impulse.is_finite() {
            return Err(Error::NotFinite {
                element: "push".to_owned(),
                field: "impulse",
            });
        }
        self.pending_push += impulse;
        Ok(())
    }

    /// World pose of the torso (root link) frame.
    pub fn torso_pose(&self) -> Pose {
        *self.bodies[self.torso].position()
    }

    /// The joint angles, rad, in [`JointId`] order.
    pub fn joint_angles(&self) -> Vec<f32> {
        let Some(mb) = self.multibody_joints.get_multibody(self.multibody) else {
            return vec![f32::NAN; self.joints.len()];
        };
        self.joints
            .iter()
            .map(|j| mb.link(j.link_id).map_or(f32::NAN, |l| l.joint.coords()[3]))
            .collect()
    }

    /// The Rapier multibody of the robot and the rigid bodies, for tests of the physics engine
    /// itself (crates/nao-sim/tests/patched_rapier.rs checks the vendored rapier3d's mass
    /// matrix). Changing them behind the simulation's back voids its invariants: not an API.
    #[doc(hidden)]
    pub fn rapier_multibody_mut(&mut self) -> Option<(&mut Multibody, &mut RigidBodySet)> {
        let mb = self.multibody_joints.get_multibody_mut(self.multibody)?;
        Some((mb, &mut self.bodies))
    }

    /// Total mass of the simulated bodies, kg.
    pub fn total_mass(&self) -> f32 {
        self.bodies.iter().map(|(_, b)| b.mass()).sum()
    }

    /// World position of the whole-body centre of mass, m.
    pub fn centre_of_mass(&self) -> Vector {
        let (mut m, mut c) = (0.0, Vector::ZERO);
        for (_, b) in self.bodies.iter() {
            m += b.mass();
            c += b.center_of_mass() * b.mass();
        }
        c / m.max(f32::MIN_POSITIVE)
    }
}
