#version 450
// Lit opaque meshes, fragment stage (DESIGN §8). The colour is lit per vertex (mesh.vert:
// one key light plus ambient times the MTL diffuse colour, two-sided, the hover highlight),
// which is exact for the flat faces of walls, slabs and most furniture and keeps the
// per-pixel work small on a CPU rasteriser. Colours are linear; the output is encoded to sRGB
// here when the target is UNORM (the offscreen image: the PNG it becomes is sRGB); an sRGB
// swapchain format encodes on store instead. The alpha is the instance tint's (1 except for
// a selection drawn transparent).

layout(push_constant) uniform Push {
    mat4 view_proj;
    vec4 eye;
    vec4 light_dir;
    vec4 light;
} pc;

layout(location = 0) in vec3 v_lit;
layout(location = 1) in float v_alpha;

layout(location = 0) out vec4 o_color;

// The sRGB curve 1.055 x^(1/2.4) - 0.055 through three square roots (within 0.4/255 of it:
// at most one level of an 8-bit channel), far cheaper than pow on a CPU rasteriser.
vec3 srgb_encode(vec3 c) {
    vec3 x = clamp(c, vec3(0.0), vec3(1.0));
    vec3 low = x * 12.92;
    vec3 s1 = sqrt(x);
    vec3 s2 = sqrt(s1);
    vec3 s3 = sqrt(s2);
    vec3 high = 0.585122381 * s1 + 0.783140355 * s2 - 0.368262736 * s3;
    return mix(low, high, step(vec3(0.0031308), x));
}

void main() {
    // light.z: 1 when the target is UNORM (encode here), 0 when it is an sRGB format.
    vec3 encoded = pc.light.z > 0.5 ? srgb_encode(v_lit) : clamp(v_lit, vec3(0.0), vec3(1.0));
    o_color = vec4(encoded, v_alpha);
}
