//! `cpg-core`'s reference scenario on a Cortex-M4F: the default network with
//! phase resetting, printed over semihosting, then exit 0. Under QEMU:
//!
//!     qemu-system-arm -cpu cortex-m4 -machine mps2-an386 -nographic \
//!         -semihosting-config enable=on,target=native -kernel <elf>
//!
//! `scripts/firmware-test` builds it, runs it and compares its output with
//! the host's (`cargo run -p cpg-core --example reference_run`). A panic
//! prints and exits 1 (panic-semihosting with `exit`).
#![no_std]
#![no_main]

#[path = "../../examples/reference/scenario.rs"]
mod scenario;

use core::fmt;

use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hio};
use panic_semihosting as _;

/// `core::fmt::Write` onto the semihosting stdout.
struct HostOut(hio::HostStream);

impl fmt::Write for HostOut {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        self.0.write_all(s.as_bytes()).map_err(|_| fmt::Error)
    }
}

#[entry]
fn main() -> ! {
    let ran = match hio::hstdout() {
        Ok(stdout) => scenario::run(&mut HostOut(stdout)).is_ok(),
        Err(()) => false,
    };
    debug::exit(if ran {
        debug::EXIT_SUCCESS
    } else {
        debug::EXIT_FAILURE
    });
    loop {
        cortex_m::asm::wfi();
    }
}
