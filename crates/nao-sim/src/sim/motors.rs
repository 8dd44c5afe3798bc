//! The joint servos and limits.
//!
//! A servo is a PD controller, torque `kp·(target − q) − kd·q̇`, capped at the joint's effort
//! limit. It is integrated implicitly, as a Rapier multibody joint spring (stiffness `kp`) and
//! joint damping (`kd`) in the generalized mass matrix, not as a motor constraint: a motor adds
//! one solver row (and one factorised-mass-matrix solve) per joint per step, the spring adds
//! nothing. The cap: when the PD torque at the start of the step would exceed the effort limit,
//! the spring's rest angle is moved so that it gives exactly the limit.
//!
//! A joint-limit row only acts once the joint is past its limit (its impulse bounds are zero
//! otherwise), so the limit is switched on for the steps where the joint is outside its range
//! and off for the others: the same dynamics, without the rows that do nothing.

use rapier3d::prelude::*;

use super::SimJoint;

/// Index of the revolute coordinate in a joint's spatial coordinates (AngX).
pub(super) const ANG_X: usize = 3;

/// Sets each actuated joint's spring and damping for the coming step, and switches the limit
/// rows of the joints outside their range on.
pub(super) fn apply(mb: &mut Multibody, joints: &[SimJoint], targets: &[f32], kp: f32, kd: f32) {
    for (joint, &target) in joints.iter().zip(targets) {
        let v = mb.generalized_velocity()[joint.dof];
        let Some(link) = mb.link_mut(joint.link_id) else {
            continue;
        };
        let q = link.joint.coords()[ANG_X];
        if joint.actuated {
            let torque = (kp * (target - q) - kd * v).clamp(-joint.effort, joint.effort);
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
            mb.damping_mut()[joint.dof] = kd;
        }
    }
}
