//! The `nao-cpg` command as a library: its arguments and subcommands, so that the Python
//! bindings run `evolve` with exactly the command's options and outputs.

pub mod args;
mod body;
pub mod commands;
mod live;
mod params_file;
pub mod preset;
pub mod to_spec;
mod workers;
