//! The project's own JSON messages and their JSON schemas.

use serde::Serialize;

/// Foxglove's JSON time: seconds and nanoseconds.
#[derive(Debug, Clone, Copy, Serialize)]
pub(crate) struct Time {
    pub sec: u32,
    pub nsec: u32,
}

impl Time {
    pub fn from_nanos(ns: u64) -> Self {
        Time {
            sec: (ns / 1_000_000_000) as u32,
            nsec: (ns % 1_000_000_000) as u32,
        }
    }
}

/// `/joints/angles` and `/joints/targets`.
#[derive(Debug, Serialize)]
pub(crate) struct JointState<'a> {
    pub timestamp: Time,
    pub names: &'a [String],
    pub positions: &'a [f32],
}

/// `/cpg/outputs`.
#[derive(Debug, Serialize)]
pub(crate) struct CpgOutputs<'a> {
    pub timestamp: Time,
    pub names: &'a [String],
    pub outputs: &'a [f32],
    pub pacemaker_phase: Option<f32>,
    pub period_s: Option<f32>,
}

/// One foot of `/fsr`.
#[derive(Debug, Serialize)]
pub(crate) struct Foot {
    pub fsr: [f32; 4],
    pub total: f32,
    pub cop_x: Option<f32>,
    pub cop_y: Option<f32>,
}

/// `/fsr`.
#[derive(Debug, Serialize)]
pub(crate) struct FootForces {
    pub timestamp: Time,
    pub left: Foot,
    pub right: Foot,
}

/// The gyrometer of `/imu`.
#[derive(Debug, Serialize)]
pub(crate) struct Gyro {
    pub x: f32,
    pub y: f32,
    pub z: f32,
}

/// `/imu`.
#[derive(Debug, Serialize)]
pub(crate) struct Imu {
    pub timestamp: Time,
    pub trunk_pitch: f32,
    pub trunk_roll: f32,
    pub gyro: Gyro,
}

/// `/cpg/phase_reset`.
#[derive(Debug, Serialize)]
pub(crate) struct PhaseResetEvent {
    pub timestamp: Time,
    pub time_s: f64,
    pub event: &'static str,
    pub leg: Option<&'static str>,
    pub verdict: Option<&'static str>,
    pub interval_s: Option<f32>,
    pub phase: Option<f32>,
    pub reset_lead_s: Option<f32>,
}

/// `/cpg/pose`: eq. 7 term by term, rad.
#[derive(Debug, Serialize)]
pub(crate) struct PoseCorrection {
    pub timestamp: Time,
    pub error: f32,
    pub integral: f32,
    pub correction: f32,
    pub bias1: f32,
}

const TIME: &str = r#"{"type":"object","title":"time","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0,"maximum":999999999}}}"#;

/// The JSON schema of each message, by schema name.
pub(crate) fn schema(name: &str) -> String {
    let nullable = r#"{"type":["number","null"]}"#;
    let numbers = r#"{"type":"array","items":{"type":"number"}}"#;
    let strings = r#"{"type":"array","items":{"type":"string"}}"#;
    let body = match name {
        "nao_cpg.JointState" => format!(
            r#""description":"Joint angles, rad, in the simulation's joint order","properties":{{"timestamp":{TIME},"names":{strings},"positions":{numbers}}}"#
        ),
        "nao_cpg.CpgOutputs" => format!(
            r#""description":"The oscillators' outputs in topology order and the pacemaker's phase","properties":{{"timestamp":{TIME},"names":{strings},"outputs":{numbers},"pacemaker_phase":{nullable},"period_s":{nullable}}}"#
        ),
        "nao_cpg.FootForces" => {
            let foot = format!(
                r#"{{"type":"object","properties":{{"fsr":{{"type":"array","items":{{"type":"number"}},"minItems":4,"maxItems":4,"description":"N: front-left, front-right, rear-left, rear-right"}},"total":{{"type":"number"}},"cop_x":{nullable},"cop_y":{nullable}}}}}"#
            );
            format!(
                r#""description":"Foot force sensors, N, and centre of pressure in the foot frame, m","properties":{{"timestamp":{TIME},"left":{foot},"right":{foot}}}"#
            )
        }
        "nao_cpg.Imu" => format!(
            r#""description":"Trunk pitch and roll, rad; gyrometer, rad/s, torso frame","properties":{{"timestamp":{TIME},"trunk_pitch":{{"type":"number"}},"trunk_roll":{{"type":"number"}},"gyro":{{"type":"object","properties":{{"x":{{"type":"number"}},"y":{{"type":"number"}},"z":{{"type":"number"}}}}}}}}"#
        ),
        "nao_cpg.PoseCorrection" => format!(
            r#""description":"Pose control (eq. 7), rad: the trunk pitch error, the integral term, the whole correction and BIAS1 after it","properties":{{"timestamp":{TIME},"error":{{"type":"number"}},"integral":{{"type":"number"}},"correction":{{"type":"number"}},"bias1":{{"type":"number"}}}}"#
        ),
        "nao_cpg.PhaseResetEvent" => {
            let text = r#"{"type":["string","null"]}"#;
            format!(
                r#""description":"A phase reset started or released","properties":{{"timestamp":{TIME},"time_s":{{"type":"number"}},"event":{{"type":"string","enum":["started","released"]}},"leg":{text},"verdict":{text},"interval_s":{nullable},"phase":{nullable},"reset_lead_s":{nullable}}}"#
            )
        }
        _ => String::new(),
    };
    format!(
        r#"{{"$schema":"https://json-schema.org/draft/2020-12/schema","title":"{name}","type":"object",{body}}}"#
    )
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_schema_is_json() {
        for name in [
            "nao_cpg.JointState",
            "nao_cpg.CpgOutputs",
            "nao_cpg.FootForces",
            "nao_cpg.Imu",
            "nao_cpg.PoseCorrection",
            "nao_cpg.PhaseResetEvent",
        ] {
            let v: serde_json::Value = serde_json::from_str(&super::schema(name)).unwrap();
            assert_eq!(v["title"], name);
            assert!(v["properties"]["timestamp"].is_object(), "{name}");
        }
    }
}
