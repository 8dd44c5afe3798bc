//! The command line, as clap derive types; the doc comments are the help.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

/// CPG locomotion for a simulated NAO humanoid: Matsuoka oscillators, a
/// feedback CPG network, and a genetic algorithm that tunes it
/// (Cristiano, Puig & García, ROBOT 2013).
#[derive(Debug, Parser)]
#[command(name = "nao-cpg", version, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Integrate one Table 1 oscillator and write its state and output as CSV (the paper's Fig. 2).
    ///
    /// Columns: t, u1, v1, u2, v2, output.
    ///
    /// Example: nao-cpg oscillator --kf 0.2 --seconds 5 --csv fig2.csv
    Oscillator(OscillatorArgs),
    /// Run the CPG network open loop and write the pacemaker and the 12 joint targets as CSV.
    ///
    /// Columns: t, pacemaker, then one per driven joint by NAOqi name (radians).
    ///
    /// Example: nao-cpg network --params best.json --seconds 10 --csv targets.csv
    Network(NetworkArgs),
}

/// Where a CSV goes and how finely it is sampled.
#[derive(Debug, Args)]
pub struct CsvOut {
    /// Output CSV file; `-` writes to standard output.
    #[arg(long, value_name = "FILE")]
    pub csv: PathBuf,
    /// Simulated duration in seconds.
    #[arg(long, default_value_t = 10.0, value_name = "T")]
    pub seconds: f64,
    /// Integration step in seconds (fixed-step Runge–Kutta 4).
    #[arg(long, default_value_t = 0.001, value_name = "DT")]
    pub dt: f32,
}

#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct OscillatorArgs {
    /// Frequency gain k_f (eq. 5); Table 1 gives 0.2193, k_f = 0.2 gives 2.28 Hz.
    #[arg(long, default_value_t = 0.2193, value_name = "K")]
    pub kf: f32,
    #[command(flatten)]
    pub out: CsvOut,
}

#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct NetworkArgs {
    /// CPG parameters as JSON (the 11 genes, e.g. an `evolve` run's best.json); default: the paper's Table 4.
    #[arg(long, value_name = "FILE")]
    pub params: Option<PathBuf>,
    #[command(flatten)]
    pub out: CsvOut,
}
