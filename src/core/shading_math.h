// The shading model as plain functions (no GL): what shaders/*.glsl compute
// per fragment, written once more in double so that tests compare rendered
// pixels with an independent computation, and so the conventions are stated
// in one place.
//
// Blinn-Phong, in linear RGB, per light:
//   I = ka Ia A ao_a  +  kd Il A max(n.l, 0) ao_d  +  ks Il max(n.h, 0)^s  [n.l > 0]
// with A(u,v) = base_color * albedo map (sRGB-decoded), Ia the ambient light,
// Il the light's colour * intensity (a point light's divided by distance^2),
// h = normalize(l + v), s(u,v) the exponent from the specular map (or the
// material's shininess), ao_a = mix(1, ao(u,v), ao_strength) scaling the
// ambient term and, with ao_diffuse, ao_d = ao_a the diffuse term too. The
// specular term is cut where n.l <= 0 so light does not leak to the back.
// The ambient term carries the albedo A: "Ia" of the formula is read as
// the ambient light reflected by the surface colour.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace subdisp {

// IEC 61966-2-1 transfer functions on [0, 1] (values outside are clamped).
inline double srgbToLinear(double c) {
    c = std::clamp(c, 0.0, 1.0);
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}
inline double linearToSrgb(double l) {
    l = std::clamp(l, 0.0, 1.0);
    return l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055;
}

// Specular maps -> Blinn-Phong exponent s in [1, shininessMax]:
//   roughness r: s = 2 / r^4 - 2 (the exponent whose lobe matches a GGX/
//                Beckmann lobe of roughness alpha = r^2), clamped;
//   gloss g:     r = 1 - g, then as roughness;
//   exponent e:  s = e * shininessMax (the map stores s / shininessMax).
enum class SpecularKind { Roughness, Exponent, Gloss };
inline SpecularKind specularKindFromName(const std::string& s) {
    return s == "exponent" ? SpecularKind::Exponent : s == "gloss" ? SpecularKind::Gloss : SpecularKind::Roughness;
}
inline double roughnessToExponent(double r, double shininessMax) {
    r = std::clamp(r, 0.0, 1.0);
    double r4 = r * r * r * r;
    double s = r4 > 0 ? 2.0 / r4 - 2.0 : shininessMax;
    return std::clamp(s, 1.0, std::max(1.0, shininessMax));
}
inline double specularExponent(double mapValue, SpecularKind kind, double shininessMax) {
    switch (kind) {
        case SpecularKind::Exponent: return std::clamp(mapValue * shininessMax, 1.0, std::max(1.0, shininessMax));
        case SpecularKind::Gloss: return roughnessToExponent(1.0 - mapValue, shininessMax);
        default: return roughnessToExponent(mapValue, shininessMax);
    }
}

// Tangent-space normal maps: stored colour c in [0,1]^3 (8-bit: byte/255)
// encodes n = 2c - 1, i.e. c = n/2 + 0.5 (byte = round(255 (n/2 + 0.5))).
// +Y maps (OpenGL, glTF) have green = +bitangent; -Y maps (DirectX) flip it.
// strength scales the tilt: n' = normalize(n.x k, n.y k, n.z).
// A zero vector (c = 0.5 grey: an unset texel) decodes to +Z. A strength so
// large that the length overflows (|strength| ~ 1e154) leaves the pure tilt.
inline glm::dvec3 decodeNormal(glm::dvec3 c, bool yUp = true, double strength = 1.0) {
    glm::dvec3 n = 2.0 * c - 1.0;
    if (!yUp) n.y = -n.y;
    glm::dvec3 m(n.x * strength, n.y * strength, n.z);
    double len = glm::length(m);
    if (std::isfinite(len)) return len > 1e-12 ? m / len : glm::dvec3(0, 0, 1);
    glm::dvec2 t = glm::dvec2(n.x, n.y) * (strength < 0 ? -1.0 : 1.0);
    double tl = glm::length(t);
    return tl > 0 ? glm::dvec3(t / tl, 0.0) : glm::dvec3(0, 0, 1);
}
// Bytes in [0, 255].
inline glm::ivec3 encodeNormal8(glm::dvec3 n) {
    auto q = [](double x) { return static_cast<int>(std::lround(std::clamp(255.0 * (x * 0.5 + 0.5), 0.0, 255.0))); };
    return {q(n.x), q(n.y), q(n.z)};
}

struct BlinnPhongTerms {
    glm::dvec3 n{0, 0, 1}, l{0, 0, 1}, v{0, 0, 1};  // unit: normal, toward light, toward viewer
    glm::dvec3 albedo{1};                          // A (linear)
    glm::dvec3 ambient{0}, light{1};               // Ia, Il
    double ka = 1, kd = 1, ks = 0, exponent = 32;
    double aoAmbient = 1, aoDiffuse = 1;
};

// One directional light plus ambient, as stated at the top.
// When the light is exactly opposite the viewer (l = -v) the half vector is
// undefined; the specular term is 0 there (n.l > 0 means the viewer is on
// the other side), not normalize(0) = NaN.
inline glm::dvec3 blinnPhong(const BlinnPhongTerms& t) {
    double ndl = glm::dot(t.n, t.l);
    glm::dvec3 hv = t.l + t.v;
    double hl = glm::length(hv);
    double ndh = hl > 1e-12 ? std::max(glm::dot(t.n, hv / hl), 0.0) : 0.0;
    glm::dvec3 I = t.ka * t.ambient * t.albedo * t.aoAmbient + t.kd * t.light * t.albedo * std::max(ndl, 0.0) * t.aoDiffuse;
    if (ndl > 0) I += t.ks * t.light * std::pow(ndh, t.exponent);
    return I;
}

}  // namespace subdisp
