#version 450 core
// The tessellated surface. Positions are relative to the mesh origin
// (render/gpu_mesh.h); u_viewProj includes the translation back.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_tangent;   // xyz tangent, w handedness
layout(location = 3) in vec2 a_uv;
layout(location = 4) in vec2 a_uvScale;   // object units per unit of s, t
layout(location = 5) in float a_offset;   // displacement applied

uniform mat4 u_viewProj;

out Surface {
    vec3 position;
    vec3 normal;
    vec4 tangent;
    vec2 uv;
    vec2 uvScale;
    float offset;
} vs_out;

void main() {
    vs_out.position = a_position;
    vs_out.normal = a_normal;
    vs_out.tangent = a_tangent;
    vs_out.uv = a_uv;
    vs_out.uvScale = a_uvScale;
    vs_out.offset = a_offset;
    gl_Position = u_viewProj * vec4(a_position, 1.0);
}
