//! What a soft contact lets a search exploit. The best gait of a paper-scale search run with
//! Rapier's own contact (60 Hz, damping ratio 10, the default then) walks 1.41 m in Rapier but
//! 0.89 m in the cross-check's rigid MuJoCo: in Rapier its feet sink a millimetre under load and
//! drag along the ground at the start of each swing, bearing a few newtons, and that drag
//! carries it. With rigid MuJoCo's contact law in Rapier (160 Hz, critically damped: a 1 ms time
//! constant; the default now) the lightly loaded feet slide a tenth as far, and it walks as far
//! as in MuJoCo.

mod common;

use cpg_core::CpgParams;
use nao_sim::Physics;
use nao_walk::walk;

/// Found by `nao-cpg evolve --seed 2` with Rapier's own contact and one stabilization pass
/// (genes in `Gene::ALL` order: kf, GAIN1–6, BIAS1–4).
const DRAG_GAIT: [f32; 11] = [
    0.274_902_14,
    0.263_721_8,
    0.324_665_43,
    0.316_403_54,
    0.321_456_82,
    0.133_376_26,
    0.035_182_92,
    -0.425_794_96,
    0.965_485_6,
    -0.563_894_5,
    1.784_858_6,
];

/// A foot's load below which a foot drags rather than stands, N.
const LIGHT_N: f32 = 5.0;

/// The nominal open-loop walk at `physics`: distance, m, and how far the feet slid forward
/// while bearing less than [`LIGHT_N`], m.
fn drag(physics: Physics) -> (f64, f64) {
    let model = nao_sim::nao::model().unwrap();
    let config = common::open_loop(physics);
    let period = f64::from(physics.control_period_s);
    let mut slid = 0.0;
    let params = CpgParams::new(DRAG_GAIT).unwrap();
    let out = walk(&model, params, &config, &mut |v| {
        for side in 0..2 {
            let contacts = v.sim.foot_contacts(side);
            let load: f32 = contacts.iter().map(|c| c.normal_force).sum();
            if load > 0.0 && load < LIGHT_N {
                let vx: f32 = contacts
                    .iter()
                    .map(|c| c.velocity.x * c.normal_force)
                    .sum::<f32>()
                    / load;
                slid += f64::from(vx) * period;
            }
        }
    })
    .unwrap();
    assert!(!out.metrics.fell, "{:?}", out.metrics);
    (out.metrics.distance_m, slid)
}

#[test]
fn a_stiff_contact_does_not_let_a_lightly_loaded_foot_carry_the_walk() {
    let (soft_distance, soft_drag) = drag(Physics::default().with_contact(Physics::RAPIER_CONTACT));
    let (distance, dragged) = drag(Physics::default());
    println!(
        "Rapier's own contact: {soft_distance:.3} m, {soft_drag:.3} m dragged under {LIGHT_N} N; \
         the default: {distance:.3} m, {dragged:.3} m"
    );
    assert!(soft_drag > 0.5, "{soft_drag} m");
    assert!(
        dragged < 0.2 * soft_drag,
        "{dragged} m against {soft_drag} m"
    );
    // Rigid MuJoCo: 0.889 m, 7 runs median (python -m nao_cpg.crosscheck, rigid contacts).
    assert!((0.75..1.05).contains(&distance), "{distance} m");
    assert!(soft_distance > 1.3, "{soft_distance} m");
}
