//! What the studies share: reading the gaits they walk.
//!
//! Each study is a program in `src/bin/`, run from the repository root, e.g.
//! `cargo run --release -p nao-cpg-experiments --bin convergence -- 2:1:4 1:1:4 -- gaits/*.json`.
//! This crate is a workspace member outside `default-members`: `cargo test --workspace` keeps
//! it compiling, a plain `cargo build` does not build it.

use anyhow::Context;
use cpg_core::CpgParams;
use nao_walk::spec::GaitFile;

/// The genes of a gait named on the command line: a gait file, or `table4` for the paper's
/// Table 4.
pub fn gait_params(name: &str) -> anyhow::Result<CpgParams> {
    if name == "table4" {
        return Ok(CpgParams::TABLE_4);
    }
    let text = std::fs::read_to_string(name).with_context(|| format!("cannot read {name}"))?;
    let gait = GaitFile::from_json(&text).with_context(|| format!("{name} is not a gait file"))?;
    Ok(gait.params)
}
