//! `nao-cpg robustness`: open against closed loop on seeded obstacle courses.

use anyhow::{Context, Result, bail};
use cpg_core::CpgParams;
use nao_sim::RobotModel;
use nao_walk::WalkConfig;
use nao_walk::robustness::{
    CourseRun, Estimate, Robustness, RobustnessConfig, Summary, course_pair,
};
use nao_walk::spec::Courses;
use rayon::prelude::*;

use crate::args::RobustnessArgs;
use crate::{body, params_file, to_spec, workers};

/// The courses of a `robustness` run as a job: each course (walked open and closed loop) is
/// a pure function of the options, the gait and the body, so the courses can be walked on
/// local threads or, from the Python bindings, as Ray tasks, and reported as the command does.
#[derive(Debug)]
pub struct RobustnessJob {
    args: RobustnessArgs,
    params: CpgParams,
    model: RobotModel,
    urdf: Option<String>,
    config: RobustnessConfig,
}

impl RobustnessJob {
    /// The job of `args`, the gait and the body read from their files.
    pub fn new(args: RobustnessArgs) -> Result<Self> {
        let params = params_file::load(args.params.as_deref())?;
        let (model, urdf) = body::model_and_urdf(&args.body)?;
        Self::with(args, params, model, urdf)
    }

    /// The job of `args` with this gait and body (`urdf`: its text, `None` for the built-in
    /// NAO); a worker's, the driver having read the files.
    pub fn with(
        args: RobustnessArgs,
        params: CpgParams,
        model: RobotModel,
        urdf: Option<String>,
    ) -> Result<Self> {
        let spec = to_spec::random_course(
            args.seed,
            args.obstacles,
            args.max_height,
            args.course_length,
        )
        .ranges()
        .map_err(|e| to_spec::name_option(e.into()))?;
        if !(1..=Courses::MOST).contains(&args.courses) {
            bail!(
                "--courses must be from 1 to {}, got {}",
                Courses::MOST,
                args.courses
            );
        }
        if !(args.push.is_finite() && args.push >= 0.0) {
            bail!("--push must be an impulse >= 0 N s, got {}", args.push);
        }
        if !(args.push_duration.is_finite() && args.push_duration >= 0.0) {
            bail!(
                "--push-duration must be a time >= 0 s, got {}",
                args.push_duration
            );
        }
        let config = RobustnessConfig {
            courses: args.courses,
            obstacles: args.obstacles,
            spec,
            seed: args.seed,
            walk: WalkConfig {
                seconds: args.seconds,
                pose_reference_s: args.feedback.pose_reference,
                ..WalkConfig::default()
            },
            closed_loop: args
                .feedback
                .feedback()
                .controller()
                .map_err(|e| to_spec::name_option(e.into()))?,
            push_n_s: (args.push > 0.0).then_some(args.push),
            push_duration_s: args.push_duration,
            controller: args.controller.controller(),
        };
        config.walk.validate().context("invalid --seconds")?;
        Ok(Self {
            args,
            params,
            model,
            urdf,
            config,
        })
    }

    /// How many courses.
    pub fn courses(&self) -> usize {
        self.config.courses
    }

    /// The gait walked.
    pub fn params(&self) -> CpgParams {
        self.params
    }

    /// The text of the `--urdf` body (`None`: the built-in NAO).
    pub fn urdf(&self) -> Option<&str> {
        self.urdf.as_deref()
    }

    /// `--threads`: how many threads walk here (`None`: one per core).
    pub fn threads(&self) -> Option<usize> {
        self.args.threads
    }

    /// The courses `indices`, each walked open loop then closed loop, in parallel on the
    /// current rayon pool; in `indices`' order.
    pub fn walk(&self, indices: &[usize]) -> Result<Vec<(CourseRun, CourseRun)>> {
        indices.par_iter().map(|&i| self.course(i)).collect()
    }

    /// Course `index` walked open loop, then closed loop.
    pub fn course(&self, index: usize) -> Result<(CourseRun, CourseRun)> {
        if index >= self.config.courses {
            bail!(
                "course {index} does not exist: the run has {}",
                self.config.courses
            );
        }
        course_pair(&self.model, self.params, &self.config, index)
            .with_context(|| format!("a walk on course {index} failed"))
    }

    /// Prints the result of every course's pair, in course order, as the command does: a
    /// table, or one JSON object with `--json`.
    pub fn report(&self, runs: Vec<(CourseRun, CourseRun)>) -> Result<()> {
        if runs.len() != self.config.courses {
            bail!(
                "{} courses' results for a run of {}",
                runs.len(),
                self.config.courses
            );
        }
        print_report(&self.args, &self.config, &Robustness::of(runs))
    }
}

pub fn run(args: RobustnessArgs) -> Result<()> {
    let pool = workers::pool(args.threads)?;
    let job = RobustnessJob::new(args)?;
    let all: Vec<usize> = (0..job.courses()).collect();
    let runs = pool.install(|| job.walk(&all))?;
    job.report(runs)
}

fn print_report(
    args: &RobustnessArgs,
    config: &RobustnessConfig,
    result: &Robustness,
) -> Result<()> {
    if args.json {
        println!("{}", serde_json::to_string(result)?);
        return Ok(());
    }
    let (o, c) = (&result.open_loop, &result.closed_loop);
    let push = if args.push > 0.0 && args.push_duration > 0.0 {
        format!(
            ", one {} N s push over {} s each ({:.2} N)",
            args.push,
            args.push_duration,
            f64::from(args.push) / args.push_duration
        )
    } else if args.push > 0.0 {
        format!(", one {} N s push each", args.push)
    } else {
        String::new()
    };
    println!(
        "{} courses of {} obstacles up to {:.0} mm from {} to {} m, {} s each, seed {}{push}",
        args.courses,
        args.obstacles,
        args.max_height * 1000.0,
        config.spec.x_range.0,
        config.spec.x_range.1,
        args.seconds,
        args.seed
    );
    println!("{:<22}{:<30}{:<30}", "", "open loop", "closed loop");
    let count = |k: usize, n: usize, rate: &Estimate| {
        format!(
            "{k}/{n} ({:.0}%–{:.0}%)",
            100.0 * rate.low,
            100.0 * rate.high
        )
    };
    let falls = |s: &Summary| count(s.falls, s.courses, &s.fall_rate);
    let traversals = |s: &Summary| count(s.traversals, s.courses, &s.traversal_rate);
    let est = |e: &Estimate| format!("{:.3} [{:.3}, {:.3}]", e.value, e.low, e.high);
    println!("{:<22}{:<30}{:<30}", "falls (95% CI)", falls(o), falls(c));
    println!(
        "{:<22}{:<30}{:<30}",
        "traversed (95% CI)",
        traversals(o),
        traversals(c)
    );
    println!(
        "{:<22}{:<30}{:<30}",
        "distance m (95% CI)",
        est(&o.distance_m),
        est(&c.distance_m)
    );
    println!(
        "{:<22}{:<30}{:<30}",
        "deviation m (95% CI)",
        est(&o.lateral_deviation_m),
        est(&c.lateral_deviation_m)
    );
    println!(
        "{:<22}{:<30}{:<30}",
        "resets (95% CI)",
        est(&o.phase_resets),
        est(&c.phase_resets)
    );
    let p = &result.paired;
    println!(
        "paired: both fell on {}, only open loop on {}, only closed loop on {}; \
         McNemar exact p = {:.2e}",
        p.both, p.only_open, p.only_closed, p.p_value
    );
    Ok(())
}
