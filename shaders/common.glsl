// Shared constants and colour conversions (core/shading_math.h states them).
const float PI = 3.14159265358979;

vec3 linearToSrgb(vec3 l) {
    l = clamp(l, 0.0, 1.0);
    return mix(12.92 * l, 1.055 * pow(l, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), l));
}

// What a pass writes to colour attachment 0: linear radiance times exposure,
// or its sRGB encoding when the framebuffer does not encode (windows).
uniform float u_exposure = 1.0;
uniform bool u_encodeSrgb = false;

vec4 outputColor(vec3 linear) {
    vec3 c = linear * u_exposure;
    return vec4(u_encodeSrgb ? linearToSrgb(c) : c, 1.0);
}
