#version 450 core
// Per-triangle tint over an already drawn surface (render/overlays.h), with
// surface.vert: the triangle's category (SSBO at binding 1, one float per
// triangle, read by gl_PrimitiveID) picks a palette colour; category 0
// leaves the pixel alone. Alpha-blended into colour attachment 0 only.
#include "common.glsl"

layout(std430, binding = 1) readonly buffer TintValues {
    float values[];
} u_tint;
uniform vec4 u_palette[4];  // categories 1..4: linear RGB + alpha

layout(location = 0) out vec4 o_color;
layout(location = 1) out float o_coverage;

void main() {
    int k = int(u_tint.values[gl_PrimitiveID] + 0.5);
    if (k <= 0 || k > 4) discard;
    vec4 c = u_palette[k - 1];
    o_color = vec4(outputColor(c.rgb / max(u_exposure, 1e-6)).rgb, c.a);
    o_coverage = 1.0;
}
