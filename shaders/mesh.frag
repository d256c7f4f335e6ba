#version 450
// Lit opaque meshes, fragment stage (DESIGN §8): one key light plus ambient, times the vertex
// (MTL diffuse) colour. Lighting is two-sided: the normal is turned towards the eye, so faces
// seen from behind (culling is off) are lit like their front. Colours are linear; the output
// is encoded to sRGB here when the target is UNORM (the offscreen image: the PNG it becomes
// is sRGB); an sRGB swapchain format encodes on store instead.
// Highlights: a hovered instance is drawn a quarter of the way towards white; the alpha is
// the instance tint's (1 except for a selection drawn transparent).

layout(push_constant) uniform Push {
    mat4 view_proj;
    vec4 eye;
    vec4 light_dir;
    vec4 light;
} pc;

layout(location = 0) in vec3 v_normal;
layout(location = 1) in vec3 v_color;
layout(location = 2) in vec3 v_world;
layout(location = 3) in float v_alpha;
layout(location = 4) flat in uint v_flags;

const uint FLAG_HOVERED = 1u;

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
    // A degenerate normal (zero length) would make the colour NaN: treat it as facing up.
    vec3 n = vec3(0.0, 0.0, 1.0);
    float len = length(v_normal);
    if (len > 1e-12) {
        n = v_normal / len;
    }
    if (dot(n, pc.eye.xyz - v_world) < 0.0) {
        n = -n;
    }
    float key = max(dot(n, pc.light_dir.xyz), 0.0) * pc.light.x;
    vec3 lit = v_color * (pc.light.y + key);
    if ((v_flags & FLAG_HOVERED) != 0u) {
        lit = mix(lit, vec3(1.0), 0.25);
    }
    // light.z: 1 when the target is UNORM (encode here), 0 when it is an sRGB format.
    vec3 encoded = pc.light.z > 0.5 ? srgb_encode(lit) : clamp(lit, vec3(0.0), vec3(1.0));
    o_color = vec4(encoded, v_alpha);
}
