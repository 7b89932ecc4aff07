#version 450 core
// Wireframe overlay: the surface's triangles drawn as lines on top.
#include "common.glsl"

uniform vec3 u_wireColor;  // linear

layout(location = 0) out vec4 o_color;
layout(location = 1) out float o_coverage;

void main() {
    o_color = outputColor(u_wireColor / max(u_exposure, 1e-6));
    o_coverage = 1.0;
}
