//! The program starts on the machine's Vulkan driver and says what it used.

#[test]
fn startup_report_names_the_vulkan_device_and_reads_back_the_clear_colour() {
    let report = walkedit::startup_report().unwrap_or_else(|e| panic!("{e}"));
    assert!(report.contains("Vulkan device `"), "{report}");
    // 0.5 rounds to 128 and 1.0 to 255 in UNORM: the pixel really came back from the device.
    assert!(report.contains("[0, 128, 255, 255]"), "{report}");
}
