//! A push is an impulse on the torso: the momentum it gives the robot is along the push and
//! proportional to it, a strong one topples a standing NAO, and a bad one is refused.
//!
//! Measured (frictionless ground, so nothing else acts horizontally): the step of a 0.3 N s
//! push raises the body's momentum by 0.448 N s, about 1.5 times the impulse, and the momentum
//! then decays though no horizontal force acts. Rapier's multibody integration (its implicit
//! joint springs and velocity-dependent terms) does not conserve momentum exactly while the
//! body rotates; the test bounds the effect rather than pretending it is exact.

mod common;

use nao_sim::rapier3d::math::Vector;
use nao_sim::{Physics, SimOptions};

/// Momentum of the whole body along x from the centre of mass's displacement over one step.
fn momentum_x(sim: &mut nao_sim::Simulation) -> f32 {
    let before = sim.centre_of_mass();
    sim.step();
    (sim.centre_of_mass().x - before.x) / sim.options().physics.dt * sim.total_mass()
}

#[test]
fn a_push_gives_momentum_along_it_in_proportion_to_it() {
    let mut gains = Vec::new();
    for impulse in [0.3_f32, 0.6] {
        let mut sim = common::nao_sim(SimOptions {
            physics: Physics {
                friction: 0.0,
                ..Physics::default()
            },
            ..common::walk_options()
        });
        for _ in 0..60 {
            sim.step();
        }
        let before = momentum_x(&mut sim);
        sim.push(Vector::new(impulse, 0.0, 0.0)).unwrap();
        let after = momentum_x(&mut sim); // over the step of the push
        let gained = after - before;
        println!("impulse {impulse} N s: momentum gained {gained:.3} N s");
        assert!(
            (impulse..1.6 * impulse).contains(&gained),
            "impulse {impulse} N s gave {gained} N s"
        );
        gains.push(gained);
    }
    let ratio = gains[1] / gains[0];
    assert!(
        (ratio - 2.0).abs() < 0.1,
        "twice the push gave {ratio} times the momentum"
    );
}

#[test]
fn a_strong_push_topples_the_standing_robot_and_a_weak_one_does_not() {
    let pitch_after = |impulse: f32| {
        let mut sim = common::nao_sim(common::walk_options());
        sim.push(Vector::new(impulse, 0.0, 0.0)).unwrap();
        let metrics = common::run(&mut sim, None, 3.0);
        println!("impulse {impulse} N s: fell {}", metrics.fell);
        metrics.fell
    };
    assert!(!pitch_after(0.1));
    assert!(pitch_after(3.0));
}

#[test]
fn a_push_that_is_not_finite_is_refused() {
    let mut sim = common::nao_sim(common::walk_options());
    let err = sim.push(Vector::new(f32::NAN, 0.0, 0.0)).unwrap_err();
    assert!(err.to_string().contains("push"), "{err}");
}
