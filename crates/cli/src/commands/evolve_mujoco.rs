//! A search checked in MuJoCo: MuJoCo runs in the `nao_cpg` Python package, so `nao-cpg
//! evolve` hands such a run, options and folder unchanged, to `python -m nao_cpg.evolve`,
//! which runs the same search (the same Rust walks) and adds the check.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Result, bail};

/// The interpreter to use, if set (the only one tried then).
pub const PYTHON_VAR: &str = "NAO_CPG_PYTHON";

/// What the Python search writes beside the checkpoint of a run it checks in MuJoCo.
pub const TRANSFER_SETTINGS: &str = "transfer.json";

/// Whether the run in `dir` was begun with MuJoCo's check (and so continues with it).
pub fn is_checked_run(dir: &Path) -> bool {
    dir.join(TRANSFER_SETTINGS).exists()
}

/// Runs `python -m nao_cpg.evolve` with this command's own options (`args`: what followed
/// `evolve`), on the first interpreter that imports `nao_cpg` (of this version) and `mujoco`;
/// returns only if it could not be started.
pub fn hand_over(args: &[OsString]) -> Result<()> {
    let python = python()?;
    let mut command = Command::new(&python);
    command.args(["-m", "nao_cpg.evolve"]).args(args);
    #[cfg(unix)]
    {
        use std::os::unix::process::CommandExt;
        // Replaced rather than waited for: its exit status, signals and output are the run's.
        let err = command.exec();
        bail!("cannot run {}: {err}", python.display());
    }
    #[cfg(not(unix))]
    {
        let status = command
            .status()
            .map_err(|e| anyhow::anyhow!("cannot run {}: {e}", python.display()))?;
        std::process::exit(status.code().unwrap_or(2));
    }
}

/// The options that followed `evolve` on this process's command line.
pub fn own_args() -> Vec<OsString> {
    std::env::args_os()
        .skip(1)
        .skip_while(|a| a != "evolve")
        .skip(1)
        .collect()
}

/// The checkout this command was built from (its `.venv` and `scripts/`).
fn checkout() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The interpreters looked at, in order: `$NAO_CPG_PYTHON` alone if set; else the active
/// virtualenv's, this checkout's `.venv` (where `scripts/install-python` puts the package),
/// and `python3` on the PATH.
fn candidates() -> Vec<PathBuf> {
    if let Some(python) = std::env::var_os(PYTHON_VAR) {
        return vec![python.into()];
    }
    let mut found = Vec::new();
    if let Some(venv) = std::env::var_os("VIRTUAL_ENV") {
        found.push(Path::new(&venv).join("bin/python"));
    }
    let venv = checkout().join(".venv/bin/python");
    if venv.exists() {
        found.push(venv);
    }
    found.push("python3".into());
    found
}

/// The first interpreter that can run the search. Where none can and none is named, the
/// checkout's `scripts/install-python` installs the package into its `.venv`, once, so that
/// the default search runs on a fresh machine; otherwise an error says why each could not.
fn python() -> Result<PathBuf> {
    let mut why = Vec::new();
    for python in candidates() {
        match probe(&python) {
            Ok(()) => return Ok(python),
            Err(reason) => why.push(format!("{}: {reason}", python.display())),
        }
    }
    let install = checkout().join("scripts/install-python");
    if std::env::var_os(PYTHON_VAR).is_none() && install.is_file() {
        eprintln!(
            "nao-cpg: no interpreter has the nao_cpg package with MuJoCo ({}); installing them \
             into {} with {} (once)",
            why.join("; "),
            checkout().join(".venv").display(),
            install.display()
        );
        // Its progress on stderr: stdout is the search's summary.
        let status = Command::new(&install)
            .stdout(std::io::stderr())
            .status()
            .map_err(|e| anyhow::anyhow!("cannot run {}: {e}", install.display()))?;
        let venv = checkout().join(".venv/bin/python");
        match probe(&venv) {
            Ok(()) if status.success() => return Ok(venv),
            Ok(()) => why.push(format!("{} failed ({status})", install.display())),
            Err(reason) => why.push(format!("after {}: {reason}", install.display())),
        }
    }
    bail!(
        "MuJoCo's check runs in the nao_cpg Python package {} with `mujoco`, and no \
         interpreter here has it ({}). Install it (`scripts/install-python` builds it into \
         .venv; or `pip install ./crates/py-bindings mujoco`), name one with {PYTHON_VAR}=PATH, \
         or run the paper's search, Rapier's alone: --preset paper",
        env!("CARGO_PKG_VERSION"),
        why.join("; ")
    )
}

/// Whether `python` imports `nao_cpg` of this version and `mujoco`.
fn probe(python: &Path) -> Result<(), String> {
    let out = Command::new(python)
        .args([
            "-c",
            "import sys, nao_cpg, mujoco; sys.stdout.write(nao_cpg.__version__)",
        ])
        .output()
        .map_err(|e| format!("cannot run it ({e})"))?;
    if !out.status.success() {
        let stderr = String::from_utf8_lossy(&out.stderr);
        let last = stderr.lines().rev().find(|l| !l.trim().is_empty());
        return Err(last.unwrap_or("it failed").trim().to_owned());
    }
    let version = String::from_utf8_lossy(&out.stdout);
    if version != env!("CARGO_PKG_VERSION") {
        return Err(format!(
            "its nao_cpg is {version}, this command {}",
            env!("CARGO_PKG_VERSION")
        ));
    }
    Ok(())
}
