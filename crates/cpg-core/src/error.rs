//! The crate's one error type.

use crate::network::{Gene, Joint};

/// Everything that can be wrong with the input of `cpg-core`.
///
/// Each variant names the offending element, so a caller can report it as is.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CpgError {
    /// A gene is NaN or infinite.
    #[error("gene {gene} is not a finite number ({value})")]
    GeneNotFinite {
        /// The gene.
        gene: Gene,
        /// Its value.
        value: f32,
    },
    /// A gene lies outside its bounds (Table 3 of the paper).
    #[error("gene {gene} = {value} is outside its bounds [{lower}, {upper}]")]
    GeneOutOfBounds {
        /// The gene.
        gene: Gene,
        /// Its value.
        value: f32,
        /// The lower bound.
        lower: f32,
        /// The upper bound.
        upper: f32,
    },
    /// An oscillator parameter is NaN, infinite, or of the wrong sign.
    #[error("oscillator parameter {name} = {value} is invalid: {requirement}")]
    InvalidOscillatorParameter {
        /// The parameter's name (the paper's symbol in snake case).
        name: &'static str,
        /// Its value.
        value: f32,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// A controller or feedback parameter is NaN, infinite, or out of its range.
    #[error("controller parameter {name} = {value} is invalid: {requirement}")]
    InvalidControllerParameter {
        /// The parameter's name.
        name: &'static str,
        /// Its value.
        value: f32,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// The time step is zero, negative, NaN or infinite.
    #[error("time step {dt} s is not a positive finite number")]
    NonPositiveTimeStep {
        /// The rejected time step in seconds.
        dt: f32,
    },
    /// A topology node names a master oscillator that does not exist.
    #[error(
        "oscillator {node} is driven by oscillator {master}, which does not exist (the topology has {count})"
    )]
    MissingMaster {
        /// The slave's index.
        node: usize,
        /// The missing master's index.
        master: usize,
        /// How many oscillators the topology has.
        count: usize,
    },
    /// A topology node is driven by itself or by an oscillator listed after it.
    ///
    /// Masters must come before their slaves: this makes the network acyclic
    /// (the paper's connections are unidirectional) and fixes the order of
    /// evaluation.
    #[error(
        "oscillator {node} is driven by oscillator {master}: masters must be listed before their slaves"
    )]
    MasterNotBeforeSlave {
        /// The slave's index.
        node: usize,
        /// The master's index.
        master: usize,
    },
    /// The pacemaker has a master, or is not a node of the topology.
    #[error("the pacemaker (oscillator {node}) must exist and have no master")]
    InvalidPacemaker {
        /// The pacemaker's index.
        node: usize,
    },
    /// Two oscillators drive the same joint.
    #[error("joint {joint} is driven by oscillators {first} and {second}")]
    JointDrivenTwice {
        /// The joint.
        joint: Joint,
        /// The first oscillator driving it.
        first: usize,
        /// The second.
        second: usize,
    },
    /// The oscillator parameters give no sustained oscillation.
    #[error("the oscillator parameters give no sustained oscillation")]
    NoOscillation,
    /// A joint name that NAOqi does not know.
    #[error("unknown joint name")]
    UnknownJoint,
    /// A gene name that the chromosome does not have.
    #[error("unknown gene name")]
    UnknownGene,
    /// A pilot was given no driven joints, or more than the robot has.
    #[error("a pilot drives 1 to 24 joints, {count} were given")]
    InvalidDrivenJoints {
        /// How many were given.
        count: usize,
    },
    /// A joint is listed twice among a pilot's driven joints.
    #[error("joint {joint} is listed twice among the driven joints")]
    JointListedTwice {
        /// The joint.
        joint: Joint,
    },
    /// A driven joint's stand angle is NaN or infinite.
    #[error("the stand angle of joint {joint} is not a finite number")]
    StandAngleNotFinite {
        /// The joint.
        joint: Joint,
    },
    /// A phase reset was asked for too soon to be carried out.
    #[error("a phase reset needs at least {min_s} s of lead time, {requested_s} s was asked")]
    ResetTooSoon {
        /// The lead time asked for, in seconds.
        requested_s: f32,
        /// The shortest lead time the resetter can honour, in seconds.
        min_s: f32,
    },
}
