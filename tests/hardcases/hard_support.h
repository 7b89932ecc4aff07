// The hard-case suite as the C++ tests see it: the manifest written by
// tests/hardcases/generate.py at configure time (build/hardcases/), and the
// checks every case must pass, each computed independently of the code under
// test where that is possible.
#pragma once

#include <array>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/image.h"
#include "core/io_mesh.h"
#include "core/subdivision.h"
#include "core/tessellate.h"
#include "core/texture.h"

namespace subdisp::hard {

using json = nlohmann::json;

inline const std::string& dir() {
    static const std::string d = SUBDISP_BINARY_DIR "/hardcases";
    return d;
}

inline const json& manifest() {
    static const json m = [] {
        std::ifstream in(dir() + "/manifest.json");
        if (!in) return json::object();
        return json::parse(in);
    }();
    return m;
}

// Path of a manifest entry's file: relative entries live under dir().
inline std::string path(const std::string& f) { return !f.empty() && f[0] == '/' ? f : dir() + "/" + f; }

// Names of a section's cases; entries marked "disabled" (a known crash
// outside our code, with a DISABLED_ test of their own) are left out.
inline std::vector<std::string> names(const char* section) {
    std::vector<std::string> out;
    if (manifest().contains(section))
        for (const json& c : manifest()[section])
            if (!c.contains("disabled")) out.push_back(c["name"].get<std::string>());
    return out;
}

inline const json& entry(const char* section, const std::string& name) {
    for (const json& c : manifest()[section])
        if (c["name"] == name) return c;
    static const json none;
    ADD_FAILURE() << "no hard case " << name;
    return none;
}

inline Scheme schemeOf(const json& c) {
    std::string s = c.value("scheme", "catmark");
    return s == "loop" ? Scheme::Loop : s == "bilinear" ? Scheme::Bilinear : Scheme::Catmark;
}

// Control mesh of a mesh case (expects success).
inline ControlMesh loadCase(const json& c) {
    MeshReadOptions o;
    o.scheme = schemeOf(c);
    auto r = readMesh(path(c["file"].get<std::string>()), o);
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
    return r.ok() ? r.value().mesh : ControlMesh{};
}

// The bumps height map every displaced mesh case uses (loaded once).
inline const HeightMap& bumps() {
    static const HeightMap h = [] {
        auto img = loadImage(path(manifest()["height_map"].get<std::string>()));
        EXPECT_TRUE(img.ok());
        auto hm = HeightMap::fromImage(img.value());
        return hm.ok() ? hm.value() : HeightMap{};
    }();
    return h;
}

// Undirected edges used by exactly one triangle, vertices welded by the
// exact bits of their positions (independent of posId: a crack of one ulp
// shows up here).
inline int64_t boundaryEdgesByPosition(const TessMesh& m) {
    std::map<std::array<uint64_t, 3>, uint32_t> ids;
    std::vector<uint32_t> id(m.P.size());
    for (size_t i = 0; i < m.P.size(); ++i) {
        std::array<uint64_t, 3> k;
        std::memcpy(k.data(), &m.P[i].x, sizeof k);
        id[i] = ids.emplace(k, static_cast<uint32_t>(ids.size())).first->second;
    }
    std::map<std::pair<uint32_t, uint32_t>, int> uses;
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3)
        for (int k = 0; k < 3; ++k) {
            uint32_t a = id[m.indices[t + k]], b = id[m.indices[t + (k + 1) % 3]];
            if (a != b) ++uses[{std::min(a, b), std::max(a, b)}];
        }
    int64_t n = 0;
    for (auto& [e, u] : uses) n += u == 1;
    return n;
}

// Boundary edges a tessellation of `sd` with these rates has: the sum of the
// rates of the edges with exactly one face that has a limit surface, with
// two refinements that follow from how points are shared (tessellate.h):
//  * edges of rate 1 have no points of their own, so the rate-1 edges that
//    join the same two vertices (a face can use a vertex pair twice, as in
//    OpenSubdiv's catmark_nonman_edges) form one segment, open when exactly
//    one limit face uses it;
//  * self-edges (a face that lists a vertex twice in a row, `f 1 2 2 3`)
//    add none: their points fold back onto each other (point k onto point
//    r - k), and tessellate() gives each such pair one position id, so the
//    fold is closed (HardFixedBugs.SelfEdgesFoldShut).
inline int64_t expectedBoundaryEdges(const Subdivision& sd, const TessRates& rates) {
    const Far::TopologyLevel& L = sd.base();
    int64_t n = 0;
    std::map<std::pair<int, int>, int> rate1Uses;  // vertex pair -> limit faces using it at rate 1
    for (int e = 0; e < L.GetNumEdges(); ++e) {
        auto ev = L.GetEdgeVertices(e);
        int lim = 0;
        for (int f : L.GetEdgeFaces(e)) lim += sd.faceHasLimit(f) ? 1 : 0;
        if (ev[0] == ev[1]) continue;  // a self-edge: folded shut
        if (rates.edge[e] == 1) {
            rate1Uses[{std::min(ev[0], ev[1]), std::max(ev[0], ev[1])}] += lim;
        } else if (lim == 1) {
            n += rates.edge[e];
        }
    }
    for (auto& [pair, uses] : rate1Uses) n += uses == 1;
    return n;
}

// Faces of `sd` with a limit surface.
inline int limitFaces(const Subdivision& sd) {
    int n = 0;
    for (int f = 0; f < sd.numFaces(); ++f) n += sd.faceHasLimit(f) ? 1 : 0;
    return n;
}

// Whether two distinct vertices used by faces share a position (then
// welding by position merges what the topology keeps apart).
inline bool hasCoincidentVertices(const ControlMesh& m) {
    std::vector<uint8_t> used(m.positions.size(), 0);
    for (int32_t v : m.faceVerts) used[v] = 1;
    std::map<std::array<double, 3>, int> seen;
    for (size_t i = 0; i < m.positions.size(); ++i)
        if (used[i] && !seen.emplace(std::array<double, 3>{m.positions[i].x, m.positions[i].y, m.positions[i].z}, 0).second)
            return true;
    return false;
}

// Every attribute finite, normals and tangents unit, handedness +-1.
inline ::testing::AssertionResult frameIsSound(const TessMesh& m) {
    if (!allFinite(m)) return ::testing::AssertionFailure() << "non-finite attribute or bad index";
    for (size_t i = 0; i < m.numVertices(); ++i) {
        float nl = glm::length(m.N[i]), tl = glm::length(glm::vec3(m.T[i]));
        if (std::abs(nl - 1) > 1e-4f || std::abs(tl - 1) > 1e-4f || std::abs(std::abs(m.T[i].w) - 1) > 0)
            return ::testing::AssertionFailure() << "vertex " << i << ": |N| " << nl << ", |T| " << tl << ", w "
                                                 << m.T[i].w;
    }
    return ::testing::AssertionSuccess();
}

// Bit-exact equality of two tessellations (every array).
inline ::testing::AssertionResult sameBits(const TessMesh& a, const TessMesh& b) {
    auto eq = [](const auto& x, const auto& y) {
        return x.size() == y.size() && (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0);
    };
    if (!eq(a.P, b.P)) return ::testing::AssertionFailure() << "P differs";
    if (!eq(a.N, b.N)) return ::testing::AssertionFailure() << "N differs";
    if (!eq(a.T, b.T)) return ::testing::AssertionFailure() << "T differs";
    if (!eq(a.UV, b.UV)) return ::testing::AssertionFailure() << "UV differs";
    if (!eq(a.face, b.face) || !eq(a.param, b.param)) return ::testing::AssertionFailure() << "face/param differ";
    if (!eq(a.posId, b.posId) || !eq(a.offset, b.offset)) return ::testing::AssertionFailure() << "posId/offset differ";
    if (!eq(a.indices, b.indices)) return ::testing::AssertionFailure() << "indices differ";
    if (!eq(a.faceTriStart, b.faceTriStart) || !eq(a.faceVertStart, b.faceVertStart))
        return ::testing::AssertionFailure() << "face ranges differ";
    return ::testing::AssertionSuccess();
}

// docs/hard_cases.md holds generated sections between
//   <!-- BEGIN generated: NAME ... -->  and  <!-- END generated: NAME -->
// The tests produce the text and compare; SUBDISP_UPDATE_DOCS=1 in the
// environment rewrites the section instead (then review the diff).
inline ::testing::AssertionResult docsSection(const std::string& name, const std::string& text) {
    const std::string file = SUBDISP_MODELS "/../docs/hard_cases.md";
    std::ifstream in(file);
    if (!in) return ::testing::AssertionFailure() << file << ": cannot read";
    std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string begin = "<!-- BEGIN generated: " + name, end = "<!-- END generated: " + name + " -->";
    size_t b = doc.find(begin), e = doc.find(end);
    if (b == std::string::npos || e == std::string::npos || e < b)
        return ::testing::AssertionFailure() << file << ": no section " << name;
    b = doc.find('\n', b) + 1;
    if (doc.compare(b, e - b, text) == 0) return ::testing::AssertionSuccess();
    const char* upd = std::getenv("SUBDISP_UPDATE_DOCS");
    if (upd && std::string(upd) == "1") {
        doc.replace(b, e - b, text);
        std::ofstream(file, std::ios::binary) << doc;
        return ::testing::AssertionSuccess() << "rewrote " << name;
    }
    return ::testing::AssertionFailure()
           << file << ": section '" << name << "' is out of date; re-run this test with SUBDISP_UPDATE_DOCS=1 and "
           << "review the diff. Generated text:\n" << text;
}

inline std::string baseName(const std::string& p) {
    size_t s = p.rfind('/');
    return s == std::string::npos ? p : p.substr(s + 1);
}

// An error message with every absolute directory removed (for docs).
inline std::string stripDirs(std::string m) {
    for (const std::string& d : {dir() + "/meshes/", dir() + "/textures/", dir() + "/", std::string(SUBDISP_MODELS "/")}) {
        size_t p;
        while ((p = m.find(d)) != std::string::npos) m.erase(p, d.size());
    }
    return m;
}

}  // namespace subdisp::hard
