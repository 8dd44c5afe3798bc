//! `nao-cpg walk`: one simulated walk and its metrics, optionally recorded to MCAP and plotted.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow};
use cpg_core::Topology;
use nao_cpg_plots::{Obstacle, PhaseReset, Size, TorsoPath, phase_reset, torso_path};
use nao_record::{LiveServer, Outputs, RecordError, Recorder, RecordingStats};
use nao_sim::{ObstacleCourse, ObstacleShape};
use nao_walk::firmware::FirmwareReport;
use nao_walk::spec::{Experiment, Feedback, GaitFile, Ground, WalkSpec, name_of};
use nao_walk::{StepView, WalkConfig, walk_with};
use serde_json::{Value, json};

use crate::args::WalkArgs;
use crate::live::{self, Pacer};
use crate::{body, params_file, to_spec};

/// The walk asked for: the gait's own (its replay, or its evaluation on its first course), with
/// each option typed on the command line overriding its part.
fn walk_spec(args: &WalkArgs, gait: &GaitFile) -> Result<WalkSpec> {
    let given = |id: &str| args.given.iter().any(|g| g == id);
    let mut spec = gait.replay_walk();
    if given("seconds") {
        spec.seconds = args.seconds;
    }
    let f = &args.feedback;
    let fb = &mut spec.feedback;
    if args.open_loop {
        *fb = Feedback::OPEN_LOOP;
    } else {
        if args.closed_loop {
            fb.phase_reset = true;
            fb.pose_control = true;
        }
        let defaults = f.feedback();
        for (id, on) in [
            ("no_phase_reset", &mut fb.phase_reset),
            ("no_pose_control", &mut fb.pose_control),
        ] {
            if given(id) {
                *on = false;
            }
        }
        if given("k1") {
            fb.k1 = defaults.k1;
        }
        if given("ki") {
            fb.ki = defaults.ki;
        }
        if given("gyro") {
            fb.gyro = defaults.gyro;
        }
        if given("pose_reference") {
            fb.pose_reference_s = defaults.pose_reference_s;
        }
        if given("reset_method") {
            fb.reset_method = defaults.reset_method;
        }
    }
    if let Some(path) = &args.terrain {
        spec.ground = Ground::Course(
            ObstacleCourse::from_file(path)
                .with_context(|| format!("cannot load the terrain {}", path.display()))?,
        );
    } else if let Some(n) = args.obstacles {
        spec.ground = Ground::Random(to_spec::random_course(
            args.seed,
            n,
            args.max_height,
            args.course_length,
        ));
    } else if args.flat {
        spec.ground = Ground::Flat;
    }
    if args.no_stop_on_fall {
        spec.stop_on_fall = false;
    }
    Ok(spec)
}

/// The gait of `--params` or `--preset`, and a name for it.
fn gait(args: &WalkArgs) -> Result<(GaitFile, String)> {
    match (&args.params, args.preset) {
        (Some(path), _) => Ok((params_file::load_gait(path)?, path.display().to_string())),
        (None, preset) => Ok((preset.gait(), format!("preset {}", name_of(&preset)))),
    }
}

/// What the plots need from each step of the walk.
#[derive(Debug, Default)]
struct PhaseTrace {
    pacemaker: usize,
    data: PhaseReset,
}

impl PhaseTrace {
    fn new() -> Self {
        PhaseTrace {
            pacemaker: Topology::paper().pacemaker(),
            data: PhaseReset::default(),
        }
    }

    fn push(&mut self, step: &StepView<'_>) {
        let d = &mut self.data;
        d.time.push(step.time_s);
        d.pacemaker
            .push(f64::from(step.control.network.output(self.pacemaker)));
        d.left_force.push(f64::from(step.sensors.foot_total[0]));
        d.right_force.push(f64::from(step.sensors.foot_total[1]));
        if step.control.reset_started {
            d.hold_starts.push(step.time_s);
        }
        if step.control.reset.released {
            d.releases.push(step.time_s);
        }
    }
}

/// A recording or a stream in progress; the first error stops it and is reported after the
/// walk.
struct Recording<'a> {
    path: Option<&'a Path>,
    recorder: Recorder,
    error: Option<RecordError>,
}

/// What failed: the file, or the stream when there is none.
fn output_context(path: Option<&Path>) -> String {
    match path {
        Some(path) => format!("cannot record to {}", path.display()),
        None => "cannot stream the walk".to_owned(),
    }
}

pub fn run(args: &WalkArgs) -> Result<()> {
    let (gait, source) = gait(args)?;
    let params = gait.params;
    let spec = walk_spec(args, &gait)?;
    if args.print_spec {
        println!("{}", Experiment::walk(spec).to_json());
        return Ok(());
    }
    let model = body::model(&args.body)?;
    let config = spec
        .config()
        .context("invalid walk settings")
        .map_err(to_spec::name_option)?;
    if args.params.is_none() {
        eprintln!("walking {source}: {}", args.preset.about());
    } else if !gait.knows_its_walk() {
        eprintln!(
            "{source} records no spec: walking the paper's feedback on flat ground unless options say otherwise"
        );
    } else if args.given.is_empty() || args.given == ["params"] {
        eprintln!(
            "replaying {source}: {} s, {}, {} ({})",
            spec.seconds,
            spec.feedback.loop_name(),
            spec.ground.describe(),
            spec.physics.describe()
        );
    }

    // The outputs are opened before the walk, so that a bad path fails at once.
    if let Some(dir) = &args.plot {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create the plot folder {}", dir.display()))?;
    }
    let server = args.live.live.map(live::serve).transpose()?;
    let outputs = match (&args.record, &server) {
        (Some(path), Some(server)) => Some(Outputs::file(path).and_live(server)),
        (Some(path), None) => Some(Outputs::file(path)),
        (None, Some(server)) => Some(Outputs::live(server)),
        (None, None) => None,
    };
    let mut recording = match outputs {
        Some(outputs) => {
            let path = args.record.as_deref();
            let recorder = Recorder::new(outputs, &model, &config.sim)
                .with_context(|| output_context(path))?;
            Some(Recording {
                path,
                recorder: recorder.record_every(args.record_every as usize),
                error: None,
            })
        }
        None => None,
    };
    let mut trace = args.plot.as_ref().map(|_| PhaseTrace::new());
    let mut simulated_s = 0.0;
    let pacer = server.as_ref().map(|_| Pacer::new(args.live.speed));

    let controller = args.controller.controller();
    let out = walk_with(&model, params, &config, &controller, &mut |step| {
        simulated_s = step.time_s;
        if let Some(r) = recording.as_mut().filter(|r| r.error.is_none()) {
            r.error = r.recorder.record(step).err();
        }
        if let Some(t) = trace.as_mut() {
            t.push(step);
        }
        if let Some(p) = &pacer {
            p.wait_until(step.time_s);
        }
    })
    .context("the walk failed")?;
    let wall_s = pacer.as_ref().map(Pacer::elapsed_s);

    let recorded = match recording {
        Some(r) => Some(finish_recording(r, simulated_s, args.record_every)?),
        None => None,
    };
    let streamed = match (server, &recorded, wall_s) {
        (Some(server), Some(r), Some(wall_s)) => {
            Some(Streamed::stop(server, r, wall_s, args.live.speed))
        }
        _ => None,
    };
    let plots = match (&args.plot, trace) {
        (Some(dir), Some(trace)) => write_plots(
            dir,
            trace.data,
            &out.metrics.torso_path,
            &config,
            args.size.plot_size,
        )?,
        _ => Vec::new(),
    };

    let m = &out.metrics;
    if args.json {
        let mut value = json!({
            "distance_m": m.distance_m,
            "velocity_mps": m.velocity_mps,
            "lateral_deviation_m": m.lateral_deviation_m,
            "max_lateral_deviation_m": m.max_lateral_deviation_m,
            "duration_s": m.duration_s,
            "fell": m.fell,
            "fall_time_s": m.fall_time_s,
            "strongly_oscillates": m.strongly_oscillates,
            "swing_clearance_m": m.swing_clearance_m,
            "swings": m.swings,
            "forward_slip_m": m.forward_slip_m,
            "swing_advance_m": m.swing_advance_m,
            "fitness": out.fitness,
            "phase_resets": out.phase_resets,
            "closed_loop": spec.feedback.is_closed_loop(),
            "obstacles": config.sim.terrain.obstacles.len(),
        });
        if let Some(r) = recorded.as_ref().filter(|r| r.path.is_some()) {
            value["recording"] = r.json();
        }
        if let Some(s) = &streamed {
            value["live"] = s.json();
        }
        if !plots.is_empty() {
            value["plots"] = json!(plots);
        }
        if let Some(f) = &out.firmware {
            value["firmware"] = firmware_json(f);
        }
        println!("{value}");
    } else {
        println!(
            "walked {:.3} m in {:.2} s: {:.3} m/s, lateral deviation {:.3} m",
            m.distance_m, m.duration_s, m.velocity_mps, m.lateral_deviation_m
        );
        match m.fall_time_s {
            Some(t) => println!("fell at {t:.2} s"),
            None => println!("did not fall"),
        }
        println!(
            "swing clearance {:.1} mm, mean of {} swings",
            m.swing_clearance_m * 1e3,
            m.swings
        );
        println!(
            "strongly oscillates: {}; phase resets: {}; fitness {:.3} ({})",
            m.strongly_oscillates,
            out.phase_resets,
            out.fitness,
            spec.feedback.loop_name()
        );
        if let Some(f) = &out.firmware {
            println!("{}", firmware_text(f));
        }
        if let Some(r) = recorded.as_ref().filter(|r| r.path.is_some()) {
            eprintln!("{}", r.text());
        }
        if let Some(s) = &streamed {
            eprintln!("{}", s.text());
        }
        if !plots.is_empty() {
            let names: Vec<_> = plots.iter().map(|p| p.display().to_string()).collect();
            eprintln!("plotted {}", names.join(", "));
        }
    }
    Ok(())
}

/// The Cortex-M4's clock the time estimates are for, MHz (an STM32F4's).
const M4_MHZ: f64 = 168.0;

fn firmware_text(f: &FirmwareReport) -> String {
    let h = &f.hello;
    let mut text = format!(
        "controller: firmware (emulated Cortex-M4F), {} steps; state: Pilot {} B, CpgController<{}> {} B",
        f.ticks.len(),
        h.pilot_bytes,
        h.oscillators,
        h.controller_bytes
    );
    if let Some(m) = &f.memory {
        text += &format!(
            ", stack high-water {} B, static RAM {} B",
            m.stack_bytes, m.static_bytes
        );
    }
    if let Some([min, median, max]) = f.instructions_per_step() {
        text += &format!(
            "\ninstructions per control step: median {median}, min {min}, max {max} \
             (~{:.0} us median, {:.0} us max at {M4_MHZ} MHz and 1 cycle per instruction)",
            median as f64 / M4_MHZ,
            max as f64 / M4_MHZ
        );
    }
    text
}

fn firmware_json(f: &FirmwareReport) -> Value {
    let h = &f.hello;
    let instructions = f.instructions_per_step().map(|[min, median, max]| {
        json!({"min": min, "median": median, "max": max,
               "median_us_at_168_mhz": median as f64 / M4_MHZ,
               "max_us_at_168_mhz": max as f64 / M4_MHZ})
    });
    json!({
        "steps": f.ticks.len(),
        "protocol_version": h.version,
        "pilot_bytes": h.pilot_bytes,
        "controller_bytes": h.controller_bytes,
        "instructions_per_tick": h.instructions_per_tick,
        "instructions_per_step": instructions,
        "stack_bytes": f.memory.map(|m| m.stack_bytes),
        "static_bytes": f.memory.map(|m| m.static_bytes),
    })
}

/// A finished recording, for the report.
struct Recorded {
    path: Option<PathBuf>,
    stats: RecordingStats,
    simulated_s: f64,
    every: u32,
}

impl Recorded {
    fn bytes_per_second(&self) -> Option<f64> {
        (self.simulated_s > 0.0).then(|| self.stats.bytes as f64 / self.simulated_s)
    }

    fn json(&self) -> Value {
        json!({
            "path": self.path,
            "steps": self.stats.steps,
            "messages": self.stats.messages,
            "bytes": self.stats.bytes,
            "simulated_s": self.simulated_s,
            "bytes_per_simulated_s": self.bytes_per_second(),
            "record_every": self.every,
        })
    }

    fn text(&self) -> String {
        let path = self.path.as_deref().unwrap_or(Path::new("-"));
        let rate = match self.bytes_per_second() {
            Some(b) => format!("{:.1} KiB per simulated second", b / 1024.0),
            None => "no simulated time".to_owned(),
        };
        format!(
            "recorded {}: {} steps, {} messages, {} bytes over {:.3} simulated s ({rate})",
            path.display(),
            self.stats.steps,
            self.stats.messages,
            self.stats.bytes,
            self.simulated_s,
        )
    }
}

fn finish_recording(r: Recording<'_>, simulated_s: f64, every: u32) -> Result<Recorded> {
    let context = || output_context(r.path);
    if let Some(e) = r.error {
        // Close what was written; the first error is the one to report.
        let _ = r.recorder.finish();
        return Err(anyhow!(e)).with_context(context);
    }
    let stats = r.recorder.finish().with_context(context)?;
    Ok(Recorded {
        path: r.path.map(Path::to_path_buf),
        stats,
        simulated_s,
        every,
    })
}

/// A finished stream, for the report.
struct Streamed {
    url: String,
    messages: u64,
    wall_s: f64,
    speed: f64,
}

impl Streamed {
    /// Stops the server (its clients are disconnected) once the walk is over.
    fn stop(server: LiveServer, recorded: &Recorded, wall_s: f64, speed: f64) -> Self {
        let url = format!("ws://{}", server.local_addr());
        server.stop();
        Streamed {
            url,
            messages: recorded.stats.streamed,
            wall_s,
            speed,
        }
    }

    fn json(&self) -> Value {
        json!({
            "url": self.url,
            "messages": self.messages,
            "wall_s": self.wall_s,
            "speed": self.speed,
        })
    }

    fn text(&self) -> String {
        format!(
            "streamed {} messages on {} over {:.2} s at {}x real time",
            self.messages, self.url, self.wall_s, self.speed
        )
    }
}

fn shape_name(shape: ObstacleShape) -> &'static str {
    match shape {
        ObstacleShape::Round => "round",
        ObstacleShape::Triangular => "triangular",
        ObstacleShape::Rectangular => "rectangular",
    }
}

/// Writes Fig. 7 and the torso's path into `dir`, PNG and SVG; returns the files written.
fn write_plots(
    dir: &Path,
    reset: PhaseReset,
    torso: &[[f64; 4]],
    config: &WalkConfig,
    size: Size,
) -> Result<Vec<PathBuf>> {
    let path = TorsoPath {
        x: torso.iter().map(|s| s[1]).collect(),
        y: torso.iter().map(|s| s[2]).collect(),
        obstacles: config
            .sim
            .terrain
            .obstacles
            .iter()
            .map(|o| Obstacle {
                x: o.x,
                y: o.y,
                width: o.effective_width(),
                length: o.length,
                label: shape_name(o.shape).to_owned(),
            })
            .collect(),
    };
    let mut written = Vec::new();
    for ext in ["png", "svg"] {
        let file = dir.join(format!("phase_reset.{ext}"));
        phase_reset(&reset, &file, size)
            .with_context(|| format!("cannot plot {}", file.display()))?;
        written.push(file);
        let file = dir.join(format!("torso_path.{ext}"));
        torso_path(&path, &file, size)
            .with_context(|| format!("cannot plot {}", file.display()))?;
        written.push(file);
    }
    Ok(written)
}
