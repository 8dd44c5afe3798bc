//! Loading the 11 CPG genes from a JSON file.

use std::path::Path;

use anyhow::{Context, Result};
use cpg_core::CpgParams;

/// Reads genes from `path`: either a bare object of the 11 genes
/// (`{"kf": ..., "GAIN1": ..., ...}`) or any object holding one under
/// `"params"` (as `evolve` writes `best.json`). `None` gives Table 4.
pub fn load(path: Option<&Path>) -> Result<CpgParams> {
    let Some(path) = path else {
        return Ok(CpgParams::TABLE_4);
    };
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read parameter file {}", path.display()))?;
    let value: serde_json::Value = serde_json::from_str(&text)
        .with_context(|| format!("{} is not valid JSON", path.display()))?;
    let genes = value.get("params").cloned().unwrap_or(value);
    serde_json::from_value(genes)
        .with_context(|| format!("{} does not hold valid CPG parameters", path.display()))
}
