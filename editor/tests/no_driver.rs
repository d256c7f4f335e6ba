//! On a machine without a Vulkan driver the program fails and says how to install one.

use std::process::Command;

#[test]
fn a_missing_vulkan_driver_is_an_error_that_says_how_to_install_one() {
    // Point the loader at a driver manifest that does not exist: that is what a machine
    // without a Vulkan driver looks like to WalkEdit.
    let missing = "/nonexistent/walkedit-no-vulkan-driver.json";
    let output = Command::new(env!("CARGO_BIN_EXE_walkedit"))
        .env("VK_ICD_FILENAMES", missing)
        .env("VK_DRIVER_FILES", missing)
        .output()
        .expect("running walkedit");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("apt-get install mesa-vulkan-drivers libvulkan1"),
        "{stderr}"
    );
}

#[test]
fn with_the_driver_present_the_program_reports_its_device() {
    assert!(
        std::env::var_os("DISPLAY").is_some_and(|d| !d.is_empty()),
        "DISPLAY is not set: the window needs an X server; run `cargo xtask test` or under Xvfb"
    );
    let output = Command::new(env!("CARGO_BIN_EXE_walkedit"))
        .args(["--exit-after", "1"])
        .output()
        .expect("running walkedit");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(stdout.contains("Vulkan device `"), "{stdout}");
}
