//! Feedback into the network (paper §3): phase resetting of the pacemaker
//! from foot contacts, and pose control of BIAS1 from the trunk pitch; and,
//! beyond the paper, gyro feedback to the ankles.

mod gyro;
mod phase_reset;
mod pose;
mod support;
mod trigger;

pub use gyro::{GYRO_LIMIT_RAD, GyroFeedback};
pub use phase_reset::{PhaseResetConfig, PhaseResetter, ResetMethod, ResetStep, jump, jump_shift};
pub use pose::{INTEGRAL_LIMIT_RAD, PitchReference, PoseControl, PoseController, PoseCorrection};
pub use support::{Leg, SupportDetector};
pub use trigger::{ResetTrigger, ResetTriggerConfig, SupportChange, Verdict};
