//! Measuring a walk: the torso's path, forward progress, average velocity, lateral deviation,
//! falls and strong oscillation. Each definition is in the doc of the field or type.

use serde::{Deserialize, Serialize};

use rapier3d::math::Vector;

use crate::sim::{Sensors, Simulation};

/// Online fall detection, fed once per step.
///
/// The robot has fallen when the torso frame drops below `height_fraction` (default 0.6) of
/// its height at the first sample, or when the trunk's pitch or roll exceeds `max_tilt_rad`
/// (default 0.8 rad, about 46°). Once fallen it stays fallen.
#[derive(Clone, Debug)]
pub struct FallDetector {
    /// Fraction of the starting torso height below which the robot has fallen.
    pub height_fraction: f64,
    /// Largest trunk pitch or roll magnitude, rad, beyond which the robot has fallen.
    pub max_tilt_rad: f64,
    start_height: Option<f64>,
    fall_time: Option<f64>,
}

impl Default for FallDetector {
    fn default() -> Self {
        FallDetector {
            height_fraction: 0.6,
            max_tilt_rad: 0.8,
            start_height: None,
            fall_time: None,
        }
    }
}

impl FallDetector {
    /// Feeds one sample (time s, torso height m, trunk pitch and roll rad); returns whether the
    /// robot has fallen by now.
    pub fn update(&mut self, time: f64, torso_height: f64, pitch: f64, roll: f64) -> bool {
        let start = *self.start_height.get_or_insert(torso_height);
        let fallen = !torso_height.is_finite()
            || torso_height < self.height_fraction * start
            || pitch.is_nan()
            || pitch.abs() > self.max_tilt_rad
            || roll.is_nan()
            || roll.abs() > self.max_tilt_rad;
        if fallen && self.fall_time.is_none() {
            self.fall_time = Some(time);
        }
        self.fall_time.is_some()
    }

    /// The time of the fall, s, if any.
    pub fn fall_time(&self) -> Option<f64> {
        self.fall_time
    }
}

/// The measured result of a walk.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WalkMetrics {
    /// Forward progress, m: the torso's displacement along +x (the walking direction) from the
    /// first to the last sample. Negative when the robot walked backwards.
    pub distance_m: f64,
    /// Average straight-line velocity, m/s: `distance_m` over the duration.
    pub velocity_mps: f64,
    /// Lateral deviation, m: |y_end − y_start| of the torso, the distance from the straight
    /// walking line through the start point at the end of the walk.
    pub lateral_deviation_m: f64,
    /// The largest |y − y_start| reached during the walk, m.
    pub max_lateral_deviation_m: f64,
    /// Duration of the measured walk, s (up to the fall, if it fell).
    pub duration_s: f64,
    /// Whether the robot fell (see [`FallDetector`]).
    pub fell: bool,
    /// Time of the fall, s.
    pub fall_time_s: Option<f64>,
    /// Whether the trunk strongly oscillates: the RMS of the trunk's roll and pitch rates (the
    /// gyrometer's x and y) after the first second exceeds `OSCILLATION_RMS_RATE` (1.5 rad/s),
    /// or the RMS of pitch or roll about their means exceeds `OSCILLATION_RMS_TILT`
    /// (0.2 rad, about 11°).
    pub strongly_oscillates: bool,
    /// RMS trunk roll/pitch rate after the first second, rad/s.
    pub rms_trunk_rate: f64,
    /// The largest of the RMS pitch and roll deviations from their means, rad.
    pub rms_trunk_tilt: f64,
    /// Swing-foot clearance, m: the mean, over the swings of both feet, of the highest the
    /// foot's lowest point rose above the ground plane during the swing. A swing is an interval
    /// of at least `MIN_SWING_S` (0.1 s) in which the foot bears no force; 0 when there was
    /// none. A shuffling gait scores a few mm; stepping over an obstacle of height h needs
    /// more than h.
    pub swing_clearance_m: f64,
    /// How many swings [`Self::swing_clearance_m`] averages.
    pub swings: usize,
    /// Forward foot slip, m: the mean over the two feet of how far along +x the sole's point
    /// under the centre of pressure slid while the foot bore force, summed between consecutive
    /// samples in contact (sliding back counts against it). It is the part of
    /// [`Self::distance_m`] a gait makes by sliding its feet rather than stepping, which goes
    /// as far as a contact model lets a foot slip. (Measured at the default physics: 0.07–0.13 m
    /// of 0.7–1.1 m for the stepping gaits in gaits/, 0.54 m of 0.99 m for the one that
    /// slides.)
    #[serde(default)]
    pub forward_slip_m: f64,
    /// Swing advance, m: the mean over the two feet of how far along +x each was carried in its
    /// swings (from lifting off to touching down, swings as [`Self::swing_clearance_m`] counts
    /// them). A walk that steps makes its distance here; one that slides or chatters (unloads a
    /// foot for less than `MIN_SWING_S`) makes it elsewhere, in what the contact model allows.
    #[serde(default)]
    pub swing_advance_m: f64,
    /// The torso's path, `[t, x, y, z]` per sample.
    pub torso_path: Vec<[f64; 4]>,
}

/// RMS trunk rate threshold of [`WalkMetrics::strongly_oscillates`], rad/s.
pub const OSCILLATION_RMS_RATE: f64 = 1.5;
/// RMS trunk tilt threshold of [`WalkMetrics::strongly_oscillates`], rad.
pub const OSCILLATION_RMS_TILT: f64 = 0.2;

/// The shortest interval without foot force that counts as a swing, s: shorter ones are
/// contact chatter, not steps.
pub const MIN_SWING_S: f64 = 0.1;

/// One foot's swing in progress: when and where (x, m) it left the ground, and its highest
/// sole height since.
#[derive(Clone, Copy, Debug)]
struct Swing {
    start_s: f64,
    start_x_m: f64,
    peak_m: f64,
}

/// Collects samples during a walk and computes [`WalkMetrics`]. Feed it every step (or every
/// few steps) with [`WalkRecorder::record`]; stop early when [`WalkRecorder::fell`] says so.
#[derive(Clone, Debug, Default)]
pub struct WalkRecorder {
    /// The fall detector used.
    pub fall: FallDetector,
    path: Vec<[f64; 4]>,
    tilt: Vec<[f64; 2]>,
    rate_sq: f64,
    rate_n: usize,
    swing: [Option<Swing>; 2],
    /// Sum and count of the finished swings' peaks.
    clearance_sum: f64,
    swings: usize,
    /// Both feet's summed forward travel in those swings, m.
    advance_sum: f64,
    /// Per foot, the world position of the last sample's centre of pressure and that point in
    /// the foot frame, while the foot is in contact.
    pressed: [Option<([f32; 3], [f32; 3])>; 2],
    /// Both feet's summed forward slip, m.
    slip_sum: f64,
}

impl WalkRecorder {
    /// A recorder with the default fall detector.
    pub fn new() -> Self {
        Self::default()
    }

    /// Records the simulation's current state (and its sensors, which it reads); returns
    /// whether the robot has fallen.
    pub fn record(&mut self, sim: &Simulation, sensors: &Sensors) -> bool {
        let t = sim.time();
        let p = sim.torso_pose().translation;
        let fell = self.record_sample(t, [f64::from(p.x), f64::from(p.y), f64::from(p.z)], sensors);
        if !fell {
            let feet = sim.foot_poses();
            let foot_x = feet.map(|pose| pose.translation.x);
            self.record_feet(t, sim.sole_heights(), foot_x, sensors.foot_total);
            for (side, pose) in feet.into_iter().enumerate() {
                let world = |c: [f32; 3]| (pose * Vector::from_array(c)).to_array();
                self.record_pressure(side, sensors.centre_of_pressure[side], world);
            }
        }
        fell
    }

    /// Records one foot's centre of pressure `centre` (foot frame, `None` without contact),
    /// with `world` placing a foot-frame point in the world at this sample, for
    /// [`WalkMetrics::forward_slip_m`]: the point pressed at the last sample is followed to
    /// where the foot has carried it now.
    pub fn record_pressure(
        &mut self,
        side: usize,
        centre: Option<[f32; 3]>,
        world: impl Fn([f32; 3]) -> [f32; 3],
    ) {
        if let (Some((was, local)), Some(_)) = (self.pressed[side], centre) {
            let now = world(local);
            self.slip_sum += f64::from(now[0] - was[0]);
        }
        self.pressed[side] = centre.map(|c| (world(c), c));
    }

    /// Records the feet: time s, each sole's height above the ground plane m, each foot's
    /// position along x m, each foot's force N (left, right), for
    /// [`WalkMetrics::swing_clearance_m`] and [`WalkMetrics::swing_advance_m`].
    pub fn record_feet(
        &mut self,
        t: f64,
        sole_heights_m: [f32; 2],
        foot_x_m: [f32; 2],
        foot_force_n: [f32; 2],
    ) {
        for side in 0..2 {
            let height = f64::from(sole_heights_m[side]);
            let x = f64::from(foot_x_m[side]);
            match (&mut self.swing[side], foot_force_n[side] > 0.0) {
                (None, false) => {
                    self.swing[side] = Some(Swing {
                        start_s: t,
                        start_x_m: x,
                        peak_m: height,
                    })
                }
                (Some(swing), false) => swing.peak_m = swing.peak_m.max(height),
                (Some(swing), true) => {
                    if t - swing.start_s >= MIN_SWING_S && swing.peak_m.is_finite() {
                        self.clearance_sum += swing.peak_m;
                        self.swings += 1;
                        self.advance_sum += x - swing.start_x_m;
                    }
                    self.swing[side] = None;
                }
                (None, true) => {}
            }
        }
    }

    /// Records one sample given explicitly: time s, torso position m, sensors.
    pub fn record_sample(&mut self, t: f64, torso: [f64; 3], sensors: &Sensors) -> bool {
        if self.fall.fall_time().is_some() {
            return true;
        }
        let (pitch, roll) = (
            f64::from(sensors.trunk_pitch),
            f64::from(sensors.trunk_roll),
        );
        self.path.push([t, torso[0], torso[1], torso[2]]);
        self.tilt.push([pitch, roll]);
        if t > 1.0 {
            let [gx, gy, _] = sensors.gyro.map(f64::from);
            self.rate_sq += gx * gx + gy * gy;
            self.rate_n += 1;
        }
        self.fall.update(t, torso[2], pitch, roll)
    }

    /// Whether the robot has fallen.
    pub fn fell(&self) -> bool {
        self.fall.fall_time().is_some()
    }

    /// The metrics of the walk so far.
    pub fn metrics(&self) -> WalkMetrics {
        let (first, last) = match (self.path.first(), self.path.last()) {
            (Some(f), Some(l)) => (*f, *l),
            _ => ([0.0; 4], [0.0; 4]),
        };
        let duration = last[0] - first[0];
        let distance = last[1] - first[1];
        let max_dev = self
            .path
            .iter()
            .map(|p| (p[2] - first[2]).abs())
            .fold(0.0, f64::max);
        let rms_rate = if self.rate_n > 0 {
            (self.rate_sq / self.rate_n as f64).sqrt()
        } else {
            0.0
        };
        let n = self.tilt.len().max(1) as f64;
        let mean = [0, 1].map(|k| self.tilt.iter().map(|t| t[k]).sum::<f64>() / n);
        let rms_tilt = [0, 1]
            .map(|k| {
                (self
                    .tilt
                    .iter()
                    .map(|t| (t[k] - mean[k]).powi(2))
                    .sum::<f64>()
                    / n)
                    .sqrt()
            })
            .into_iter()
            .fold(0.0, f64::max);
        WalkMetrics {
            distance_m: distance,
            velocity_mps: if duration > 0.0 {
                distance / duration
            } else {
                0.0
            },
            lateral_deviation_m: (last[2] - first[2]).abs(),
            max_lateral_deviation_m: max_dev,
            duration_s: duration,
            fell: self.fell(),
            fall_time_s: self.fall.fall_time(),
            strongly_oscillates: rms_rate > OSCILLATION_RMS_RATE || rms_tilt > OSCILLATION_RMS_TILT,
            rms_trunk_rate: rms_rate,
            rms_trunk_tilt: rms_tilt,
            swing_clearance_m: if self.swings > 0 {
                self.clearance_sum / self.swings as f64
            } else {
                0.0
            },
            swings: self.swings,
            forward_slip_m: self.slip_sum / 2.0,
            swing_advance_m: self.advance_sum / 2.0,
            torso_path: self.path.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_torso_dropping_to_half_height_is_a_fall_at_that_time() {
        let mut d = FallDetector::default();
        assert!(!d.update(0.0, 0.3, 0.0, 0.0));
        assert!(!d.update(0.5, 0.25, 0.1, 0.0));
        assert!(d.update(1.0, 0.15, 0.1, 0.0));
        assert!(d.update(1.5, 0.3, 0.0, 0.0), "a fall is final");
        assert_eq!(d.fall_time(), Some(1.0));
    }

    #[test]
    fn swing_clearance_and_advance_count_the_swings_long_enough_to_count() {
        let mut r = WalkRecorder::new();
        let dt = 0.01;
        // Left foot: a 0.2 s swing peaking at 12 mm, then a 0.05 s flicker (chatter) at 30 mm,
        // then a 0.3 s swing peaking at 8 mm, carried 2 mm forward per sample while unloaded.
        // Right foot stands throughout.
        let mut heights = vec![0.0; 5];
        heights.extend((0..20).map(|i| 0.012 * (1.0 - ((i as f32 - 10.0) / 10.0).abs())));
        heights.extend([0.0; 5]);
        heights.extend([0.03; 5]);
        heights.extend([0.0; 5]);
        heights.extend((0..30).map(|i| 0.008 * (1.0 - ((i as f32 - 15.0) / 15.0).abs())));
        heights.extend([0.0; 5]);
        let mut x = 0.0;
        for (k, &h) in heights.iter().enumerate() {
            let force = if h > 0.0 { 0.0 } else { 20.0 };
            r.record_feet(k as f64 * dt, [h, 0.0], [x, 0.0], [force, 20.0]);
            if h > 0.0 {
                x += 0.002;
            }
        }
        let (sum, n) = (r.clearance_sum, r.swings);
        assert_eq!(n, 2, "the 0.05 s flicker is not a swing");
        assert!(
            (sum / n as f64 - 0.010).abs() < 1e-6,
            "mean of 12 and 8 mm, got {sum}"
        );
        // 19 and 29 unloaded samples in the two swings; the flicker's 5 are chatter.
        let advance = r.metrics().swing_advance_m;
        assert!(
            (advance - 0.002 * 48.0 / 2.0).abs() < 1e-6,
            "the left foot's swings over two feet, got {advance}"
        );
    }

    #[test]
    fn forward_slip_follows_the_pressed_point_while_the_foot_bears_force() {
        let mut r = WalkRecorder::new();
        // Left foot: pressed at its heel (x = -0.03 in the foot frame) while the foot slides
        // 1 cm forward per sample for 4 samples, then lifted and carried 5 cm (a step: no
        // slip), then pressed again and slid 2 cm back. Right foot: pressed, still, with its
        // centre of pressure rolling from heel to toe (no slip either).
        let mut left_x = 0.0f32;
        let feed = |r: &mut WalkRecorder, left_x: f32, left: Option<[f32; 3]>, cop_x: f32| {
            r.record_pressure(0, left, |c| [c[0] + left_x, c[1], c[2]]);
            r.record_pressure(1, Some([cop_x, 0.0, -0.04]), |c| [c[0] + 0.5, c[1], c[2]]);
        };
        let heel = Some([-0.03, 0.01, -0.04]);
        for k in 0..5 {
            feed(&mut r, left_x, heel, -0.03 + 0.01 * k as f32);
            left_x += 0.01;
        }
        left_x -= 0.01;
        for _ in 0..5 {
            left_x += 0.01;
            feed(&mut r, left_x, None, 0.02);
        }
        for _ in 0..3 {
            feed(&mut r, left_x, heel, 0.02);
            left_x -= 0.01;
        }
        // Left: +4 cm, then -2 cm; right: 0. The mean of the two feet: 1 cm.
        assert!(
            (r.metrics().forward_slip_m - 0.01).abs() < 1e-6,
            "{}",
            r.slip_sum
        );
    }

    #[test]
    fn a_tilt_beyond_the_limit_is_a_fall() {
        let mut d = FallDetector::default();
        assert!(!d.update(0.0, 0.3, 0.0, 0.0));
        assert!(d.update(0.1, 0.3, 0.0, -0.9));
    }
}
