//! `nao-cpg`: the command line of the nao-cpg project.

use std::process::ExitCode;

use clap::Parser;
use nao_cpg_cli::{args, commands};

fn main() -> ExitCode {
    let args = args::Cli::parse();
    match commands::run(args) {
        Ok(code) => code,
        Err(err) => {
            eprintln!("error: {err}");
            for cause in err.chain().skip(1) {
                eprintln!("  caused by: {cause}");
            }
            ExitCode::from(2)
        }
    }
}
