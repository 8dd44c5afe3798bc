//! The vendored rapier3d (vendor/rapier3d, see its PATCHES.md) assembles the multibody mass
//! matrix on each link's active columns only. Here its mass matrix is checked against the
//! textbook `M(q) = Σᵢ Jᵢᵀ·diag(mᵢ, mᵢ, mᵢ, Iᵢ)·Jᵢ + diag(armature)`, computed independently in
//! f64 from the public API (each link's body Jacobian, its rigid body's mass and principal
//! inertia in its world pose), at random poses and velocities of the NAO. Its step skips the
//! forward kinematics that upstream runs at the start of every step when nothing it reads has
//! changed; here a change made between steps is shown to be seen.
//!
//! The walk that shows the whole step unchanged is crates/walk/tests/patched_rapier_walk.rs.

// Matrix entries by row and column read as the formula does.
#![allow(clippy::needless_range_loop)]

mod common;

use nao_sim::gait::OpenLoopGait;
use nao_sim::rapier3d::math::Vector;
use nao_sim::rapier3d::prelude::*;

/// A small deterministic generator of values in [-1, 1) (xorshift64*).
struct Xorshift(u64);

impl Xorshift {
    fn next(&mut self) -> f32 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let r = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d);
        ((r >> 40) as f64 / (1u64 << 24) as f64 * 2.0 - 1.0) as f32
    }
}

fn column(v: Vector) -> [f64; 3] {
    [f64::from(v.x), f64::from(v.y), f64::from(v.z)]
}

/// The textbook joint-space mass matrix of `mb` at its current pose, in f64 (row major).
fn textbook_mass_matrix(mb: &Multibody, bodies: &RigidBodySet) -> Vec<Vec<f64>> {
    let n = mb.ndofs();
    let mut m = vec![vec![0.0f64; n]; n];
    for (i, link) in mb.links().enumerate() {
        let rb = &bodies[link.rigid_body_handle()];
        let mprops = &rb.mass_properties().local_mprops;
        let mass = f64::from(mprops.mass());
        // World inertia about the centre of mass: R·diag(p)·Rᵀ, R the principal axes in the world.
        let rot = rb.position().rotation * mprops.principal_inertia_local_frame;
        let axes = [
            column(rot * Vector::X),
            column(rot * Vector::Y),
            column(rot * Vector::Z),
        ];
        let p = column(mprops.principal_inertia());
        let mut inertia = [[0.0f64; 3]; 3];
        for (r, row) in inertia.iter_mut().enumerate() {
            for (c, e) in row.iter_mut().enumerate() {
                *e = (0..3).map(|k| axes[k][r] * p[k] * axes[k][c]).sum();
            }
        }
        let j = mb.body_jacobian(i);
        assert_eq!((j.nrows(), j.ncols()), (6, n));
        let jf = |r: usize, c: usize| f64::from(j[(r, c)]);
        for a in 0..n {
            for b in 0..n {
                let linear: f64 = (0..3).map(|r| mass * jf(r, a) * jf(r, b)).sum();
                let mut angular = 0.0;
                for r in 0..3 {
                    for c in 0..3 {
                        angular += jf(3 + r, a) * inertia[r][c] * jf(3 + c, b);
                    }
                }
                m[a][b] += linear + angular;
            }
        }
    }
    for (k, row) in m.iter_mut().enumerate() {
        row[k] += f64::from(mb.armature()[k]);
    }
    m
}

/// The matrix that `mb.inv_augmented_mass()` factorises, rebuilt from its factors: P·A = L·U.
fn factorised_mass_matrix(mb: &Multibody) -> Vec<Vec<f64>> {
    let lu = mb.inv_augmented_mass();
    let mut a = lu.l() * lu.u();
    lu.p().inv_permute_rows(&mut a);
    (0..a.nrows())
        .map(|r| (0..a.ncols()).map(|c| f64::from(a[(r, c)])).collect())
        .collect()
}

#[test]
fn the_mass_matrix_is_the_sum_of_the_links_quadratic_forms_at_random_states() {
    let mut sim = common::nao_sim(common::walk_options());
    // Start from a state of a walk rather than the initial stance.
    common::run(&mut sim, Some(&OpenLoopGait::default()), 0.5);
    let (mb, bodies) = sim.rapier_multibody_mut().expect("the NAO's multibody");
    let n = mb.ndofs();
    assert_eq!(n, 18, "free base + 12 leg joints");
    // The link that owns each DoF, and each link's ancestors (itself included).
    let mut owner = vec![usize::MAX; n];
    let mut ancestors: Vec<Vec<usize>> = Vec::new();
    for (i, link) in mb.links().enumerate() {
        let a = link.assembly_id();
        owner[a..a + link.joint().ndofs()].fill(i);
        let mut chain: Vec<usize> = link.parent_id().map_or(vec![], |p| ancestors[p].clone());
        chain.push(i);
        ancestors.push(chain);
    }
    assert!(owner.iter().all(|&o| o != usize::MAX));
    let mut uncoupled = 0;
    let mut rng = Xorshift(0x9e37_79b9_7f4a_7c15);
    let mut worst = 0.0f64;
    for pose in 0..8 {
        // A random displacement of every DoF (0.3 m / 0.3 rad at most) and random velocities
        // (which this matrix must not depend on: the velocity-dependent gyroscopic and Coriolis
        // terms go to the other, private, factorisation, covered by the walk test).
        let disp: Vec<f32> = (0..n).map(|_| 0.3 * rng.next()).collect();
        mb.apply_displacements(&disp);
        for v in mb.generalized_velocity_mut().iter_mut() {
            *v = 3.0 * rng.next();
        }
        mb.forward_kinematics(bodies, false);
        mb.update_rigid_bodies(bodies, true);
        // Runs forward kinematics and assembles the mass matrix (at dt = 0: M + armature).
        let inv_inertia = mb.dof_inverse_inertia(bodies);
        assert!(inv_inertia.iter().all(|x| x.is_finite() && *x > 0.0));

        let expected = textbook_mass_matrix(mb, bodies);
        let got = factorised_mass_matrix(mb);
        assert_eq!(got.len(), n, "no kinematic DoF is removed");
        for a in 0..n {
            for b in 0..n {
                // Relative to the scale of the entry's row and column.
                let scale = (expected[a][a] * expected[b][b]).sqrt();
                let err = (got[a][b] - expected[a][b]).abs() / scale;
                worst = worst.max(err);
                assert!(
                    err < 2e-5,
                    "pose {pose}: M[{a}][{b}] = {} but Σ JᵀMJ gives {} (relative error {err:e})",
                    got[a][b],
                    expected[a][b]
                );
            }
        }
        // The structure the patch relies on: the DoFs of two links of which neither is an
        // ancestor of the other (e.g. of the two legs) do not couple.
        for a in 0..n {
            for b in 0..n {
                let (la, lb) = (owner[a], owner[b]);
                if !ancestors[la].contains(&lb) && !ancestors[lb].contains(&la) {
                    assert_eq!(expected[a][b], 0.0, "pose {pose}: M[{a}][{b}]");
                    uncoupled += 1;
                }
            }
        }
    }
    assert!(uncoupled >= 8 * 2 * 36, "the two legs' 6×6 blocks at least");
    println!("worst relative error of the mass matrix: {worst:e}");
}

/// Every rigid body's pose and velocities, as bits.
fn state_bits(sim: &mut nao_sim::Simulation) -> Vec<u32> {
    let (_, bodies) = sim.rapier_multibody_mut().expect("the NAO's multibody");
    let mut bits = Vec::new();
    for (_, rb) in bodies.iter() {
        let p = rb.position();
        let values = [
            p.translation.to_array(),
            rb.linvel().to_array(),
            rb.angvel().to_array(),
        ];
        bits.extend(values.iter().flatten().map(|v| v.to_bits()));
        bits.extend(p.rotation.to_array().map(f32::to_bits));
    }
    bits
}

#[test]
fn a_joint_moved_between_steps_is_stepped_from_its_new_pose() {
    let gait = OpenLoopGait::default();
    let displaced = |explicit_forward_kinematics: bool| {
        let mut sim = common::nao_sim(common::walk_options());
        common::run(&mut sim, Some(&gait), 0.3);
        let (mb, bodies) = sim.rapier_multibody_mut().expect("the NAO's multibody");
        let mut rng = Xorshift(0x2545_f491_4f6c_dd1d);
        let disp: Vec<f32> = (0..mb.ndofs())
            .map(|i| if i < 6 { 0.0 } else { 0.05 * rng.next() })
            .collect();
        mb.apply_displacements(&disp);
        if explicit_forward_kinematics {
            // What upstream does at the start of every step.
            mb.forward_kinematics(bodies, true);
        }
        common::run(&mut sim, Some(&gait), 0.3);
        state_bits(&mut sim)
    };
    let mut untouched = common::nao_sim(common::walk_options());
    common::run(&mut untouched, Some(&gait), 0.6);
    let upstream = displaced(true);
    assert_ne!(
        upstream,
        state_bits(&mut untouched),
        "the displacement changes the walk"
    );
    assert_eq!(
        displaced(false),
        upstream,
        "a step after a joint displacement must run the forward kinematics of the new pose"
    );
}
