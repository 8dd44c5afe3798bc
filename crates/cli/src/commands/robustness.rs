//! `nao-cpg robustness`: open against closed loop on seeded obstacle courses.

use anyhow::{Context, Result, bail};
use nao_walk::WalkConfig;
use nao_walk::robustness::{Estimate, RobustnessConfig, Summary, robustness};

use crate::args::RobustnessArgs;
use crate::{body, course_spec, params_file, workers};

pub fn run(args: &RobustnessArgs) -> Result<()> {
    let params = params_file::load(args.params.as_deref())?;
    let model = body::model(&args.body)?;
    let spec = course_spec::ranges(args.max_height, args.course_length)?;
    if args.courses == 0 {
        bail!("--courses must be at least 1");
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
        closed_loop: args.feedback.control()?,
        push_n_s: (args.push > 0.0).then_some(args.push),
        push_duration_s: args.push_duration,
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
