//! What host and controller say to each other.

use cpg_core::{
    ControllerStep, CpgParams, JOINT_COUNT, Joint, PAPER_OSCILLATORS, PilotConfig, Real, Sensors,
};
use serde::{Deserialize, Serialize};

/// From the host.
// Not boxed: the firmware has no allocator, and a message lives only while it is framed.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Request {
    /// The host's protocol version.
    Hello {
        /// [`crate::VERSION`] of the host.
        version: u16,
    },
    /// Build the pilot of a walk (replacing any before).
    Start(Start),
    /// One control period's raw readings.
    Step(Sensors),
    /// What the controller has measured of itself so far.
    Report,
}

/// What a walk's pilot is built from (see [`cpg_core::Pilot::new`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Start {
    /// The genes.
    pub params: CpgParams,
    /// The pilot's settings.
    pub config: PilotConfig,
    /// The driven joints and their stand angles, rad; the first `joint_count` are used.
    pub joints: [(Joint, Real); JOINT_COUNT],
    /// How many of `joints` are driven.
    pub joint_count: u8,
    /// The reading of the robot standing before the walk.
    pub first: Sensors,
}

impl Start {
    /// A start for `joints` (at most [`JOINT_COUNT`]; more are cut off, and the controller
    /// refuses none).
    pub fn new(
        params: CpgParams,
        config: PilotConfig,
        joints: &[(Joint, Real)],
        first: Sensors,
    ) -> Self {
        let mut all = [(Joint::ALL[0], 0.0); JOINT_COUNT];
        let n = joints.len().min(JOINT_COUNT);
        all[..n].copy_from_slice(&joints[..n]);
        Self {
            params,
            config,
            joints: all,
            joint_count: n as u8,
            first,
        }
    }

    /// The driven joints with their stand angles.
    pub fn joints(&self) -> &[(Joint, Real)] {
        &self.joints[..usize::from(self.joint_count).min(JOINT_COUNT)]
    }
}

/// From the controller, one per request.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Reply {
    /// The answer to [`Request::Hello`].
    Hello(Hello),
    /// The pilot is built.
    Started,
    /// The answer to [`Request::Step`].
    Stepped(Stepped),
    /// The answer to [`Request::Report`].
    Report(Report),
    /// The request was not carried out.
    Refused(Refusal),
}

/// What the controller says of itself.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Hello {
    /// Its [`crate::VERSION`].
    pub version: u16,
    /// The oscillators of its network.
    pub oscillators: u16,
    /// The size of its controller state, `size_of::<Pilot>()`, bytes.
    pub pilot_bytes: u32,
    /// The size of the CPG controller inside it, `size_of::<CpgController<13>>()`, bytes.
    pub controller_bytes: u32,
    /// Instructions per tick of its step timer, when it knows ([`Stepped::ticks`]); 0 if not.
    pub instructions_per_tick: u32,
}

/// One control period's answer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Stepped {
    /// The targets of the driven joints, rad, in [`Start::joints`] order (the rest are 0).
    pub targets: [Real; JOINT_COUNT],
    /// What the controller step did.
    pub step: ControllerStep<PAPER_OSCILLATORS>,
    /// Phase resets started since the walk began.
    pub resets: u32,
    /// The step's duration in ticks of the controller's timer (see [`Hello`]).
    pub ticks: u32,
}

/// What the controller measured of itself.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Report {
    /// The deepest the stack has been since boot, bytes (from a painted stack; 0 if unknown).
    pub stack_bytes: u32,
    /// Static RAM (`.data` and `.bss`), bytes.
    pub static_bytes: u32,
}

/// Why a request was not carried out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Refusal {
    /// The host's protocol version is not the controller's.
    Version {
        /// The controller's.
        controller: u16,
        /// The host's.
        host: u16,
    },
    /// The request's frame was damaged (a [`crate::LinkError`]'s description).
    BadFrame,
    /// A step before any start.
    NotStarted,
    /// The start's settings were refused by [`cpg_core::Pilot::new`].
    InvalidStart,
}
