//! One module per subcommand.

use std::process::ExitCode;

use anyhow::Result;

use crate::args::{Cli, Command};

mod csv;
pub mod evolve;
mod evolve_live;
mod evolve_mujoco;
mod gaits;
mod network;
mod oscillator;
pub mod robustness;
mod walk;

/// Runs the parsed command line.
pub fn run(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Oscillator(args) => oscillator::run(&args),
        Command::Network(args) => network::run(&args),
        Command::Urdf => {
            print!("{}", nao_sim::nao::urdf_string());
            Ok(())
        }
        Command::Walk(args) => walk::run(&args),
        Command::Evolve(args) => evolve::run(&args),
        Command::Robustness(args) => robustness::run(args),
        Command::Gaits(args) => gaits::run(&args),
    }?;
    Ok(ExitCode::SUCCESS)
}
