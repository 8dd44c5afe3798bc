//! The topics of a walk and their schemas, the same for the MCAP file and the live server.

use foxglove::Encode;
use foxglove::messages::{FrameTransforms, SceneUpdate};

use crate::json;

/// Every topic a recording has, in the order its channels are written.
pub const TOPICS: [&str; 9] = [
    "/tf",
    "/scene",
    "/joints/angles",
    "/joints/targets",
    "/cpg/outputs",
    "/fsr",
    "/imu",
    "/cpg/phase_reset",
    "/cpg/pose",
];

/// A topic, as its index in [`TOPICS`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Topic {
    Tf,
    Scene,
    Angles,
    Targets,
    Cpg,
    Fsr,
    Imu,
    Reset,
    Pose,
}

impl Topic {
    pub const ALL: [Topic; 9] = [
        Topic::Tf,
        Topic::Scene,
        Topic::Angles,
        Topic::Targets,
        Topic::Cpg,
        Topic::Fsr,
        Topic::Imu,
        Topic::Reset,
        Topic::Pose,
    ];

    pub fn index(self) -> usize {
        self as usize
    }

    pub fn name(self) -> &'static str {
        TOPICS[self.index()]
    }

    /// The schema's name, also the one an encoding error names.
    pub fn schema_name(self) -> &'static str {
        match self {
            Topic::Tf => "foxglove.FrameTransforms",
            Topic::Scene => "foxglove.SceneUpdate",
            Topic::Angles | Topic::Targets => "nao_cpg.JointState",
            Topic::Cpg => "nao_cpg.CpgOutputs",
            Topic::Fsr => "nao_cpg.FootForces",
            Topic::Imu => "nao_cpg.Imu",
            Topic::Reset => "nao_cpg.PhaseResetEvent",
            Topic::Pose => "nao_cpg.PoseCorrection",
        }
    }

    /// How a message of this topic is encoded: `protobuf` or `json`.
    pub fn message_encoding(self) -> &'static str {
        match self {
            Topic::Tf | Topic::Scene => "protobuf",
            _ => "json",
        }
    }

    /// The schema's encoding (`protobuf` or `jsonschema`) and its bytes.
    pub fn schema(self) -> (&'static str, Vec<u8>) {
        let proto =
            |s: Option<foxglove::Schema>| s.map(|s| s.data.into_owned()).unwrap_or_default();
        match self {
            Topic::Tf => ("protobuf", proto(FrameTransforms::get_schema())),
            Topic::Scene => ("protobuf", proto(SceneUpdate::get_schema())),
            _ => ("jsonschema", json::schema(self.schema_name()).into_bytes()),
        }
    }
}
