// subdisp tessellate: control mesh -> (displaced) tessellation + stats.
#include <chrono>
#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "core/io_mesh.h"
#include "core/io_write.h"
#include "core/subdivision.h"
#include "core/tessellate.h"

namespace subdisp::cli {

namespace {
struct TessellateArgs {
    std::string mesh, out, stats, scheme = "catmark";
    int uniform = -1;
    int threads = 0;
};
}  // namespace

Runner addTessellate(CLI::App& app) {
    auto a = std::make_shared<TessellateArgs>();
    app.add_option("--mesh", a->mesh, "Control mesh (.obj with vt and OpenSubdiv 't' tags, .ply, .off)")
        ->required();
    app.add_option("--uniform", a->uniform, "Uniform tessellation: every edge gets rate 2^L")
        ->check(CLI::Range(0, 10));
    app.add_option("--out", a->out, "Write the tessellation (.ply binary, or .obj)");
    app.add_option("--stats", a->stats, "Write statistics as JSON");
    app.add_option("--scheme", a->scheme, "Subdivision scheme")
        ->check(CLI::IsMember({"catmark", "loop", "bilinear"}))
        ->capture_default_str();
    app.add_option("--threads", a->threads, "Worker threads (0 = all cores)")->check(CLI::Range(0, 1024));
    return [a]() -> int {
        MeshReadOptions ro;
        ro.scheme = a->scheme == "loop" ? Scheme::Loop : a->scheme == "bilinear" ? Scheme::Bilinear : Scheme::Catmark;
        auto loaded = readMesh(a->mesh, ro);
        if (!loaded) return fail(loaded.error().message);
        for (const auto& w : loaded->warnings) warn(w);
        std::vector<std::string> warnings;
        auto sd = Subdivision::create(loaded->mesh, &warnings);
        for (const auto& w : warnings) warn(w);
        if (!sd) return fail(sd.error().message);
        int level = a->uniform < 0 ? 3 : a->uniform;
        TessRates rates = uniformRates(**sd, 1 << level);
        TessOptions to;
        to.threads = a->threads;
        TessStats ts;
        TessMesh tm = tessellate(**sd, rates, Displacement{}, to, &ts);
        int64_t boundary = countBoundaryEdges(tm);
        bool finite = allFinite(tm);
        if (!finite) return fail(a->mesh + ": tessellation produced non-finite values (please report this mesh)");
        if (!a->out.empty()) {
            Status s = writeMesh(tm, a->out);
            if (!s) return fail(s.error().message);
        }
        nlohmann::json j;
        j["mesh"] = a->mesh;
        j["scheme"] = schemeName(loaded->mesh.scheme);
        j["mode"] = "uniform";
        j["uniform_level"] = level;
        j["base_faces"] = (*sd)->numFaces();
        j["vertices"] = tm.numVertices();
        j["positions"] = tm.numPositions;
        j["triangles"] = tm.numTriangles();
        j["boundary_edges"] = boundary;
        j["watertight"] = boundary == 0;
        j["finite"] = finite;
        j["faces_without_limit"] = ts.facesWithoutLimit;
        j["tessellate_ms"] = ts.milliseconds;
        const TopologySummary& S = (*sd)->summary();
        j["control"] = {{"vertices", (*sd)->numVertices()}, {"edges", (*sd)->numEdges()},
                        {"boundary_edges", S.boundaryEdges}, {"non_manifold_edges", S.nonManifoldEdges},
                        {"non_manifold_vertices", S.nonManifoldVertices}, {"holes", S.holes},
                        {"uv_seam_edges", S.uvSeamEdges}, {"max_valence", S.maxValence}};
        if (!a->stats.empty()) {
            std::ofstream f(a->stats);
            if (!f) return fail(a->stats + ": cannot create file");
            f << j.dump(2) << "\n";
        }
        std::printf("%s: %zu vertices, %zu triangles, %lld boundary edges (%s), %.1f ms\n", a->mesh.c_str(),
                    tm.numVertices(), tm.numTriangles(), static_cast<long long>(boundary),
                    boundary == 0 ? "watertight" : "open", ts.milliseconds);
        return 0;
    };
}

}  // namespace subdisp::cli
