//! `nao-cpg`: the command line of the nao-cpg project.

use std::process::ExitCode;

use clap::parser::ValueSource;
use clap::{CommandFactory, FromArgMatches};
use nao_cpg_cli::{args, commands, preset};

fn main() -> ExitCode {
    let argv = match preset::expand_command_line(std::env::args_os().collect()) {
        Ok(argv) => argv,
        Err(err) => {
            eprintln!("error: {err}");
            return ExitCode::from(2);
        }
    };
    let matches = args::Cli::command().get_matches_from(argv);
    let mut args = match args::Cli::from_arg_matches(&matches) {
        Ok(args) => args,
        Err(e) => e.exit(),
    };
    // Which options were typed, so that a gait file's own settings fill in the rest.
    if let (args::Command::Walk(walk), Some(("walk", m))) =
        (&mut args.command, matches.subcommand())
    {
        walk.given = m
            .ids()
            .filter(|id| m.value_source(id.as_str()) == Some(ValueSource::CommandLine))
            .map(|id| id.to_string())
            .collect();
    }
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
