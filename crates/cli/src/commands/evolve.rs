//! `nao-cpg evolve`: the paper's genetic algorithm over the CPG's genes.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use cpg_core::feedback::PoseController;
use cpg_core::{ControllerConfig, ResetMethod};
use ga::{
    Ask, Bounds, Convergence, Crossover, Ga, GaConfig, GenerationStats, Mutation, NegativeFitness,
    Outcome, Progress, Search,
};
use indicatif::{ProgressBar, ProgressStyle};
use nao_cpg_plots::{FitnessHistory, Size, fitness_history};
use nao_sim::{ObstacleCourse, RobotModel};
use nao_walk::{WalkConfig, WalkFitness, gene_bounds, params_from_genes, walk};
use serde::{Deserialize, Serialize};
use serde_json::json;

use super::evolve_live::LiveEvolve;
use crate::args::{self, CrossoverArg, EvolveArgs, MutationArg, NegativeArg};
use crate::{body, course_spec, live, params_file, workers};

/// A search in its output folder: the evaluation settings beside the checkpoint, the ask/tell
/// state, the outputs kept current after every generation. `nao-cpg evolve` evaluates its
/// generations on local threads; the Python bindings hand the same job's generations to Ray.
#[derive(Debug)]
pub struct EvolveJob {
    out: PathBuf,
    settings: Settings,
    urdf: Option<String>,
    fitness: WalkFitness,
    search: Search,
    /// `--threads`: how many threads evaluate here (`None`: one per core).
    threads: Option<usize>,
    /// `--quiet`: no progress shown.
    quiet: bool,
    /// When the first generation was asked for (the summary's rate counts from then).
    started: Option<Instant>,
    evaluations: usize,
}

impl EvolveJob {
    /// The job of `args`: a fresh run in `--out` (its settings written there), or the run
    /// checkpointed in `--resume`, which evaluates as the run it continues.
    pub fn new(args: &EvolveArgs) -> Result<Self> {
        let (model, urdf) = body::model_and_urdf(&args.body)?;
        let out = args.resume.clone().unwrap_or_else(|| args.out.clone());
        // The evaluation's own settings live beside the checkpoint, so that a
        // resumed run evaluates as the run it continues.
        let settings = match &args.resume {
            Some(dir) => read_settings(dir)?,
            None => Settings::of(args),
        };
        let fitness = settings.fitness(model)?;
        let initial = args
            .init
            .iter()
            .map(|path| {
                Ok(params_file::load(Some(path))?
                    .genes()
                    .map(f64::from)
                    .to_vec())
            })
            .collect::<Result<Vec<_>>>()?;
        let problem = fitness.problem();
        prepare_folder(&out)?;
        let search = match &args.resume {
            Some(dir) => Search::resume(&problem, dir)?,
            None => {
                let ga = Ga::new(ga_config(args)?, Bounds::new(gene_bounds())?, problem)?;
                let search = ga.start(&initial)?;
                write_atomic(
                    &out,
                    SETTINGS,
                    serde_json::to_string_pretty(&settings)?.as_bytes(),
                )?;
                search
            }
        };
        let search = search.reuse_evaluations(!ga::Fitness::depends_on_seed(&fitness));
        Ok(Self {
            out,
            settings,
            urdf,
            fitness,
            search,
            threads: args.threads,
            quiet: args.quiet,
            started: None,
            evaluations: 0,
        })
    }

    /// The output folder.
    pub fn out(&self) -> &Path {
        &self.out
    }

    /// What each individual's fitness is.
    pub fn fitness(&self) -> &WalkFitness {
        &self.fitness
    }

    /// The evaluation settings as `evolve.json` holds them: with the body, all a remote worker
    /// needs to rebuild [`Self::fitness`] ([`fitness_of_settings`]).
    pub fn settings_json(&self) -> Result<String> {
        Ok(serde_json::to_string(&self.settings)?)
    }

    /// `--threads`: how many threads evaluate on this machine (`None`: one per core).
    pub fn threads(&self) -> Option<usize> {
        self.threads
    }

    /// `--quiet`: whether to show no progress.
    pub fn quiet(&self) -> bool {
        self.quiet
    }

    /// The text of the `--urdf` body (`None`: the built-in NAO).
    pub fn urdf(&self) -> Option<&str> {
        self.urdf.as_deref()
    }

    /// The search (its settings, the generation asked, the history).
    pub fn search(&self) -> &Search {
        &self.search
    }

    /// The genomes of the current generation to evaluate; `None` once the run has finished.
    pub fn ask(&mut self) -> Option<Ask> {
        self.started.get_or_insert_with(Instant::now);
        self.search.ask()
    }

    /// Their fitness, in the order asked: completes the generation, writes the checkpoint,
    /// then history.csv and best.json, so that a killed run leaves them behind.
    pub fn tell(&mut self, generation: usize, fitness: &[f64]) -> Result<()> {
        self.search.tell(generation, fitness)?;
        if let Some(cp) = self.search.checkpoint() {
            cp.write(&self.out)?;
        }
        if let Some(p) = self.search.progress() {
            self.evaluations += p.stats.evaluations;
            write_progress(&self.out, &p)?;
        }
        Ok(())
    }

    /// After the last generation: the best gait walked again on every evaluation course,
    /// best.json with its figures, history.csv and the fitness plots; prints the summary.
    pub fn finish(&self) -> Result<()> {
        let outcome = self
            .search
            .outcome()
            .context("the search has not evaluated a generation")?;
        if !self.search.is_finished() {
            bail!("the search is not finished");
        }
        let seconds = self.started.map_or(0.0, |t| t.elapsed().as_secs_f64());
        finish(
            &self.out,
            &self.fitness,
            &outcome,
            self.evaluations,
            seconds,
        )
    }
}

/// The fitness a run with the settings `settings_json` (as [`EvolveJob::settings_json`] gives
/// them) evaluates with on `model`.
pub fn fitness_of_settings(settings_json: &str, model: RobotModel) -> Result<WalkFitness> {
    let settings: Settings =
        serde_json::from_str(settings_json).context("invalid evaluation settings")?;
    settings.fitness(model)
}

pub fn run(args: &EvolveArgs) -> Result<()> {
    // Served first, so that an address in use fails before the output folder is touched.
    let server = args.live.live.map(live::serve).transpose()?;
    let mut job = EvolveJob::new(args)?;
    let pool = workers::pool(job.threads)?;
    let bar = if job.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(0)
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} gen {pos}/{len} [{bar:30}] {msg} (elapsed {elapsed}, left ~{eta})",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    // Dropped at the end, or on an error: the replay thread and the server stop with it.
    let live = match server {
        Some(server) => Some(LiveEvolve::start(server, args.live.speed, &job.fitness)?),
        None => None,
    };
    while let Some(ask) = job.ask() {
        let values = pool
            .install(|| ga::evaluate_ask(&job.fitness, &ask))
            .context("the genetic algorithm stopped")?;
        job.tell(ask.generation, &values)?;
        if let Some(live) = &live {
            live.generation(&job.search)?;
        }
        if let Some(p) = job.search.progress() {
            bar.set_length(p.generations as u64);
            bar.set_position(p.stats.generation as u64 + 1);
            let rate = p.stats.evaluations as f64 / p.stats.seconds.max(1e-9);
            bar.set_message(format!(
                "best {:.3} mean {:.3} | {rate:.1} eval/s",
                p.best.fitness, p.stats.mean
            ));
        }
    }
    bar.finish_and_clear();
    job.finish()
}

impl Settings {
    /// The settings of a fresh run's command line.
    fn of(args: &EvolveArgs) -> Self {
        Settings {
            seconds: args.seconds,
            closed_loop: args.closed_loop,
            obstacles: args.obstacles,
            course_seed: args.course_seed,
            courses: args.courses,
            max_height_m: args.max_height,
            course_length_m: args.course_length,
            fall_credit: args.fall_credit,
            traverse_bonus: args.traverse_bonus,
            clearance_m: args.clearance,
            gamma: args.gamma,
            perturbed_runs: args.perturbed_runs,
            robust: args.robust.into(),
            feedback: Feedback {
                phase_reset: !args.feedback.no_phase_reset,
                pose_control: !args.feedback.no_pose_control,
                k1: args.feedback.k1,
                ki: args.feedback.ki,
                gyro: args.feedback.gyro,
                pose_reference_s: args.feedback.pose_reference,
                reset_method: args.feedback.reset_method.into(),
            },
        }
    }

    /// What each individual's fitness is under these settings, on `model`.
    fn fitness(&self, model: RobotModel) -> Result<WalkFitness> {
        let settings = self;
        if !(1..=50).contains(&settings.perturbed_runs) {
            bail!(
                "--perturbed-runs must be from 1 to 50, got {}",
                settings.perturbed_runs
            );
        }
        if !(0.0..=1000.0).contains(&settings.gamma) {
            bail!("--gamma must be from 0 to 1000, got {}", settings.gamma);
        }
        if !(0.0..=0.1).contains(&settings.clearance_m) {
            bail!(
                "--clearance must be from 0 to 0.1 m, got {}",
                settings.clearance_m
            );
        }
        if !(0.0..=100.0).contains(&settings.traverse_bonus) {
            bail!(
                "--traverse-bonus must be from 0 to 100, got {}",
                settings.traverse_bonus
            );
        }
        if !(0.0..=1.0).contains(&settings.fall_credit) {
            bail!(
                "--fall-credit must be from 0 to 1, got {}",
                settings.fall_credit
            );
        }
        if settings.courses == 0 {
            bail!("--courses must be at least 1");
        }
        course_spec::check_counts(settings.obstacles, settings.courses)?;
        // The paper evaluates open loop, on flat ground (§2.3, §4); --closed-loop
        // evolves the gait with its feedback, --obstacles on seeded courses.
        let (control, pose_reference_s) = if settings.closed_loop {
            let f = settings.feedback;
            let control = args::closed_loop(
                f.phase_reset,
                f.pose_control,
                f.k1,
                f.ki,
                f.gyro,
                f.reset_method,
            )?;
            (control, f.pose_reference_s)
        } else {
            (ControllerConfig::open_loop(), 0.0)
        };
        let walk_config = WalkConfig {
            seconds: settings.seconds,
            control,
            pose_reference_s,
            ..WalkConfig::default()
        };
        walk_config
            .validate()
            .context("invalid --seconds or --pose-reference")?;
        let courses = if settings.obstacles == 0 {
            Vec::new()
        } else {
            let spec = course_spec::ranges(settings.max_height_m, settings.course_length_m)?;
            (0..settings.courses as u64)
                .map(|i| {
                    ObstacleCourse::random(
                        settings.course_seed.wrapping_add(i),
                        settings.obstacles,
                        &spec,
                    )
                })
                .collect()
        };
        let fitness = WalkFitness {
            model,
            config: walk_config,
            courses,
            fall_credit: settings.fall_credit,
            clearance_m: settings.clearance_m,
            gamma: settings.gamma,
            traverse_bonus: settings.traverse_bonus,
            perturbed_runs: settings.perturbed_runs,
            robust: settings.robust,
        };
        Ok(fitness)
    }
}

fn ga_config(args: &EvolveArgs) -> Result<GaConfig> {
    let config = GaConfig {
        population: args.population,
        generations: args.generations,
        crossover_probability: args.crossover_probability,
        mutation_probability: args.mutation_probability,
        elites: 1,
        crossover: match args.crossover {
            CrossoverArg::Blend => Crossover::Blend { alpha: 0.5 },
            CrossoverArg::Arithmetic => Crossover::Arithmetic,
            CrossoverArg::Uniform => Crossover::Uniform,
            CrossoverArg::SinglePoint => Crossover::SinglePoint,
        },
        mutation: match args.mutation {
            MutationArg::Gaussian => Mutation::Gaussian { sigma: 0.1 },
            MutationArg::Uniform => Mutation::Uniform,
        },
        negative_fitness: match args.negative_fitness {
            NegativeArg::Clamp => NegativeFitness::Clamp,
            NegativeArg::Shift => NegativeFitness::Shift,
        },
        convergence: Convergence {
            epsilon: args.epsilon,
            window: args.window,
        },
        seed: args.seed,
    };
    config.validate()?;
    Ok(config)
}

/// The file holding the evaluation settings of a run, in its folder.
const SETTINGS: &str = "evolve.json";

/// How each individual is evaluated, kept beside the checkpoint.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
struct Settings {
    /// Seconds of each walk.
    seconds: f64,
    /// With phase resetting and pose control (absent in runs from before the option: open loop).
    #[serde(default)]
    closed_loop: bool,
    /// Obstacles on the evaluation course (0: flat ground, the paper's).
    #[serde(default)]
    obstacles: usize,
    /// The seed of the first course; course i has seed `course_seed + i`.
    #[serde(default)]
    course_seed: u64,
    /// How many courses (absent in runs from before the option: one).
    #[serde(default = "one")]
    courses: usize,
    /// The tallest obstacle, m (absent in runs from before the option:
    /// nao-sim's default, 12 mm).
    #[serde(default = "course_spec::default_max_height")]
    max_height_m: f64,
    /// Where the obstacles end, m (absent in runs from before the option:
    /// nao-sim's default, 2 m).
    #[serde(default = "course_spec::default_length")]
    course_length_m: f64,
    /// What a fall keeps of eq. 6 (absent in runs from before the option: 0).
    #[serde(default)]
    fall_credit: f64,
    /// What a traversed course adds to its score (absent in runs from
    /// before the option: 0).
    #[serde(default)]
    traverse_bonus: f64,
    /// The swing clearance a gait must reach for its whole score, m
    /// (absent in runs from before the option: 0, none).
    #[serde(default)]
    clearance_m: f64,
    /// Eq. 6's γ (absent in runs from before the option: the paper's 100).
    #[serde(default = "paper_gamma")]
    gamma: f64,
    /// Perturbed walks per course (absent in runs from before the option:
    /// 1, the nominal walk alone).
    #[serde(default = "one")]
    perturbed_runs: usize,
    /// How they combine (absent: the mean).
    #[serde(default)]
    robust: nao_walk::Robust,
    /// The feedback of a closed-loop run (absent in runs from before the
    /// option: the paper's, both controllers, K1 = 10 from the stand pose).
    #[serde(default)]
    feedback: Feedback,
}

/// Which feedback a closed-loop run evaluates with (see `FeedbackArgs`).
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
struct Feedback {
    phase_reset: bool,
    pose_control: bool,
    k1: f32,
    /// Runs from before `--ki` used eq. 7 alone.
    #[serde(default)]
    ki: f32,
    /// The gyro feedback's K_G, s (runs from before `--gyro`: 0, off).
    #[serde(default)]
    gyro: f32,
    pose_reference_s: f64,
    /// Runs from before the flag existed reset by holding.
    #[serde(default)]
    reset_method: ResetMethod,
}

impl Default for Feedback {
    fn default() -> Self {
        Feedback {
            phase_reset: true,
            pose_control: true,
            k1: PoseController::default().k1,
            ki: 0.0,
            gyro: 0.0,
            pose_reference_s: 0.0,
            reset_method: ResetMethod::Hold,
        }
    }
}

fn paper_gamma() -> f64 {
    nao_walk::GAMMA
}

fn one() -> usize {
    1
}

/// The evaluation settings of the run in `dir`.
fn read_settings(dir: &Path) -> Result<Settings> {
    let path = dir.join(SETTINGS);
    let text = fs::read_to_string(&path).with_context(|| {
        format!(
            "cannot resume from {}: no {}",
            dir.display(),
            path.display()
        )
    })?;
    serde_json::from_str(&text).with_context(|| format!("{} is corrupt", path.display()))
}

/// Creates the output folder and proves it writable before any work.
fn prepare_folder(dir: &Path) -> Result<()> {
    fs::create_dir_all(dir)
        .with_context(|| format!("cannot create the output folder {}", dir.display()))?;
    let probe = dir.join(".write-test");
    fs::write(&probe, b"")
        .with_context(|| format!("the output folder {} is not writable", dir.display()))?;
    fs::remove_file(&probe).with_context(|| format!("cannot clean up in {}", dir.display()))?;
    Ok(())
}

/// Writes `bytes` to `dir/name` through a temporary file and a rename.
fn write_atomic(dir: &Path, name: &str, bytes: &[u8]) -> Result<PathBuf> {
    let path = dir.join(name);
    let tmp = dir.join(format!(".{name}.tmp"));
    let mut f =
        fs::File::create(&tmp).with_context(|| format!("cannot write {}", tmp.display()))?;
    f.write_all(bytes)
        .and_then(|()| f.sync_all())
        .with_context(|| format!("cannot write {}", tmp.display()))?;
    fs::rename(&tmp, &path).with_context(|| format!("cannot write {}", path.display()))?;
    Ok(path)
}

fn history_csv(history: &[GenerationStats]) -> String {
    let mut csv = String::from("generation,best,mean,std,zero,best_so_far,evaluations,seconds\n");
    for s in history {
        csv += &format!(
            "{},{},{},{},{},{},{},{:.3}\n",
            s.generation, s.best, s.mean, s.std, s.zero, s.best_so_far, s.evaluations, s.seconds
        );
    }
    csv
}

fn best_json(best: &ga::Individual, seed: u64, extra: serde_json::Value) -> Result<String> {
    let params = params_from_genes(&best.genes).map_err(anyhow::Error::msg)?;
    let mut value = json!({
        "params": params,
        "fitness": best.fitness,
        "generation": best.generation,
        "seed": seed,
    });
    if let (Some(obj), serde_json::Value::Object(more)) = (value.as_object_mut(), extra) {
        obj.extend(more);
    }
    Ok(serde_json::to_string_pretty(&value)? + "\n")
}

fn write_progress(dir: &Path, p: &Progress<'_>) -> Result<()> {
    let cp = ga::Checkpoint::read(dir)?;
    write_atomic(dir, "history.csv", history_csv(&cp.history).as_bytes())?;
    write_atomic(
        dir,
        "best.json",
        best_json(p.best, cp.config.seed, json!({}))?.as_bytes(),
    )?;
    Ok(())
}

fn finish(
    dir: &Path,
    fitness: &WalkFitness,
    outcome: &Outcome,
    evaluations: usize,
    seconds: f64,
) -> Result<()> {
    let cp = ga::Checkpoint::read(dir)?;
    let params = params_from_genes(&outcome.best.genes).map_err(anyhow::Error::msg)?;
    // The best gait walked again on every evaluation course (flat ground if
    // none); "terrain" and "metrics" are the first course's walk, "courses"
    // has every course's.
    let mut config = fitness.config.clone();
    let mut replays = Vec::with_capacity(fitness.terrains().len());
    for terrain in fitness.terrains() {
        config.sim.terrain = terrain.clone();
        replays.push(walk(&fitness.model, params, &config, &mut |_| {})?.metrics);
    }
    let m = &replays[0];
    let control = &fitness.config.control;
    let metrics = json!({
        "evaluation": {
            "seconds": fitness.config.seconds,
            "control": args::loop_name(control),
            "feedback": {
                "phase_reset": control.phase_reset,
                "pose_control": control.pose_control,
                "k1": control.pose.k1,
                "ki": control.pose.ki,
                "gyro": control.gyro.k_g,
                "pose_reference_s": fitness.config.pose_reference_s,
                "reset_method": control.reset_method,
            },
            "clearance_m": fitness.clearance_m,
            "gamma": fitness.gamma,
            "traverse_bonus": fitness.traverse_bonus,
            "perturbed_runs": fitness.perturbed_runs,
            "robust": fitness.robust.name(),
            "terrain": if fitness.courses.is_empty() {
                json!("flat")
            } else {
                json!(fitness.courses[0])
            },
            "courses": fitness.courses,
        },
        "metrics": {
            "distance_m": m.distance_m,
            "velocity_mps": m.velocity_mps,
            "lateral_deviation_m": m.lateral_deviation_m,
            "fell": m.fell,
            "strongly_oscillates": m.strongly_oscillates,
            "swing_clearance_m": m.swing_clearance_m,
            "swings": m.swings,
        },
        "courses": replays.iter().map(|m| json!({
            "distance_m": m.distance_m,
            "velocity_mps": m.velocity_mps,
            "lateral_deviation_m": m.lateral_deviation_m,
            "fell": m.fell,
            "swing_clearance_m": m.swing_clearance_m,
        })).collect::<Vec<_>>(),
        "converged": outcome.converged,
    });
    write_atomic(
        dir,
        "best.json",
        best_json(&outcome.best, cp.config.seed, metrics)?.as_bytes(),
    )?;
    write_atomic(dir, "history.csv", history_csv(&outcome.history).as_bytes())?;
    let plot = FitnessHistory {
        best: outcome.history.iter().map(|s| s.best).collect(),
        mean: outcome.history.iter().map(|s| s.mean).collect(),
        std: Some(outcome.history.iter().map(|s| s.std).collect()),
    };
    for name in ["fitness.png", "fitness.svg"] {
        fitness_history(
            &plot,
            dir.join(name),
            Size {
                width: 900,
                height: 600,
            },
        )
        .with_context(|| format!("cannot plot {}", dir.join(name).display()))?;
    }
    println!(
        "best fitness {:.3} (generation {}): {:.3} m/s, lateral deviation {:.3} m, swing clearance {:.1} mm, fell: {}",
        outcome.best.fitness,
        outcome.best.generation,
        m.velocity_mps,
        m.lateral_deviation_m,
        m.swing_clearance_m * 1e3,
        m.fell
    );
    if replays.len() > 1 {
        let falls = replays.iter().filter(|m| m.fell).count();
        let mean_v = replays.iter().map(|m| m.velocity_mps).sum::<f64>() / replays.len() as f64;
        println!(
            "on its {} courses: fell on {falls}, mean velocity {mean_v:.3} m/s (the line above is the first course)",
            replays.len()
        );
    }
    if evaluations > 0 {
        println!(
            "{evaluations} evaluations in {seconds:.1} s ({:.1} per second)",
            evaluations as f64 / seconds
        );
    }
    println!(
        "wrote {}/best.json, history.csv, fitness.png, fitness.svg, checkpoint.json",
        dir.display()
    );
    println!("replay: nao-cpg walk --params {}/best.json", dir.display());
    Ok(())
}
