#include "options.h"

#include <cmath>
#include <cstdio>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include <unistd.h>

#include "core/parse_number.h"

namespace subdisp::cli {

std::optional<int> parseCommandLine(CLI::App& app, int argc, char** argv,
                                    const std::function<int(const std::string&)>& fail) {
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        return fail(e.what() + std::string(" (see --help)"));
    }
    return std::nullopt;
}

namespace {
// A validator over the value as a double: `check` returns "" or what is wrong.
CLI::Validator doubleValidator(std::string description, std::function<std::string(double)> check) {
    return CLI::Validator(
        [check](std::string& s) -> std::string {
            double x = 0;
            if (!CLI::detail::lexical_cast(s, x)) return "'" + s + "' is not a number";
            if (!std::isfinite(x)) return "'" + s + "' is not a finite number";
            return check(x);
        },
        std::move(description));
}
}  // namespace

CLI::Validator finiteNumber() {
    return doubleValidator("FINITE", [](double) { return std::string(); });
}
CLI::Validator finiteRange(double lo, double hi) {
    return doubleValidator("in [" + formatNumber(lo) + ", " + formatNumber(hi) + "]", [lo, hi](double x) {
        return x < lo || x > hi ? formatNumber(x) + " is outside [" + formatNumber(lo) + ", " + formatNumber(hi) + "]"
                                : std::string();
    });
}
CLI::Validator finitePositive(double hi) {
    return doubleValidator("POSITIVE", [hi](double x) {
        if (x <= 0) return formatNumber(x) + " is not > 0";
        if (x > hi) return formatNumber(x) + " is above " + formatNumber(hi);
        return std::string();
    });
}

CLI::Validator nonEmpty() {
    return CLI::Validator([](std::string& s) { return s.empty() ? std::string("the path is empty") : std::string(); },
                          "PATH");
}

namespace {
std::string resolvedPath(const std::string& p) {
    std::error_code ec;
    std::filesystem::path r = std::filesystem::weakly_canonical(p, ec);
    if (ec) r = std::filesystem::absolute(p, ec).lexically_normal();
    return r.string();
}
}  // namespace

namespace {
// Where the file could be written, as far as can be told before writing it.
Status writablePath(const NamedPath& o) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path p = o.path;
    if (fs::is_directory(p, ec)) return makeError(o.path, o.name + " is a directory");
    fs::path dir = p.parent_path();
    if (dir.empty()) dir = ".";
    if (!fs::exists(p, ec)) {
        if (!fs::is_directory(dir, ec)) return makeError(o.path, o.name + ": no such directory " + dir.string());
        if (::access(dir.c_str(), W_OK) != 0)
            return makeError(o.path, o.name + ": cannot create files in " + dir.string() + " (" + std::strerror(errno) + ")");
    } else if (::access(p.c_str(), W_OK) != 0) {
        return makeError(o.path, o.name + ": cannot write the file (" + std::string(std::strerror(errno)) + ")");
    }
    return okStatus();
}
}  // namespace

Status checkOutputs(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs) {
    std::vector<std::pair<const NamedPath*, std::string>> seen, in;  // (which, resolved path)
    for (const NamedPath& i : inputs)
        if (!i.path.empty()) in.emplace_back(&i, resolvedPath(i.path));
    for (const NamedPath& o : outputs) {
        if (o.path.empty()) continue;
        if (Status s = writablePath(o); !s) return s;
        const std::string r = resolvedPath(o.path);
        for (const auto& [other, resolved] : seen)
            if (resolved == r)
                return makeError(o.path, other->name + " and " + o.name +
                                             " name the same file: give each output a path of its own");
        for (const auto& [input, resolved] : in)
            if (resolved == r) return makeError(o.path, o.name + " is " + input->name + ": writing it would replace the input");
        seen.emplace_back(&o, r);
    }
    return okStatus();
}

std::vector<NamedPath> sceneInputs(const Scene& scene) {
    std::vector<NamedPath> in{{"the scene file", scene.path},           {"the mesh", scene.mesh},
                              {"the height map", scene.height.map},     {"the albedo map", scene.material.albedo},
                              {"the specular map", scene.material.specular}, {"the normal map", scene.material.normal},
                              {"the AO map", scene.material.ao},         {"the environment map", scene.environment.file}};
    static const char* const kFace[6] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};
    for (int i = 0; i < 6; ++i)
        in.push_back({std::string("the environment's ") + kFace[i] + " face", scene.environment.faces[i]});
    return in;
}

std::string& currentInput() {
    static std::string input;
    return input;
}

void addSceneOptions(CLI::App& app, SceneArgs& a) {
    // (An empty path was ignored: no scene, no mesh, no displacement.)
    app.add_option("--scene", a.scene, "Scene file (JSON; see models/*.json). Flags below override its fields")
        ->check(nonEmpty());
    app.add_option("--mesh", a.mesh, "Control mesh (.obj with vt and OpenSubdiv 't' tags, .ply, .off)")->check(nonEmpty());
    app.add_option("--height", a.height,
                   "Height map (PNG 8/16-bit, JPEG, TIFF, EXR, HDR, PFM). 1-2 channels: first channel; "
                   "3+: Rec.709 luminance of RGB. t = 0 is the bottom row")
        ->check(nonEmpty());
    // The ranges of the scene's height.scale and height.midlevel.
    app.add_option("--height-scale", a.heightScale, "Displacement per unit of height, in object units")
        ->check(finiteRange(-kMaxHeightScale, kMaxHeightScale));
    app.add_option("--midlevel", a.midlevel, "Height value that means no displacement (default 0)")
        ->check(finiteRange(-kMaxHeightScale, kMaxHeightScale));
    app.add_option("--wrap", a.wrap, "Height map wrap mode")->check(CLI::IsMember({"repeat", "clamp"}));
    app.add_option("--height-filter", a.filter,
                   "Height function from the texels: bilinear (C0, default) or catmull-rom (C1 bicubic)")
        ->check(CLI::IsMember({"bilinear", "catmull-rom"}));
    app.add_option("--scheme", a.scheme, "Subdivision scheme (default catmark)")
        ->check(CLI::IsMember({"catmark", "loop", "bilinear"}));
    app.add_option("--uv-scale", a.uvScale, "Scale applied to the mesh UVs: S,T (texture tiling)")
        ->delimiter(',')
        ->expected(2)
        ->check(finiteRange(-kMaxUVTransform, kMaxUVTransform));
}

void addCameraOptions(CLI::App& app, CameraArgs& a) {
    app.add_option("--eye", a.eye, "Camera position x,y,z")->delimiter(',')->expected(3)->check(finiteRange(-kMaxCameraCoordinate, kMaxCameraCoordinate));
    app.add_option("--target", a.target, "Point looked at x,y,z")
        ->delimiter(',')
        ->expected(3)
        ->check(finiteRange(-kMaxCameraCoordinate, kMaxCameraCoordinate));
    app.add_option("--up", a.up, "Up direction x,y,z (default 0,1,0)")->delimiter(',')->expected(3)->check(finiteNumber());
    app.add_option("--fov", a.fov, "Vertical field of view in degrees (default 40)")->check(finiteNumber());
    app.add_option("--size", a.size, "Image size WxH in pixels (default 1280x720)");
}

void addLodOptions(CLI::App& app, LodArgs& a) {
    app.add_option("--tolerance", a.tolerance,
                   "Maximum screen-space error in pixels between the triangles and the exact displaced "
                   "surface (default 1)")
        ->check(finitePositive());
    app.add_option("--max-rate", a.maxRate, "Cap on every edge/inner tessellation rate (default 64)")
        ->check(CLI::Range(1, 4096));
    app.add_option("--cull", a.cull,
                   "Faces off screen or facing away: reduce (rate 1, default), drop (omit), none (tessellate)")
        ->check(CLI::IsMember({"reduce", "drop", "none"}));
    app.add_option("--threads", a.threads, "Worker threads (0 = all cores)")->check(CLI::Range(0, 1024));
    app.add_flag("--no-measure", a.noMeasure,
                 "Skip the independent error measurement (faster; rates then come from the sparse estimate only)");
    app.add_option("--patch-level", a.patchLevel,
                   "Refine the cage K times before choosing per-patch rates (-1 = auto: the smallest K <= 3 "
                   "giving >= 2048 patches)")
        ->check(CLI::Range(-1, 4));
    app.add_option("--silhouette-factor", a.silhouetteFactor,
                   "Contour triangles must meet tolerance x this factor (default 0.5; 1 = like the rest)")
        ->check(finiteRange(0.05, 1.0));
    app.add_option("--memory-limit", a.memoryLimitGiB,
                   "Memory the meshes, the adaptive rule's measurement and a render's GPU upload may use, GiB "
                   "(default: half of this machine's). Where the adaptive rule's next refinement would need more, "
                   "it stops there with a warning; a uniform tessellation that needs more is refused")
        ->check(finiteRange(0.001, 1e6));
}

Result<Scene> buildScene(const SceneArgs& s, const CameraArgs& c) {
    Scene scene;
    if (!s.scene.empty()) {
        auto r = loadScene(s.scene);
        if (!r) return r.error();
        scene = r.value();
    } else if (s.mesh.empty()) {
        return Error{"no input: give --scene FILE or --mesh FILE"};
    }
    // The non-throwing overload: with a deleted working directory absolute()
    // throws, and the path as given is still the best name for messages.
    auto abs = [](const std::string& p) {
        std::error_code ec;
        std::filesystem::path a = std::filesystem::absolute(p, ec);
        return ec ? p : a.lexically_normal().string();
    };
    if (!s.mesh.empty()) scene.mesh = abs(s.mesh);
    currentInput() = !scene.mesh.empty() ? scene.mesh : s.scene;
    if (!s.scheme.empty()) scene.scheme = s.scheme;
    if (!s.height.empty()) scene.height.map = abs(s.height);
    if (s.heightScale) scene.height.scale = *s.heightScale;
    if (s.midlevel) scene.height.midlevel = *s.midlevel;
    if (!s.wrap.empty()) scene.height.wrap = s.wrap == "clamp" ? Wrap::Clamp : Wrap::Repeat;
    if (!s.filter.empty())
        scene.height.filter = s.filter == "catmull-rom" ? HeightFilter::CatmullRom : HeightFilter::Bilinear;
    if (s.uvScale.size() == 2) scene.uvScale = {s.uvScale[0], s.uvScale[1]};
    if (!std::isfinite(scene.height.scale) || !std::isfinite(scene.height.midlevel))
        return Error{"--height-scale and --midlevel must be finite"};
    if (!scene.height.map.empty() && scene.height.scale == 0.0 && !s.heightScale && s.scene.empty())
        scene.height.scale = 0.0;  // explicit: a height map without --height-scale displaces nothing
    if (c.eye.size() == 3 || c.target.size() == 3 || c.up.size() == 3) {
        if (c.eye.size() != 3 || c.target.size() != 3)
            return Error{"camera: give both --eye and --target (and optionally --up)"};
        scene.camera.given = true;
        scene.camera.eye = {c.eye[0], c.eye[1], c.eye[2]};
        scene.camera.target = {c.target[0], c.target[1], c.target[2]};
        if (c.up.size() == 3) scene.camera.up = {c.up[0], c.up[1], c.up[2]};
    }
    if (c.fov) scene.camera.fov = *c.fov;
    if (!(scene.camera.fov > 0.0 && scene.camera.fov < 180.0))
        return Error{std::string(c.fov ? "--fov " : "camera: field of view ") + formatNumber(scene.camera.fov) +
                     " is outside (0, 180) degrees"};
    if (c.fov && !Camera::usableFov(*c.fov))  // (Camera::make's limits, said of the flag, not the scene file)
        return Error{"--fov " + formatNumber(*c.fov) + " is degenerate (" + Camera::kFovRangeHint + ")"};
    if (!c.size.empty()) {
        long long w = 0, h = 0;
        if (!parseSize(c.size, w, h)) return Error{"--size '" + c.size + "' is not WxH (e.g. 1280x720)"};
        if (w <= 0 || h <= 0) return Error{"--size " + c.size + " is empty"};
        if (w > 16384 || h > 16384) return Error{"--size " + c.size + " exceeds 16384"};
        scene.width = static_cast<int>(w);
        scene.height_px = static_cast<int>(h);
    }
    return scene;
}

LodOptions lodOptions(const LodArgs& a, const Scene& scene) {
    LodOptions o;
    o.tolerancePx = a.tolerance ? *a.tolerance : scene.tolerance;
    o.maxRate = a.maxRate ? *a.maxRate : scene.maxRate;
    o.cull = a.cull == "drop" ? CullMode::Drop : a.cull == "none" ? CullMode::None : CullMode::Reduce;
    o.threads = a.threads;
    o.measure = !a.noMeasure;
    o.patchLevel = a.patchLevel;
    if (a.silhouetteFactor) o.silhouetteFactor = *a.silhouetteFactor;
    if (a.memoryLimitGiB) o.memoryLimitBytes = static_cast<uint64_t>(*a.memoryLimitGiB * double(uint64_t(1) << 30));
    return o;
}

}  // namespace subdisp::cli
