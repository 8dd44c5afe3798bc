//! The walk controller on a Cortex-M4F: cpg-core's `Pilot` answering the host over the UART
//! with cpg-link's frames (a [`Request`] in, a [`Reply`] out). Under QEMU:
//!
//!     qemu-system-arm -cpu cortex-m4 -machine mps2-an386 -nographic -icount shift=0 \
//!         -semihosting-config enable=on,target=native -serial tcp:HOST:PORT -kernel <elf>
//!
//! `nao-cpg walk --controller firmware` starts it so and walks the simulated NAO with it. A
//! panic prints over semihosting and exits 1, which the host reports.
#![no_std]
#![no_main]

mod stack;
mod timer;
mod uart;

use core::mem::size_of;

use cortex_m_rt::entry;
use cpg_core::{CpgController, JOINT_COUNT, PAPER_OSCILLATORS, Pilot};
use cpg_link::{
    Accumulator, Hello, MAX_FRAME, Refusal, Reply, Report, Request, Start, Stepped, VERSION,
};
use panic_semihosting as _;

/// The sequence number of a reply to a frame too damaged to have one.
const NO_SEQUENCE: u32 = u32::MAX;

#[entry]
fn main() -> ! {
    stack::paint();
    let peripherals = cortex_m::Peripherals::take();
    let mut timer = peripherals.map(|p| timer::StepTimer::new(p.SYST));
    let instructions_per_tick = timer.as_mut().map_or(0, timer::StepTimer::calibrate);
    let mut serial = uart::Uart::new();
    let mut frames = Accumulator::new();
    let mut out = [0u8; MAX_FRAME + 1];
    let mut pilot: Option<Pilot> = None;
    loop {
        let Some(frame) = frames.push(serial.read_byte()) else {
            continue;
        };
        let (seq, reply) = match frame.and_then(|f| cpg_link::decode::<Request>(f)) {
            Err(_) => (NO_SEQUENCE, Reply::Refused(Refusal::BadFrame)),
            Ok((seq, Request::Hello { version })) if version != VERSION => (
                seq,
                Reply::Refused(Refusal::Version {
                    controller: VERSION,
                    host: version,
                }),
            ),
            Ok((seq, Request::Hello { .. })) => (
                seq,
                Reply::Hello(Hello {
                    version: VERSION,
                    oscillators: PAPER_OSCILLATORS as u16,
                    pilot_bytes: size_of::<Pilot>() as u32,
                    controller_bytes: size_of::<CpgController<PAPER_OSCILLATORS>>() as u32,
                    instructions_per_tick,
                }),
            ),
            Ok((seq, Request::Start(start))) => (seq, begin(&start, &mut pilot)),
            Ok((seq, Request::Report)) => (
                seq,
                Reply::Report(Report {
                    stack_bytes: stack::high_water(),
                    static_bytes: stack::static_bytes(),
                }),
            ),
            Ok((seq, Request::Step(sensors))) => match pilot.as_mut() {
                None => (seq, Reply::Refused(Refusal::NotStarted)),
                Some(pilot) => {
                    let mut targets = [0.0; JOINT_COUNT];
                    let started = timer.as_ref().map(timer::StepTimer::now);
                    let step = pilot.step(&sensors, &mut targets);
                    let ticks = match (timer.as_ref(), started) {
                        (Some(t), Some(s)) => t.since(s),
                        _ => 0,
                    };
                    let resets = pilot.controller().resets();
                    (
                        seq,
                        Reply::Stepped(Stepped {
                            targets,
                            step,
                            resets,
                            ticks,
                        }),
                    )
                }
            },
        };
        // Every reply fits a frame (cpg-link's tests check the largest); should one not, the
        // host's read times out and names the request.
        if let Ok(n) = cpg_link::encode(seq, &reply, &mut out) {
            serial.write_all(&out[..n]);
        }
    }
}

fn begin(start: &Start, pilot: &mut Option<Pilot>) -> Reply {
    *pilot = None;
    match Pilot::new(start.params, &start.config, start.joints(), &start.first) {
        Ok(p) => {
            *pilot = Some(p);
            Reply::Started
        }
        Err(_) => Reply::Refused(Refusal::InvalidStart),
    }
}
