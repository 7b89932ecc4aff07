#version 450 core
// The environment seen through each pixel: the ray through the pixel
// centre, from the camera basis (exact for the tests' centre pixels).
#include "common.glsl"
#include "envmap.glsl"

uniform vec2 u_viewportSize;
uniform vec3 u_camForward, u_camRight, u_camUp;  // right/up scaled by tan(fov/2) (and aspect)
uniform vec2 u_viewportOrigin;

layout(location = 0) out vec4 o_color;
layout(location = 1) out float o_coverage;

void main() {
    vec2 ndc = (gl_FragCoord.xy - u_viewportOrigin) / u_viewportSize * 2.0 - 1.0;
    vec3 dir = u_camForward + ndc.x * u_camRight + ndc.y * u_camUp;
    o_color = outputColor(envLookup(dir));
    o_coverage = 0.0;
}
