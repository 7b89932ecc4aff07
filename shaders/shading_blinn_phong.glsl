// Blinn-Phong in linear RGB, exactly core/shading_math.h:
//   I = ka Ia A ao_a + kd Il A max(n.l,0) ao_d + ks Il max(n.h,0)^s [n.l > 0]
// for the directional light (scaled by the parallax self-shadow factor) and
// the optional point light (Il / distance^2).
uniform vec3 u_lightDir;     // unit, toward the light
uniform vec3 u_lightColor;   // colour * intensity
uniform vec3 u_ambient;      // Ia
uniform bool u_hasPoint;
uniform vec3 u_pointPosition;  // relative to the mesh origin
uniform vec3 u_pointColor;     // colour * intensity

struct ShadeInputs {
    vec3 n, v, position;
    vec3 albedo;
    float ks, exponent;
    float aoAmbient, aoDiffuse;
    float shadow;  // visibility of the directional light in [0, 1]
};

vec3 blinnPhongLight(ShadeInputs s, vec3 l, vec3 Il) {
    float ndl = dot(s.n, l);
    // As the CPU: no half vector when the light is exactly opposite the
    // viewer (normalize(0) is NaN), and x^0 = 1 for every x (GLSL leaves
    // pow(0, 0) undefined).
    vec3 hv = l + s.v;
    float hl = dot(hv, hv);
    float ndh = hl > 1e-24 ? max(dot(s.n, hv * inversesqrt(hl)), 0.0) : 0.0;
    vec3 I = u_kd * Il * s.albedo * max(ndl, 0.0) * s.aoDiffuse;
    if (ndl > 0.0) I += s.ks * Il * (s.exponent > 0.0 ? pow(ndh, s.exponent) : 1.0);
    return I;
}

vec3 shadeBlinnPhong(ShadeInputs s) {
    vec3 I = u_ka * u_ambient * s.albedo * s.aoAmbient;
    I += s.shadow * blinnPhongLight(s, u_lightDir, u_lightColor);
    if (u_hasPoint) {
        vec3 d = u_pointPosition - s.position;
        float d2 = max(dot(d, d), 1e-8);
        I += blinnPhongLight(s, d * inversesqrt(d2), u_pointColor / d2);
    }
    return I;
}
