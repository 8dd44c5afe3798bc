//! The built-in NAO H25 V5: its URDF, its stand pose, its motors' stall torques, and the foot
//! force sensor (FSR) and inertial unit positions. Which joints a controller drives and which
//! it holds still is the controller's to say (nao-walk hands in cpg-core's).
//!
//! All figures come from the NAO H25 V5 documentation and the public NAO V5 URDFs (masses,
//! centres of mass and inertias of the 25 massive links, joint origins, axes and limits), written
//! out once as `data/nao_h25_v5.urdf`. Total mass 5.305 kg.

use crate::Result;
use crate::model::RobotModel;

/// The built-in URDF text (`nao-cpg urdf` prints it).
pub fn urdf_string() -> &'static str {
    include_str!("../data/nao_h25_v5.urdf")
}

/// The built-in model, parsed and validated.
pub fn model() -> Result<RobotModel> {
    RobotModel::from_str(urdf_string())
}

/// The stand pose (rad): knees bent, arms down, Table 2's fixed angles for the other joints.
pub const STAND_POSE: [(&str, f32); 20] = [
    ("LHipPitch", -0.4),
    ("RHipPitch", -0.4),
    ("LKneePitch", 0.8),
    ("RKneePitch", 0.8),
    ("LAnklePitch", -0.4),
    ("RAnklePitch", -0.4),
    ("LShoulderPitch", 1.45),
    ("RShoulderPitch", 1.45),
    ("LHipRoll", 0.0),
    ("RHipRoll", 0.0),
    ("LAnkleRoll", 0.0),
    ("RAnkleRoll", 0.0),
    ("LShoulderRoll", 0.23),
    ("RShoulderRoll", -0.23),
    ("LElbowYaw", -1.51),
    ("RElbowYaw", 1.51),
    ("LElbowRoll", -0.5),
    ("RElbowRoll", 0.5),
    ("LHipYawPitch", 0.0),
    ("RHipYawPitch", 0.0),
];

/// Stall torque of the leg joints' geared motors, N m: the Maxon RE-max 24's stall torque
/// (59.5 mN m) times the joint's reduction, 130.85 for the pitch joints and 201.3 for the roll
/// and HipYawPitch joints (Aldebaran's NAO V3.2-V4 actuator tables; gear losses not counted).
/// The arms' and head's motors are not listed: they stall at their URDF effort limit.
pub const STALL_TORQUES: [(&str, f32); 12] = [
    ("LHipYawPitch", PITCH_STALL_NM * 201.3 / 130.85),
    ("RHipYawPitch", PITCH_STALL_NM * 201.3 / 130.85),
    ("LHipRoll", PITCH_STALL_NM * 201.3 / 130.85),
    ("RHipRoll", PITCH_STALL_NM * 201.3 / 130.85),
    ("LAnkleRoll", PITCH_STALL_NM * 201.3 / 130.85),
    ("RAnkleRoll", PITCH_STALL_NM * 201.3 / 130.85),
    ("LHipPitch", PITCH_STALL_NM),
    ("RHipPitch", PITCH_STALL_NM),
    ("LKneePitch", PITCH_STALL_NM),
    ("RKneePitch", PITCH_STALL_NM),
    ("LAnklePitch", PITCH_STALL_NM),
    ("RAnklePitch", PITCH_STALL_NM),
];

/// 59.5 mN m × 130.85, N m.
const PITCH_STALL_NM: f32 = 0.0595 * 130.85;

/// The foot links (the AnkleRoll children), left then right.
pub const FOOT_LINKS: [&str; 2] = ["l_ankle", "r_ankle"];

/// Height of the ankle frame above the sole plane, m (URDF `l_sole` offset).
pub const FOOT_HEIGHT: f32 = 0.04511;

/// FSR positions in the foot (ankle) frame, m, in the order front-left, front-right, rear-left,
/// rear-right; `[left foot, right foot]`. The sensors lie in the sole plane (z = -0.04511).
pub const FSR_POSITIONS: [[[f32; 2]; 4]; 2] = [
    [
        [0.07025, 0.0299],
        [0.07025, -0.0231],
        [-0.03025, 0.0299],
        [-0.02965, -0.0191],
    ],
    [
        [0.07025, 0.0231],
        [0.07025, -0.0299],
        [-0.03025, 0.0191],
        [-0.02965, -0.0299],
    ],
];

/// The sole outline in the foot frame, m: `[x_min, x_max, y_min, y_max]`, left then right
/// (front 110 mm, back 50 mm, inner 38.78 mm, outer 50.02 mm from the ankle axis).
pub const SOLE_OUTLINE: [[f32; 4]; 2] = [
    [-0.05, 0.11, -0.03878, 0.05002],
    [-0.05, 0.11, -0.05002, 0.03878],
];

/// The gyrometer in the torso frame, m (the accelerometer is 2 mm lower).
pub const IMU_POSITION: [f32; 3] = [-0.008, 0.006, 0.029];
