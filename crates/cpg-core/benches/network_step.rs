//! One step of the paper's network (13 oscillators, RK4, and the mapping to
//! 24 joint targets), open loop and with the closed-loop controller; the
//! size of the state a firmware keeps; and a walk's start (the pilot), with
//! and without the limit cycle measured beforehand.

use std::hint::black_box;

use cpg_core::{
    ControllerConfig, CpgController, CpgParams, Integrator, Joint, NetworkInputs,
    PAPER_OSCILLATORS, PaperNetwork, Pilot, PilotConfig, Sensors, TimeStep,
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

/// A walk's start: the warm-up of 3 s at the 10 ms control period, and the limit cycle that
/// phase resetting steers to, which `Pilot::new` measures and a host measures once.
fn pilot_start(c: &mut Criterion) {
    let joints: Vec<(Joint, f32)> = Joint::ALL.iter().map(|&j| (j, 0.0)).collect();
    let config = PilotConfig {
        control: ControllerConfig::default(),
        dt: TimeStep::new(0.01).unwrap(),
        warmup_steps: 300,
        ramp_steps: 100,
        pose_reference_steps: 0,
        pitch_filter_s: 0.5,
    };
    let first = Sensors {
        left_foot_n: 25.0,
        right_foot_n: 25.0,
        trunk_pitch_rad: 0.01,
        trunk_pitch_rate_rad_s: 0.0,
    };
    let cycle = Pilot::limit_cycle().unwrap();
    let mut group = c.benchmark_group("pilot_start");
    group.bench_function("measuring_the_cycle", |b| {
        b.iter(|| black_box(Pilot::new(CpgParams::TABLE_4, &config, &joints, &first)))
    });
    group.bench_function("cycle_given", |b| {
        b.iter(|| {
            black_box(Pilot::with_limit_cycle(
                CpgParams::TABLE_4,
                &config,
                &joints,
                &first,
                cycle,
            ))
        })
    });
    group.finish();
}

criterion_group!(benches, network_step, pilot_start);
criterion_main!(benches);
