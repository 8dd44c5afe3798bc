//! Gait files: the 11 genes, the spec they were evolved under, the walk they replay, where they
//! came from and what the replay measured.

use cpg_core::CpgParams;
use nao_sim::WalkMetrics;
use serde::{Deserialize, Serialize};

use super::{Experiment, Feedback, Ground, WalkSpec, json_error};
use crate::WalkError;

/// A gait file, as `evolve` writes `best.json` and as `gaits/` holds them. Only `params` is
/// required: a bare object of the 11 genes is a gait file too.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GaitFile {
    /// The genes.
    pub params: CpgParams,
    /// The search it was evolved under.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spec: Option<Experiment>,
    /// The walk it replays when it differs from its evaluation (e.g. the feedback it was found
    /// to walk with afterwards); absent: its evaluation on its first course.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub replay: Option<WalkSpec>,
    /// Where it came from: the command, its parents, notes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub provenance: Option<serde_json::Value>,
    /// What its replay measured.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub metrics: Option<Figures>,
    /// Everything else the file holds (fitness, generation, every course's figures).
    #[serde(flatten)]
    pub rest: serde_json::Map<String, serde_json::Value>,
}

/// A replay's figures, as gait files record them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Figures {
    /// Distance walked, m.
    pub distance_m: f64,
    /// Average straight-line velocity, m/s.
    pub velocity_mps: f64,
    /// Lateral deviation at the end, m.
    pub lateral_deviation_m: f64,
    /// Whether it fell.
    pub fell: bool,
    /// Whether it strongly oscillates.
    #[serde(default)]
    pub strongly_oscillates: bool,
    /// Mean swing-foot clearance, m.
    #[serde(default)]
    pub swing_clearance_m: f64,
    /// Swings of either foot.
    #[serde(default)]
    pub swings: usize,
    /// The feet's mean forward slip, m.
    #[serde(default)]
    pub forward_slip_m: f64,
    /// The distance the feet were carried in their swings, m (mean of the two).
    #[serde(default)]
    pub swing_advance_m: f64,
}

impl From<&WalkMetrics> for Figures {
    fn from(m: &WalkMetrics) -> Self {
        Self {
            distance_m: m.distance_m,
            velocity_mps: m.velocity_mps,
            lateral_deviation_m: m.lateral_deviation_m,
            fell: m.fell,
            strongly_oscillates: m.strongly_oscillates,
            swing_clearance_m: m.swing_clearance_m,
            swings: m.swings,
            forward_slip_m: m.forward_slip_m,
            swing_advance_m: m.swing_advance_m,
        }
    }
}

impl GaitFile {
    /// Reads a gait file: an object with `"params"` (and whatever else), or the bare genes.
    pub fn from_json(text: &str) -> Result<Self, WalkError> {
        let value: serde_json::Value = serde_json::from_str(text).map_err(|e| json_error(&e))?;
        let gait = if let Some(params) = value.get("params") {
            // Checked alone first, so that a bad gene is named as one of `params`.
            CpgParams::deserialize(params).map_err(|e| WalkError::Spec {
                reason: format!("params: {e}"),
            })?;
            let gait: Self = serde_json::from_value(value).map_err(|e| json_error(&e))?;
            if let Some(spec) = &gait.spec {
                spec.validate()?;
            }
            if let Some(replay) = &gait.replay {
                replay.validate()?;
            }
            gait
        } else {
            Self::bare(serde_json::from_value(value).map_err(|e| json_error(&e))?)
        };
        Ok(gait)
    }

    /// The genes alone.
    pub fn bare(params: CpgParams) -> Self {
        Self {
            params,
            spec: None,
            replay: None,
            provenance: None,
            metrics: None,
            rest: serde_json::Map::new(),
        }
    }

    /// Pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a gait file is plain data") + "\n"
    }

    /// The walk this gait replays: its `replay`, or its evaluation on its first course, or
    /// for a file that records neither the paper's feedback on flat ground.
    pub fn replay_walk(&self) -> WalkSpec {
        if let Some(replay) = &self.replay {
            return replay.clone();
        }
        match &self.spec {
            Some(spec) => {
                let mut walk = spec.walk.clone();
                if let Some(c) = spec.search.as_ref().and_then(|s| s.courses) {
                    walk.ground = Ground::Random(c.course);
                }
                walk
            }
            None => WalkSpec {
                feedback: Feedback::PAPER,
                ..WalkSpec::default()
            },
        }
    }

    /// Whether the file says how it walks (a spec or a replay), rather than only its genes.
    pub fn knows_its_walk(&self) -> bool {
        self.spec.is_some() || self.replay.is_some()
    }
}
