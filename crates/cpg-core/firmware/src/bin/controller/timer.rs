//! A control step's duration from SysTick, clocked by the core. Under QEMU with `-icount
//! shift=0` each instruction advances the clock 1 ns, so ticks count instructions (40 per tick
//! at the board's 25 MHz); [`StepTimer::calibrate`] measures the ratio rather than assume it.

use cortex_m::peripheral::SYST;
use cortex_m::peripheral::syst::SystClkSource;

const RELOAD: u32 = 0x00FF_FFFF;
/// Iterations of the calibration loop, two instructions each.
const CALIBRATION_LOOPS: u32 = 200_000;

/// SysTick counting down from its largest reload, free running.
pub struct StepTimer(SYST);

impl StepTimer {
    pub fn new(mut syst: SYST) -> Self {
        syst.set_clock_source(SystClkSource::Core);
        syst.set_reload(RELOAD);
        syst.clear_current();
        syst.enable_counter();
        Self(syst)
    }

    /// The counter now.
    pub fn now(&self) -> u32 {
        SYST::get_current()
    }

    /// Ticks since `start` (one wrap of the 24-bit counter at most).
    pub fn since(&self, start: u32) -> u32 {
        start.wrapping_sub(SYST::get_current()) & RELOAD
    }

    /// Instructions per tick, from a loop of known length; 0 if the timer does not move.
    pub fn calibrate(&mut self) -> u32 {
        let start = self.now();
        let mut n = CALIBRATION_LOOPS;
        // SAFETY: a register-only countdown loop; touches no memory.
        unsafe {
            core::arch::asm!("2:", "subs {n}, #1", "bne 2b", n = inout(reg) n, options(nomem, nostack));
        }
        let _ = n;
        let ticks = self.since(start);
        if ticks == 0 {
            0
        } else {
            (2 * CALIBRATION_LOOPS + ticks / 2) / ticks
        }
    }
}
