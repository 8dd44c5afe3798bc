//! The NAO's body joints by NAOqi name, and a set of joint angles.

use crate::{CpgError, Real};
use core::fmt;

macro_rules! joints {
    ($($variant:ident),* $(,)?) => {
        /// A joint of the NAO H25 body, named as NAOqi names it. The hands
        /// (`LHand`, `RHand` and their finger joints) are not modelled.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        #[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
        #[allow(missing_docs)]
        pub enum Joint { $($variant),* }

        impl Joint {
            /// Every joint, in NAOqi's body order.
            pub const ALL: [Joint; JOINT_COUNT] = [$(Joint::$variant),*];

            /// The NAOqi name, e.g. `"LHipPitch"`.
            pub const fn name(self) -> &'static str {
                match self { $(Joint::$variant => stringify!($variant)),* }
            }
        }
    };
}

/// How many joints [`Joint`] has.
pub const JOINT_COUNT: usize = 24;

joints!(
    HeadYaw,
    HeadPitch,
    LShoulderPitch,
    LShoulderRoll,
    LElbowYaw,
    LElbowRoll,
    LWristYaw,
    LHipYawPitch,
    LHipRoll,
    LHipPitch,
    LKneePitch,
    LAnklePitch,
    LAnkleRoll,
    RHipYawPitch,
    RHipRoll,
    RHipPitch,
    RKneePitch,
    RAnklePitch,
    RAnkleRoll,
    RShoulderPitch,
    RShoulderRoll,
    RElbowYaw,
    RElbowRoll,
    RWristYaw,
);

impl Joint {
    /// The joint's position in [`Joint::ALL`] and in [`JointAngles`].
    #[inline]
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The joint with a NAOqi name.
    pub fn from_name(name: &str) -> Result<Self, CpgError> {
        Self::ALL
            .into_iter()
            .find(|j| j.name() == name)
            .ok_or(CpgError::UnknownJoint)
    }
}

impl fmt::Display for Joint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The joints the paper holds still while the CPG walks, at their Table 2
/// angles, rad: head, `HipYawPitch`, shoulder roll, elbows, and the wrists,
/// which the paper does not list, at 0. They are the joints
/// [`PAPER_DRIVEN_JOINTS`](super::PAPER_DRIVEN_JOINTS) leaves out.
pub const PAPER_HELD_JOINTS: [(Joint, Real); 12] = [
    (Joint::HeadYaw, 0.0),
    (Joint::HeadPitch, 0.0),
    (Joint::LHipYawPitch, 0.0),
    (Joint::RHipYawPitch, 0.0),
    (Joint::LShoulderRoll, 0.23),
    (Joint::RShoulderRoll, -0.23),
    (Joint::LElbowYaw, -1.51),
    (Joint::RElbowYaw, 1.51),
    (Joint::LElbowRoll, -0.5),
    (Joint::RElbowRoll, 0.5),
    (Joint::LWristYaw, 0.0),
    (Joint::RWristYaw, 0.0),
];

/// One angle per [`Joint`], in radians, in the NAO's sign conventions.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct JointAngles(pub [Real; JOINT_COUNT]);

impl JointAngles {
    /// All joints at zero.
    pub const ZERO: Self = Self([0.0; JOINT_COUNT]);

    /// The angle of one joint.
    #[inline]
    pub fn get(&self, joint: Joint) -> Real {
        self.0[joint.index()]
    }

    /// Sets the angle of one joint.
    #[inline]
    pub fn set(&mut self, joint: Joint, angle: Real) {
        self.0[joint.index()] = angle;
    }

    /// `(joint, angle)` pairs in [`Joint::ALL`] order.
    pub fn iter(&self) -> impl Iterator<Item = (Joint, Real)> + '_ {
        Joint::ALL.into_iter().zip(self.0.iter().copied())
    }

    /// The paper's Table 2: the angles of [`PAPER_HELD_JOINTS`], the joints
    /// the CPG does not drive; the CPG-driven joints are 0 here.
    pub const fn table_2() -> Self {
        let mut a = [0.0; JOINT_COUNT];
        let mut i = 0;
        while i < PAPER_HELD_JOINTS.len() {
            let (joint, angle) = PAPER_HELD_JOINTS[i];
            a[joint.index()] = angle;
            i += 1;
        }
        Self(a)
    }
}

impl core::ops::Index<Joint> for JointAngles {
    type Output = Real;
    fn index(&self, joint: Joint) -> &Real {
        &self.0[joint.index()]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_index_matches_order() {
        for (i, j) in Joint::ALL.into_iter().enumerate() {
            assert_eq!(j.index(), i);
            assert_eq!(Joint::from_name(j.name()), Ok(j));
        }
        assert_eq!(Joint::from_name("LHand"), Err(CpgError::UnknownJoint));
    }
}
