#version 450
// Lit opaque meshes, vertex stage (DESIGN §8): transforms, and lights each vertex with one
// key light plus ambient times its MTL diffuse colour, two-sided (the normal turned towards
// the eye); a hovered instance is drawn a quarter of the way towards white.
//
// Per vertex (binding 0): position, normal and MTL diffuse colour in the class's local frame.
// Per instance (binding 1): the model matrix (four columns), the normal matrix (three columns,
// the inverse transpose of the model's linear part), a colour tint (alpha: the transparent
// style's opacity) and the highlight flags (bit 0 hovered, 1 selected, 2 focal; mirrored by
// `InstanceFlags` in engine/src/render/pipeline.rs).

layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_color;

layout(location = 3) in vec4 i_model0;
layout(location = 4) in vec4 i_model1;
layout(location = 5) in vec4 i_model2;
layout(location = 6) in vec4 i_model3;
layout(location = 7) in vec4 i_normal0;
layout(location = 8) in vec4 i_normal1;
layout(location = 9) in vec4 i_normal2;
layout(location = 10) in vec4 i_tint;
layout(location = 11) in uint i_flags;

// 112 bytes; the layout is mirrored by `PushConstants` in engine/src/render/pipeline.rs.
layout(push_constant) uniform Push {
    mat4 view_proj;   // world -> clip (Vulkan: Y down, depth 0..1, reversed)
    vec4 eye;         // xyz: the eye in world coordinates
    vec4 light_dir;   // xyz: unit vector towards the key light
    vec4 light;       // x: key light strength, y: ambient strength, z: 1 = encode sRGB in the shader
} pc;

layout(location = 0) out vec3 v_lit;
layout(location = 1) out float v_alpha;

const uint FLAG_HOVERED = 1u;

void main() {
    mat4 model = mat4(i_model0, i_model1, i_model2, i_model3);
    mat3 normal_matrix = mat3(i_normal0.xyz, i_normal1.xyz, i_normal2.xyz);
    vec4 world = model * vec4(a_position, 1.0);
    // A degenerate normal (zero length) would make the colour NaN: treat it as facing up.
    vec3 n = normal_matrix * a_normal;
    float len = length(n);
    n = len > 1e-12 ? n / len : vec3(0.0, 0.0, 1.0);
    // Two-sided: the normal is turned towards the eye. On a flat face every vertex lies in
    // the face's plane, so all its vertices agree, as every pixel of it would.
    if (dot(n, pc.eye.xyz - world.xyz) < 0.0) {
        n = -n;
    }
    float key = max(dot(n, pc.light_dir.xyz), 0.0) * pc.light.x;
    vec3 lit = a_color * i_tint.rgb * (pc.light.y + key);
    if ((i_flags & FLAG_HOVERED) != 0u) {
        lit = mix(lit, vec3(1.0), 0.25);
    }
    v_lit = lit;
    v_alpha = i_tint.a;
    gl_Position = pc.view_proj * world;
}
