#version 450 core
// Overlay lines (render/overlays.h): dicing frustum, rate-coloured edge
// curves, normal / tangent-frame glyphs. Positions are relative to the line
// set's origin; u_viewProj includes the translation back.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_color;  // linear RGB + alpha

uniform mat4 u_viewProj;
// Pulls the lines toward the eye by this fraction of clip w, so lines lying
// on the surface win the depth test against it (polygon offset does not
// apply to line primitives).
uniform float u_depthBias = 0.0;

out vec4 v_color;

void main() {
    v_color = a_color;
    vec4 clip = u_viewProj * vec4(a_position, 1.0);
    clip.z -= u_depthBias * clip.w;
    gl_Position = clip;
}
