//! The host-side `no_std` gate of `cpg-core` (see `scripts/firmware-test`).
//!
//! A `#![no_std]` staticlib with its own `#[panic_handler]` that steps a
//! [`CpgController`] over the paper's network. If `cpg-core` without `std`,
//! or a dependency it pulls in (also with `serde`), links `std`, `std`'s
//! panic handler clashes with this one and the build fails with
//! `duplicate lang item panic_impl`.
#![no_std]

use core::panic::PanicInfo;

use cpg_core::{
    ControllerConfig, CpgController, CpgParams, Joint, PaperNetwork, Sensors, TimeStep,
};

/// Steps the default controller `steps` times at 10 ms with the left foot
/// loaded and returns the last left hip pitch target, rad (NaN if the
/// default configuration were invalid).
#[unsafe(no_mangle)]
pub extern "C" fn cpg_core_nostd_gate(steps: u32) -> f32 {
    let network = PaperNetwork::paper(CpgParams::TABLE_4);
    let (Ok(mut controller), Ok(dt)) = (
        CpgController::new(network, ControllerConfig::default()),
        TimeStep::new(0.01),
    ) else {
        return f32::NAN;
    };
    let sensors = Sensors {
        left_foot_n: 50.0,
        ..Sensors::default()
    };
    let mut target = f32::NAN;
    for _ in 0..steps {
        target = controller.step(dt, &sensors).network.targets[Joint::LHipPitch];
    }
    target
}

#[panic_handler]
fn panic(_: &PanicInfo) -> ! {
    loop {}
}
