//! What the studies share: reading the gaits they walk.
//!
//! Each study is a program in `src/bin/`, run from the repository root, e.g.
//! `cargo run --release -p nao-cpg-experiments --bin convergence -- 2:1:4 1:1:4 -- gaits/*.json`.
//! This crate is a workspace member outside `default-members`: `cargo test --workspace` keeps
//! it compiling, a plain `cargo build` does not build it.

use anyhow::Context;
use cpg_core::CpgParams;
use nao_walk::spec::{Feedback, GaitFile};

/// The genes of a gait named on the command line: a gait file, or `table4` for the paper's
/// Table 4.
pub fn gait_params(name: &str) -> anyhow::Result<CpgParams> {
    Ok(gait_with_feedback(name)?.0)
}

/// The genes of a gait named on the command line and the feedback it walks with: its
/// replay's, or that of the search that evolved it; open loop for `table4` and for a file of
/// bare genes.
pub fn gait_with_feedback(name: &str) -> anyhow::Result<(CpgParams, Feedback)> {
    if name == "table4" {
        return Ok((CpgParams::TABLE_4, Feedback::OPEN_LOOP));
    }
    let gait = read_gait(name)?;
    let feedback = if gait.knows_its_walk() {
        gait.replay_walk().feedback
    } else {
        Feedback::OPEN_LOOP
    };
    Ok((gait.params, feedback))
}

fn read_gait(name: &str) -> anyhow::Result<GaitFile> {
    let text = std::fs::read_to_string(name).with_context(|| format!("cannot read {name}"))?;
    GaitFile::from_json(&text).with_context(|| format!("{name} is not a gait file"))
}
