//! `nao-cpg network`: the open-loop CPG network's joint targets, as CSV and/or a plot.

use anyhow::{Context, Result};
use cpg_core::{Joint, NetworkInputs, NetworkOutput, PAPER_OSCILLATORS, PaperNetwork};
use nao_cpg_plots::{JointTargets, Series};

use super::csv::{self, Thinning};
use crate::args::NetworkArgs;
use crate::params_file;

/// Which panel of the joint-target plot a joint goes in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Group {
    LegsSagittal,
    LegsCoronal,
    Arms,
}

fn group(joint: Joint) -> Group {
    let name = joint.name();
    if name.contains("Shoulder") || name.contains("Elbow") || name.contains("Wrist") {
        Group::Arms
    } else if name.ends_with("Roll") {
        Group::LegsCoronal
    } else {
        Group::LegsSagittal
    }
}

pub fn run(args: &NetworkArgs) -> Result<()> {
    let (dt, n) = csv::steps(&args.out)?;
    let params = params_file::load(args.params.as_deref())?;
    let mut net = PaperNetwork::paper(params);
    let pacemaker = net.topology().pacemaker();
    let driven: Vec<_> = net
        .topology()
        .nodes()
        .iter()
        .filter_map(|node| node.joint)
        .collect();
    csv::check_plot_path(&args.out)?;

    let mut w = csv::open_optional(&args.out)?;
    if let Some(w) = w.as_mut() {
        write!(w, "t,pacemaker")?;
        for joint in &driven {
            write!(w, ",{joint}")?;
        }
        writeln!(w)?;
    }
    let plotting = args.out.plot.is_some();
    let thinning = Thinning::new(n);
    let mut time = Vec::new();
    let mut series: Vec<Vec<f64>> = vec![Vec::new(); driven.len()];
    let mut emit = |i: u64, out: &NetworkOutput<PAPER_OSCILLATORS>| -> Result<()> {
        let t = i as f64 * f64::from(dt.seconds());
        if let Some(w) = w.as_mut() {
            let values = std::iter::once(out.output(pacemaker))
                .chain(driven.iter().map(|&j| out.targets[j]));
            csv::row(&mut **w, t, values)?;
        }
        if plotting && thinning.keeps(i) {
            time.push(t);
            for (s, &j) in series.iter_mut().zip(&driven) {
                s.push(f64::from(out.targets[j]));
            }
        }
        Ok(())
    };
    emit(0, &net.current(None))?;
    for i in 1..=n {
        let out = net.step(dt, &NetworkInputs::OPEN_LOOP);
        emit(i, &out)?;
    }
    if let Some(mut w) = w {
        w.flush().context("cannot write the CSV")?;
    }
    if let Some(path) = &args.out.plot {
        let mut targets = JointTargets {
            time,
            ..JointTargets::default()
        };
        for (&joint, values) in driven.iter().zip(series) {
            let named: Series = (joint.name().to_owned(), values);
            match group(joint) {
                Group::LegsSagittal => targets.legs_sagittal.push(named),
                Group::LegsCoronal => targets.legs_coronal.push(named),
                Group::Arms => targets.arms.push(named),
            }
        }
        nao_cpg_plots::joint_targets(&targets, path, args.out.size.plot_size)
            .with_context(|| format!("cannot plot {}", path.display()))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joints_fall_in_their_panels() {
        assert_eq!(group(Joint::LHipPitch), Group::LegsSagittal);
        assert_eq!(group(Joint::RKneePitch), Group::LegsSagittal);
        assert_eq!(group(Joint::LAnklePitch), Group::LegsSagittal);
        assert_eq!(group(Joint::RHipRoll), Group::LegsCoronal);
        assert_eq!(group(Joint::LAnkleRoll), Group::LegsCoronal);
        assert_eq!(group(Joint::LShoulderPitch), Group::Arms);
        assert_eq!(group(Joint::RShoulderRoll), Group::Arms);
    }
}
