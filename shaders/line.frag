#version 450
// Overlay lines, fragment stage (DESIGN §8): the vertex colour, sRGB-encoded like the mesh
// shader's output (the target is UNORM); alpha is left linear for blending.

layout(location = 0) in vec4 v_color;

layout(location = 0) out vec4 o_color;

vec3 srgb_encode(vec3 c) {
    vec3 x = clamp(c, vec3(0.0), vec3(1.0));
    vec3 low = x * 12.92;
    vec3 high = 1.055 * pow(x, vec3(1.0 / 2.4)) - 0.055;
    return mix(low, high, step(vec3(0.0031308), x));
}

void main() {
    o_color = vec4(srgb_encode(v_color.rgb), clamp(v_color.a, 0.0, 1.0));
}
