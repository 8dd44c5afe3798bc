//! What several walk tests share.

use cpg_core::CpgParams;

/// docs/evolved-seed-2.json: `nao-cpg evolve --seed 2`'s best gait, which
/// walks flat ground open loop and with phase resetting.
pub fn seed_2_gait() -> CpgParams {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/evolved-seed-2.json"
    ))
    .unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    serde_json::from_value(v["params"].clone()).unwrap()
}
