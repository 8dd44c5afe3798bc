//! `nao-cpg oscillator`: one Table 1 oscillator (Fig. 2), as CSV and/or a plot.

use anyhow::{Context, Result};
use cpg_core::{Coupling, Feedback, Oscillator, OscillatorParams};
use nao_cpg_plots::OscillatorTrace;

use super::csv::{self, Thinning};
use crate::args::OscillatorArgs;

pub fn run(args: &OscillatorArgs) -> Result<()> {
    let (dt, n) = csv::steps(&args.out)?;
    let mut osc = Oscillator::new(OscillatorParams::TABLE_1, args.kf).context("invalid --kf")?;
    csv::check_plot_path(&args.out)?;
    let mut w = csv::open_optional(&args.out)?;
    let mut trace = args.out.plot.as_ref().map(|_| OscillatorTrace::default());
    let thinning = Thinning::new(n);
    if let Some(w) = w.as_mut() {
        writeln!(w, "t,u1,v1,u2,v2,output")?;
    }
    let mut emit = |i: u64, osc: &Oscillator| -> Result<()> {
        let s = osc.state();
        let t = i as f64 * f64::from(dt.seconds());
        let values = [s.u1, s.v1, s.u2, s.v2, osc.output()];
        if let Some(w) = w.as_mut() {
            csv::row(&mut **w, t, values)?;
        }
        if let Some(trace) = trace.as_mut().filter(|_| thinning.keeps(i)) {
            trace.time.push(t);
            let [u1, v1, u2, v2, o] = values.map(f64::from);
            trace.u1.push(u1);
            trace.v1.push(v1);
            trace.u2.push(u2);
            trace.v2.push(v2);
            trace.output.push(o);
        }
        Ok(())
    };
    emit(0, &osc)?;
    for i in 1..=n {
        osc.step(dt, Coupling::NONE, Feedback::NONE);
        emit(i, &osc)?;
    }
    if let Some(mut w) = w {
        w.flush().context("cannot write the CSV")?;
    }
    if let (Some(path), Some(trace)) = (&args.out.plot, trace) {
        nao_cpg_plots::oscillator(&trace, path, args.out.size.plot_size)
            .with_context(|| format!("cannot plot {}", path.display()))?;
    }
    Ok(())
}
