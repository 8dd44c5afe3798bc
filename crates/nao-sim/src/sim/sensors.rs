//! The robot's sensors: foot force sensors (FSRs), centre of pressure, inertial unit, encoders.

use rapier3d::glamx::EulerRot;
use rapier3d::prelude::*;

use super::Simulation;

/// What a foot's sensors need: its body, its frame in that body, its colliders, its FSRs.
#[derive(Clone, Debug)]
pub(crate) struct Foot {
    pub body: RigidBodyHandle,
    pub link_in_body: Pose,
    pub colliders: Vec<ColliderHandle>,
    pub fsr: [[f32; 2]; 4],
}

/// One reading of all sensors.
#[derive(Clone, Debug, PartialEq)]
pub struct Sensors {
    /// Force on each FSR, N, `[left, right]`, each front-left, front-right, rear-left,
    /// rear-right. Every contact point's normal force is shared among the four sensors by
    /// bilinear interpolation over the rectangle they span (clamped at its edges), so the four
    /// always sum to the foot's total force.
    pub fsr: [[f32; 4]; 2],
    /// Total normal force under each foot, N.
    pub foot_total: [f32; 2],
    /// Centre of pressure of each foot in the foot (ankle) frame, m, `(x, y, z)`: the
    /// force-weighted mean of the contact points (z, the sole's height in that frame, lets
    /// the point be followed as the foot tilts). `None` when the foot bears no force.
    pub centre_of_pressure: [Option<[f32; 3]>; 2],
    /// Trunk pitch, rad: rotation about the world-horizontal y axis, positive leaning forward
    /// (z-y-x Euler angles of the torso frame).
    pub trunk_pitch: f32,
    /// Trunk roll, rad: rotation about the torso's x axis, positive leaning to the right.
    pub trunk_roll: f32,
    /// Angular rate of the torso in the torso frame (the gyrometer), rad/s, `[x, y, z]`.
    pub gyro: [f32; 3],
    /// Joint angles, rad, in [`super::JointId`] order.
    pub joint_angles: Vec<f32>,
}

impl Simulation {
    /// World poses of the two foot frames, left then right.
    pub fn foot_poses(&self) -> [Pose; 2] {
        self.feet
            .each_ref()
            .map(|f| *self.bodies[f.body].position() * f.link_in_body)
    }

    /// Height of each foot's lowest point above the ground plane z = 0, m, left then right: the
    /// bottom of the world-aligned bounding box of the foot's colliders. On flat ground it is
    /// the sole's clearance (0 when a foot stands flat, a little below under contact
    /// penetration).
    pub fn sole_heights(&self) -> [f32; 2] {
        self.feet.each_ref().map(|foot| {
            foot.colliders
                .iter()
                .filter_map(|&ch| self.colliders.get(ch))
                .map(|c| c.compute_aabb().mins.z)
                .fold(f32::INFINITY, f32::min)
        })
    }

    /// Reads every sensor (the forces are those of the last step).
    pub fn sensors(&self) -> Sensors {
        let mut fsr = [[0.0; 4]; 2];
        let mut foot_total = [0.0; 2];
        let mut centre_of_pressure = [None; 2];
        for side in 0..2 {
            let load = self.foot_load(side);
            fsr[side] = load.fsr;
            foot_total[side] = load.total;
            centre_of_pressure[side] = load.centre().map(|c| c.to_array());
        }
        let torso = &self.bodies[self.torso];
        let (_, pitch, roll) = torso.rotation().to_euler(EulerRot::ZYX);
        let gyro = torso.rotation().inverse() * self.torso_angvel();
        Sensors {
            fsr,
            foot_total,
            centre_of_pressure,
            trunk_pitch: pitch,
            trunk_roll: roll,
            gyro: gyro.to_array(),
            joint_angles: self.joint_angles(),
        }
    }
}

/// One contact point under a foot, as of the last step: what the foot's friction had to hold.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootContact {
    /// The point on the foot, world frame, m.
    pub point: Vector,
    /// Normal force, N.
    pub normal_force: f32,
    /// Magnitude of the friction force, N (at most the friction coefficient times
    /// [`Self::normal_force`] in Coulomb's law).
    pub friction_force: f32,
    /// Velocity of the foot at the point at the end of the step, world frame, m/s (its
    /// horizontal part is the slip).
    pub velocity: Vector,
}

impl Simulation {
    /// The contact points under foot `side` (0 left, 1 right) that bore a force in the last
    /// step. Empty for a side other than 0 or 1.
    pub fn foot_contacts(&self, side: usize) -> Vec<FootContact> {
        let Some(foot) = self.feet.get(side) else {
            return Vec::new();
        };
        let (linvel, angvel) = self.body_velocity(foot.body);
        let com = self.bodies[foot.body].center_of_mass();
        let mut out = Vec::new();
        self.each_loaded_point(foot, |collider, local, normal_force, friction_force| {
            let point = *collider.position() * local;
            out.push(FootContact {
                point,
                normal_force,
                friction_force,
                velocity: linvel + angvel.cross(point - com),
            });
        });
        out
    }

    /// A body's velocity at the end of the last step, world frame: its centre of mass's, m/s,
    /// and its angular velocity, rad/s. Read from the multibody's generalized velocities, since
    /// a link body's own velocity is a step old (see [`Self::torso_angvel`]).
    fn body_velocity(&self, body: RigidBodyHandle) -> (Vector, Vector) {
        let link = self.multibody_joints.rigid_body_link(body);
        let multibody = link.and_then(|l| self.multibody_joints.get_multibody(l.multibody));
        match (link, multibody) {
            (Some(link), Some(mb)) => {
                let v = mb.body_jacobian(link.id) * mb.generalized_velocity();
                (Vector::new(v[0], v[1], v[2]), Vector::new(v[3], v[4], v[5]))
            }
            _ => {
                let rb = &self.bodies[body];
                (rb.linvel(), rb.angvel())
            }
        }
    }

    /// Calls `visit(collider, point in the collider's frame, normal force N, friction force N)`
    /// for each of the last step's contact points under `foot` that bore a force.
    fn each_loaded_point(&self, foot: &Foot, mut visit: impl FnMut(&Collider, Vector, f32, f32)) {
        let substep_dt = self.options.physics.dt / self.options.physics.substeps as f32;
        for &ch in &foot.colliders {
            let Some(collider) = self.colliders.get(ch) else {
                continue;
            };
            for pair in self.narrow_phase.contact_pairs_with(ch) {
                let foot_is_first = pair.collider1 == ch;
                for manifold in pair.solver_manifolds() {
                    for point in &manifold.points {
                        let force = point.data.impulse / substep_dt;
                        if force.is_nan() || force <= 0.0 {
                            continue;
                        }
                        let local = if foot_is_first {
                            point.local_p1
                        } else {
                            point.local_p2
                        };
                        let friction = point.data.tangent_impulse.norm() / substep_dt;
                        visit(collider, local, force, friction);
                    }
                }
            }
        }
    }
}

/// The contact forces under one foot, as of the last step.
struct FootLoad {
    /// Per FSR, N.
    fsr: [f32; 4],
    /// Total normal force, N.
    total: f32,
    /// Sum of force × contact point in the foot frame, N m.
    moment: Vector,
}

impl FootLoad {
    /// The centre of pressure in the foot frame, m, if the foot bears any force.
    fn centre(&self) -> Option<Vector> {
        (self.total > 0.0).then(|| self.moment / self.total)
    }
}

impl Simulation {
    /// The normal forces of the last step's contacts under foot `side`, shared among its FSRs.
    fn foot_load(&self, side: usize) -> FootLoad {
        let foot = &self.feet[side];
        let mut load = FootLoad {
            fsr: [0.0; 4],
            total: 0.0,
            moment: Vector::ZERO,
        };
        let link_in_body = foot.link_in_body.inverse();
        self.each_loaded_point(foot, |collider, local, force, _| {
            let in_link = link_in_body
                * collider
                    .position_wrt_parent()
                    .copied()
                    .unwrap_or(Pose::IDENTITY);
            let p = in_link * local;
            load.total += force;
            load.moment += p * force;
            share(&mut load.fsr, &foot.fsr, p.x, p.y, force);
        });
        load
    }
}

impl Simulation {
    /// The torso's angular velocity, world frame, rad/s, as of the end of the last step.
    ///
    /// Read from the multibody's generalized velocities, not from the torso's rigid body:
    /// Rapier writes a link body's velocity before the step's last substep, so the body's
    /// reading is a step old.
    fn torso_angvel(&self) -> Vector {
        let Some(mb) = self.multibody_joints.get_multibody(self.multibody) else {
            return self.bodies[self.torso].angvel();
        };
        match mb.link(0) {
            Some(root) => {
                root.joint
                    .jacobian_mul_coordinates(mb.generalized_velocity().as_slice())
                    .angvel
            }
            None => self.bodies[self.torso].angvel(),
        }
    }
}

/// Shares `force` at `(x, y)` among four sensors at the corners of their bounding rectangle.
fn share(out: &mut [f32; 4], fsr: &[[f32; 2]; 4], x: f32, y: f32, force: f32) {
    let (x_rear, x_front) = (fsr[2][0].min(fsr[3][0]), fsr[0][0].max(fsr[1][0]));
    let (y_right, y_left) = (fsr[1][1].min(fsr[3][1]), fsr[0][1].max(fsr[2][1]));
    let u = ((x - x_rear) / (x_front - x_rear)).clamp(0.0, 1.0); // 1 at the front
    let v = ((y - y_right) / (y_left - y_right)).clamp(0.0, 1.0); // 1 at the left
    out[0] += force * u * v;
    out[1] += force * u * (1.0 - v);
    out[2] += force * (1.0 - u) * v;
    out[3] += force * (1.0 - u) * (1.0 - v);
}
