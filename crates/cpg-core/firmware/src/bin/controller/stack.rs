//! The stack's high-water mark: the free RAM between the static data and the stack is painted
//! with a pattern at boot; the deepest the stack has grown is where the pattern ends.

use core::ptr::{addr_of, read_volatile, write_volatile};

const PAINT: u32 = 0xA5A5_A5A5;
/// Left unpainted below the stack pointer at boot: the frame `paint` runs in.
const MARGIN: usize = 256;

unsafe extern "C" {
    // cortex-m-rt's linker script: where static RAM starts and ends, and the stack's top.
    static __sdata: u32;
    static __ebss: u32;
    static _stack_start: u32;
}

fn bottom() -> usize {
    (addr_of!(__ebss) as usize + 3) & !3
}

fn top() -> usize {
    addr_of!(_stack_start) as usize
}

/// Paints the free RAM below the current stack pointer.
pub fn paint() {
    let sp = cortex_m::register::msp::read() as usize;
    let mut at = bottom();
    while at + 4 <= sp.saturating_sub(MARGIN) {
        // SAFETY: word-aligned RAM between the end of .bss and below the live stack, which
        // nothing uses (there is no heap).
        unsafe { write_volatile(at as *mut u32, PAINT) };
        at += 4;
    }
}

/// The deepest the stack has been since `paint`, bytes.
pub fn high_water() -> u32 {
    let mut at = bottom();
    // SAFETY: reads of the painted region, word-aligned, below the stack's top.
    while at < top() && unsafe { read_volatile(at as *const u32) } == PAINT {
        at += 4;
    }
    (top() - at) as u32
}

/// `.data` and `.bss`, bytes.
pub fn static_bytes() -> u32 {
    (bottom() - addr_of!(__sdata) as usize) as u32
}
