#version 450 core
// Overlay lines: the vertex colour, unaffected by exposure (like the
// wireframe), alpha-blended into colour attachment 0 only.
#include "common.glsl"

in vec4 v_color;
uniform float u_alpha = 1.0;

layout(location = 0) out vec4 o_color;
layout(location = 1) out float o_coverage;

void main() {
    o_color = vec4(outputColor(v_color.rgb / max(u_exposure, 1e-6)).rgb, v_color.a * u_alpha);
    o_coverage = 1.0;
}
