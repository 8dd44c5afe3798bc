//! `nao-cpg oscillator`: one Table 1 oscillator (Fig. 2).

use anyhow::{Context, Result};
use cpg_core::{Coupling, Feedback, Oscillator, OscillatorParams};

use super::csv;
use crate::args::OscillatorArgs;

pub fn run(args: &OscillatorArgs) -> Result<()> {
    let (dt, n) = csv::steps(&args.out)?;
    let mut osc = Oscillator::new(OscillatorParams::TABLE_1, args.kf).context("invalid --kf")?;
    let mut w = csv::open(&args.out.csv)?;
    writeln!(w, "t,u1,v1,u2,v2,output")?;
    let emit = |w: &mut dyn std::io::Write, i: u64, osc: &Oscillator| {
        let s = osc.state();
        csv::row(
            w,
            i as f64 * f64::from(dt.seconds()),
            [s.u1, s.v1, s.u2, s.v2, osc.output()],
        )
    };
    emit(&mut *w, 0, &osc)?;
    for i in 1..=n {
        osc.step(dt, Coupling::NONE, Feedback::NONE);
        emit(&mut *w, i, &osc)?;
    }
    w.flush().context("cannot write the CSV")?;
    Ok(())
}
