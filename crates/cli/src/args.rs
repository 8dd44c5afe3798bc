//! The command line, as clap derive types; the doc comments are the help.

use std::net::SocketAddr;
use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use cpg_core::ResetMethod;
use ga::{Crossover, Mutation, NegativeFitness, SelectBy};
use nao_cpg_plots::Size;
use nao_walk::spec::Preset;
use nao_walk::{Credit, KeepBy, Robust};

use crate::to_spec::named;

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
    /// Integrate one Table 1 oscillator and write its state and output as CSV, or plot them (the paper's Fig. 2).
    ///
    /// CSV columns: t, u1, v1, u2, v2, output. The plot draws the same five series against time.
    /// At least one of --csv and --plot.
    ///
    /// Examples:
    ///   nao-cpg oscillator --kf 0.2 --seconds 5 --csv fig2.csv
    ///   nao-cpg oscillator --kf 0.2 --seconds 5 --plot fig2.svg --plot-size 1200x600
    #[command(verbatim_doc_comment)]
    Oscillator(OscillatorArgs),
    /// Run the CPG network open loop and write the pacemaker and the 12 joint targets as CSV, or plot the targets.
    ///
    /// CSV columns: t, pacemaker, then one per driven joint by NAOqi name (radians). The plot
    /// stacks three panels: leg pitch joints, leg roll joints, arms. At least one of --csv and
    /// --plot.
    ///
    /// Examples:
    ///   nao-cpg network --params best.json --seconds 10 --csv targets.csv
    ///   nao-cpg network --seconds 4 --csv - --plot targets.png
    #[command(verbatim_doc_comment)]
    Network(NetworkArgs),
    /// Print the built-in NAO H25 V5 model as URDF.
    ///
    /// Example: nao-cpg urdf > nao.urdf && check_urdf nao.urdf
    #[command(verbatim_doc_comment)]
    Urdf,
    /// Walk the simulated NAO with the CPG and print the walk's metrics; optionally record it for Foxglove and plot it.
    ///
    /// Walks a gait file's own walk (its duration, feedback, ground and physics; without
    /// --params the project's best gait with its gyro feedback), each option given replacing
    /// its part; --print-spec shows the result as JSON.
    ///
    /// --record writes an MCAP file (zstd chunks) that Foxglove opens as is: in a 3D panel with
    /// the fixed frame `world`, /tf moves the robot's links and /scene draws them, the ground and
    /// the obstacles; /joints/angles, /joints/targets, /cpg/outputs, /fsr, /imu and
    /// /cpg/phase_reset are JSON for the Plot and Raw Messages panels. The recording's size is
    /// printed on stderr (with --json: in the "recording" object).
    ///
    /// --plot DIR writes phase_reset.png and .svg (the paper's Fig. 7: the pacemaker's output,
    /// the foot forces, the instants a reset held and released the pacemaker) and
    /// torso_path.png and .svg (the torso's path seen from above, over the obstacles).
    ///
    /// Examples:
    ///   nao-cpg walk                             # the best gait, as it walks best
    ///   nao-cpg walk --preset table4             # the paper's Table 4 and feedback
    ///   nao-cpg walk --params evolve-out/best.json --seconds 16
    ///   nao-cpg walk --params best.json --obstacles 8 --seed 3 --json
    ///   nao-cpg walk --obstacles 4 --seed 7 --record walk.mcap --plot walk-plots
    ///   nao-cpg walk --seconds 60 --record long.mcap --record-every 4
    ///   nao-cpg walk --live                      # watch it: Foxglove, ws://127.0.0.1:8765
    #[command(verbatim_doc_comment)]
    Walk(WalkArgs),
    /// Search the CPG's 11 genes with the paper's genetic algorithm.
    ///
    /// By default (--preset walks) for walks that both engines believe: each individual walks
    /// 16 s on flat ground with gyro feedback and scores f = 80·vel − 20·dev (0 if it falls or
    /// strongly oscillates); an elite is kept only if it steps and stands through six pushes
    /// in Rapier and then passes MuJoCo's verdict over the same seven runs. MuJoCo runs in the
    /// nao_cpg Python package, so this search is handed to `python -m nao_cpg.evolve` (its
    /// interpreter: $NAO_CPG_PYTHON, the virtualenv, the checkout's .venv, python3); about 35
    /// minutes on 2 cores. --preset paper is the paper's search: open loop, f = 80·vel −
    /// 100·dev, 200 × 50, Rapier alone.
    ///
    /// Writes to --out: evolve.json (the run's spec, which --spec runs again), best.json (the
    /// gait with its spec and provenance, for walk --params), history.csv, fitness.png and
    /// fitness.svg (Fig. 6), and checkpoint.json after every generation; a search checked in
    /// MuJoCo adds transfer.json and transfer.csv.
    ///
    /// --live serves /evolve/fitness (each generation's best and mean, with the history) and
    /// the best gait so far walking, replayed at --speed on a thread of its own while a client
    /// is subscribed, with the topics of `walk --record`.
    ///
    /// Examples:
    ///   nao-cpg evolve                                  # a search for walks, seed 0
    ///   nao-cpg evolve --preset paper                   # the paper's run: 200 × 50, seed 0
    ///   nao-cpg evolve --preset paper --population 40 --generations 10 --seed 7 --out quick
    ///   nao-cpg evolve --resume quick                   # continue a killed run
    ///   nao-cpg evolve --preset paper --seed 3 --print-spec > s.json && nao-cpg evolve --spec s.json
    ///   nao-cpg evolve --preset paper --live 127.0.0.1:8765  # watch it in Foxglove
    // A preset stands for options typed before the user's, which override them.
    #[command(verbatim_doc_comment, args_override_self = true)]
    Evolve(EvolveArgs),
    /// Walk one gait open loop and closed loop over the same seeded obstacle courses.
    ///
    /// Prints falls (with Wilson 95% intervals), mean distance, lateral deviation and phase
    /// resets (with 95% intervals) for each controller. Course i is the random course of
    /// seed nao_walk::robustness::course_seed(S, i).
    ///
    /// Examples:
    ///   nao-cpg robustness --params evolve-out/best.json --courses 100 --seed 1 --json
    ///   nao-cpg robustness --params gaits/step-credit-gait.json --obstacles 3 --course-length 0.8 \
    ///       --max-height 0.01 --no-phase-reset --no-pose-control --gyro 0.06   # gyro alone
    #[command(verbatim_doc_comment)]
    Robustness(RobustnessArgs),
    /// Print the table of a folder of gait files (their replays, figures and provenance), or
    /// write it as the folder's README.md.
    ///
    /// Examples:
    ///   nao-cpg gaits                          # the table of gaits/
    ///   nao-cpg gaits gaits --measure --write  # re-walk every replay, update metrics and README.md
    #[command(verbatim_doc_comment)]
    Gaits(GaitsArgs),
}

#[derive(Debug, Args)]
pub struct GaitsArgs {
    /// The folder of gait files (*.json).
    #[arg(default_value = "gaits", value_name = "DIR")]
    pub dir: PathBuf,
    /// Walk every gait's replay (built-in NAO) and write its figures into its file as "metrics".
    #[arg(long)]
    pub measure: bool,
    /// Write the table to DIR/README.md instead of standard output.
    #[arg(long)]
    pub write: bool,
}

/// Where a time series goes (a CSV, a plot, or both) and how finely it is sampled.
#[derive(Debug, Args)]
pub struct CsvOut {
    /// Output CSV file; `-` writes to standard output.
    #[arg(long, value_name = "FILE", required_unless_present = "plot")]
    pub csv: Option<PathBuf>,
    /// Plot the series to FILE, PNG or SVG by its extension (.png, .svg).
    #[arg(long, value_name = "FILE", value_parser = parse_plot_path)]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub size: PlotSizeArg,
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

/// Who computes the joint targets.
#[derive(Debug, Clone, Args)]
pub struct ControllerArgs {
    /// Who computes the joint targets: `host` (this process) or `firmware[=ELF]`, the same
    /// controller as a Cortex-M4F image on QEMU's mps2-an386, spoken to over its UART each
    /// control period (bit for bit the same walk). ELF defaults to $NAO_CPG_FIRMWARE or the
    /// image scripts/build-firmware builds in this checkout.
    #[arg(long, value_name = "host|firmware[=ELF]", default_value = "host", value_parser = parse_controller)]
    pub controller: ControllerArg,
    /// The longest wait for each of the firmware's replies, ms (a hung emulator is an error
    /// after it).
    #[arg(long, value_name = "MS", default_value_t = 2000,
          value_parser = clap::value_parser!(u64).range(1..=600_000))]
    pub firmware_timeout: u64,
}

/// `--controller`'s value.
#[derive(Debug, Clone, PartialEq)]
pub enum ControllerArg {
    /// This process.
    Host,
    /// The firmware image, or the default one.
    Firmware(Option<PathBuf>),
}

fn parse_controller(text: &str) -> Result<ControllerArg, String> {
    match text.split_once('=') {
        None if text == "host" => Ok(ControllerArg::Host),
        None if text == "firmware" => Ok(ControllerArg::Firmware(None)),
        Some(("firmware", elf)) if !elf.is_empty() => {
            Ok(ControllerArg::Firmware(Some(PathBuf::from(elf))))
        }
        _ => Err(format!(
            "`{text}` is neither `host`, `firmware` nor `firmware=ELF`"
        )),
    }
}

impl ControllerArgs {
    /// The walk's controller.
    pub fn controller(&self) -> nao_walk::Controller {
        match &self.controller {
            ControllerArg::Host => nao_walk::Controller::Host,
            ControllerArg::Firmware(elf) => {
                let elf = elf
                    .clone()
                    .unwrap_or_else(nao_walk::firmware::default_image);
                nao_walk::Controller::Firmware(nao_walk::firmware::FirmwareOptions {
                    reply_timeout: std::time::Duration::from_millis(self.firmware_timeout),
                    ..nao_walk::firmware::FirmwareOptions::new(elf)
                })
            }
        }
    }
}

/// Which feedback a closed-loop walk uses.
#[derive(Debug, Args)]
pub struct FeedbackArgs {
    /// Closed loop without phase resetting (§3.1).
    #[arg(long)]
    pub no_phase_reset: bool,
    /// Closed loop without pose control (eq. 7).
    #[arg(long)]
    pub no_pose_control: bool,
    /// Eq. 7's reference: the gait's own mean trunk pitch over S seconds after the start-up
    /// ramp (pose control starts after them); 0: the stand pose's pitch, from the first step.
    #[arg(long, value_name = "S", default_value_t = 0.0)]
    pub pose_reference: f64,
    /// Eq. 7's gain K1, rad of BIAS1 per rad of trunk pitch (the paper's is 10).
    #[arg(long, value_name = "K", default_value_t = cpg_core::feedback::PoseController::default().k1)]
    pub k1: f32,
    /// The gain of an integral term added to eq. 7 (beyond the paper), rad of BIAS1 per rad·s
    /// of accumulated pitch error, bounded to 0.3 rad: it removes the lasting offset of a
    /// steady push, which eq. 7 alone only shrinks. 0: eq. 7 as published.
    #[arg(long, value_name = "K", default_value_t = 0.0)]
    pub ki: f32,
    /// Gyro feedback to the ankles (beyond the paper): its gain K_G, s. Both ankle pitch targets
    /// take K_G times the trunk's pitch rate (rad/s, positive pitching forward), bounded to
    /// 0.25 rad, which damps the body's rocking over its feet. 0 to 1; 0: off, the paper's loop.
    #[arg(long, value_name = "K", default_value_t = 0.0)]
    pub gyro: f32,
    /// How a phase reset reaches its phase: hold the pacemaker and release it (the paper's), or
    /// jump the whole network there at once.
    #[arg(long, value_name = "hold|jump", default_value = "hold", value_parser = named::<ResetMethod>)]
    pub reset_method: ResetMethod,
}

/// Which body and ground.
#[derive(Debug, Args)]
pub struct BodyArgs {
    /// A URDF of the robot (NAOqi joint names); default: the built-in NAO H25 V5.
    #[arg(long, value_name = "FILE")]
    pub urdf: Option<PathBuf>,
}

#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct WalkArgs {
    /// A gait file (e.g. an `evolve` run's best.json, or one of gaits/): it replays the walk it
    /// records (duration, feedback, ground, physics) unless options say otherwise; bare genes
    /// walk the paper's feedback on flat ground.
    #[arg(long, value_name = "FILE", conflicts_with = "preset")]
    pub params: Option<PathBuf>,
    /// A named gait instead of --params: `best`, the project's best gait with the feedback it
    /// walks with (the default), or `table4`, the paper's Table 4 with its feedback (K1 = 10).
    #[arg(long, value_name = "best|table4", default_value = "best", value_parser = named::<Preset>)]
    pub preset: Preset,
    /// Print the walk's spec (JSON) instead of walking.
    #[arg(long)]
    pub print_spec: bool,
    #[command(flatten)]
    pub body: BodyArgs,
    /// Duration of the walk, s.
    #[arg(long, default_value_t = 16.0, value_name = "T")]
    pub seconds: f64,
    /// No feedback: neither phase resetting nor pose control.
    #[arg(long, conflicts_with = "closed_loop")]
    pub open_loop: bool,
    /// Phase resetting and pose control on, also for a gait that was evaluated open loop.
    #[arg(long)]
    pub closed_loop: bool,
    /// The options given on the command line (the rest are defaults, which a gait file's
    /// evaluation replaces).
    #[arg(skip)]
    pub given: Vec<String>,
    #[command(flatten)]
    pub feedback: FeedbackArgs,
    #[command(flatten)]
    pub controller: ControllerArgs,
    /// Obstacles from a JSON file (see nao_sim::terrain).
    #[arg(long, value_name = "FILE", conflicts_with = "obstacles")]
    pub terrain: Option<PathBuf>,
    /// A random obstacle course of N obstacles, drawn from --seed.
    #[arg(long, value_name = "N")]
    pub obstacles: Option<usize>,
    /// Flat ground, also for a gait file evaluated on a course.
    #[arg(long, conflicts_with_all = ["terrain", "obstacles"])]
    pub flat: bool,
    /// The seed of the random obstacle course (a `robustness --json` run's `course_seed`
    /// walks that course again, with its --max-height and --course-length).
    #[arg(long, default_value_t = 0, value_name = "S", requires = "obstacles")]
    pub seed: u64,
    /// The random course's tallest obstacle, m (heights are drawn from 2 mm up to this).
    #[arg(long, default_value_t = nao_walk::spec::RandomCourse::default().max_height_m, value_name = "M", requires = "obstacles")]
    pub max_height: f64,
    /// Where the random course's obstacles end, m.
    #[arg(long, default_value_t = nao_walk::spec::RandomCourse::default().length_m, value_name = "L", requires = "obstacles")]
    pub course_length: f64,
    /// Keep simulating after a fall (by default the walk stops there).
    #[arg(long)]
    pub no_stop_on_fall: bool,
    /// Print one JSON object on stdout instead of text.
    #[arg(long)]
    pub json: bool,
    /// Record the walk to FILE, an MCAP file for Foxglove (see above); an existing file is replaced.
    #[arg(long, value_name = "FILE")]
    pub record: Option<PathBuf>,
    /// Record every N-th simulation step only (phase-reset events are kept whatever step they fall on).
    #[arg(long, value_name = "N", default_value_t = 1, requires = "record",
          value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    pub record_every: u32,
    /// Write the walk's plots into DIR (created if missing): phase_reset.png/.svg, torso_path.png/.svg.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub size: PlotSizeArg,
    #[command(flatten)]
    pub live: LiveArgs,
}

/// Streaming to the Foxglove app while the simulation runs.
#[derive(Debug, Clone, Copy, Args)]
pub struct LiveArgs {
    /// Serve the walk live on a Foxglove WebSocket server at ADDR (IP:PORT; default
    /// 127.0.0.1:8765; port 0 takes a free port, printed), with the topics of --record; in
    /// the Foxglove app: Open connection, Foxglove WebSocket, ws://ADDR.
    #[arg(long, value_name = "ADDR", num_args = 0..=1,
          default_missing_value = "127.0.0.1:8765", value_parser = parse_addr)]
    pub live: Option<SocketAddr>,
    /// Pace of the live walk in times real time (2: two simulated seconds per second).
    #[arg(long, value_name = "X", default_value_t = 1.0, requires = "live",
          value_parser = parse_speed)]
    pub speed: f64,
}

/// Parses an `IP:PORT` to serve on.
fn parse_addr(text: &str) -> Result<SocketAddr, String> {
    let text = text.trim();
    let local = text
        .strip_prefix("localhost:")
        .map(|port| format!("127.0.0.1:{port}"));
    local
        .as_deref()
        .unwrap_or(text)
        .parse()
        .map_err(|_| format!("`{text}` is not an address IP:PORT, e.g. 127.0.0.1:8765"))
}

/// Parses a factor of real time: finite and above 0 (0 would never end a walk).
fn parse_speed(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
        _ => Err(format!(
            "`{text}` is not a pace: a positive, finite number of times real time (e.g. 1, 4, 100)"
        )),
    }
}

/// The size of the plotted images.
#[derive(Debug, Clone, Copy, Args)]
pub struct PlotSizeArg {
    /// Size of the plots, WIDTHxHEIGHT in pixels (each 64 to 8192; an SVG's width and height).
    #[arg(long, value_name = "WxH", default_value = "900x600", value_parser = parse_size)]
    pub plot_size: Size,
}

/// Parses `WIDTHxHEIGHT`, e.g. `900x600`.
fn parse_size(text: &str) -> Result<Size, String> {
    let (w, h) = text
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("`{text}` is not WIDTHxHEIGHT, e.g. 900x600"))?;
    let side = |s: &str, what: &str| -> Result<u32, String> {
        let v: u32 = s
            .trim()
            .parse()
            .map_err(|_| format!("the {what} `{s}` is not a whole number of pixels"))?;
        if (64..=8192).contains(&v) {
            Ok(v)
        } else {
            Err(format!("the {what} {v} px is outside 64..=8192"))
        }
    };
    Ok(Size {
        width: side(w, "width")?,
        height: side(h, "height")?,
    })
}

/// Accepts a path ending in `.png` or `.svg` (any case).
fn parse_plot_path(text: &str) -> Result<PathBuf, String> {
    let path = PathBuf::from(text);
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("png" | "svg") => Ok(path),
        _ => Err(format!(
            "cannot tell the image format of `{text}`: the extension must be .png or .svg"
        )),
    }
}

#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct EvolveArgs {
    /// A named search, whose options any typed besides it override: walks (the default: 60
    /// generations, gyro feedback, ten elites kept only if they step and stand through six
    /// pushes in Rapier and pass MuJoCo's verdict over the same seven runs; it stands for
    /// --generations 60 --elites 10 --keep-pushes 6 --keep-by steps --gamma 20 --closed-loop
    /// --no-phase-reset --no-pose-control --gyro 0.06 --transfer-kept --transfer-runs 7) or
    /// paper (the paper's search: each option's own default). --spec and --resume runs keep
    /// their own settings.
    // Replaced by its options before parsing (crate::preset), so never set here.
    #[arg(long, value_name = "paper|walks")]
    pub preset: Option<String>,
    /// Individuals per generation.
    #[arg(long, default_value_t = 200, value_name = "N")]
    pub population: usize,
    /// Generations at most.
    #[arg(long, default_value_t = 50, value_name = "G")]
    pub generations: usize,
    /// The seed that fixes the whole run.
    #[arg(long, default_value_t = 0, value_name = "S")]
    pub seed: u64,
    /// Worker threads; default: one per core.
    #[arg(long, value_name = "T")]
    pub threads: Option<usize>,
    #[command(flatten)]
    pub body: BodyArgs,
    /// Output folder.
    #[arg(long, default_value = "evolve-out", value_name = "DIR")]
    pub out: PathBuf,
    /// Run the search an experiment spec FILE describes (JSON, see nao_walk::spec; a run's
    /// evolve.json is one) instead of the options that set the evaluation and the GA.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["population", "generations", "seed", "seconds", "closed_loop", "obstacles", "course_seed", "courses", "max_height", "course_length", "fall_credit", "clearance", "gamma", "traverse_bonus", "perturbed_runs", "robust", "friction_spread", "slip_penalty", "credit", "keep_pushes", "keep_by", "keep_fine_dt", "no_phase_reset", "no_pose_control", "pose_reference", "k1", "ki", "gyro", "reset_method", "crossover_probability", "mutation_probability", "elites", "crossover", "mutation", "negative_fitness", "select_by", "epsilon", "window"])]
    pub spec: Option<PathBuf>,
    /// Continue the run checkpointed in DIR (its settings are the checkpoint's); outputs go to DIR.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["spec", "population", "generations", "seed", "out", "seconds", "closed_loop", "obstacles", "course_seed", "courses", "max_height", "course_length", "fall_credit", "clearance", "gamma", "traverse_bonus", "perturbed_runs", "robust", "friction_spread", "slip_penalty", "credit", "keep_pushes", "keep_by", "keep_fine_dt", "no_phase_reset", "no_pose_control", "pose_reference", "k1", "ki", "gyro", "reset_method", "init", "crossover_probability", "mutation_probability", "elites", "crossover", "mutation", "negative_fitness", "select_by", "epsilon", "window"])]
    pub resume: Option<PathBuf>,
    /// Seconds each individual walks (a resumed run keeps its own, from DIR/evolve.json).
    #[arg(long, default_value_t = 16.0, value_name = "T")]
    pub seconds: f64,
    /// Evaluate each individual closed loop (phase resetting and pose control), so the gait is
    /// evolved with the feedback it will walk with; default open loop, as in the paper (a
    /// resumed run keeps its own, from DIR/evolve.json).
    #[arg(long)]
    pub closed_loop: bool,
    /// The feedback of --closed-loop (ignored open loop).
    #[command(flatten)]
    pub feedback: FeedbackArgs,
    /// Start from the gait in FILE (a best.json or a parameter file), as a member of the first
    /// generation; repeat for several. The rest of that generation is random. For example, a
    /// run on obstacle courses started from the best gait found on flat ground.
    #[arg(long, value_name = "FILE")]
    pub init: Vec<PathBuf>,
    /// Evaluate on courses of N random obstacles (nao-sim's default ranges: x from 0.2 to 2 m;
    /// heights up to --max-height) instead of flat ground, the same courses for every
    /// individual, so that the search rewards gaits that step over obstacles.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub obstacles: usize,
    /// The seed of the first course; course i has seed S + i.
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub course_seed: u64,
    /// How many courses each individual walks (with --obstacles); its fitness is the mean of
    /// eq. 6 over them, a fall scoring 0 on its course.
    #[arg(long, value_name = "K", default_value_t = 1, requires = "obstacles")]
    pub courses: usize,
    /// The tallest obstacle of those courses, m (heights are drawn from 2 mm up to this).
    #[arg(
        long,
        value_name = "M",
        default_value_t = nao_walk::spec::RandomCourse::default().max_height_m,
        requires = "obstacles"
    )]
    pub max_height: f64,
    /// Where the obstacles of those courses end, m: centres from 0.2 m to L.
    #[arg(
        long,
        value_name = "L",
        default_value_t = nao_walk::spec::RandomCourse::default().length_m,
        requires = "obstacles"
    )]
    pub course_length: f64,
    /// What a fall keeps of eq. 6, 0 to 1: a fallen walk scores F·(α·d/T − γ·dev), d the
    /// distance before the fall, T the walk's duration (0, the paper's: a fall scores 0). On
    /// obstacle courses, where every random gait falls, this rewards getting further.
    #[arg(long, value_name = "F", default_value_t = 0.0)]
    pub fall_credit: f64,
    /// The swing-foot clearance a gait must reach to keep its whole score, m (0, the paper's:
    /// none). A walk's score is multiplied by min(1, c/M)·min(1, n/T), c its mean swing
    /// clearance, n its swings, T its duration in s: the search then prefers gaits that lift
    /// their feet and step about once a second over gaits that slide them.
    #[arg(long, value_name = "M", default_value_t = 0.0)]
    pub clearance: f64,
    /// Eq. 6's γ, per m of lateral deviation (the paper's 100). On obstacle courses, which turn
    /// the robot, a smaller γ lets the search trade heading for progress.
    #[arg(long, value_name = "G", default_value_t = nao_walk::GAMMA)]
    pub gamma: f64,
    /// Added to a course's score when the walk traverses it (no fall, the torso past the last
    /// obstacle), 0 to 100 (0, the paper's: nothing). Eq. 6 alone ranks a slow gait that
    /// survives above a faster one that gets across more often.
    #[arg(long, value_name = "B", default_value_t = 0.0, requires = "obstacles")]
    pub traverse_bonus: f64,
    /// Perturbed walks per course and individual, 1 to 50: the nominal walk, then walks each
    /// pushed once by 0.01 N s at 0.3 s in another direction (1, the paper's: the nominal walk
    /// alone). A gait whose score survives them is not living off one trajectory.
    #[arg(long, value_name = "K", default_value_t = 1)]
    pub perturbed_runs: usize,
    /// How the perturbed walks' scores combine: their mean, or the worst (floored at 0, so
    /// the first walk that scores nothing ends the course's evaluation).
    #[arg(long, value_name = "mean|worst", default_value = "mean", value_parser = named::<Robust>)]
    pub robust: Robust,
    /// Relative uncertainty of the ground's friction, 0 to 0.5: each course is also walked at
    /// µ·(1 − S) and µ·(1 + S), scored with the perturbed walks (0, the paper's: µ alone). A gait
    /// that slides its feet goes as far as the friction lets it; one that steps does not care.
    #[arg(long, value_name = "S", default_value_t = 0.0)]
    pub friction_spread: f64,
    /// How much of the feet's forward slip is taken off each walk's distance, 0 to 1 (0, the
    /// paper's: none). A gait that slides its feet goes as far as the contact model lets them
    /// slip; at 1 only the distance made without slipping counts.
    #[arg(long, value_name = "W", default_value_t = 0.0)]
    pub slip_penalty: f64,
    /// Which distance eq. 6 credits: the torso's (the paper's), or no more than the distance
    /// the feet are carried in their swings (steps), so that sliding the feet or chattering
    /// (unloading them for less than 0.1 s) makes no progress that counts.
    #[arg(long, value_name = "torso|steps", default_value = "torso", value_parser = named::<Credit>)]
    pub credit: Credit,
    /// Pushed walks, 0 to 50, that the elites and the reported best must also stand: they are
    /// ranked by the worst score of their nominal walk and pushed runs 1 to N, or with
    /// --keep-by falls by the nominal score if none of those falls (0, the paper's: the
    /// nominal walk decides). Selection still goes by the nominal score; only the few genomes
    /// that could be kept are walked again.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub keep_pushes: usize,
    /// What each pushed walk of --keep-pushes must do: score (the worst eq. 6 of them ranks
    /// the kept) or only not fall (falls: the nominal score ranks the kept, and a genome that
    /// falls in one of them is not kept). A push turns a stepping gait, which eq. 6 charges as
    /// lateral deviation. steps: as falls, and the nominal walk and each pushed one must step
    /// (at least 0.5 swings/s, no more than half its distance forward slip), not slide or
    /// stand.
    #[arg(long, value_name = "score|falls|steps", default_value = "score", value_parser = named::<KeepBy>)]
    pub keep_by: KeepBy,
    /// A finer physics step, s, at which --keep-by falls or steps walks the nominal and
    /// pushed walks again: each must hold there too and go at least 60% of the nominal walk's
    /// distance (0, the default: no second step). The acceptance's finer step is 0.001.
    #[arg(long, value_name = "S", default_value_t = 0.0)]
    pub keep_fine_dt: f64,
    /// Probability that two parents are crossed.
    #[arg(long, default_value_t = 0.8, value_name = "P")]
    pub crossover_probability: f64,
    /// Probability that each gene of a child mutates.
    #[arg(long, default_value_t = 0.1, value_name = "P")]
    pub mutation_probability: f64,
    /// Best individuals carried into the next generation unchanged (the paper's 1).
    #[arg(long, default_value_t = 1, value_name = "N")]
    pub elites: usize,
    /// Crossover operator: BLX-0.5 blend, whole arithmetic, uniform gene swap, single cut point.
    #[arg(long, value_name = "blend|arithmetic|uniform|single_point", default_value = "blend",
          value_parser = named::<Crossover>)]
    pub crossover: Crossover,
    /// Mutation operator: a uniform redraw within the bounds, or a normal deviate of σ = 10% of
    /// the gene's range.
    #[arg(long, value_name = "uniform|gaussian", default_value = "uniform", value_parser = named::<Mutation>)]
    pub mutation: Mutation,
    /// What roulette selection does with negative fitness: count it as 0, or shift all by the lowest.
    #[arg(long, value_name = "clamp|shift", default_value = "clamp", value_parser = named::<NegativeFitness>)]
    pub negative_fitness: NegativeFitness,
    /// What roulette selection weighs parents by: their fitness (the paper's), or, with
    /// --keep-pushes, their keep score once checked, so that what the check refused is not bred.
    #[arg(long, value_name = "fitness|kept", default_value = "fitness", value_parser = named::<SelectBy>)]
    pub select_by: SelectBy,
    /// Stop when the best fitness of the last --window generations spans less than this (0: never).
    #[arg(long, default_value_t = 0.01, value_name = "EPS")]
    pub epsilon: f64,
    /// Generations over which --epsilon is judged.
    #[arg(long, default_value_t = 25, value_name = "W")]
    pub window: usize,
    /// No progress bar (for scripts); the summary is still printed.
    #[arg(long)]
    pub quiet: bool,
    /// Print the search's spec (JSON, for --spec) instead of running it.
    #[arg(long, conflicts_with = "resume")]
    pub print_spec: bool,
    #[command(flatten)]
    pub live: LiveArgs,
    #[command(flatten)]
    pub mujoco: MujocoCheckArgs,
}

/// MuJoCo's check inside the search. MuJoCo runs in the `nao_cpg` Python package, so a search
/// with any of these (or a resumed one that has them) is run by `python -m nao_cpg.evolve`,
/// with the same options and folder.
#[derive(Debug, Args)]
#[command(next_help_heading = MujocoCheckArgs::HEADING)]
pub struct MujocoCheckArgs {
    /// Walk each generation's best N again in MuJoCo, each keeping the lower of the two
    /// engines' scores.
    #[arg(long, value_name = "N")]
    pub transfer: Option<usize>,
    /// With --keep-pushes: walk each genome that held its pushed walks again in MuJoCo and
    /// keep it only if MuJoCo agrees (by the keep rule).
    #[arg(long)]
    pub transfer_kept: bool,
    /// With --transfer-kept and --keep-by falls or steps: judge the kept over MuJoCo's
    /// nominal walk and pushed runs 1 to R-1, as the cross-check does (default 1).
    #[arg(long, value_name = "R")]
    pub transfer_runs: Option<usize>,
    /// MuJoCo's contact for the check: soft, stiff or rigid (default rigid).
    #[arg(long, value_name = "CONTACT")]
    pub transfer_contact: Option<String>,
}

impl MujocoCheckArgs {
    /// The help heading its options are listed under.
    pub const HEADING: &str = "MuJoCo's check (run by the nao_cpg Python package)";

    /// Whether any option of the check was given.
    pub fn any(&self) -> bool {
        self.transfer.is_some()
            || self.transfer_kept
            || self.transfer_runs.is_some()
            || self.transfer_contact.is_some()
    }
}

#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct RobustnessArgs {
    /// CPG parameters as JSON (e.g. an `evolve` run's best.json); default: the paper's Table 4.
    #[arg(long, value_name = "FILE")]
    pub params: Option<PathBuf>,
    #[command(flatten)]
    pub body: BodyArgs,
    /// How many courses.
    #[arg(long, default_value_t = 100, value_name = "N")]
    pub courses: usize,
    /// Obstacles per course.
    #[arg(long, default_value_t = 8, value_name = "K")]
    pub obstacles: usize,
    /// The tallest obstacle, m (heights are drawn from 2 mm up to this).
    #[arg(long, default_value_t = nao_walk::spec::RandomCourse::default().max_height_m, value_name = "M")]
    pub max_height: f64,
    /// Where the obstacles end, m: their centres are drawn from 0.2 m to L (a slow gait
    /// traverses a shorter course in its 16 s; keep the density with fewer --obstacles).
    #[arg(long, default_value_t = nao_walk::spec::RandomCourse::default().length_m, value_name = "L")]
    pub course_length: f64,
    /// The seed all courses derive from.
    #[arg(long, default_value_t = 0, value_name = "S")]
    pub seed: u64,
    /// Duration of each walk, s.
    #[arg(long, default_value_t = 16.0, value_name = "T")]
    pub seconds: f64,
    /// Also push the torso once per course: a horizontal impulse of J N s in a seeded
    /// direction at a seeded time in the middle half of the walk (0: no push).
    #[arg(long, value_name = "J", default_value_t = 0.0)]
    pub push: f32,
    /// Spread each push over S seconds, a steady force of J / S N (0: a blow within one step).
    #[arg(long, value_name = "S", default_value_t = 0.0)]
    pub push_duration: f64,
    #[command(flatten)]
    pub feedback: FeedbackArgs,
    #[command(flatten)]
    pub controller: ControllerArgs,
    /// Worker threads; default: one per core.
    #[arg(long, value_name = "T")]
    pub threads: Option<usize>,
    /// Print one JSON object on stdout instead of a table.
    #[arg(long)]
    pub json: bool,
}
