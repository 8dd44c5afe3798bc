//! The joint servos and limits.
//!
//! A servo is a PD controller, torque `kp·(target − q) − kd·q̇`, limited by the motor's
//! torque-speed line ([`torque_bounds`]). It is integrated as a Rapier multibody joint spring
//! (stiffness `kp`) plus joint damping in the generalized mass matrix, not as a motor
//! constraint: a motor adds one solver row (and one factorised-mass-matrix solve) per joint per
//! step, the spring adds nothing.
//!
//! Rapier's spring is backward Euler: besides `kp` it damps by `kp·h` (h the substep), which at
//! h = 15 ms and kp = 60 is 0.9 N m s/rad, more than the servo's own 0.6. The joint damping is
//! therefore set to `kd − kp·h`, so that the velocity term the joint feels is `kd` at any step
//! (the spring's position term stays explicit: symplectic Euler, no numerical damping). The
//! limit: when the PD torque at the start of the step is outside the bounds, the spring's rest
//! angle is moved so that it gives exactly the bound.
//!
//! A joint-limit row only acts once the joint is past its limit (its impulse bounds are zero
//! otherwise), so the limit is switched on for the steps where the joint is outside its range
//! and off for the others: the same dynamics, without the rows that do nothing.

use rapier3d::prelude::*;

use super::SimJoint;

/// Index of the revolute coordinate in a joint's spatial coordinates (AngX).
pub(super) const ANG_X: usize = 3;

/// The servo gains, as the joint feels them.
#[derive(Clone, Copy, Debug)]
pub(super) struct Gains {
    /// Position gain, N m/rad.
    pub kp: f32,
    /// Velocity gain, N m s/rad.
    pub kd: f32,
    /// The integration substep, s.
    pub substep_s: f32,
    /// Whether the torque-speed line limits the torque (else only the effort does).
    pub speed_limited: bool,
}

/// The torque a joint's motor can give at joint speed `speed` (rad/s), N m, as `(min, max)`.
///
/// A geared DC motor's torque falls linearly with speed, from the stall torque at rest to zero
/// at the no-load speed (the URDF's velocity limit): driving with the motion it is bounded by
/// that line, and by the effort limit (the motor board's current limit); braking against the
/// motion only by the effort limit.
pub(crate) fn torque_bounds(joint: &SimJoint, speed: f32, speed_limited: bool) -> (f32, f32) {
    let effort = joint.effort;
    if !speed_limited {
        return (-effort, effort);
    }
    let driving = |s: f32| {
        let line = joint.stall * (1.0 - s / joint.velocity);
        line.clamp(0.0, effort)
    };
    if speed >= 0.0 {
        (-effort, driving(speed))
    } else {
        (-driving(-speed), effort)
    }
}

/// Sets each actuated joint's spring and damping for the coming step, and switches the limit
/// rows of the joints outside their range on.
pub(super) fn apply(mb: &mut Multibody, joints: &[SimJoint], targets: &[f32], gains: Gains) {
    let Gains {
        kp,
        kd,
        substep_s,
        speed_limited,
    } = gains;
    for (joint, &target) in joints.iter().zip(targets) {
        let v = mb.generalized_velocity()[joint.dof];
        let Some(link) = mb.link_mut(joint.link_id) else {
            continue;
        };
        let q = link.joint.coords()[ANG_X];
        if joint.actuated {
            let (lo, hi) = torque_bounds(joint, v, speed_limited);
            let pd = kp * (target - q) - kd * v;
            // NaN bounds come from a diverged state (NaN speed): no torque rather than a panic.
            let torque = if lo <= hi { pd.clamp(lo, hi) } else { 0.0 };
            let rest = if kp > 0.0 {
                q + (torque + kd * v) / kp
            } else {
                q
            };
            link.joint.set_spring(ANG_X, kp, rest);
        }
        let outside = joint.limited && (q <= joint.lower || q >= joint.upper);
        link.joint
            .data
            .limit_axes
            .set(JointAxesMask::ANG_X, outside);
        if joint.actuated {
            mb.damping_mut()[joint.dof] = kd - kp * substep_s;
        }
    }
}
