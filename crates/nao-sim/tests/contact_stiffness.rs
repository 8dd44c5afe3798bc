//! The contact's stiffness: standing, the cross-check's rigid MuJoCo contact (160 Hz, critically
//! damped, the default) lets the soles sink a fraction of what Rapier's own (60 Hz, damping
//! ratio 10) does, and a foot reports its contacts' forces.
mod common;

use nao_sim::{Physics, SimOptions, Simulation};

/// How deep the soles sink standing 2 s, m (the deeper foot, at the end), and the simulation.
fn stand(physics: Physics) -> (f32, Simulation) {
    let mut sim = common::nao_sim(SimOptions {
        physics,
        ..common::walk_options()
    });
    common::run(&mut sim, None, 2.0);
    let sink = -sim.sole_heights().into_iter().fold(f32::INFINITY, f32::min);
    (sink, sim)
}

#[test]
fn a_stiff_contact_holds_the_standing_feet_near_the_surface() {
    let default = Physics::default();
    assert_eq!(default.with_contact(Physics::RIGID_CONTACT), default);
    let (stiff, sim) = stand(default);
    let (soft, _) = stand(default.with_contact(Physics::RAPIER_CONTACT));
    println!("sink standing: default contact {stiff:.6} m, Rapier's own {soft:.6} m");
    assert!(stiff > 0.0, "the soles do not touch: {stiff} m");
    assert!(stiff < 0.3 * soft, "{stiff} m against {soft} m");

    // The contacts' normal forces carry the robot's weight; friction stays inside its cone.
    let weight = sim.total_mass() * 9.81;
    let contacts: Vec<_> = (0..2).flat_map(|side| sim.foot_contacts(side)).collect();
    let normal: f32 = contacts.iter().map(|c| c.normal_force).sum();
    assert!(
        (normal - weight).abs() < 0.05 * weight,
        "{normal} N for {weight} N"
    );
    let mu = Physics::default().friction;
    for c in &contacts {
        assert!(c.friction_force <= mu * c.normal_force * 1.001, "{c:?}");
        assert!(c.velocity.length() < 0.01, "a standing foot moves: {c:?}");
    }
    assert!(sim.foot_contacts(2).is_empty());
}

#[test]
fn a_contact_that_is_not_a_spring_is_refused() {
    for (hz, zeta) in [
        (0.0, 1.0),
        (f32::NAN, 1.0),
        (160.0, -1.0),
        (160.0, f32::INFINITY),
    ] {
        let physics = Physics::default().with_contact((hz, zeta));
        let err = physics.validate().unwrap_err().to_string();
        assert!(err.contains("contact_"), "{hz} Hz, {zeta}: {err}");
    }
}
