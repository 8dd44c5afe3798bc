//! A fixed open-loop sinusoidal gait: a stand-in controller for this crate's tests and
//! benchmark. It is not the CPG: it moves [`OpenLoopGait::JOINTS`] as sines of one frequency
//! about the stand pose, legs in anti-phase, arms opposite to the legs, with a lateral sway of
//! the hip and ankle rolls; the joints to hold still are the experiment's
//! ([`OpenLoopGait::sim_options`]).

use std::f32::consts::TAU;

use crate::SimOptions;

/// Amplitudes (rad) and frequency of the open-loop gait.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OpenLoopGait {
    /// Step frequency, Hz (one full left-right cycle per period). Default 0.7.
    pub frequency_hz: f32,
    /// Hip pitch swing amplitude, rad. Default 0.1.
    pub hip_pitch: f32,
    /// Knee flexion amplitude, rad (added on the leg's swing half-cycle). Default 0.3.
    pub knee: f32,
    /// Hip and ankle roll sway amplitude, rad. Default 0.1.
    pub roll: f32,
    /// Shoulder pitch swing amplitude, rad. Default 0.2.
    pub shoulder: f32,
}

impl Default for OpenLoopGait {
    fn default() -> Self {
        OpenLoopGait {
            frequency_hz: 0.7,
            hip_pitch: 0.1,
            knee: 0.3,
            roll: 0.1,
            shoulder: 0.2,
        }
    }
}

impl OpenLoopGait {
    /// The joints the gait moves, in the order of [`Self::targets`]: those the paper's CPG
    /// drives, so that the tests and the benchmark simulate the walks' 13-body model.
    pub const JOINTS: [&str; 12] = [
        "LShoulderPitch",
        "RShoulderPitch",
        "LHipPitch",
        "RHipPitch",
        "LKneePitch",
        "RKneePitch",
        "LAnklePitch",
        "RAnklePitch",
        "LHipRoll",
        "RHipRoll",
        "LAnkleRoll",
        "RAnkleRoll",
    ];

    /// The simulation reduced for this gait: [`Self::JOINTS`] required, `held` locked at
    /// their angles (rad). Which joints to hold is the experiment's choice, not the gait's:
    /// nao-sim's tests and benchmark pass the paper's (cpg-core's), as the walks do.
    pub fn sim_options(held: &[(&str, f32)]) -> SimOptions {
        SimOptions::reduced(&Self::JOINTS, held)
    }

    /// Targets of [`Self::JOINTS`] (same order) at time `t` s. The amplitudes ramp up over the
    /// first second so the gait starts from the stand pose.
    pub fn targets(&self, t: f32) -> [f32; 12] {
        let ramp = t.clamp(0.0, 1.0);
        let phase = TAU * self.frequency_hz * t;
        let (s, c) = (phase.sin() * ramp, phase.cos() * ramp);
        // Left leg swings forward while s > 0; the right leg in anti-phase.
        let lift = |x: f32| self.knee * x.max(0.0);
        let hip_l = -0.4 - self.hip_pitch * s - 0.5 * lift(c);
        let hip_r = -0.4 + self.hip_pitch * s - 0.5 * lift(-c);
        let knee_l = 0.8 + lift(c);
        let knee_r = 0.8 + lift(-c);
        // Keep the soles parallel to the ground: ankle = -(hip + knee).
        let ankle_l = -(hip_l + knee_l);
        let ankle_r = -(hip_r + knee_r);
        // Sway towards the stance foot: body right (negative roll) while the left foot lifts.
        let roll = self.roll * c;
        [
            1.45 + self.shoulder * s,
            1.45 - self.shoulder * s,
            hip_l,
            hip_r,
            knee_l,
            knee_r,
            ankle_l,
            ankle_r,
            roll,
            roll,
            -roll,
            -roll,
        ]
    }
}
