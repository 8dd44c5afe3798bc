//! Reading gait files: the 11 CPG genes, and the walk they record.

use std::path::Path;

use anyhow::{Context, Result};
use cpg_core::CpgParams;
use nao_walk::spec::GaitFile;

/// The genes of the gait file at `path` (see [`load_gait`]); `None` gives Table 4.
pub fn load(path: Option<&Path>) -> Result<CpgParams> {
    match path {
        Some(path) => Ok(load_gait(path)?.params),
        None => Ok(CpgParams::TABLE_4),
    }
}

/// Reads a gait file: an object holding the genes under `"params"` (as `evolve` writes
/// best.json, with its spec) or the bare object of the 11 genes.
pub fn load_gait(path: &Path) -> Result<GaitFile> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read the gait file {}", path.display()))?;
    GaitFile::from_json(&text)
        .with_context(|| format!("{} is not a valid gait file", path.display()))
}
