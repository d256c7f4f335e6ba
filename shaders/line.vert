#version 450
// Overlay lines, vertex stage (DESIGN §8): hover and selection boxes, the selection-point
// octahedron, axis hint lines, the portal debug view.
//
// Per vertex (binding 0): position (world space, or normalised device coordinates for the
// screen layer, drawn with an identity `view_proj`) and a linear RGBA colour.

layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_color;

// 80 bytes; the layout is mirrored by `LinePushConstants` in
// engine/src/render/overlay_pipeline.rs.
layout(push_constant) uniform Push {
    mat4 view_proj;   // world -> clip (Vulkan: Y down, depth 0..1, reversed); identity for NDC
    vec4 params;      // x: opacity factor (1, or the faded see-through pass)
} pc;

layout(location = 0) out vec4 v_color;

void main() {
    v_color = vec4(a_color.rgb, a_color.a * pc.params.x);
    gl_Position = pc.view_proj * vec4(a_position, 1.0);
}
