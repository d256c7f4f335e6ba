//! Compiles the GLSL shaders of `shaders/` to SPIR-V with naga (no system shader compiler).
//!
//! Each `shaders/<name>.<stage>` becomes `$OUT_DIR/<name>.<stage>.spv`, which
//! `engine/src/render/shaders.rs` embeds with `include_bytes!`. The SPIR-V writer's flags are
//! empty: its default flips `gl_Position.y`, but the projection already targets Vulkan's
//! Y-down clip space. A shader error fails the build with naga's message.

use std::path::{Path, PathBuf};

use naga::back::spv;
use naga::front::glsl;
use naga::valid::{Capabilities, ValidationFlags, Validator};
use naga::ShaderStage;

/// The shaders to compile: file name under `shaders/` and stage.
const SHADERS: &[(&str, ShaderStage)] = &[
    ("mesh.vert", ShaderStage::Vertex),
    ("mesh.frag", ShaderStage::Fragment),
    ("line.vert", ShaderStage::Vertex),
    ("line.frag", ShaderStage::Fragment),
];

fn main() {
    // The manifest folder as cargo gives it at run time: a build script compiled once may run
    // for a checkout at another path (a shared target folder), so no `env!` here.
    let manifest = std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
    let shader_dir = Path::new(&manifest).join("../shaders");
    let out_dir = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    for &(name, stage) in SHADERS {
        let path = shader_dir.join(name);
        println!("cargo:rerun-if-changed={}", path.display());
        let source = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
        let words = compile(&path, &source, stage);
        let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
        let out = out_dir.join(format!("{name}.spv"));
        std::fs::write(&out, bytes)
            .unwrap_or_else(|e| panic!("cannot write {}: {e}", out.display()));
    }
}

/// GLSL `source` of `stage` to SPIR-V words; panics (failing the build) with naga's message.
fn compile(path: &Path, source: &str, stage: ShaderStage) -> Vec<u32> {
    let module = glsl::Frontend::default()
        .parse(&glsl::Options::from(stage), source)
        .unwrap_or_else(|e| panic!("{}: {}", path.display(), e.emit_to_string(source)));
    let info = Validator::new(ValidationFlags::all(), Capabilities::PUSH_CONSTANT)
        .validate(&module)
        .unwrap_or_else(|e| panic!("{}: {}", path.display(), e.emit_to_string(source)));
    let options = spv::Options {
        flags: spv::WriterFlags::empty(),
        ..spv::Options::default()
    };
    spv::write_vec(&module, &info, &options, None)
        .unwrap_or_else(|e| panic!("{}: SPIR-V output failed: {e}", path.display()))
}
