//! Frames survive the trip, and damage to them is caught.

use cpg_core::{ControllerConfig, CpgParams, Joint, Pilot, PilotConfig, Sensors, TimeStep};
use cpg_link::{Accumulator, LinkError, MAX_FRAME, Reply, Request, Start, Stepped, decode, encode};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn start() -> Start {
    let joints: Vec<(Joint, f32)> = Joint::ALL.iter().map(|&j| (j, -0.1)).collect();
    let config = PilotConfig {
        control: ControllerConfig::default(),
        dt: TimeStep::new(0.01).unwrap(),
        warmup_steps: 300,
        ramp_steps: 100,
        pose_reference_steps: 0,
        pitch_filter_s: 0.5,
    };
    let first = Sensors {
        left_foot_n: 20.0,
        right_foot_n: 21.5,
        trunk_pitch_rad: 0.03,
        trunk_pitch_rate_rad_s: 0.0,
    };
    Start::new(CpgParams::TABLE_4, config, &joints, first)
}

/// A step of a real pilot, with a support change and pose control in it.
fn stepped() -> Reply {
    let s = start();
    let mut pilot = Pilot::new(s.params, &s.config, s.joints(), &s.first).unwrap();
    let mut targets = [0.0; cpg_core::JOINT_COUNT];
    let mut last = None;
    for i in 0..400 {
        let left = if (i / 50) % 2 == 0 { 40.0 } else { 2.0 };
        let sensors = Sensors {
            left_foot_n: left,
            right_foot_n: 42.0 - left,
            trunk_pitch_rad: 0.05,
            trunk_pitch_rate_rad_s: 0.1,
        };
        let step = pilot.step(&sensors, &mut targets);
        if step.support_change.is_some() && step.pose.is_some() {
            last = Some(step);
        }
    }
    let step = last.expect("a support change under pose control");
    Reply::Stepped(Stepped {
        targets,
        step,
        resets: pilot.controller().resets(),
        ticks: 12345,
    })
}

fn framed<T: serde::Serialize>(seq: u32, msg: &T) -> Vec<u8> {
    let mut out = [0u8; MAX_FRAME + 1];
    let n = encode(seq, msg, &mut out).unwrap();
    out[..n].to_vec()
}

#[test]
fn the_largest_messages_fit_and_come_back_equal() {
    for (seq, request) in [
        (
            0,
            Request::Hello {
                version: cpg_link::VERSION,
            },
        ),
        (1, Request::Start(start())),
        (u32::MAX, Request::Step(start().first)),
    ] {
        let mut frame = framed(seq, &request);
        assert_eq!(frame.pop(), Some(0), "ends with its delimiter");
        assert!(!frame.contains(&0), "no zero inside a frame");
        let (got_seq, got): (u32, Request) = decode(&mut frame).unwrap();
        assert_eq!((got_seq, &got), (seq, &request));
    }
    let reply = stepped();
    let mut frame = framed(7, &reply);
    frame.pop();
    assert!(frame.len() <= MAX_FRAME);
    let (seq, got): (u32, Reply) = decode(&mut frame).unwrap();
    assert_eq!((seq, got), (7, reply));
}

#[test]
fn every_single_byte_corruption_is_caught() {
    let reply = stepped();
    let frame = framed(42, &reply);
    let body = frame.len() - 1;
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for i in 0..body {
        for _ in 0..8 {
            let mut damaged = frame[..body].to_vec();
            let flip = rng.random_range(1..=255u8);
            damaged[i] ^= flip;
            let got = decode::<Reply>(&mut damaged);
            assert!(got.is_err(), "byte {i} ^ {flip:#04x} went through: {got:?}");
        }
    }
}

#[test]
fn truncated_merged_and_oversized_frames_are_named() {
    let frame = framed(3, &Request::Step(start().first));
    let body = &frame[..frame.len() - 1];
    for cut in 1..body.len() {
        assert!(
            decode::<Request>(&mut body[..cut].to_vec()).is_err(),
            "cut at {cut}"
        );
    }
    let mut merged = [body, body].concat();
    assert!(decode::<Request>(&mut merged).is_err());
    let mut long = vec![1u8; MAX_FRAME + 1];
    assert_eq!(
        decode::<Request>(&mut long),
        Err(LinkError::TooLong { max: MAX_FRAME })
    );
    // A reply read as a request is refused, not misread.
    let mut reply = framed(4, &Reply::Started);
    reply.pop();
    assert_eq!(decode::<Request>(&mut reply), Err(LinkError::Message));
}

#[test]
fn the_accumulator_finds_the_next_frame_after_garbage() {
    let good = framed(9, &Request::Hello { version: 1 });
    let mut line = vec![0x55; 40];
    line.extend_from_slice(&[0]);
    line.extend(std::iter::repeat_n(0x77, MAX_FRAME + 10));
    line.push(0);
    line.extend_from_slice(&good);
    let mut acc = Accumulator::new();
    let mut results = Vec::new();
    for &b in &line {
        if let Some(frame) = acc.push(b) {
            results.push(frame.map(|f| decode::<Request>(f).map(|(s, _)| s)));
        }
    }
    assert_eq!(results.len(), 3, "{results:?}");
    assert!(
        matches!(results[0], Ok(Err(_))),
        "garbage: {:?}",
        results[0]
    );
    assert_eq!(results[1], Err(LinkError::TooLong { max: MAX_FRAME }));
    assert_eq!(results[2], Ok(Ok(9)));
}

#[test]
fn genes_out_of_bounds_do_not_decode() {
    // The wire shape of a start up to its genes (postcard writes a struct's fields in order).
    #[derive(serde::Serialize)]
    enum Lookalike {
        #[allow(dead_code)]
        Hello(u16),
        Start([f32; 11]),
    }
    let mut genes = CpgParams::TABLE_4.genes();
    for bad in [f32::NAN, f32::INFINITY, 1e6] {
        genes[3] = bad;
        let mut frame = framed(1, &Lookalike::Start(genes));
        frame.pop();
        assert_eq!(
            decode::<Request>(&mut frame),
            Err(LinkError::Message),
            "gene {bad}"
        );
    }
}
