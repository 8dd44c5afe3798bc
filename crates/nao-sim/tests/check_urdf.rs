//! The built-in URDF passes ROS's `check_urdf` (Debian package liburdfdom-tools). Skipped when
//! the tool is absent, unless `NAO_CPG_REQUIRE_TOOLS=1`, when its absence fails the test.

use std::process::Command;

#[test]
fn check_urdf_accepts_the_built_in_model() {
    let path = std::env::temp_dir().join(format!("nao_h25_v5_{}.urdf", std::process::id()));
    std::fs::write(&path, nao_sim::nao::urdf_string()).unwrap();
    let output = Command::new("check_urdf").arg(&path).output();
    let _ = std::fs::remove_file(&path);
    let output = match output {
        Ok(o) => o,
        Err(e) => {
            let required = std::env::var("NAO_CPG_REQUIRE_TOOLS").is_ok_and(|v| v == "1");
            assert!(
                !required,
                "check_urdf is required (NAO_CPG_REQUIRE_TOOLS=1) but cannot run: {e}"
            );
            eprintln!("check_urdf not found ({e}); install liburdfdom-tools to run this test");
            return;
        }
    };
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "check_urdf failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(stdout.contains("Successfully Parsed XML"), "{stdout}");
    assert!(stdout.contains("root Link: torso"), "{stdout}");
}
