//! `nao-cpg walk` and `robustness` with `--controller firmware`: the controller image on QEMU
//! gives the host's walk, prints its figures, and a bad `--controller` is a clear error.
//!
//! Needs qemu-system-arm and the image scripts/build-firmware builds (or `NAO_CPG_FIRMWARE`):
//! skipped without them, failed if `NAO_CPG_REQUIRE_TOOLS=1`.

mod common;

use common::{fails, ok};

fn firmware() -> Option<String> {
    let elf = nao_walk::firmware::default_image();
    if elf.is_file() {
        return Some(format!("firmware={}", elf.display()));
    }
    let why = format!(
        "no controller image at {} (scripts/build-firmware)",
        elf.display()
    );
    assert!(!common::tools_required(), "{why}");
    eprintln!("skipped: {why}");
    None
}

/// The firmware-controller options: the image, and a reply timeout long enough for a loaded
/// machine to boot the emulator (these tests are about the walk, not the latency).
fn on_firmware<'a>(args: &mut Vec<&'a str>, controller: &'a str) {
    args.extend(["--controller", controller, "--firmware-timeout", "30000"]);
}

fn json(text: &str) -> serde_json::Value {
    serde_json::from_str(text).unwrap()
}

#[test]
fn walk_with_the_firmware_is_the_host_walk_and_reports_the_mcu() {
    let Some(controller) = firmware() else { return };
    let dir = tempfile::tempdir().unwrap();
    let walk = [
        "walk",
        "--preset",
        "table4",
        "--seconds",
        "4",
        "--obstacles",
        "3",
        "--seed",
        "1",
        "--gyro",
        "0.06",
        "--json",
    ];
    let host = json(&ok(dir.path(), &walk));
    let mut args = walk.to_vec();
    on_firmware(&mut args, &controller);
    let mcu = json(&ok(dir.path(), &args));
    for key in [
        "distance_m",
        "lateral_deviation_m",
        "duration_s",
        "fell",
        "phase_resets",
        "fitness",
    ] {
        assert_eq!(host[key], mcu[key], "{key}");
    }
    assert!(host.get("firmware").is_none());
    let f = &mcu["firmware"];
    let steps = (mcu["duration_s"].as_f64().unwrap() / 0.01).round() as u64;
    assert_eq!(f["steps"].as_u64(), Some(steps), "{f}");
    assert_eq!(
        f["protocol_version"].as_u64(),
        Some(u64::from(cpg_link::VERSION))
    );
    assert_eq!(f["controller_bytes"].as_u64(), Some(988), "{f}");
    let median = f["instructions_per_step"]["median"].as_u64().unwrap();
    let max = f["instructions_per_step"]["max"].as_u64().unwrap();
    assert!((1_000..1_000_000).contains(&median) && max >= median, "{f}");
    assert!(f["stack_bytes"].as_u64().is_some_and(|b| b > 1024), "{f}");

    let mut text = walk[..walk.len() - 1].to_vec();
    on_firmware(&mut text, &controller);
    let out = ok(dir.path(), &text);
    assert!(
        out.contains("controller: firmware (emulated Cortex-M4F)"),
        "{out}"
    );
    assert!(
        out.contains("instructions per control step: median"),
        "{out}"
    );
}

#[test]
fn robustness_with_the_firmware_is_the_host_run() {
    let Some(controller) = firmware() else { return };
    let dir = tempfile::tempdir().unwrap();
    let run = [
        "robustness",
        "--courses",
        "2",
        "--obstacles",
        "3",
        "--seconds",
        "3",
        "--seed",
        "4",
        "--json",
    ];
    let host = json(&ok(dir.path(), &run));
    let mut args = run.to_vec();
    on_firmware(&mut args, &controller);
    let mcu = json(&ok(dir.path(), &args));
    assert_eq!(host["runs"], mcu["runs"]);
}

#[test]
fn a_bad_controller_is_named() {
    let dir = tempfile::tempdir().unwrap();
    fails(
        dir.path(),
        &["walk", "--controller", "fpga"],
        "neither `host`, `firmware` nor `firmware=ELF`",
    );
    fails(
        dir.path(),
        &["walk", "--controller", "firmware="],
        "neither",
    );
    fails(
        dir.path(),
        &[
            "walk",
            "--seconds",
            "1",
            "--controller",
            "firmware=/nonexistent/image.elf",
        ],
        "no controller image at /nonexistent/image.elf",
    );
    fails(
        dir.path(),
        &[
            "robustness",
            "--courses",
            "1",
            "--seconds",
            "1",
            "--controller",
            "firmware=/nonexistent/image.elf",
        ],
        "no controller image at /nonexistent/image.elf",
    );
}
