//! `walkedit render`: a view of a generated preset into a PNG, and clear errors for bad input.

use std::path::PathBuf;
use std::process::Command;

fn walkedit(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_walkedit"))
        .args(args)
        .output()
        .expect("running walkedit")
}

fn out_path(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!(
        "walkedit-cli-render-{name}-{}.png",
        std::process::id()
    ))
}

/// The size and RGBA pixels of a PNG file.
fn read_png(path: &std::path::Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::fs::File::open(path).expect("the PNG exists"));
    let mut reader = decoder.read_info().expect("a PNG header");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("PNG data");
    assert_eq!(info.color_type, png::ColorType::Rgba);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

#[test]
fn renders_a_preset_view_into_a_png() {
    let out = out_path("room");
    let _ = std::fs::remove_file(&out);
    let output = walkedit(&[
        "render",
        "--preset",
        "room",
        "--eye",
        "1,1,1.6",
        "--yaw",
        "30",
        "--pitch",
        "-10",
        "--size",
        "96x54",
        "--out",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    assert!(stderr.contains("frame 96x54"), "{stderr}");
    let (width, height, pixels) = read_png(&out);
    assert_eq!((width, height), (96, 54));
    let first = &pixels[..4];
    assert!(
        pixels.chunks_exact(4).any(|p| p != first),
        "a uniform image"
    );
    // The same view from the opposite side of the building (a negative eye coordinate):
    // outside, looking away, nothing but the clear colour.
    let output = walkedit(&[
        "render",
        "--preset",
        "room",
        "--eye",
        "-3,2,1.6",
        "--yaw",
        "-180",
        "--size",
        "8x8",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let (_, _, pixels) = read_png(&out);
    assert!(pixels.chunks_exact(4).all(|p| p == [150, 170, 195, 255]));
    std::fs::remove_file(&out).unwrap();
}

#[test]
fn bad_input_exits_2_with_a_message() {
    let out = out_path("bad");
    let out = out.to_str().unwrap();
    for (args, expected) in [
        (
            vec!["--preset", "room", "--eye", "1,2", "--out", out],
            "X,Y,Z",
        ),
        (
            vec![
                "--preset", "room", "--eye", "1,2,3", "--size", "0x9", "--out", out,
            ],
            "WxH",
        ),
        (
            vec!["--preset", "nowhere", "--eye", "1,2,3", "--out", out],
            "nowhere",
        ),
        (
            vec!["/nonexistent/scene.walk", "--eye", "1,2,3", "--out", out],
            "scene.walk",
        ),
        (
            vec![
                "--preset", "room", "--eye", "1,2,3", "--size", "100000x4", "--out", out,
            ],
            "image size 100000x4",
        ),
        (
            vec![
                "--preset",
                "room",
                "--eye",
                "1,2,3",
                "--size",
                "4x4",
                "--out",
                "/nonexistent/dir/x.png",
            ],
            "cannot write /nonexistent/dir/x.png",
        ),
    ] {
        let output = walkedit(&[&["render"], &args[..]].concat());
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(expected), "{args:?}: {stderr}");
    }
    assert!(!std::path::Path::new(out).exists());
}

/// The triangles of the `drawn:` line of a render's stderr.
fn triangles_drawn(stderr: &str) -> u64 {
    let line = stderr
        .lines()
        .find(|l| l.starts_with("drawn:"))
        .unwrap_or_else(|| panic!("no drawn line in {stderr}"));
    let before = line.split(" triangles").next().expect("a triangles count");
    before
        .rsplit(' ')
        .next()
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no count in {line}"))
}

#[test]
fn portal_culling_draws_less_than_the_frustum_and_the_portal_view_draws_over_it() {
    let view = |culling: &str, portals: bool, name: &str| {
        let out = out_path(name);
        let mut args = vec![
            "render",
            "--preset",
            "storeys",
            "--eye",
            "0.6,0.6,1.7",
            "--yaw",
            "30",
            "--pitch",
            "-10",
            "--size",
            "160x90",
            "--culling",
            culling,
            "--out",
        ];
        let path = out.to_str().unwrap().to_owned();
        args.push(&path);
        if portals {
            args.push("--portals");
        }
        let output = walkedit(&args);
        let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
        assert!(output.status.success(), "{stderr}");
        let pixels = read_png(&out).2;
        let _ = std::fs::remove_file(&out);
        (stderr, pixels)
    };
    let (portal, plain) = view("portal", false, "portal");
    let (frustum, _) = view("frustum", false, "frustum");
    let (_, debug) = view("portal", true, "debug");
    assert!(
        portal.contains("visibility (Portal): eye in ground.cell"),
        "{portal}"
    );
    assert!(frustum.contains("visibility (Frustum)"), "{frustum}");
    let (p, f) = (triangles_drawn(&portal), triangles_drawn(&frustum));
    assert!(p > 0 && p < f, "portal {p} triangles, frustum {f}");
    assert_ne!(plain, debug, "the portal view drew nothing");
    let bad = walkedit(&[
        "render",
        "--preset",
        "room",
        "--eye",
        "1,1,1",
        "--culling",
        "occlusion",
        "--out",
        "/tmp/never.png",
    ]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("portal"));
}
