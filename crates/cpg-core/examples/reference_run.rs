//! Prints the reference scenario (`reference/scenario.rs`) on the host.
//!
//! The firmware in `crates/cpg-core/firmware` prints the same scenario on a
//! Cortex-M4F under QEMU; `scripts/firmware-test` checks that both print the
//! same text.
//!
//!     cargo run --release -p cpg-core --example reference_run

#[path = "reference/scenario.rs"]
mod scenario;

use std::io::Write as _;

/// Collects `core::fmt` output for stdout.
fn main() -> std::process::ExitCode {
    let mut text = String::new();
    let ran = scenario::run(&mut text);
    let printed = std::io::stdout().write_all(text.as_bytes());
    match (ran, printed) {
        (Ok(()), Ok(())) => std::process::ExitCode::SUCCESS,
        _ => {
            eprintln!("reference_run: the scenario failed");
            std::process::ExitCode::FAILURE
        }
    }
}
