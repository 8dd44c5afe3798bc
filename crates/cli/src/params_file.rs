//! Loading the 11 CPG genes from a JSON file.

use std::path::Path;

use anyhow::{Context, Result};
use cpg_core::CpgParams;

/// Reads genes from `path`: either a bare object of the 11 genes
/// (`{"kf": ..., "GAIN1": ..., ...}`) or any object holding one under
/// `"params"` (as `evolve` writes `best.json`). `None` gives Table 4.
pub fn load(path: Option<&Path>) -> Result<CpgParams> {
    Ok(load_gait(path)?.0)
}

/// [`load`], and the evaluation the file records, if it records one (`evolve`'s best.json
/// does; bare genes and older files do not); the file is read once.
pub fn load_gait(path: Option<&Path>) -> Result<(CpgParams, Option<Evaluation>)> {
    let Some(path) = path else {
        return Ok((CpgParams::TABLE_4, None));
    };
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read parameter file {}", path.display()))?;
    let value: serde_json::Value = serde_json::from_str(&text)
        .with_context(|| format!("{} is not valid JSON", path.display()))?;
    let evaluation = value.get("evaluation").cloned();
    let genes = value.get("params").cloned().unwrap_or(value);
    let params = serde_json::from_value(genes)
        .with_context(|| format!("{} does not hold valid CPG parameters", path.display()))?;
    let evaluation = evaluation
        .map(serde_json::from_value)
        .transpose()
        .with_context(|| format!("{}: its \"evaluation\" is invalid", path.display()))?;
    Ok((params, evaluation))
}

/// How `evolve` evaluated a gait, as its `best.json` records it under `"evaluation"`: what
/// `walk` replays unless told otherwise.
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
pub struct Evaluation {
    /// Duration of each walk, s.
    pub seconds: f64,
    /// `"open loop"` or `"closed loop"`.
    pub control: String,
    /// The controller it walked with (files from before it was recorded have only `control`).
    pub feedback: Option<EvaluatedFeedback>,
    /// `"flat"`, or the first evaluation course.
    pub terrain: serde_json::Value,
}

/// The feedback of an evaluation, field by field as `evolve` writes it; fields that older
/// files lack were off, or at their defaults, when they were written.
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize)]
pub struct EvaluatedFeedback {
    pub phase_reset: bool,
    pub pose_control: bool,
    pub k1: f32,
    #[serde(default)]
    pub ki: f32,
    #[serde(default)]
    pub gyro: f32,
    #[serde(default)]
    pub pose_reference_s: f64,
    #[serde(default)]
    pub reset_method: cpg_core::ResetMethod,
}

impl Evaluation {
    /// The feedback it walked with.
    pub fn feedback(&self) -> EvaluatedFeedback {
        self.feedback.unwrap_or_else(|| {
            let closed = self.control != "open loop";
            EvaluatedFeedback {
                phase_reset: closed,
                pose_control: closed,
                k1: cpg_core::feedback::PoseController::default().k1,
                ki: 0.0,
                gyro: 0.0,
                pose_reference_s: 0.0,
                reset_method: cpg_core::ResetMethod::Hold,
            }
        })
    }

    /// The evaluation's ground.
    pub fn terrain(&self) -> Result<nao_sim::ObstacleCourse> {
        if self.terrain == "flat" {
            return Ok(nao_sim::ObstacleCourse::flat());
        }
        nao_sim::ObstacleCourse::from_json(&self.terrain.to_string())
            .context("the gait file's evaluation terrain is invalid")
    }
}
