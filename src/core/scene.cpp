#include "core/scene.h"
#include "core/json_reader.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

namespace subdisp {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

// The largest colour, reflectance or light intensity a scene may give.
constexpr double kBright = 1e4;

}  // namespace

Result<Scene> loadScene(const std::string& path) {
    auto parsed = parseJsonFile(path);
    if (!parsed) return parsed.error();
    const json& j = parsed.value();
    JsonReader r{path, directoryOf(path), std::nullopt};
    Scene s;
    s.path = path;
    auto done = [&]() -> Result<Scene> {
        if (r.err) return *r.err;
        return s;
    };
    if (!r.keys(j, "", {"mesh", "scheme", "uv_transform", "height", "material", "environment", "light", "camera",
                        "render", "description"}))
        return done();
    if (!j.contains("mesh")) return makeError(path, "scene has no 'mesh'");
    r.pathOf(j, "mesh", s.mesh, "");  // may be empty when --mesh gives it (prepareScene checks)
    r.string(j, "scheme", s.scheme, "");
    if (s.scheme != "catmark" && s.scheme != "loop" && s.scheme != "bilinear")
        r.fail("'scheme' must be catmark, loop or bilinear");
    if (j.contains("uv_transform") && r.keys(j["uv_transform"], "uv_transform", {"scale", "offset"})) {
        r.vec<2>(j["uv_transform"], "scale", s.uvScale, "uv_transform.", -kMaxUVTransform, kMaxUVTransform);
        r.vec<2>(j["uv_transform"], "offset", s.uvOffset, "uv_transform.", -kMaxUVTransform, kMaxUVTransform);
    }
    if (j.contains("height") && r.keys(j["height"], "height", {"map", "scale", "midlevel", "wrap", "filter"})) {
        const json& h = j["height"];
        r.pathOf(h, "map", s.height.map, "height.");
        r.number(h, "scale", s.height.scale, "height.", -kMaxHeightScale, kMaxHeightScale);
        r.number(h, "midlevel", s.height.midlevel, "height.", -kMaxHeightScale, kMaxHeightScale);
        std::string w = "repeat";
        r.string(h, "wrap", w, "height.");
        if (w != "repeat" && w != "clamp") r.fail("'height.wrap' must be repeat or clamp");
        s.height.wrap = w == "clamp" ? Wrap::Clamp : Wrap::Repeat;
        std::string flt = "bilinear";
        r.string(h, "filter", flt, "height.");
        if (flt != "bilinear" && flt != "catmull-rom") r.fail("'height.filter' must be bilinear or catmull-rom");
        s.height.filter = flt == "catmull-rom" ? HeightFilter::CatmullRom : HeightFilter::Bilinear;
    }
    if (j.contains("material") &&
        r.keys(j["material"], "material",
               {"albedo", "specular", "specular_kind", "normal", "normal_y", "normal_strength", "ao", "ao_strength",
                "ao_diffuse", "ka", "kd", "ks", "shininess", "shininess_max", "reflectivity", "base_color",
                "specular_scales_ks"})) {
        const json& m = j["material"];
        SceneMaterial& M = s.material;
        const std::string w = "material.";
        r.pathOf(m, "albedo", M.albedo, w);
        r.pathOf(m, "specular", M.specular, w);
        r.string(m, "specular_kind", M.specularKind, w);
        if (M.specularKind != "roughness" && M.specularKind != "exponent" && M.specularKind != "gloss")
            r.fail("'material.specular_kind' must be roughness, exponent or gloss");
        r.pathOf(m, "normal", M.normal, w);
        std::string ny = "+Y";
        r.string(m, "normal_y", ny, w);
        if (ny != "+Y" && ny != "-Y") r.fail("'material.normal_y' must be \"+Y\" or \"-Y\"");
        M.normalYUp = ny == "+Y";
        r.number(m, "normal_strength", M.normalStrength, w, 0, 100);
        r.pathOf(m, "ao", M.ao, w);
        r.number(m, "ao_strength", M.aoStrength, w, 0, 1);
        r.boolean(m, "ao_diffuse", M.aoDiffuse, w);
        // Reflectances and colours: non-negative and at most kBright (HDR
        // headroom, far inside the float range of the shading).
        r.number(m, "ka", M.ka, w, 0, kBright);
        r.number(m, "kd", M.kd, w, 0, kBright);
        r.number(m, "ks", M.ks, w, 0, kBright);
        r.number(m, "shininess", M.shininess, w, 0, 1e5);
        r.number(m, "shininess_max", M.shininessMax, w, 0, 1e5);
        r.number(m, "reflectivity", M.reflectivity, w, 0, 1);
        r.vec<3>(m, "base_color", M.baseColor, w, 0, kBright);
        r.boolean(m, "specular_scales_ks", M.specularScalesKs, w);
    }
    if (j.contains("environment") &&
        r.keys(j["environment"], "environment", {"type", "file", "files", "intensity", "background"})) {
        const json& e = j["environment"];
        SceneEnvironment& E = s.environment;
        r.string(e, "type", E.type, "environment.");
        if (E.type != "" && E.type != "sphere" && E.type != "cube" && E.type != "equirect")
            r.fail("'environment.type' must be sphere, cube or equirect");
        r.pathOf(e, "file", E.file, "environment.");
        if (e.contains("files")) {
            const json& f = e["files"];
            if (!f.is_array() || f.size() != 6)
                r.fail("'environment.files' must list 6 cube faces: +X -X +Y -Y +Z -Z");
            else
                for (int i = 0; i < 6; ++i) {
                    if (!f[i].is_string()) { r.fail("'environment.files' entries must be strings"); break; }
                    std::string p = f[i].get<std::string>();
                    E.faces[i] = fs::path(p).is_absolute() ? p : (r.dir / p).lexically_normal().string();
                }
        }
        // A map without its type, or a key of the other kind, was ignored
        // silently (no environment, or a cube whose 'file' went unread).
        if (E.type.empty() && (e.contains("file") || e.contains("files")))
            r.fail(std::string("'environment.") + (e.contains("file") ? "file" : "files") +
                   "' needs 'environment.type' (sphere, cube or equirect)");
        if (E.type == "cube" && e.contains("file"))
            r.fail("a cube environment takes 'environment.files' (6 faces), not 'environment.file'");
        if ((E.type == "sphere" || E.type == "equirect") && e.contains("files"))
            r.fail("a " + E.type + " environment takes 'environment.file', not 'environment.files'");
        if (E.type == "cube" && E.faces[0].empty()) r.fail("cube environment needs 'environment.files'");
        if ((E.type == "sphere" || E.type == "equirect") && E.file.empty())
            r.fail(E.type + " environment needs 'environment.file'");
        r.number(e, "intensity", E.intensity, "environment.", 0, kBright);
        r.boolean(e, "background", E.background, "environment.");
    }
    if (j.contains("light") && r.keys(j["light"], "light", {"direction", "color", "intensity", "ambient", "point"})) {
        const json& l = j["light"];
        SceneLight& L = s.light;
        if (r.vec<3>(l, "direction", L.direction, "light.") && l.contains("direction")) {
            // A direction: only its sense matters. Zero has none (the light
            // was lost from the image), and one of 1e308s overflows when
            // normalised: scaled so that its largest component is 1.
            const double m = std::max({std::abs(L.direction.x), std::abs(L.direction.y), std::abs(L.direction.z)});
            if (m == 0) r.fail("'light.direction' is zero (it points toward the light)");
            else L.direction /= m;
        }
        r.vec<3>(l, "color", L.color, "light.", 0, kBright);
        r.number(l, "intensity", L.intensity, "light.", 0, kBright);
        r.vec<3>(l, "ambient", L.ambient, "light.", 0, kBright);
        if (l.contains("point") && r.keys(l["point"], "light.point", {"position", "color", "intensity"})) {
            L.hasPoint = true;
            r.vec<3>(l["point"], "position", L.pointPosition, "light.point.");
            r.vec<3>(l["point"], "color", L.pointColor, "light.point.", 0, kBright);
            r.number(l["point"], "intensity", L.pointIntensity, "light.point.", 0, kBright);
        }
    }
    if (j.contains("camera") && r.keys(j["camera"], "camera", {"eye", "target", "up", "fov"})) {
        const json& c = j["camera"];
        // A view is an eye and a target (the CLI's --eye and --target, a
        // suite's views): one without the other used to get the default of
        // the other, whatever the model; only "fov" keeps the framed view.
        const bool eye = c.contains("eye"), target = c.contains("target");
        if (eye != target || (c.contains("up") && !eye))
            r.fail("'camera' needs both 'eye' and 'target' (and optionally 'up'), or neither (a framed view)");
        s.camera.given = eye && target;
        r.vec<3>(c, "eye", s.camera.eye, "camera.", -kMaxCameraCoordinate, kMaxCameraCoordinate);
        r.vec<3>(c, "target", s.camera.target, "camera.", -kMaxCameraCoordinate, kMaxCameraCoordinate);
        r.vec<3>(c, "up", s.camera.up, "camera.");
        if (r.number(c, "fov", s.camera.fov, "camera.") && c.contains("fov") &&
            !(s.camera.fov > 0.0 && s.camera.fov < 180.0))
            r.fail("'camera.fov' is " + formatNumber(s.camera.fov) + ", outside (0, 180) degrees");
    }
    if (j.contains("render") && r.keys(j["render"], "render",
                                           {"size", "tolerance", "mode", "msaa", "max_rate", "parallax", "normal_map",
                                            "parallax_shadows", "exposure"})) {
        const json& rr = j["render"];
        if (rr.contains("size")) {
            const json& z = rr["size"];
            if (!z.is_array() || z.size() != 2 || !z[0].is_number_integer() || !z[1].is_number_integer())
                r.fail("'render.size' must be [width, height]");
            else {
                const json size{{"width", z[0]}, {"height", z[1]}};
                r.integer(size, "width", s.width, "render.size.", 1, 16384);  // the limits of --size
                r.integer(size, "height", s.height_px, "render.size.", 1, 16384);
            }
        }
        r.number(rr, "tolerance", s.tolerance, "render.");
        if (!(s.tolerance > 0)) r.fail("'render.tolerance' must be > 0 pixels");
        r.string(rr, "mode", s.mode, "render.");
        // render's --mode names (the shading modes, then the debug views):
        // checked here so that every command refuses a misspelt one (only
        // render did; tessellate took "bogus").
        {
            static const char* const kModes[] = {"displaced", "parallax", "normal", "flat",
                                                 "normals", "tangents", "uv", "rates"};
            if (!s.mode.empty() && std::find(std::begin(kModes), std::end(kModes), s.mode) == std::end(kModes))
                r.fail("'render.mode' is '" + s.mode +
                       "'; it must be displaced, parallax, normal, flat or a debug view (normals, tangents, uv, rates)");
        }
        r.integer(rr, "msaa", s.msaa, "render.", 1, 64);  // the limits of --msaa and --max-rate
        r.integer(rr, "max_rate", s.maxRate, "render.", 1, 4096);
        r.string(rr, "parallax", s.parallax, "render.");
        if (s.parallax != "offset" && s.parallax != "steep" && s.parallax != "pom")
            r.fail("'render.parallax' must be offset, steep or pom");
        r.string(rr, "normal_map", s.normalMap, "render.");
        if (s.normalMap != "auto" && s.normalMap != "on" && s.normalMap != "off")
            r.fail("'render.normal_map' must be auto, on or off");
        r.boolean(rr, "parallax_shadows", s.parallaxShadows, "render.");
        r.number(rr, "exposure", s.exposure, "render.", 0, 1e6);
        if (!(s.exposure > 0)) r.fail("'render.exposure' must be > 0");
    }
    return done();
}

}  // namespace subdisp
