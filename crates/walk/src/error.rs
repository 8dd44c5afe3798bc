//! The crate's one error type.

/// What can go wrong setting up or running a walk.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum WalkError {
    /// The body or its options are invalid.
    #[error(transparent)]
    Sim(#[from] nao_sim::Error),
    /// The CPG's parameters or configuration are invalid.
    #[error(transparent)]
    Cpg(#[from] cpg_core::CpgError),
    /// A walk setting is out of range.
    #[error("{name} = {value} is invalid: {requirement}")]
    InvalidSetting {
        /// The setting.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// The controller firmware failed.
    #[error(transparent)]
    Firmware(#[from] crate::firmware::FirmwareError),
    /// An experiment spec is malformed or of another version.
    #[error("invalid spec: {reason}")]
    Spec {
        /// What is wrong, naming the field.
        reason: String,
    },
    /// The CPG drives none of the simulated joints.
    #[error("the model has none of the joints the CPG drives")]
    NoDrivenJoints,
}
