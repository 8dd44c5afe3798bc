//! The controller firmware as a walk's controller: cpg-core's `Pilot` on an emulated
//! Cortex-M4F (QEMU's mps2-an386), spoken to over its UART with cpg-link's frames.
//!
//! QEMU connects the board's UART to a TCP socket this side listens on; every control period
//! one request goes out and one reply must come back within [`FirmwareOptions::reply_timeout`].
//! Whatever goes wrong — QEMU missing or dying, a damaged or late frame, an image of another
//! protocol version — ends the walk with a [`FirmwareError`] that names it, and QEMU is killed
//! when the controller is dropped.

mod qemu;

use std::collections::VecDeque;
use std::io::{ErrorKind, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use cpg_core::{
    ControllerStep, CpgParams, JOINT_COUNT, Joint, PAPER_OSCILLATORS, Pilot, PilotConfig, Sensors,
};
use cpg_link::{
    Accumulator, Hello, LinkError, MAX_FRAME, Refusal, Reply, Report, Request, Start, VERSION,
};
use qemu::{Qemu, accept};

/// How to run the controller firmware.
#[derive(Debug, Clone, PartialEq)]
pub struct FirmwareOptions {
    /// The controller image (an ELF of `cpg-core-controller`).
    pub elf: PathBuf,
    /// The emulator. Default `qemu-system-arm` on `PATH`.
    pub qemu: PathBuf,
    /// Longest wait for each reply. Default 2 s: a control step takes well under a millisecond
    /// of the emulator's time, so only a hung or overloaded emulator comes near it.
    pub reply_timeout: Duration,
    /// Longest wait for QEMU to start, connect and answer the handshake (the image boots
    /// meanwhile). Default 20 s.
    pub start_timeout: Duration,
    /// More arguments for QEMU (tracing, `-S` to freeze the CPU, ...).
    pub qemu_args: Vec<String>,
    /// The protocol version the host announces: [`cpg_link::VERSION`] unless a test wants the
    /// image to refuse it.
    #[doc(hidden)]
    pub announce_version: u16,
    /// Flips a byte of the request of this control step (numbered from 0), for tests.
    #[doc(hidden)]
    pub corrupt_step: Option<u64>,
    /// Drops the request of this control step on the way, for tests.
    #[doc(hidden)]
    pub lose_step: Option<u64>,
}

impl FirmwareOptions {
    /// The defaults for `elf`.
    pub fn new(elf: impl Into<PathBuf>) -> Self {
        Self {
            elf: elf.into(),
            qemu: PathBuf::from("qemu-system-arm"),
            reply_timeout: Duration::from_secs(2),
            start_timeout: Duration::from_secs(20),
            qemu_args: Vec::new(),
            announce_version: VERSION,
            corrupt_step: None,
            lose_step: None,
        }
    }
}

/// What can go wrong with the firmware controller.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FirmwareError {
    /// The image is not there.
    #[error("no controller image at {0}: build it with scripts/build-firmware")]
    MissingImage(PathBuf),
    /// QEMU could not be started.
    #[error("cannot start {qemu}: {source}")]
    Spawn {
        /// The emulator.
        qemu: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A socket operation failed.
    #[error("the serial link to QEMU: {0}")]
    Io(#[from] std::io::Error),
    /// QEMU ended.
    #[error("QEMU exited ({status}) {when}{output}")]
    Exited {
        /// Its exit status.
        status: String,
        /// During what.
        when: String,
        /// The end of what it printed.
        output: String,
    },
    /// No reply in time.
    #[error("no reply from the controller {when} within {timeout_ms} ms")]
    Timeout {
        /// During what.
        when: String,
        /// The limit.
        timeout_ms: u128,
    },
    /// A reply frame was damaged.
    #[error("damaged reply {when}: {source}")]
    BadReply {
        /// During what.
        when: String,
        /// How.
        source: LinkError,
    },
    /// A reply answered another request.
    #[error("reply {got} {when} answers another request than {expected}: a late or lost frame")]
    OutOfSequence {
        /// During what.
        when: String,
        /// The request's sequence number.
        expected: u32,
        /// The reply's.
        got: u32,
    },
    /// The controller refused a request.
    #[error("the controller refused the request {when}: {why}")]
    Refused {
        /// During what.
        when: String,
        /// Its reason.
        why: String,
    },
    /// A reply of the wrong kind.
    #[error("unexpected reply {when}: {reply}")]
    Unexpected {
        /// During what.
        when: String,
        /// What came.
        reply: String,
    },
}

/// What the firmware said of itself and measured in a walk.
#[derive(Debug, Clone, PartialEq)]
pub struct FirmwareReport {
    /// Its answer to the handshake (version, state sizes, timer calibration).
    pub hello: Hello,
    /// Each control step's duration in ticks of its timer.
    pub ticks: Vec<u32>,
    /// Its stack's high-water mark and static RAM at the end of the walk.
    pub memory: Option<Report>,
}

impl FirmwareReport {
    /// Instructions per control step (fewest, median, most), from the timer's ticks and its
    /// calibration; `None` without either. The resolution is one tick.
    pub fn instructions_per_step(&self) -> Option<[u64; 3]> {
        let per_tick = u64::from(self.hello.instructions_per_tick);
        let mut ticks = self.ticks.clone();
        ticks.sort_unstable();
        let (first, last) = (ticks.first()?, ticks.last()?);
        (per_tick > 0)
            .then(|| [*first, ticks[ticks.len() / 2], *last].map(|t| u64::from(t) * per_tick))
    }
}

/// The firmware as a controller: started, handshaken and holding a walk's pilot.
#[derive(Debug)]
pub struct FirmwarePilot {
    qemu: Qemu,
    link: TcpStream,
    frames: Accumulator,
    pending: VecDeque<u8>,
    seq: u32,
    step: u64,
    options: FirmwareOptions,
    joint_count: usize,
    resets: u32,
    report: FirmwareReport,
}

impl FirmwarePilot {
    /// Starts QEMU with the image, checks its protocol version and builds the pilot of a walk
    /// there (the arguments are [`Pilot::new`]'s, checked on this side first).
    pub fn start(
        options: &FirmwareOptions,
        params: CpgParams,
        config: &PilotConfig,
        joints: &[(Joint, f32)],
        first: &Sensors,
    ) -> Result<Self, crate::WalkError> {
        Pilot::new(params, config, joints, first)?;
        if !options.elf.is_file() {
            return Err(FirmwareError::MissingImage(options.elf.clone()).into());
        }
        let listener = TcpListener::bind("127.0.0.1:0").map_err(FirmwareError::Io)?;
        let port = listener.local_addr().map_err(FirmwareError::Io)?.port();
        let mut qemu = Qemu::spawn(options, port)?;
        let link = accept(&listener, &mut qemu, options.start_timeout)?;
        link.set_nodelay(true).map_err(FirmwareError::Io)?;
        link.set_read_timeout(Some(options.reply_timeout))
            .map_err(FirmwareError::Io)?;
        let mut pilot = Self {
            qemu,
            link,
            frames: Accumulator::new(),
            pending: VecDeque::new(),
            seq: 0,
            step: 0,
            options: options.clone(),
            joint_count: joints.len(),
            resets: 0,
            report: FirmwareReport {
                hello: Hello {
                    version: 0,
                    oscillators: 0,
                    pilot_bytes: 0,
                    controller_bytes: 0,
                    instructions_per_tick: 0,
                },
                ticks: Vec::new(),
                memory: None,
            },
        };
        let hello = Request::Hello {
            version: options.announce_version,
        };
        match pilot.ask(&hello, "in the handshake", options.start_timeout)? {
            Reply::Hello(h)
                if h.version == VERSION && usize::from(h.oscillators) == PAPER_OSCILLATORS =>
            {
                pilot.report.hello = h;
            }
            Reply::Hello(h) => {
                return Err(FirmwareError::Refused {
                    when: "in the handshake".into(),
                    why: format!(
                        "the image speaks protocol {} with {} oscillators, this host {VERSION} with {PAPER_OSCILLATORS}",
                        h.version, h.oscillators
                    ),
                }
                .into());
            }
            other => return Err(unexpected(other, "in the handshake").into()),
        }
        let start = Request::Start(Start::new(params, *config, joints, *first));
        match pilot.ask(&start, "starting the walk", options.reply_timeout)? {
            Reply::Started => Ok(pilot),
            other => Err(unexpected(other, "starting the walk").into()),
        }
    }

    /// One control period, as [`Pilot::step`] does it, on the firmware.
    pub fn step(
        &mut self,
        sensors: &Sensors,
        targets: &mut [f32],
    ) -> Result<ControllerStep<PAPER_OSCILLATORS>, FirmwareError> {
        let when = format!("at control step {}", self.step);
        let reply = self.ask(&Request::Step(*sensors), &when, self.options.reply_timeout)?;
        self.step += 1;
        match reply {
            Reply::Stepped(s) => {
                let n = self.joint_count.min(JOINT_COUNT).min(targets.len());
                targets[..n].copy_from_slice(&s.targets[..n]);
                self.resets = s.resets;
                self.report.ticks.push(s.ticks);
                Ok(s.step)
            }
            other => Err(unexpected(other, &when)),
        }
    }

    /// Asks the firmware for its memory figures (into [`Self::report`]).
    pub fn finish(&mut self) -> Result<(), FirmwareError> {
        let timeout = self.options.reply_timeout;
        match self.ask(&Request::Report, "at the end of the walk", timeout)? {
            Reply::Report(r) => {
                self.report.memory = Some(r);
                Ok(())
            }
            other => Err(unexpected(other, "at the end of the walk")),
        }
    }

    /// Phase resets the firmware's controller started.
    pub fn resets(&self) -> u32 {
        self.resets
    }

    /// What the firmware said of itself, and each step's duration so far.
    pub fn report(&self) -> &FirmwareReport {
        &self.report
    }

    /// Sends `request` and waits up to `timeout` for its reply.
    fn ask(
        &mut self,
        request: &Request,
        when: &str,
        timeout: Duration,
    ) -> Result<Reply, FirmwareError> {
        let seq = self.seq;
        self.seq = self.seq.wrapping_add(1);
        let mut frame = [0u8; MAX_FRAME + 1];
        let n = cpg_link::encode(seq, request, &mut frame).map_err(|source| {
            FirmwareError::BadReply {
                when: format!("{when} (encoding the request)"),
                source,
            }
        })?;
        let step = matches!(request, Request::Step(_)).then_some(self.step);
        if step.is_some() && step == self.options.corrupt_step {
            frame[n / 2] ^= 0x10;
        }
        let lost = step.is_some() && step == self.options.lose_step;
        if !lost && let Err(e) = self.link.write_all(&frame[..n]) {
            return Err(self
                .qemu
                .exited(when, Duration::from_secs(1))
                .unwrap_or(e.into()));
        }
        let (got, reply) = self.receive(when, timeout)?;
        if let Reply::Refused(why) = reply {
            return Err(FirmwareError::Refused {
                when: when.to_string(),
                why: refusal(why),
            });
        }
        if got != seq {
            return Err(FirmwareError::OutOfSequence {
                when: when.to_string(),
                expected: seq,
                got,
            });
        }
        Ok(reply)
    }

    fn receive(&mut self, when: &str, timeout: Duration) -> Result<(u32, Reply), FirmwareError> {
        let deadline = Instant::now() + timeout;
        loop {
            while let Some(byte) = self.pending.pop_front() {
                if let Some(frame) = self.frames.push(byte) {
                    return frame.and_then(cpg_link::decode::<Reply>).map_err(|source| {
                        FirmwareError::BadReply {
                            when: when.to_string(),
                            source,
                        }
                    });
                }
            }
            let mut buf = [0u8; 1024];
            match self.link.read(&mut buf) {
                Ok(0) => {
                    return Err(self
                        .qemu
                        .exited(when, Duration::from_secs(2))
                        .unwrap_or_else(|| FirmwareError::Io(ErrorKind::UnexpectedEof.into())));
                }
                Ok(n) => self.pending.extend(&buf[..n]),
                Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => {}
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(e) => {
                    return Err(self
                        .qemu
                        .exited(when, Duration::from_secs(1))
                        .unwrap_or(e.into()));
                }
            }
            if Instant::now() >= deadline {
                return Err(self.qemu.exited(when, Duration::ZERO).unwrap_or(
                    FirmwareError::Timeout {
                        when: when.to_string(),
                        timeout_ms: timeout.as_millis(),
                    },
                ));
            }
        }
    }
}

fn refusal(why: Refusal) -> String {
    match why {
        Refusal::Version { controller, host } => {
            format!("the image speaks protocol version {controller}, the host announced {host}")
        }
        Refusal::BadFrame => "the request's frame arrived damaged".into(),
        Refusal::NotStarted => "a step before the walk was started".into(),
        Refusal::InvalidStart => "the pilot's settings are invalid".into(),
    }
}

fn unexpected(reply: Reply, when: &str) -> FirmwareError {
    let reply = match reply {
        Reply::Hello(_) => "a handshake",
        Reply::Started => "a start",
        Reply::Stepped(_) => "a step",
        Reply::Report(_) => "a report",
        Reply::Refused(_) => "a refusal",
    };
    FirmwareError::Unexpected {
        when: when.to_string(),
        reply: reply.to_string(),
    }
}

/// The image `scripts/build-firmware` builds in this checkout, unless `NAO_CPG_FIRMWARE` names
/// another.
pub fn default_image() -> PathBuf {
    std::env::var_os("NAO_CPG_FIRMWARE")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            Path::new(env!("CARGO_MANIFEST_DIR")).join(
                "../cpg-core/firmware/target/thumbv7em-none-eabihf/release/cpg-core-controller",
            )
        })
}
