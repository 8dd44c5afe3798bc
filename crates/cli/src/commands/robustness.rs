//! `nao-cpg robustness`: open against closed loop on seeded obstacle courses.

use anyhow::{Context, Result, bail};
use nao_sim::CourseSpec;
use nao_walk::WalkConfig;
use nao_walk::robustness::{Estimate, RobustnessConfig, Summary, robustness};

use crate::args::RobustnessArgs;
use crate::{body, params_file, workers};

pub fn run(args: &RobustnessArgs) -> Result<()> {
    let params = params_file::load(args.params.as_deref())?;
    let model = body::model(&args.body)?;
    let spec = CourseSpec::default();
    if !(args.max_height.is_finite() && args.max_height >= spec.height_range.0) {
        bail!(
            "--max-height must be at least {} m, got {}",
            spec.height_range.0,
            args.max_height
        );
    }
    if args.courses == 0 {
        bail!("--courses must be at least 1");
    }
    if !(args.push.is_finite() && args.push >= 0.0) {
        bail!("--push must be an impulse >= 0 N s, got {}", args.push);
    }
    let config = RobustnessConfig {
        courses: args.courses,
        obstacles: args.obstacles,
        spec: CourseSpec {
            height_range: (spec.height_range.0, args.max_height),
            ..spec
        },
        seed: args.seed,
        walk: WalkConfig {
            seconds: args.seconds,
            pose_reference_s: args.feedback.pose_reference,
            ..WalkConfig::default()
        },
        closed_loop: args.feedback.control(),
        push_n_s: (args.push > 0.0).then_some(args.push),
    };
    let pool = workers::pool(args.threads)?;
    let result = pool
        .install(|| robustness(&model, params, &config))
        .context("a walk failed")?;
    if args.json {
        println!("{}", serde_json::to_string(&result)?);
        return Ok(());
    }
    let (o, c) = (&result.open_loop, &result.closed_loop);
    let push = if args.push > 0.0 {
        format!(", one {} N s push each", args.push)
    } else {
        String::new()
    };
    println!(
        "{} courses of {} obstacles up to {:.0} mm, {} s each, seed {}{push}",
        args.courses,
        args.obstacles,
        args.max_height * 1000.0,
        args.seconds,
        args.seed
    );
    println!("{:<22}{:<30}{:<30}", "", "open loop", "closed loop");
    let falls = |s: &Summary| {
        format!(
            "{}/{} ({:.0}%–{:.0}%)",
            s.falls,
            s.courses,
            100.0 * s.fall_rate.low,
            100.0 * s.fall_rate.high
        )
    };
    let est = |e: &Estimate| format!("{:.3} [{:.3}, {:.3}]", e.value, e.low, e.high);
    println!("{:<22}{:<30}{:<30}", "falls (95% CI)", falls(o), falls(c));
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
    Ok(())
}
