//! The controller firmware, on QEMU's emulated Cortex-M4F, walking the simulated NAO: the same
//! walk as the host's controller, bit for bit, and every failure of the link a named error in
//! bounded time.
//!
//! Needs `qemu-system-arm` and the image `scripts/build-firmware` builds (or `NAO_CPG_FIRMWARE`);
//! without them the tests skip, unless `NAO_CPG_REQUIRE_TOOLS=1`, when they fail.

use std::path::PathBuf;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use cpg_core::feedback::GyroFeedback;
use cpg_core::{ControllerConfig, ControllerStep, CpgParams, PAPER_OSCILLATORS};
use nao_sim::{CourseSpec, ObstacleCourse};
use nao_walk::firmware::{FirmwareError, FirmwareOptions, default_image};
use nao_walk::{Controller, WalkConfig, WalkError, WalkOutcome, walk_with};

/// One emulator at a time: the test that kills QEMU finds it among this process's children.
static QEMU: Mutex<()> = Mutex::new(());

fn image() -> Option<PathBuf> {
    let elf = default_image();
    let qemu = std::process::Command::new("qemu-system-arm")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if elf.is_file() && qemu {
        return Some(elf);
    }
    let why = format!(
        "firmware test needs qemu-system-arm ({}) and the image {} (scripts/build-firmware)",
        if qemu { "found" } else { "missing" },
        elf.display()
    );
    assert!(std::env::var_os("NAO_CPG_REQUIRE_TOOLS").is_none(), "{why}");
    eprintln!("skipped: {why}");
    None
}

/// A shipped gait closed loop: phase resetting, pose control and gyro feedback, on an
/// obstacle course (`nao-cpg walk --params gaits/jump-gait.json --closed-loop --gyro 0.06
/// --pose-reference 2 --obstacles 3 --seed 1 --max-height 0.008`: 16 s without a fall, 7 phase
/// resets).
fn gait_on_course(seconds: f64) -> (CpgParams, WalkConfig) {
    let text = include_str!("../../../gaits/jump-gait.json");
    let json: serde_json::Value = serde_json::from_str(text).unwrap();
    let params: CpgParams = serde_json::from_value(json["params"].clone()).unwrap();
    let mut config = WalkConfig {
        seconds,
        control: ControllerConfig {
            gyro: GyroFeedback::new(0.06).unwrap(),
            ..ControllerConfig::default()
        },
        ..WalkConfig::default()
    };
    let spec = CourseSpec {
        height_range: (0.002, 0.008),
        ..CourseSpec::default()
    };
    // Eq. 7 against the gait's own mean pitch: against the stand pose's this gait falls at 3.2 s.
    config.pose_reference_s = 2.0;
    config.sim.terrain = ObstacleCourse::random(1, 3, &spec);
    (params, config)
}

type Trace = Vec<(Vec<u32>, ControllerStep<PAPER_OSCILLATORS>)>;

fn walk_traced(
    params: CpgParams,
    config: &WalkConfig,
    controller: &Controller,
) -> (Result<WalkOutcome, WalkError>, Trace) {
    let model = nao_sim::nao::model().unwrap();
    let mut trace = Trace::new();
    let out = walk_with(&model, params, config, controller, &mut |view| {
        let targets = view.targets.iter().map(|t| t.to_bits()).collect();
        trace.push((targets, *view.control));
    });
    (out, trace)
}

#[test]
fn the_firmware_walks_as_the_host_does_bit_for_bit() {
    let _one = QEMU.lock().unwrap_or_else(|e| e.into_inner());
    let Some(elf) = image() else { return };
    let (params, config) = gait_on_course(16.0);
    let (host, host_trace) = walk_traced(params, &config, &Controller::Host);
    let firmware = Controller::Firmware(FirmwareOptions::new(elf));
    let (mcu, mcu_trace) = walk_traced(params, &config, &firmware);
    let (host, mcu) = (host.unwrap(), mcu.unwrap());
    let report = mcu.firmware.clone().expect("the firmware's report");
    println!(
        "{} control steps; host: {:.3} m, fell {}, {} resets; firmware the same: {}",
        host_trace.len(),
        host.metrics.distance_m,
        host.metrics.fell,
        host.phase_resets,
        host.metrics == mcu.metrics
    );
    // The feedback acted: the comparison covers every path of the controller.
    assert!(host.phase_resets >= 1, "no phase reset in the walk");
    assert!(
        host_trace
            .iter()
            .any(|(_, s)| s.pose.is_some_and(|p| p.error != 0.0))
    );
    assert!(
        host_trace
            .iter()
            .any(|(_, s)| s.gyro.is_some_and(|g| g != 0.0))
    );
    assert!(
        host_trace.len() >= 300,
        "a walk of {} steps",
        host_trace.len()
    );
    assert_eq!(host_trace.len(), mcu_trace.len());
    for (i, (h, m)) in host_trace.iter().zip(&mcu_trace).enumerate() {
        assert_eq!(h.0, m.0, "joint targets differ at control step {i}");
        assert_eq!(h.1, m.1, "controller step {i} differs");
    }
    assert_eq!(host.metrics, mcu.metrics);
    assert_eq!(host.phase_resets, mcu.phase_resets);
    assert_eq!(host.fitness.to_bits(), mcu.fitness.to_bits());
    assert_eq!(report.ticks.len(), mcu_trace.len());
    assert!(report.hello.instructions_per_tick > 0, "{:?}", report.hello);
    assert!(report.ticks.iter().all(|&t| t > 0));
    let memory = report.memory.expect("the firmware's memory report");
    assert!(
        (1024..64 * 1024).contains(&memory.stack_bytes),
        "{memory:?}"
    );
}

/// The walk's error, and how long it took to come.
fn failure(options: FirmwareOptions) -> (String, Duration) {
    let (params, config) = gait_on_course(2.0);
    let start = Instant::now();
    let (out, _) = walk_traced(params, &config, &Controller::Firmware(options));
    let err = out.expect_err("the walk must fail");
    assert!(matches!(err, WalkError::Firmware(_)), "{err:?}");
    (err.to_string(), start.elapsed())
}

#[test]
fn a_corrupted_request_is_refused_by_the_image() {
    let _one = QEMU.lock().unwrap_or_else(|e| e.into_inner());
    let Some(elf) = image() else { return };
    let options = FirmwareOptions {
        corrupt_step: Some(20),
        ..FirmwareOptions::new(elf)
    };
    let (msg, _) = failure(options);
    assert!(
        msg.contains("at control step 20") && msg.contains("damaged"),
        "{msg}"
    );
}

#[test]
fn a_lost_request_is_a_timeout_naming_the_step() {
    let _one = QEMU.lock().unwrap_or_else(|e| e.into_inner());
    let Some(elf) = image() else { return };
    let options = FirmwareOptions {
        lose_step: Some(30),
        reply_timeout: Duration::from_millis(500),
        ..FirmwareOptions::new(elf)
    };
    let (msg, took) = failure(options);
    assert!(
        msg.contains("no reply") && msg.contains("at control step 30 within 500 ms"),
        "{msg}"
    );
    assert!(took < Duration::from_secs(20), "took {took:?}");
}

#[test]
fn another_protocol_version_is_refused() {
    let _one = QEMU.lock().unwrap_or_else(|e| e.into_inner());
    let Some(elf) = image() else { return };
    let options = FirmwareOptions {
        announce_version: cpg_link::VERSION + 1,
        ..FirmwareOptions::new(elf)
    };
    let (msg, _) = failure(options);
    let expected = format!(
        "protocol version {}, the host announced {}",
        cpg_link::VERSION,
        cpg_link::VERSION + 1
    );
    assert!(
        msg.contains("handshake") && msg.contains(&expected),
        "{msg}"
    );
}

#[test]
fn a_hung_emulator_is_a_timeout() {
    let _one = QEMU.lock().unwrap_or_else(|e| e.into_inner());
    let Some(elf) = image() else { return };
    // `-S`: QEMU starts with its CPU stopped, so the image never answers.
    let options = FirmwareOptions {
        qemu_args: vec!["-S".into()],
        start_timeout: Duration::from_millis(1500),
        ..FirmwareOptions::new(elf)
    };
    let (msg, took) = failure(options);
    assert!(
        msg.contains("no reply") && msg.contains("handshake") && msg.contains("1500 ms"),
        "{msg}"
    );
    assert!(took < Duration::from_secs(20), "took {took:?}");
}

#[test]
fn a_killed_emulator_is_reported() {
    let _one = QEMU.lock().unwrap_or_else(|e| e.into_inner());
    let Some(elf) = image() else { return };
    let (params, config) = gait_on_course(4.0);
    let mut killed = None;
    let mut steps = 0;
    let (out, _) = {
        let model = nao_sim::nao::model().unwrap();
        let firmware = Controller::Firmware(FirmwareOptions::new(elf));
        let mut observe = |_: &nao_walk::StepView<'_>| {
            steps += 1;
            if steps == 50 {
                let pid = qemu_child().expect("QEMU among this process's children");
                let status = std::process::Command::new("kill")
                    .args(["-KILL", &pid.to_string()])
                    .status()
                    .unwrap();
                assert!(status.success());
                killed = Some(Instant::now());
            }
        };
        (
            walk_with(&model, params, &config, &firmware, &mut observe),
            (),
        )
    };
    let err = out.expect_err("the walk must fail");
    let took = killed.expect("QEMU was killed").elapsed();
    let msg = err.to_string();
    assert!(
        msg.contains("QEMU exited") && msg.contains("signal: 9"),
        "{msg}"
    );
    assert!(took < Duration::from_secs(20), "took {took:?}");
    assert!(matches!(
        err,
        WalkError::Firmware(FirmwareError::Exited { .. })
    ));
}

#[test]
fn an_image_that_is_not_the_controller_is_named() {
    let _one = QEMU.lock().unwrap_or_else(|e| e.into_inner());
    let Some(elf) = image() else { return };
    // The reference scenario's image: it prints over semihosting and exits.
    let scenario = elf.with_file_name("cpg-core-firmware");
    let options = FirmwareOptions {
        reply_timeout: Duration::from_secs(5),
        ..FirmwareOptions::new(scenario)
    };
    let (msg, _) = failure(options);
    assert!(
        msg.contains("QEMU exited") && msg.contains("handshake"),
        "{msg}"
    );
}

#[test]
fn a_missing_image_or_emulator_is_named() {
    let (msg, _) = failure(FirmwareOptions::new("/nonexistent/controller.elf"));
    assert!(
        msg.contains("no controller image at /nonexistent/controller.elf"),
        "{msg}"
    );
    let Some(elf) = image() else { return };
    let options = FirmwareOptions {
        qemu: "/nonexistent/qemu-system-arm".into(),
        ..FirmwareOptions::new(elf)
    };
    let (msg, _) = failure(options);
    assert!(
        msg.contains("cannot start /nonexistent/qemu-system-arm"),
        "{msg}"
    );
}

/// The pid of this process's `qemu-system-arm` child.
fn qemu_child() -> Option<u32> {
    let me = std::process::id().to_string();
    std::fs::read_dir("/proc")
        .ok()?
        .flatten()
        .find_map(|entry| {
            let stat = std::fs::read_to_string(entry.path().join("stat")).ok()?;
            // pid (comm) state ppid ...: comm may hold spaces, so split after its ')'.
            let (head, tail) = stat.rsplit_once(')')?;
            let comm = head.split_once('(')?.1;
            let ppid = tail.split_whitespace().nth(1)?;
            (comm.starts_with("qemu-system-arm") && ppid == me)
                .then(|| entry.file_name().to_str()?.parse().ok())
                .flatten()
        })
}
