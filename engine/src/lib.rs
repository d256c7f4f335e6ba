//! walkedit-engine: the world database and services of WalkEdit.

// The Vulkan wrapper: the one module allowed to call `ash` (raw Vulkan is `unsafe` FFI). Every
// unsafe block there carries a `// SAFETY:` comment; the contract is stated on `GpuContext`.
#[allow(unsafe_code)]
pub mod render;
