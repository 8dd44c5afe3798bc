//! `nao-cpg network`: the open-loop CPG network's joint targets.

use anyhow::{Context, Result};
use cpg_core::{NetworkInputs, NetworkOutput, PAPER_OSCILLATORS, PaperNetwork};

use super::csv;
use crate::args::NetworkArgs;
use crate::params_file;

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

    let mut w = csv::open(&args.out.csv)?;
    write!(w, "t,pacemaker")?;
    for joint in &driven {
        write!(w, ",{joint}")?;
    }
    writeln!(w)?;
    let emit = |w: &mut dyn std::io::Write, i: u64, out: &NetworkOutput<PAPER_OSCILLATORS>| {
        let t = i as f64 * f64::from(dt.seconds());
        let values =
            std::iter::once(out.output(pacemaker)).chain(driven.iter().map(|&j| out.targets[j]));
        csv::row(w, t, values)
    };
    emit(&mut *w, 0, &net.current(None))?;
    for i in 1..=n {
        let out = net.step(dt, &NetworkInputs::OPEN_LOOP);
        emit(&mut *w, i, &out)?;
    }
    w.flush().context("cannot write the CSV")?;
    Ok(())
}
