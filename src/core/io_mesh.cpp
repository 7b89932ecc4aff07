#include "core/io_mesh.h"
#include "core/input_file.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/IO/reader/OFFReader.hh>
#include <OpenMesh/Core/IO/reader/PLYReader.hh>

namespace subdisp {

int splitSharedUVs(ControlMesh& m) {
    if (!m.hasUVs()) return 0;
    std::vector<int32_t> owner(m.uvs.size(), -1);
    std::unordered_map<uint64_t, int32_t> extra;  // (vertex, value) -> new value
    const size_t before = m.uvs.size();
    for (size_t c = 0; c < m.faceUVs.size(); ++c) {
        const int32_t v = m.faceVerts[c], t = m.faceUVs[c];
        if (t < 0 || static_cast<size_t>(t) >= before) continue;  // validate() reports it
        if (owner[t] < 0) owner[t] = v;
        if (owner[t] == v) continue;
        const uint64_t key = (static_cast<uint64_t>(static_cast<uint32_t>(v)) << 32) | static_cast<uint32_t>(t);
        auto [it, added] = extra.try_emplace(key, static_cast<int32_t>(m.uvs.size()));
        if (added) m.uvs.push_back(m.uvs[t]);
        m.faceUVs[c] = it->second;
    }
    return static_cast<int>(m.uvs.size() - before);
}

Status validate(const ControlMesh& m) {
    const std::string& file = m.sourcePath;
    auto lineOf = [&](size_t f) { return f < m.faceLines.size() ? m.faceLines[f] : 0; };
    auto faceName = [&](size_t f) {
        return lineOf(f) > 0 ? std::string("face") : "face " + std::to_string(f);
    };
    if (m.faceSizes.empty()) return makeError(file, "mesh has no faces");
    for (size_t v = 0; v < m.positions.size(); ++v) {
        const glm::dvec3& p = m.positions[v];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            return makeError(file, "vertex " + std::to_string(v) + " has a non-finite coordinate");
    }
    size_t k = 0;
    for (size_t f = 0; f < m.faceSizes.size(); ++f) {
        int n = m.faceSizes[f];
        if (n < 3)
            return makeError(file, lineOf(f), faceName(f) + " has " + std::to_string(n) + " vertices (at least 3 needed)");
        if (k + n > m.faceVerts.size()) return makeError(file, "face vertex list is shorter than the face sizes say");
        for (int j = 0; j < n; ++j, ++k) {
            int32_t v = m.faceVerts[k];
            if (v < 0 || v >= m.numVertices())
                return makeError(file, lineOf(f), faceName(f) + " references vertex " + std::to_string(v) +
                                                      " out of range (" + std::to_string(m.numVertices()) + " vertices)");
        }
        if (m.scheme == Scheme::Loop && n != 3)
            return makeError(file, lineOf(f), faceName(f) + " has " + std::to_string(n) +
                                                  " vertices; the Loop scheme needs an all-triangle mesh");
    }
    if (k != m.faceVerts.size()) return makeError(file, "face vertex list is longer than the face sizes say");
    if (!m.faceUVs.empty()) {
        if (m.faceUVs.size() != m.faceVerts.size())
            return makeError(file, "face-varying UV index count differs from face vertex count");
        for (size_t i = 0; i < m.faceUVs.size(); ++i)
            if (m.faceUVs[i] < 0 || m.faceUVs[i] >= static_cast<int32_t>(m.uvs.size()))
                return makeError(file, "UV index " + std::to_string(m.faceUVs[i]) + " out of range");
        for (const glm::dvec2& uv : m.uvs)
            if (!std::isfinite(uv.x) || !std::isfinite(uv.y))
                return makeError(file, "texture coordinate is not finite");
    }
    for (const Crease& c : m.creases) {
        if (c.v0 < 0 || c.v1 < 0 || c.v0 >= m.numVertices() || c.v1 >= m.numVertices())
            return makeError(file, "crease references a vertex out of range");
        if (!(c.sharpness >= 0) || !std::isfinite(c.sharpness))
            return makeError(file, "crease sharpness is negative or not finite");
    }
    for (const Corner& c : m.corners) {
        if (c.v < 0 || c.v >= m.numVertices()) return makeError(file, "corner references a vertex out of range");
        if (!(c.sharpness >= 0) || !std::isfinite(c.sharpness))
            return makeError(file, "corner sharpness is negative or not finite");
    }
    for (int32_t h : m.holes)
        if (h < 0 || h >= m.numFaces()) return makeError(file, "hole references face " + std::to_string(h) + " out of range");
    return okStatus();
}

namespace {

// Records what OpenMesh's readers parse, verbatim: no halfedge structure, so
// nothing is refused for being non-manifold (the topology stage decides).
class VerbatimImporter final : public OpenMesh::IO::BaseImporter {
public:
    using VH = OpenMesh::VertexHandle;
    using FH = OpenMesh::FaceHandle;
    using HH = OpenMesh::HalfedgeHandle;

    ControlMesh& m;
    std::vector<glm::dvec2> vertexUV;
    bool haveVertexUV = false;
    bool haveFaceUV = false;
    std::vector<std::vector<glm::dvec2>> faceUV;

    explicit VerbatimImporter(ControlMesh& mesh) : m(mesh) {}

    VH add_vertex(const OpenMesh::Vec3f& p) override { return add_vertex(OpenMesh::Vec3d(p[0], p[1], p[2])); }
    VH add_vertex(const OpenMesh::Vec3d& p) override {
        m.positions.push_back({p[0], p[1], p[2]});
        vertexUV.push_back({0, 0});
        return VH(static_cast<int>(m.positions.size()) - 1);
    }
    VH add_vertex() override { return add_vertex(OpenMesh::Vec3d(0, 0, 0)); }
    HH add_edge(VH, VH) override { return HH(); }
    FH add_face(const VHandles& idx) override {
        m.faceSizes.push_back(static_cast<int32_t>(idx.size()));
        for (VH v : idx) m.faceVerts.push_back(v.idx());
        faceUV.emplace_back();
        return FH(static_cast<int>(m.faceSizes.size()) - 1);
    }
    FH add_face(HH) override { return FH(); }
    void add_face_texcoords(FH f, VH, const std::vector<OpenMesh::Vec2f>& tc) override {
        if (!f.is_valid() || f.idx() >= static_cast<int>(faceUV.size())) return;
        haveFaceUV = true;
        auto& dst = faceUV[f.idx()];
        dst.clear();
        for (const auto& t : tc) dst.push_back({t[0], t[1]});
    }
    void add_face_texcoords(FH f, VH v, const std::vector<OpenMesh::Vec3f>& tc) override {
        std::vector<OpenMesh::Vec2f> t2;
        for (const auto& t : tc) t2.push_back({t[0], t[1]});
        add_face_texcoords(f, v, t2);
    }
    void set_face_texindex(FH, int) override {}
    void set_point(VH v, const OpenMesh::Vec3f& p) override {
        if (v.is_valid() && v.idx() < m.numVertices()) m.positions[v.idx()] = {p[0], p[1], p[2]};
    }
    void set_halfedge(VH, HH) override {}
    void set_normal(VH, const OpenMesh::Vec3f&) override {}
    void set_normal(VH, const OpenMesh::Vec3d&) override {}
    void set_color(VH, const OpenMesh::Vec3uc&) override {}
    void set_color(VH, const OpenMesh::Vec4uc&) override {}
    void set_color(VH, const OpenMesh::Vec3f&) override {}
    void set_color(VH, const OpenMesh::Vec4f&) override {}
    void set_texcoord(VH v, const OpenMesh::Vec2f& t) override {
        if (v.is_valid() && v.idx() < static_cast<int>(vertexUV.size())) {
            vertexUV[v.idx()] = {t[0], t[1]};
            haveVertexUV = true;
        }
    }
    void set_texcoord(VH v, const OpenMesh::Vec3f& t) override { set_texcoord(v, OpenMesh::Vec2f(t[0], t[1])); }
    void set_status(VH, const OpenMesh::Attributes::StatusInfo&) override {}
    void set_next(HH, HH) override {}
    void set_face(HH, FH) override {}
    void request_face_texcoords2D() override {}
    void set_texcoord(HH, const OpenMesh::Vec2f&) override {}
    void set_texcoord(HH, const OpenMesh::Vec3f&) override {}
    void set_status(HH, const OpenMesh::Attributes::StatusInfo&) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec3uc&) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec4uc&) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec3f&) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec4f&) override {}
    void set_status(OpenMesh::EdgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
    void set_normal(FH, const OpenMesh::Vec3f&) override {}
    void set_normal(FH, const OpenMesh::Vec3d&) override {}
    void set_color(FH, const OpenMesh::Vec3uc&) override {}
    void set_color(FH, const OpenMesh::Vec4uc&) override {}
    void set_color(FH, const OpenMesh::Vec3f&) override {}
    void set_color(FH, const OpenMesh::Vec4f&) override {}
    void set_status(FH, const OpenMesh::Attributes::StatusInfo&) override {}
    void add_texture_information(int, std::string) override {}
    size_t n_vertices() const override { return m.positions.size(); }
    size_t n_faces() const override { return m.faceSizes.size(); }
    size_t n_edges() const override { return 0; }
};

std::string lowerExt(const std::string& path) {
    std::string e = std::filesystem::path(path).extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
    return e;
}

// What a PLY/OFF header declares, so that a reader which stops early (or,
// as OpenMesh's ASCII readers do at end of file, repeats the last record) is
// caught instead of giving a wrong mesh. count = -1 where unknown.
struct Declared {
    long long vertices = -1, faces = -1;
    bool ascii = false;
    long long dataLines = 0;  // non-empty lines after the header (ASCII only)
};

Declared declaredCounts(const std::string& path, const std::string& ext) {
    Declared d;
    std::ifstream in(path, std::ios::binary);
    std::string line;
    bool inData = false;
    if (ext == ".ply") {
        while (std::getline(in, line)) {
            if (inData) {
                if (line.find_first_not_of(" \t\r") != std::string::npos) ++d.dataLines;
                continue;
            }
            std::istringstream ls(line);
            std::string a, b;
            long long n;
            ls >> a;
            if (a == "format" && (ls >> b)) d.ascii = b == "ascii";
            if (a == "element" && (ls >> b >> n)) {
                if (b == "vertex") d.vertices = n;
                if (b == "face") d.faces = n;
            }
            if (a == "end_header") {
                if (!d.ascii) break;
                inData = true;
            }
        }
        return d;
    }
    // OFF: optional "OFF"/"COFF"/"NOFF"... keyword, comments, "nv nf ne", data.
    d.ascii = true;
    while (std::getline(in, line)) {
        if (size_t h = line.find('#'); h != std::string::npos) line.resize(h);
        if (inData) {
            if (line.find_first_not_of(" \t\r") != std::string::npos) ++d.dataLines;
            continue;
        }
        std::istringstream ls(line);
        std::string first;
        if (!(ls >> first)) continue;
        if (first.find("OFF") != std::string::npos) {
            if (first.size() > 3 && first.find("BINARY") != std::string::npos) { d.ascii = false; return d; }
            long long nv, nf;
            if (ls >> nv >> nf) { d.vertices = nv; d.faces = nf; inData = true; }
            continue;
        }
        std::istringstream ls2(line);
        long long nv, nf;
        if (ls2 >> nv >> nf) { d.vertices = nv; d.faces = nf; inData = true; continue; }
        return d;
    }
    return d;
}

}  // namespace

Result<LoadedMesh> readOpenMesh(const std::string& path, const MeshReadOptions& opts) {
    {
        std::ifstream probe(path, std::ios::binary);
        if (!probe) return makeError(path, "cannot open file (" + std::string(std::strerror(errno)) + ")");
    }
    LoadedMesh out;
    out.mesh.scheme = opts.scheme;
    out.mesh.sourcePath = path;
    out.mesh.boundary = BoundaryInterp::EdgeAndCorner;
    VerbatimImporter imp(out.mesh);
    OpenMesh::IO::Options ropt = OpenMesh::IO::Options::VertexTexCoord | OpenMesh::IO::Options::FaceTexCoord;
    // OpenMesh prints its complaints to std::cerr/omerr; our message is the one that counts.
    bool ok = OpenMesh::IO::IOManager().read(path, imp, ropt);
    if (!ok) return makeError(path, "OpenMesh could not parse the file as " + lowerExt(path).substr(1));
    Declared decl = declaredCounts(path, lowerExt(path));
    if (decl.faces >= 0 && decl.faces != out.mesh.numFaces())
        return makeError(path, "header declares " + std::to_string(decl.faces) + " faces but " +
                                   std::to_string(out.mesh.numFaces()) + " were read (truncated or malformed file)");
    if (decl.ascii && decl.vertices >= 0 && decl.faces >= 0 && decl.dataLines < decl.vertices + decl.faces)
        return makeError(path, "truncated: header declares " + std::to_string(decl.vertices) + " vertices and " +
                                   std::to_string(decl.faces) + " faces but the file has only " +
                                   std::to_string(decl.dataLines) + " data lines");
    if (imp.haveFaceUV) {
        for (size_t f = 0; f < imp.faceUV.size(); ++f)
            if (imp.faceUV[f].size() != static_cast<size_t>(out.mesh.faceSizes[f]))
                return makeError(path, "face " + std::to_string(f) + " has texture coordinates for only some corners");
        for (size_t f = 0; f < imp.faceUV.size(); ++f)
            for (const glm::dvec2& t : imp.faceUV[f]) {
                out.mesh.faceUVs.push_back(static_cast<int32_t>(out.mesh.uvs.size()));
                out.mesh.uvs.push_back(t);
            }
    } else if (imp.haveVertexUV) {
        out.mesh.uvs = imp.vertexUV;
        out.mesh.faceUVs = out.mesh.faceVerts;
    }
    if (out.mesh.faceSizes.empty())
        return makeError(path, out.mesh.positions.empty() ? "empty mesh (no vertices, no faces)" : "mesh has no faces");
    Status st = validate(out.mesh);
    if (!st) return st.error();
    return out;
}

Result<LoadedMesh> readMesh(const std::string& path, const MeshReadOptions& opts) {
    std::string ext = lowerExt(path);
    if (Status s = checkInputFile(path); !s) return s.error();
    if (ext == ".obj") return readObj(path, opts);
    if (ext == ".ply" || ext == ".off") return readOpenMesh(path, opts);
    return makeError(path, "unknown mesh format '" + ext + "' (expected .obj, .ply or .off)");
}

}  // namespace subdisp
