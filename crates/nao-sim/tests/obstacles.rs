//! Terrain files round-trip through JSON, random courses are reproducible from their seed and
//! stay within their documented ranges, and obstacles are solid: a wall stops the walk.
mod common;

use nao_sim::gait::OpenLoopGait;
use nao_sim::{CourseSpec, Obstacle, ObstacleCourse, ObstacleShape, SimOptions};

#[test]
fn a_course_survives_a_json_round_trip() {
    let course = ObstacleCourse::random(3, 5, &CourseSpec::default());
    assert_eq!(
        ObstacleCourse::from_json(&course.to_json()).unwrap(),
        course
    );
    let text = r#"{ "obstacles": [
        { "shape": "rectangular", "x": 0.30, "height": 0.008, "width": 0.03, "length": 1.0 },
        { "shape": "round", "x": 0.60, "height": 0.010 },
        { "shape": "triangular", "x": 0.90, "height": 0.006, "width": 0.04, "y": 0.05 } ] }"#;
    let parsed = ObstacleCourse::from_json(text).unwrap();
    assert_eq!(parsed.obstacles.len(), 3);
    assert_eq!(parsed.obstacles[1].shape, ObstacleShape::Round);
    assert_eq!(parsed.obstacles[1].effective_width(), 0.010);
    assert_eq!(parsed.obstacles[2].y, 0.05);
}

#[test]
fn random_courses_repeat_from_their_seed_and_respect_the_ranges() {
    let spec = CourseSpec::default();
    let a = ObstacleCourse::random(42, 30, &spec);
    assert_eq!(a, ObstacleCourse::random(42, 30, &spec));
    assert_ne!(a, ObstacleCourse::random(43, 30, &spec));
    assert!(a.obstacles.windows(2).all(|w| w[0].x <= w[1].x));
    for shape in [
        ObstacleShape::Round,
        ObstacleShape::Triangular,
        ObstacleShape::Rectangular,
    ] {
        assert!(
            a.obstacles.iter().any(|o| o.shape == shape),
            "no {shape:?} in 30 draws"
        );
    }
    for o in &a.obstacles {
        assert!(o.x >= spec.x_range.0 && o.x < spec.x_range.1);
        assert!(o.height >= spec.height_range.0 && o.height < spec.height_range.1);
        assert!(o.effective_width() > 0.0 && o.length == spec.length);
    }
    assert!(spec.height_range.1 >= 0.010, "heights reach at least 10 mm");
    a.validate().unwrap();
}

#[test]
fn a_wall_across_the_path_stops_the_walk() {
    let gait = OpenLoopGait::default();
    let flat = common::run(
        &mut common::nao_sim(common::walk_options()),
        Some(&gait),
        12.0,
    );
    let wall = Obstacle {
        shape: ObstacleShape::Rectangular,
        x: 0.25,
        y: 0.0,
        height: 0.1,
        width: Some(0.02),
        length: 1.0,
    };
    let options = SimOptions {
        terrain: ObstacleCourse {
            obstacles: vec![wall],
        },
        ..common::walk_options()
    };
    let blocked = common::run(&mut common::nao_sim(options), Some(&gait), 12.0);
    println!(
        "flat: {:.3} m, with a wall at 0.25 m: {:.3} m",
        flat.distance_m, blocked.distance_m
    );
    assert!(flat.distance_m > 0.3);
    let furthest = blocked
        .torso_path
        .iter()
        .map(|p| p[1])
        .fold(f64::MIN, f64::max);
    println!("furthest torso x with the wall: {furthest:.3} m");
    // The toes are 0.11 m ahead of the ankles, which are under the torso: it stays behind.
    assert!(
        furthest < 0.25 - 0.01 - 0.05,
        "the robot went through the wall (x = {furthest})"
    );
    assert!(blocked.distance_m < 0.5 * flat.distance_m);
}
