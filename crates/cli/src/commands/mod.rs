//! One module per subcommand.

use std::process::ExitCode;

use anyhow::Result;

use crate::args::{Cli, Command};

mod csv;
mod network;
mod oscillator;

/// Runs the parsed command line.
pub fn run(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Oscillator(args) => oscillator::run(&args),
        Command::Network(args) => network::run(&args),
    }?;
    Ok(ExitCode::SUCCESS)
}
