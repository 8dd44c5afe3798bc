//! `nao-cpg evolve`: the paper's genetic algorithm over the CPG's genes.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use ga::{Ask, GenerationStats, Outcome, Progress, Search};
use indicatif::{ProgressBar, ProgressStyle};
use nao_cpg_plots::{FitnessHistory, Size, fitness_history};
use nao_sim::RobotModel;
use nao_walk::spec::{Experiment, Figures};
use nao_walk::{WalkFitness, params_from_genes, walk};
use serde_json::json;

use super::evolve_live::LiveEvolve;
use super::evolve_mujoco;
use crate::args::EvolveArgs;
use crate::{body, live, params_file, workers};

/// A search in its output folder: the evaluation settings beside the checkpoint, the ask/tell
/// state, the outputs kept current after every generation. `nao-cpg evolve` evaluates its
/// generations on local threads; the Python bindings hand the same job's generations to Ray.
#[derive(Debug)]
pub struct EvolveJob {
    out: PathBuf,
    spec: Experiment,
    /// Where it came from, as best.json records it.
    provenance: serde_json::Value,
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
        if let Some(name) = &args.preset {
            bail!("--preset {name} is expanded before parsing (nao_cpg_cli::preset::expand)");
        }
        let (model, urdf) = body::model_and_urdf(&args.body)?;
        let out = args.resume.clone().unwrap_or_else(|| args.out.clone());
        // The spec lives beside the checkpoint, so that a resumed run evaluates as the run it
        // continues.
        let spec = match &args.resume {
            Some(dir) => read_spec(dir)?,
            None => args.experiment()?,
        };
        let fitness = spec.fitness(model)?;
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
        let body_text = urdf.as_deref().unwrap_or(nao_sim::nao::urdf_string());
        prepare_folder(&out)?;
        let search = match &args.resume {
            Some(dir) => Search::resume(&spec.problem(body_text), dir)?,
            None => {
                let search = spec.ga(body_text)?.start(&initial)?;
                write_atomic(&out, SPEC, (spec.to_json() + "\n").as_bytes())?;
                search
            }
        };
        let search = search
            .reuse_evaluations(!ga::Fitness::depends_on_seed(&fitness))
            .check_kept(ga::Fitness::checks_kept(&fitness));
        let provenance = json!({
            "tool": concat!("nao-cpg ", env!("CARGO_PKG_VERSION")),
            // A gait file is a spec: its own search again (with the same first members).
            "command": std::iter::once("nao-cpg evolve --spec best.json".to_owned())
                .chain(args.init.iter().map(|p| format!("--init {}", p.display())))
                .collect::<Vec<_>>()
                .join(" "),
            "parents": args.init.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
            "body": if urdf.is_some() { "--urdf" } else { "built-in NAO H25 V5" },
        });
        Ok(Self {
            out,
            spec,
            provenance,
            urdf,
            fitness,
            search,
            threads: args.threads,
            quiet: args.quiet,
            started: None,
            evaluations: 0,
        })
    }

    /// Adds `options` (a check the caller runs besides the job's own evaluation) to the
    /// command best.json gives for the run's search again.
    pub fn add_to_command(&mut self, options: &str) {
        if let Some(command) = self.provenance.get_mut("command")
            && let Some(text) = command.as_str().map(str::to_owned)
        {
            *command = json!(format!("{text} {options}"));
        }
    }

    /// The output folder.
    pub fn out(&self) -> &Path {
        &self.out
    }

    /// What each individual's fitness is.
    pub fn fitness(&self) -> &WalkFitness {
        &self.fitness
    }

    /// The run's spec, as `evolve.json` holds it: with the body, all a remote worker needs to
    /// rebuild [`Self::fitness`] ([`fitness_of_settings`]).
    pub fn settings_json(&self) -> Result<String> {
        Ok(self.spec.canonical())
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

    /// Their fitness (or keep scores, as asked), in the order asked. Once that completes the
    /// generation, writes the checkpoint, then history.csv and best.json, so that a killed run
    /// leaves them behind; returns whether it did.
    pub fn tell(&mut self, generation: usize, fitness: &[f64]) -> Result<bool> {
        if !self.search.tell(generation, fitness)? {
            return Ok(false);
        }
        if let Some(cp) = self.search.checkpoint() {
            cp.write(&self.out)?;
        }
        if let Some(p) = self.search.progress() {
            self.evaluations += p.stats.evaluations;
            write_progress(&self.out, &p, &self.gait_record())?;
        }
        Ok(true)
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
            &self.gait_record(),
            &outcome,
            self.evaluations,
            seconds,
        )
    }

    /// What every best.json of this run records besides the gait: its spec and provenance.
    fn gait_record(&self) -> serde_json::Value {
        json!({"spec": self.spec.to_value(), "provenance": self.provenance})
    }
}

/// The fitness a run with the settings `settings_json` (as [`EvolveJob::settings_json`] gives
/// them) evaluates with on `model`.
pub fn fitness_of_settings(settings_json: &str, model: RobotModel) -> Result<WalkFitness> {
    let spec = Experiment::from_json(settings_json).context("invalid evaluation settings")?;
    Ok(spec.fitness(model)?)
}

pub fn run(args: &EvolveArgs) -> Result<()> {
    if args.print_spec {
        if args.mujoco.any() {
            eprintln!(
                "note: a spec holds the search's Rapier side; its MuJoCo check is not part of \
                 it: run it with --spec FILE and the check's options (--transfer-kept \
                 --transfer-runs 7 for --preset walks)"
            );
        }
        println!("{}", args.experiment()?.to_json());
        return Ok(());
    }
    let checked = args
        .resume
        .as_deref()
        .filter(|dir| evolve_mujoco::is_checked_run(dir));
    if args.mujoco.any() || checked.is_some() {
        if args.live.live.is_some() {
            let what = match checked {
                Some(dir) => format!("{} ({})", dir.display(), evolve_mujoco::TRANSFER_SETTINGS),
                None => "this search (--transfer...)".to_owned(),
            };
            bail!("{what} is checked in MuJoCo, by the Python search, which cannot stream --live");
        }
        // Bad options are named here, before any interpreter is looked for.
        if args.resume.is_none() {
            args.experiment()?;
        }
        return evolve_mujoco::hand_over(&evolve_mujoco::own_args());
    }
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
        if !job.tell(ask.generation, &values)? {
            continue;
        }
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

/// The file holding a run's spec, in its folder.
const SPEC: &str = Experiment::SEARCH_FILE;

/// The spec of the run in `dir`.
fn read_spec(dir: &Path) -> Result<Experiment> {
    Ok(Experiment::read_search(dir)?)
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

fn best_json(
    best: &ga::Individual,
    seed: u64,
    record: &serde_json::Value,
    extra: serde_json::Value,
) -> Result<String> {
    let params = params_from_genes(&best.genes).map_err(anyhow::Error::msg)?;
    let mut value = json!({
        "params": params,
        "fitness": best.fitness,
        "generation": best.generation,
        "seed": seed,
    });
    if let (Some(kept), Some(obj)) = (best.kept, value.as_object_mut()) {
        obj.insert("kept".into(), json!(kept));
    }
    for more in [record.clone(), extra] {
        if let (Some(obj), serde_json::Value::Object(more)) = (value.as_object_mut(), more) {
            obj.extend(more);
        }
    }
    Ok(serde_json::to_string_pretty(&value)? + "\n")
}

fn write_progress(dir: &Path, p: &Progress<'_>, record: &serde_json::Value) -> Result<()> {
    let cp = ga::Checkpoint::read(dir)?;
    write_atomic(dir, "history.csv", history_csv(&cp.history).as_bytes())?;
    write_atomic(
        dir,
        "best.json",
        best_json(p.best, cp.config.seed, record, json!({}))?.as_bytes(),
    )?;
    Ok(())
}

fn finish(
    dir: &Path,
    fitness: &WalkFitness,
    record: &serde_json::Value,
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
    let metrics = json!({
        "metrics": Figures::from(m),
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
        best_json(&outcome.best, cp.config.seed, record, metrics)?.as_bytes(),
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
    if let Some(kept) = outcome.best.kept {
        let what = match fitness.shaping.keep_by {
            nao_walk::KeepBy::Score => "its score under",
            nao_walk::KeepBy::Falls => "standing",
            nao_walk::KeepBy::Steps => "stepping and standing",
        };
        let dt = fitness.shaping.keep_fine_dt;
        let fine = if dt > 0.0 {
            format!(", and at the finer step of {dt} s")
        } else {
            String::new()
        };
        println!(
            "kept for {what} {} pushes{fine}: {kept:.3}",
            fitness.shaping.keep_pushes
        );
    }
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
