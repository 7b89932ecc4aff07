#include "core/scene.h"
#include "core/input_file.h"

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

struct Reader {
    std::string file;
    fs::path dir;
    std::optional<Error> err;

    bool fail(const std::string& what) {
        if (!err) err = makeError(file, what);
        return false;
    }
    bool keys(const json& obj, const std::string& where, std::initializer_list<const char*> allowed) {
        if (!obj.is_object()) return fail((where.empty() ? std::string("a scene file") : "'" + where + "'") + " must be an object");
        std::set<std::string> ok(allowed.begin(), allowed.end());
        for (auto it = obj.begin(); it != obj.end(); ++it)
            if (!ok.count(it.key())) return fail("unknown key '" + where + (where.empty() ? "" : ".") + it.key() + "'");
        return true;
    }
    bool number(const json& obj, const char* key, double& out, const std::string& where) {
        if (!obj.contains(key)) return true;
        const json& v = obj[key];
        if (!v.is_number()) return fail("'" + where + key + "' must be a number");
        out = v.get<double>();
        if (!std::isfinite(out)) return fail("'" + where + key + "' is not finite");
        return true;
    }
    // The same within [lo, hi]: shading inputs beyond the float range (a
    // light of 1e39) would reach the image as Inf and NaN.
    bool number(const json& obj, const char* key, double& out, const std::string& where, double lo, double hi) {
        if (!number(obj, key, out, where)) return false;
        if (obj.contains(key) && (out < lo || out > hi))
            return fail("'" + where + key + "' is " + shortNumber(out) + ", outside [" + shortNumber(lo) + ", " +
                        shortNumber(hi) + "]");
        return true;
    }
    // An integer within [lo, hi] (read as 64 bits: 4294967297 is not 1).
    bool integer(const json& obj, const char* key, int& out, const std::string& where, int lo, int hi) {
        if (!obj.contains(key)) return true;
        const json& v = obj[key];
        if (!v.is_number_integer()) return fail("'" + where + key + "' must be an integer");
        const int64_t x = v.is_number_unsigned() && v.get<uint64_t>() > uint64_t(INT64_MAX) ? INT64_MAX : v.get<int64_t>();
        if (x < lo || x > hi)
            return fail("'" + where + key + "' is " + std::to_string(x) + ", outside [" + std::to_string(lo) + ", " +
                        std::to_string(hi) + "]");
        out = static_cast<int>(x);
        return true;
    }
    static std::string shortNumber(double x) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%g", x);
        return buf;
    }
    bool boolean(const json& obj, const char* key, bool& out, const std::string& where) {
        if (!obj.contains(key)) return true;
        if (!obj[key].is_boolean()) return fail("'" + where + key + "' must be true or false");
        out = obj[key].get<bool>();
        return true;
    }
    bool string(const json& obj, const char* key, std::string& out, const std::string& where) {
        if (!obj.contains(key)) return true;
        if (!obj[key].is_string()) return fail("'" + where + key + "' must be a string");
        out = obj[key].get<std::string>();
        return true;
    }
    bool pathOf(const json& obj, const char* key, std::string& out, const std::string& where) {
        std::string s;
        if (!string(obj, key, s, where)) return false;
        if (obj.contains(key)) out = s.empty() ? "" : (fs::path(s).is_absolute() ? s : (dir / s).lexically_normal().string());
        return true;
    }
    template <int N>
    bool vec(const json& obj, const char* key, glm::vec<N, double>& out, const std::string& where, double lo, double hi) {
        if (!vec<N>(obj, key, out, where)) return false;
        for (int i = 0; obj.contains(key) && i < N; ++i)
            if (out[i] < lo || out[i] > hi)
                return fail("'" + where + key + "' has " + shortNumber(out[i]) + ", outside [" + shortNumber(lo) +
                            ", " + shortNumber(hi) + "]");
        return true;
    }
    template <int N>
    bool vec(const json& obj, const char* key, glm::vec<N, double>& out, const std::string& where) {
        if (!obj.contains(key)) return true;
        const json& v = obj[key];
        if (!v.is_array() || v.size() != N) return fail("'" + where + key + "' must be an array of " + std::to_string(N) + " numbers");
        for (int i = 0; i < N; ++i) {
            if (!v[i].is_number()) return fail("'" + where + key + "' must be an array of numbers");
            out[i] = v[i].get<double>();
            if (!std::isfinite(out[i])) return fail("'" + where + key + "' is not finite");
        }
        return true;
    }
};

}  // namespace

Result<Scene> loadScene(const std::string& path) {
    if (Status s = checkInputFile(path); !s) return s.error();
    std::ifstream in(path);
    if (!in) return makeError(path, fs::exists(path) ? "cannot open scene file" : "no such file");
    json j;
    try {
        j = json::parse(in, nullptr, true, /*ignore_comments=*/true);
    } catch (const json::exception& e) {
        // nlohmann gives "[json.exception.parse_error.101] parse error at line L, column C: ..."
        // or, for a number beyond double (1e999), "[json.exception.out_of_range.406] number
        // overflow parsing '1e999'" -- not a parse_error (found by tests/fuzz/fuzz_scene).
        std::string w = e.what();
        size_t p = w.find("] ");
        return makeError(path, "invalid JSON: " + (p == std::string::npos ? w : w.substr(p + 2)));
    }
    std::error_code ec;  // absolute() throws when the working directory is gone
    fs::path abs = fs::absolute(path, ec);
    Reader r{path, (ec ? fs::path(path) : abs).parent_path(), std::nullopt};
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
        r.vec<2>(j["uv_transform"], "scale", s.uvScale, "uv_transform.", -1e6, 1e6);  // as --uv-scale
        r.vec<2>(j["uv_transform"], "offset", s.uvOffset, "uv_transform.", -1e6, 1e6);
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
        if (E.type == "cube" && E.faces[0].empty()) r.fail("cube environment needs 'environment.files'");
        if ((E.type == "sphere" || E.type == "equirect") && E.file.empty())
            r.fail(E.type + " environment needs 'environment.file'");
        r.number(e, "intensity", E.intensity, "environment.", 0, kBright);
        r.boolean(e, "background", E.background, "environment.");
    }
    if (j.contains("light") && r.keys(j["light"], "light", {"direction", "color", "intensity", "ambient", "point"})) {
        const json& l = j["light"];
        SceneLight& L = s.light;
        r.vec<3>(l, "direction", L.direction, "light.");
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
        s.camera.given = true;
        r.vec<3>(c, "eye", s.camera.eye, "camera.", -1e15, 1e15);  // as --eye and --target
        r.vec<3>(c, "target", s.camera.target, "camera.", -1e15, 1e15);
        r.vec<3>(c, "up", s.camera.up, "camera.");
        r.number(c, "fov", s.camera.fov, "camera.");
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
