//! One step of the paper's network (13 oscillators, RK4, and the mapping to
//! 24 joint targets), open loop and with the closed-loop controller; and
//! the size of the state a firmware keeps.

use std::hint::black_box;

use cpg_core::{
    ControllerConfig, CpgController, CpgParams, Integrator, NetworkInputs, PAPER_OSCILLATORS,
    PaperNetwork, Sensors, TimeStep,
};
use criterion::{Criterion, criterion_group, criterion_main};

fn network_step(c: &mut Criterion) {
    let dt = TimeStep::new(0.01).unwrap();
    println!(
        "state sizes: PaperNetwork {} B, CpgController<{PAPER_OSCILLATORS}> {} B",
        size_of::<PaperNetwork>(),
        size_of::<CpgController<PAPER_OSCILLATORS>>()
    );
    let mut group = c.benchmark_group("network_step");
    for (name, integrator) in [
        ("rk4", Integrator::RungeKutta4),
        ("euler", Integrator::ForwardEuler),
    ] {
        let mut net = PaperNetwork::paper(CpgParams::TABLE_4).with_integrator(integrator);
        group.bench_function(name, |b| {
            // The output stays where the step wrote it, as for a caller that
            // reads its fields; returning it from the closure would time
            // criterion moving 148 B of just-written memory too, whose loads
            // cannot be forwarded from the step's stores (about 10 ns more).
            b.iter(|| {
                let out = net.step(dt, black_box(&NetworkInputs::OPEN_LOOP));
                black_box(&out);
            })
        });
    }
    let mut ctl = CpgController::new(
        PaperNetwork::paper(CpgParams::TABLE_4),
        ControllerConfig::default(),
    )
    .unwrap();
    let sensors = Sensors {
        left_foot_n: 25.0,
        right_foot_n: 25.0,
        trunk_pitch_rad: 0.01,
        trunk_pitch_rate_rad_s: 0.0,
    };
    group.bench_function("controller_rk4", |b| {
        b.iter(|| black_box(ctl.step(dt, black_box(&sensors))))
    });
    group.finish();
}

criterion_group!(benches, network_step);
criterion_main!(benches);
