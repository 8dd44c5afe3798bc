//! UART0 of the mps2-an386: an Arm CMSDK APB UART (DDI0479C, §4.2), polled. QEMU connects it
//! to its first `-serial` backend.

use core::ptr::{read_volatile, write_volatile};

const BASE: usize = 0x4000_4000;
const DATA: *mut u32 = BASE as *mut u32;
const STATE: *const u32 = (BASE + 0x04) as *const u32;
const CTRL: *mut u32 = (BASE + 0x08) as *mut u32;
const BAUDDIV: *mut u32 = (BASE + 0x10) as *mut u32;
const STATE_TX_FULL: u32 = 1 << 0;
const STATE_RX_FULL: u32 = 1 << 1;
const CTRL_TX_RX_ENABLE: u32 = 0b11;
/// 25 MHz / 217 ≈ 115200 baud; the UART takes no divider below 16.
const DIVIDER: u32 = 217;

/// The polled UART.
pub struct Uart(());

impl Uart {
    /// Enables transmitter and receiver.
    pub fn new() -> Self {
        // SAFETY: the UART's registers, at their documented addresses; nothing else uses them.
        unsafe {
            write_volatile(BAUDDIV, DIVIDER);
            write_volatile(CTRL, CTRL_TX_RX_ENABLE);
        }
        Self(())
    }

    /// Waits for the next byte.
    pub fn read_byte(&mut self) -> u8 {
        // SAFETY: as in `new`.
        unsafe {
            while read_volatile(STATE) & STATE_RX_FULL == 0 {}
            read_volatile(DATA) as u8
        }
    }

    /// Sends `bytes`, waiting while the transmit buffer is full.
    pub fn write_all(&mut self, bytes: &[u8]) {
        for &b in bytes {
            // SAFETY: as in `new`.
            unsafe {
                while read_volatile(STATE) & STATE_TX_FULL != 0 {}
                write_volatile(DATA, u32::from(b));
            }
        }
    }
}
