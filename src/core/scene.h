// Scene files: one JSON document that bundles what a picture needs (mesh,
// height map with its scale/midlevel, material maps, environment, light,
// camera, render settings). Paths are relative to the scene file. Command
// line flags override fields after loading. Unknown keys are an error (a
// typo must not silently fall back to a default).
//
// {
//   "mesh": "torus.obj", "scheme": "catmark",
//   "uv_transform": {"scale": [5, 5], "offset": [0, 0]},   // applied to mesh UVs (then centreTexCoords, core/pipeline.h)
//   "height": {"map": "rock_height.jpg", "scale": 0.08, "midlevel": 0.5, "wrap": "repeat",
//              "filter": "bilinear"},
//   "material": {"albedo": "...", "specular": "...", "specular_kind": "roughness",
//                "normal": "...", "normal_y": "+Y", "normal_strength": 1.0,
//                "ao": "...", "ao_strength": 1.0, "ao_diffuse": false,
//                "ka": 1.0, "kd": 1.0, "ks": 0.3, "shininess": 32, "shininess_max": 256,
//                "reflectivity": 0.1, "base_color": [1, 1, 1], "specular_scales_ks": false},
//   "environment": {"type": "cube", "files": ["px.jpg","nx.jpg","py.jpg","ny.jpg","pz.jpg","nz.jpg"],
//                   "intensity": 1.0, "background": true},      // or "type": "sphere"/"equirect", "file": "..."
//   "light": {"direction": [-0.4, 0.6, 0.7], "color": [1, 1, 1], "intensity": 1.0,
//             "ambient": [0.15, 0.15, 0.15],
//             "point": {"position": [2, 2, 2], "color": [1, 1, 1], "intensity": 0}},
//   "camera": {"eye": [0, 0.8, 4], "target": [0, 0, 0], "up": [0, 1, 0], "fov": 40},
//   "render": {"size": [1280, 720], "tolerance": 1.0, "mode": "displaced", "msaa": 4,
//              "max_rate": 64, "parallax": "pom", "normal_map": "auto", "parallax_shadows": true,
//              "exposure": 1.0}
// }
#pragma once

#include <array>
#include <optional>
#include <string>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/result.h"
#include "core/texture.h"

namespace subdisp {

// The largest |height.scale| and |height.midlevel| (and --height-scale,
// --midlevel): larger offsets overflow what the bounds and cameras handle.
constexpr double kMaxHeightScale = 1e6;
// The same for uv_transform (and --uv-scale), and for the camera's eye and
// target (and --eye, --target).
constexpr double kMaxUVTransform = 1e6, kMaxCameraCoordinate = 1e15;

struct SceneHeight {
    std::string map;  // absolute path; empty = no displacement
    double scale = 0.0, midlevel = 0.0;
    Wrap wrap = Wrap::Repeat;
    HeightFilter filter = HeightFilter::Bilinear;  // "bilinear" | "catmull-rom" (texture.h)
};

struct SceneMaterial {
    std::string albedo, specular, normal, ao;  // absolute paths; empty = unused
    std::string specularKind = "roughness";    // roughness | exponent | gloss
    bool normalYUp = true;                     // "+Y" (OpenGL/glTF) or "-Y" (DirectX)
    double normalStrength = 1.0;
    double aoStrength = 1.0;
    bool aoDiffuse = false;
    double ka = 1.0, kd = 1.0, ks = 0.3, shininess = 32.0, shininessMax = 256.0;
    double reflectivity = 0.0;
    glm::dvec3 baseColor{0.8, 0.8, 0.8};
    bool specularScalesKs = false;             // ks *= 1 - roughness from the specular map
};

struct SceneEnvironment {
    std::string type;                 // "", "sphere", "cube", "equirect"
    std::string file;                 // sphere / equirect
    std::array<std::string, 6> faces; // cube: +X -X +Y -Y +Z -Z
    double intensity = 1.0;
    bool background = true;
};

struct SceneLight {
    glm::dvec3 direction{-0.4, 0.6, 0.7};  // toward the light
    glm::dvec3 color{1, 1, 1};
    double intensity = 1.0;
    glm::dvec3 ambient{0.15, 0.15, 0.15};
    bool hasPoint = false;
    glm::dvec3 pointPosition{0}, pointColor{1, 1, 1};
    double pointIntensity = 0.0;
};

struct SceneCamera {
    bool given = false;
    glm::dvec3 eye{0, 0, 5}, target{0}, up{0, 1, 0};
    double fov = 40.0;
};

struct Scene {
    std::string path;  // the scene file itself ("" when built from flags)
    std::string mesh;  // absolute path
    std::string scheme = "catmark";
    glm::dvec2 uvScale{1, 1}, uvOffset{0, 0};
    SceneHeight height;
    SceneMaterial material;
    SceneEnvironment environment;
    SceneLight light;
    SceneCamera camera;
    int width = 1280, height_px = 720;
    double tolerance = 1.0;
    int maxRate = 64;
    int msaa = 4;
    std::string mode = "displaced";
    // Renderer settings (docs/renderer.md): parallax variant offset|steep|pom;
    // normal map auto (the mode's default) | on | off; POM self-shadowing;
    // exposure multiplies the linear result before sRGB encoding.
    std::string parallax = "pom";
    std::string normalMap = "auto";
    bool parallaxShadows = true;
    double exposure = 1.0;
};

Result<Scene> loadScene(const std::string& path);

}  // namespace subdisp
