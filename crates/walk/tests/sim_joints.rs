//! A walk's simulation requires the 12 joints cpg-core's network drives and locks the other 12
//! at Table 2's angles; nao-sim's stand-in gait moves the same joints, so that nao-sim's tests
//! and benchmark, which lock cpg-core's held joints, simulate the model the walks do.

use cpg_core::{Joint, JointAngles, PAPER_DRIVEN_JOINTS};
use nao_sim::gait::OpenLoopGait;

#[test]
fn a_walk_drives_the_cpgs_joints_and_locks_table_2() {
    let sim = nao_walk::cpg_sim_options();
    let required: Vec<&str> = sim.required_joints.iter().map(String::as_str).collect();
    assert_eq!(required, PAPER_DRIVEN_JOINTS.map(Joint::name));
    let table_2 = JointAngles::table_2();
    assert_eq!(sim.locked_joints.len(), 12);
    for (name, angle) in &sim.locked_joints {
        let joint = Joint::from_name(name).unwrap();
        assert!(!PAPER_DRIVEN_JOINTS.contains(&joint), "{name}");
        assert_eq!(angle.to_bits(), table_2[joint].to_bits(), "{name}");
    }
    assert_eq!(
        nao_walk::WalkConfig::default().sim.locked_joints,
        sim.locked_joints
    );
}

#[test]
fn the_open_loop_gait_moves_and_holds_what_a_walk_does() {
    let walk = nao_walk::cpg_sim_options();
    let held: Vec<(&str, f32)> = walk
        .locked_joints
        .iter()
        .map(|(name, angle)| (name.as_str(), *angle))
        .collect();
    let gait = OpenLoopGait::sim_options(&held);
    assert_eq!(gait.locked_joints, walk.locked_joints);
    let mut moved = OpenLoopGait::JOINTS.to_vec();
    moved.sort_unstable();
    let mut driven = PAPER_DRIVEN_JOINTS.map(Joint::name).to_vec();
    driven.sort_unstable();
    assert_eq!(moved, driven);
}
