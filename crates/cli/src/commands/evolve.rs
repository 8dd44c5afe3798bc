//! `nao-cpg evolve`: the paper's genetic algorithm over the CPG's genes.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use cpg_core::ControllerConfig;
use ga::{
    Bounds, Convergence, Crossover, Ga, GaConfig, GenerationStats, Mutation, NegativeFitness,
    Outcome, Progress,
};
use indicatif::{ProgressBar, ProgressStyle};
use nao_cpg_plots::{FitnessHistory, Size, fitness_history};
use nao_sim::{CourseSpec, ObstacleCourse};
use nao_walk::{WalkConfig, WalkFitness, gene_bounds, params_from_genes, walk};
use serde::{Deserialize, Serialize};
use serde_json::json;

use crate::args::{CrossoverArg, EvolveArgs, MutationArg, NegativeArg};
use crate::{body, workers};

pub fn run(args: &EvolveArgs) -> Result<()> {
    let model = body::model(&args.body)?;
    let out = args.resume.clone().unwrap_or_else(|| args.out.clone());
    // The evaluation's own settings live beside the checkpoint, so that a
    // resumed run evaluates as the run it continues.
    let settings = match &args.resume {
        Some(dir) => read_settings(dir)?,
        None => Settings {
            seconds: args.seconds,
            closed_loop: args.closed_loop,
            obstacles: args.obstacles,
            course_seed: args.course_seed,
        },
    };
    // The paper evaluates open loop, on flat ground (§2.3, §4); --closed-loop
    // evolves the gait with its feedback, --obstacles on one seeded course.
    let mut walk_config = WalkConfig {
        seconds: settings.seconds,
        control: if settings.closed_loop {
            ControllerConfig::default()
        } else {
            ControllerConfig::open_loop()
        },
        ..WalkConfig::default()
    };
    walk_config.sim.terrain = ObstacleCourse::random(
        settings.course_seed,
        settings.obstacles,
        &CourseSpec::default(),
    );
    walk_config.validate().context("invalid --seconds")?;
    let fitness = WalkFitness {
        model,
        config: walk_config,
    };
    let problem = fitness.problem();
    prepare_folder(&out)?;
    if args.resume.is_none() {
        write_atomic(
            &out,
            SETTINGS,
            serde_json::to_string_pretty(&settings)?.as_bytes(),
        )?;
    }

    let pool = workers::pool(args.threads)?;

    let fresh = match args.resume {
        Some(_) => None,
        None => Some(Ga::new(
            ga_config(args)?,
            Bounds::new(gene_bounds())?,
            problem.clone(),
        )?),
    };
    let bar = if args.quiet {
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
    let started = Instant::now();
    let mut evaluations = 0usize;
    let mut failure: Option<anyhow::Error> = None;
    let mut observer = |p: &Progress<'_>| {
        evaluations += p.stats.evaluations;
        bar.set_length(p.generations as u64);
        bar.set_position(p.stats.generation as u64 + 1);
        let rate = p.stats.evaluations as f64 / p.stats.seconds.max(1e-9);
        bar.set_message(format!(
            "best {:.3} mean {:.3} | {rate:.1} eval/s",
            p.best.fitness, p.stats.mean
        ));
        // Keep the outputs current, so a killed run leaves them behind too.
        if failure.is_none()
            && let Err(e) = write_progress(&out, p)
        {
            failure = Some(e);
        }
    };
    let outcome = pool.install(|| match (&fresh, &args.resume) {
        (Some(ga), _) => ga.run(&fitness, Some(&out), &mut observer),
        (None, Some(dir)) => Ga::resume(&problem, &fitness, dir, &mut observer),
        (None, None) => unreachable!("a run is either fresh or resumed"),
    });
    bar.finish_and_clear();
    if let Some(e) = failure {
        return Err(e);
    }
    let outcome = outcome.context("the genetic algorithm stopped")?;
    let seconds = started.elapsed().as_secs_f64();
    finish(&out, &fitness, &outcome, evaluations, seconds)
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
    /// The seed of that course.
    #[serde(default)]
    course_seed: u64,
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
    let replay = walk(&fitness.model, params, &fitness.config, &mut |_| {})?;
    let m = &replay.metrics;
    let metrics = json!({
        "evaluation": {
            "seconds": fitness.config.seconds,
            "control": if fitness.config.control.phase_reset { "closed loop" } else { "open loop" },
            "terrain": if fitness.config.sim.terrain.obstacles.is_empty() {
                json!("flat")
            } else {
                json!(fitness.config.sim.terrain)
            },
        },
        "metrics": {
            "distance_m": m.distance_m,
            "velocity_mps": m.velocity_mps,
            "lateral_deviation_m": m.lateral_deviation_m,
            "fell": m.fell,
            "strongly_oscillates": m.strongly_oscillates,
        },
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
        "best fitness {:.3} (generation {}): {:.3} m/s, lateral deviation {:.3} m, fell: {}",
        outcome.best.fitness,
        outcome.best.generation,
        m.velocity_mps,
        m.lateral_deviation_m,
        m.fell
    );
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
