#include "core/io_mesh.h"
#include "core/input_file.h"
#include "core/parse_number.h"

#include <algorithm>
#include <iterator>
#include <limits>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <unordered_map>

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/IO/reader/OFFReader.hh>
#include <OpenMesh/Core/IO/reader/PLYReader.hh>
#include <OpenMesh/Core/System/omstream.hh>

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
        // Finite but huge (1e308): the surface's derivatives, their cross
        // products and squared lengths would overflow to Inf and NaN.
        if (std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}) > kMaxCoordinate)
            return makeError(file, "vertex " + std::to_string(v) + " (0-based) has a coordinate beyond +-1e30");
    }
    if (!m.positions.empty()) {
        const double diag = bounds(m).diagonal();
        if (!(diag >= kMinExtent))
            return makeError(file, "the mesh is " + formatNumber(diag) + " across (its bounding box's diagonal), below the " +
                                       formatNumber(kMinExtent) + " subdisp evaluates and draws (scale it up)");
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
            else if (std::max(std::abs(uv.x), std::abs(uv.y)) > kMaxTexCoord)
                return makeError(file, "a texture coordinate is beyond +-1e12 (after any UV transform of the scene)");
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

// OpenMesh's PLY and OFF readers trust the header (a count of 1e9 reserves
// gigabytes), stop silently at a face line with extra or missing indices,
// take "abc" for 0, repeat the last record at the end of a short file, and
// hang on some malformed headers (fuzz_mesh). So:
//   OFF (ASCII) is read here, record by record (readOffFile); binary OFF is
//     not supported;
//   PLY is checked before OpenMesh reads it (checkPly): a strict header
//     (printable lines, one format line, one vertex element before the one
//     face element, any other elements anywhere; the face element's index
//     list named vertex_indices or vertex_index); then every record of
//     every element, in the header's order, each property in turn: ASCII,
//     one record a line, each value parses and fits its type, a vertex's
//     values are finite, the line holds exactly its values; binary, the
//     index list's count is of an integer type, not negative, and its
//     indices fit in the file; both, a face's indices are in [0, vertices),
//     and the file ends with the last record; what OpenMesh would misread
//     (other lists among them) is refused first (layout(), in checkPly)
//     (OpenMesh takes "abc" for 0, a count of -1 or 2e9 at its word and
//     allocates gigabytes, and stops silently at a short face).
// The first problem, with its line, is the error.
struct PlyProperty {
    std::string name;
    bool list = false;
    std::string countType, type;  // type: the scalar's, or the list items'
    int countBytes = 0, bytes = 0;
};
struct PlyElement {
    std::string name;
    long long count = 0;
    std::vector<PlyProperty> props;
    int indexList = -1;  // the face element's vertex_indices
    int lists() const {
        int n = 0;
        for (const PlyProperty& p : props) n += p.list;
        return n;
    }
    int scalarBytes() const {
        int n = 0;
        for (const PlyProperty& p : props) n += p.list ? 0 : p.bytes;
        return n;
    }
    // The smallest binary record: its scalars, each list's count (a face's
    // index list with 3 indices).
    int smallestBytes() const {
        int n = 0;
        for (size_t k = 0; k < props.size(); ++k)
            n += props[k].list ? props[k].countBytes + (static_cast<int>(k) == indexList ? 3 * props[k].bytes : 0)
                               : props[k].bytes;
        return n;
    }
};

int plyTypeBytes(const std::string& t) {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
    if (t == "double" || t == "float64") return 8;
    return 0;
}

bool plyIntegerType(const std::string& t, bool& isSigned) {
    isSigned = t == "char" || t == "int8" || t == "short" || t == "int16" || t == "int" || t == "int32";
    return isSigned || t == "uchar" || t == "uint8" || t == "ushort" || t == "uint16" || t == "uint" || t == "uint32";
}

std::vector<std::string> tokens(const std::string& line) {
    std::vector<std::string> t;
    std::istringstream ls(line);
    for (std::string w; ls >> w;) t.push_back(w);
    return t;
}

// Checks the data lines [vertices, then faces] of an ASCII OFF file; `line`
// is the line number of the first data line minus one. The records are
// also stored in `mesh` (positions: a vertex line's first three values;
// with `texcoords`, its last two are the vertex's UV; faces with their line
// numbers).
Status checkOffRecords(std::istream& in, const std::string& path, int line, long long nv, long long nf,
                       ControlMesh& mesh, bool texcoords) {
    std::string s;
    long long vertices = 0, faces = 0;
    while (std::getline(in, s)) {
        ++line;
        if (size_t h = s.find('#'); h != std::string::npos) s.resize(h);
        std::vector<std::string> t = tokens(s);
        if (t.empty()) continue;
        if (vertices < nv) {
            if (t.size() < 3)
                return makeError(path, line, "vertex line has " + std::to_string(t.size()) + " values, expected 3 or more");
            if (texcoords && t.size() < 5) return makeError(path, line, "vertex line needs x y z ... s t");
            double x[3], st[2] = {0, 0};
            for (size_t k = 0; k < t.size(); ++k) {
                double d;
                if (!parseDouble(t[k], d)) return makeError(path, line, "unparsable number '" + t[k].substr(0, 40) + "'");
                if (!std::isfinite(d)) return makeError(path, line, "vertex value " + t[k].substr(0, 40) + " is not finite");
                if (k < 3) x[k] = d;
                if (texcoords && k + 2 >= t.size()) st[k + 2 - t.size()] = d;
            }
            mesh.positions.push_back({x[0], x[1], x[2]});
            if (texcoords) mesh.uvs.push_back({st[0], st[1]});
            ++vertices;
        } else if (faces < nf) {
            long long n;
            if (!parseInt(t[0], n) || n < 0)
                return makeError(path, line, "face vertex count '" + t[0].substr(0, 40) + "' is not a count");
            if (static_cast<long long>(t.size()) - 1 < n)
                return makeError(path, line, "face declares " + std::to_string(n) + " vertices but lists " +
                                                 std::to_string(t.size() - 1));
            for (long long k = 1; k <= n; ++k) {
                long long v;
                if (!parseInt(t[k], v)) return makeError(path, line, "vertex index '" + t[k].substr(0, 40) + "' is not an integer");
                if (v < 0 || v >= nv)
                    return makeError(path, line, "vertex index " + std::to_string(v) + " out of range (" +
                                                     std::to_string(nv) + " vertices)");
                mesh.faceVerts.push_back(static_cast<int32_t>(v));
            }
            mesh.faceSizes.push_back(static_cast<int32_t>(n));
            mesh.faceLines.push_back(line);
            ++faces;
        } else {
            return makeError(path, line, "data after the " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                                             " faces the header declares");
        }
    }
    if (vertices < nv || faces < nf)
        return makeError(path, "truncated: header declares " + std::to_string(nv) + " vertices and " +
                                   std::to_string(nf) + " faces but the file has " + std::to_string(vertices) +
                                   " and " + std::to_string(faces));
    return okStatus();
}

// The "data after" and "truncated" messages of both PLY formats.
std::string plyCounts(const std::vector<PlyElement>& els) {
    long long nv = 0, nf = 0;
    for (const PlyElement& e : els) {
        if (e.name == "vertex") nv = e.count;
        if (e.name == "face") nf = e.count;
    }
    return std::to_string(nv) + " vertices and " + std::to_string(nf) + " faces";
}

// One ASCII value of a property of type `type`: it parses, and fits the
// type (OpenMesh reads with >>, and an overflow fails its stream, so that
// every later value reads as nothing); a vertex's values are finite.
Status checkAsciiValue(const std::string& path, int line, const std::string& w, const std::string& type, bool vertex) {
    bool isSigned = false;
    if (plyIntegerType(type, isSigned)) {
        long long i;
        if (!parseInt(w, i)) return makeError(path, line, "unparsable number '" + w.substr(0, 40) + "'");
        const int bits = 8 * plyTypeBytes(type);
        const long long lo = isSigned ? -(1LL << (bits - 1)) : 0;
        const long long hi = isSigned ? (1LL << (bits - 1)) - 1 : (1LL << bits) - 1;
        if (i < lo || i > hi)
            return makeError(path, line, "value " + w.substr(0, 40) + " does not fit the property's type '" + type + "'");
        return okStatus();
    }
    double d;
    if (!parseDouble(w, d)) return makeError(path, line, "unparsable number '" + w.substr(0, 40) + "'");
    if (vertex && !std::isfinite(d)) return makeError(path, line, "vertex value " + w.substr(0, 40) + " is not finite");
    if ((type == "float" || type == "float32") && std::isfinite(d) && std::abs(d) > std::numeric_limits<float>::max())
        return makeError(path, line, "value " + w.substr(0, 40) + " does not fit the property's type '" + type + "'");
    return okStatus();
}

// Every ASCII record (see above); `line` is the header's last line.
Status checkAsciiPly(std::istream& in, const std::string& path, int line, const std::vector<PlyElement>& els,
                     long long nv) {
    std::string s;
    auto nextLine = [&](std::vector<std::string>& t) {
        while (std::getline(in, s)) {
            ++line;
            t = tokens(s);
            if (!t.empty()) return true;
        }
        return false;
    };
    std::vector<std::string> t;
    long long readV = 0, readF = 0;  // records read
    for (const PlyElement& e : els) {
        const bool isVertex = e.name == "vertex", isFace = e.name == "face";
        const std::string what = isVertex ? "vertex" : isFace ? "face" : "'" + e.name.substr(0, 40) + "'";
        for (long long r = 0; r < e.count; ++r) {
            if (!nextLine(t))
                return makeError(path, "truncated: header declares " + plyCounts(els) + " but the file has " +
                                           std::to_string(readV) + " and " + std::to_string(readF));
            if (isVertex && t.size() != e.props.size())
                return makeError(path, line, "vertex line has " + std::to_string(t.size()) + " values, expected " +
                                                 std::to_string(e.props.size()));
            size_t at = 0;
            for (size_t k = 0; k < e.props.size(); ++k) {
                const PlyProperty& p = e.props[k];
                if (!p.list) {
                    if (at >= t.size())
                        return makeError(path, line, what + " line has " + std::to_string(t.size()) +
                                                         " values, too few for its properties");
                    const std::string& w = t[at++];
                    if (Status st = checkAsciiValue(path, line, w, p.type, isVertex); !st) return st;
                    continue;
                }
                // The one list layout() lets through: the faces' indices.
                long long n;
                if (at >= t.size() || !parseInt(t[at], n) || n < 0)
                    return makeError(path, line, "face vertex count '" + (at < t.size() ? t[at].substr(0, 40) : "") +
                                                     "' is not a count");
                ++at;
                if (static_cast<long long>(t.size() - at) < n)
                    return makeError(path, line, "face declares " + std::to_string(n) + " vertices but lists " +
                                                     std::to_string(t.size() - at));
                for (long long j = 0; j < n; ++j) {
                    const std::string& w = t[at++];
                    long long v;
                    if (!parseInt(w, v)) return makeError(path, line, "vertex index '" + w.substr(0, 40) + "' is not an integer");
                    if (v < 0 || v >= nv)
                        return makeError(path, line, "vertex index " + std::to_string(v) + " out of range (" +
                                                         std::to_string(nv) + " vertices)");
                }
                if (k + 1 == e.props.size() && at < t.size())
                    return makeError(path, line, "face declares " + std::to_string(n) + " vertices but the line has " +
                                                     std::to_string(t.size() - at) + " more values");
            }
            if (at < t.size())
                return makeError(path, line, what + " line has " + std::to_string(t.size() - at) +
                                                 " more values than its properties");
            readV += isVertex;
            readF += isFace;
        }
    }
    if (nextLine(t)) return makeError(path, line, "data after the " + plyCounts(els) + " the header declares");
    return okStatus();
}

// Every binary record (see above); `in` is at the first data byte.
Status checkBinaryPly(std::istream& in, const std::string& path, uint64_t fileSize, bool bigEndian,
                      const std::vector<PlyElement>& els, long long nv) {
    // The one list layout() lets through: the faces' indices.
    const PlyProperty* indices = nullptr;
    for (const PlyElement& e : els)
        if (e.indexList >= 0) indices = &e.props[e.indexList];
    bool countSigned = false, itemSigned = false;
    if (indices && !plyIntegerType(indices->countType, countSigned))
        return makeError(path, "the count type of the list '" + indices->name.substr(0, 40) +
                                   "' must be an integer type (not '" + indices->countType.substr(0, 40) + "')");
    if (indices && !plyIntegerType(indices->type, itemSigned))
        return makeError(path, "the face list's index type must be an integer type (not '" +
                                   indices->type.substr(0, 40) + "')");
    std::vector<unsigned char> buf(size_t(1) << 16);  // buffered reads: a record is a few bytes
    size_t have = 0, at = 0;
    auto fill = [&](size_t bytes) {
        if (at + bytes <= have) return true;
        std::copy(buf.begin() + at, buf.begin() + have, buf.begin());
        have -= at;
        at = 0;
        in.read(reinterpret_cast<char*>(buf.data() + have), static_cast<std::streamsize>(buf.size() - have));
        have += static_cast<size_t>(in.gcount());
        return at + bytes <= have;
    };
    auto take = [&](int bytes, bool isSigned, long long& out) {
        if (!fill(bytes)) return false;
        uint64_t v = 0;
        for (int k = 0; k < bytes; ++k) v = (v << 8) | buf[at + (bigEndian ? k : bytes - 1 - k)];
        at += bytes;
        if (isSigned && bytes < 8 && (v >> (8 * bytes - 1)) & 1) v |= ~uint64_t(0) << (8 * bytes);
        out = static_cast<long long>(v);
        return true;
    };
    auto skip = [&](uint64_t bytes) {  // past bytes that need no check
        const uint64_t inBuf = std::min<uint64_t>(bytes, have - at);
        at += inBuf;
        bytes -= inBuf;
        if (!bytes) return true;
        const std::streamoff pos = in.tellg();
        if (pos < 0 || static_cast<uint64_t>(pos) + bytes > fileSize) return false;
        in.seekg(static_cast<std::streamoff>(pos + static_cast<std::streamoff>(bytes)));
        return static_cast<bool>(in);
    };
    for (const PlyElement& e : els) {
        const bool isFace = e.name == "face";
        const std::string what = e.name == "vertex" ? "vertex" : isFace ? "face" : "'" + e.name.substr(0, 40) + "' record";
        if (!e.lists()) {  // fixed-size records
            if (!skip(static_cast<uint64_t>(e.count) * e.scalarBytes()))
                return makeError(path, "truncated: the " + std::to_string(e.count) + " " +
                                           (e.name == "vertex" ? "vertices" : "'" + e.name.substr(0, 40) + "' records") +
                                           " do not fit in the file");
            continue;
        }
        for (long long r = 0; r < e.count; ++r) {
            const std::string rec = what + " " + std::to_string(r);
            for (size_t k = 0; k < e.props.size(); ++k) {
                const PlyProperty& p = e.props[k];
                if (!p.list) {
                    if (!skip(p.bytes)) return makeError(path, "truncated: " + rec + " is cut short");
                    continue;
                }
                long long n = 0;
                if (!take(p.countBytes, countSigned, n))
                    return makeError(path, "truncated: " + what + " " + std::to_string(r) + " of " +
                                               std::to_string(e.count) + " is missing");
                if (n < 0) return makeError(path, rec + " declares " + std::to_string(n) + " vertices");
                if (static_cast<uint64_t>(n) * p.bytes > fileSize)
                    return makeError(path, rec + " declares " + std::to_string(n) + " vertices, more than the file's " +
                                               std::to_string(fileSize) + " bytes can hold");
                for (long long j = 0; j < n; ++j) {
                    long long idx = 0;
                    if (!take(p.bytes, itemSigned, idx))
                        return makeError(path, "truncated: " + rec + " lists fewer than its " + std::to_string(n) + " vertices");
                    if (idx < 0 || idx >= nv)
                        return makeError(path, rec + ": vertex index " + std::to_string(idx) + " out of range (" +
                                                   std::to_string(nv) + " vertices)");
                }
            }
        }
    }
    if (at < have || in.peek() != std::char_traits<char>::eof())
        return makeError(path, "data after the " + plyCounts(els) + " the header declares");
    return okStatus();
}

// OpenMesh 9 reads a face list's count only in some types (binary: uchar,
// uint8, uint16 or int; ASCII: uchar, uint8 or int, as tried here; "could
// not parse" for the rest): a file that is otherwise well-formed is told
// which.
Status supportedFaceCount(const std::string& path, const PlyElement* face, std::initializer_list<const char*> types) {
    if (!face) return okStatus();
    const std::string& t = face->props[face->indexList].countType;
    std::string names;
    for (const char* ok : types) {
        if (t == ok) return okStatus();
        names += std::string(names.empty() ? "" : " or ") + ok;
    }
    return makeError(path, "the face list's count type '" + t.substr(0, 40) + "' is not supported here (use " + names + ")");
}

Status checkPly(const std::string& path, uint64_t fileSize, long long& nv, long long& nf) {
    std::ifstream in(path, std::ios::binary);
    std::string s;
    int line = 0;
    if (!std::getline(in, s) || (s != "ply" && s != "ply\r")) return makeError(path, 1, "not a PLY file (no 'ply' line)");
    ++line;
    std::string format;
    std::vector<PlyElement> els;
    bool ended = false, binaryDataMisplaced = false;
    while (std::getline(in, s)) {
        ++line;
        // Header lines are printable text (OpenMesh's header parser never
        // returned on one with a NUL byte; found by fuzz_mesh).
        for (unsigned char c : s)
            if ((c < 0x20 && c != '\t' && c != '\r') || c > 0x7e)
                return makeError(path, line, "PLY header line holds a byte that is not printable text");
        std::vector<std::string> t = tokens(s);
        if (!t.empty() && t[0] == "end_header") {
            ended = true;
            break;
        }
        // OpenMesh finds binary data by the end of the last property or
        // element line plus "\nend_header\n": anything else in between
        // shifts it.
        std::string bare = s;
        if (!bare.empty() && bare.back() == '\r') bare.pop_back();
        binaryDataMisplaced = t.empty() || t[0] == "comment" || t[0] == "obj_info" ||
                              (!bare.empty() && (bare.back() == ' ' || bare.back() == '\t'));
        if (t.empty()) continue;
        if (t[0] == "format") {
            if (!format.empty() || !els.empty()) return makeError(path, line, "the format line must come once, before the elements");
            if (t.size() != 3 || t[2] != "1.0" ||
                (t[1] != "ascii" && t[1] != "binary_little_endian" && t[1] != "binary_big_endian"))
                return makeError(path, line, "expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
            format = t[1];
        }
        else if (t[0] == "element") {
            long long n;
            if (t.size() != 3 || !parseInt(t[2], n) || n < 0)
                return makeError(path, line, "bad element line (expected 'element NAME COUNT', COUNT >= 0)");
            PlyElement e;
            e.name = t[1];
            e.count = n;
            els.push_back(std::move(e));
        } else if (t[0] == "property") {
            if (els.empty()) return makeError(path, line, "property before any element");
            PlyElement& e = els.back();
            PlyProperty p;
            if (t.size() == 5 && t[1] == "list") {
                p.list = true;
                p.countType = t[2];
                p.type = t[3];
                p.name = t[4];
                p.countBytes = plyTypeBytes(t[2]);
                p.bytes = plyTypeBytes(t[3]);
                if (!p.countBytes || !p.bytes)
                    return makeError(path, line, "unknown property type '" + (p.countBytes ? t[3] : t[2]).substr(0, 40) + "'");
                if (e.name == "face" && e.indexList < 0 && (p.name == "vertex_indices" || p.name == "vertex_index"))
                    e.indexList = static_cast<int>(e.props.size());
            } else if (t.size() == 3) {
                p.type = t[1];
                p.name = t[2];
                p.bytes = plyTypeBytes(t[1]);
                if (!p.bytes) return makeError(path, line, "unknown property type '" + t[1].substr(0, 40) + "'");
            } else {
                return makeError(path, line, "bad property line (expected 'property TYPE NAME' or 'property list TYPE TYPE NAME')");
            }
            e.props.push_back(std::move(p));
        } else if (t[0] != "comment" && t[0] != "obj_info") {
            return makeError(path, line, "unknown PLY header line '" + t[0].substr(0, 40) + "'");
        }
    }
    if (!ended) return makeError(path, "PLY header has no end_header");
    if (format.empty()) return makeError(path, "PLY header has no format line");
    const PlyElement* vert = nullptr;
    const PlyElement* face = nullptr;
    for (const PlyElement& e : els) {
        // One of each, vertices first (OpenMesh loops forever on a second
        // face element before the vertices; found by fuzz_mesh).
        if ((e.name == "vertex" && vert) || (e.name == "face" && face))
            return makeError(path, "PLY header declares a second '" + e.name + "' element");
        if (e.name == "face" && !vert) return makeError(path, "PLY header declares the faces before the vertices");
        if (e.name == "vertex") vert = &e;
        if (e.name == "face") face = &e;
    }
    if (!vert) return makeError(path, "PLY header declares no vertex element");
    nv = vert->count;
    nf = face ? face->count : 0;
    if (vert->lists()) return makeError(path, "a list property on the vertex element is not supported");
    if (face && face->indexList < 0)
        return makeError(path, "the face element has no 'vertex_indices' list");
    // OpenMesh skips a face's properties before its index list and then
    // misreads the record (a scalar first: its value taken as the count).
    if (face && face->indexList > 0)
        return makeError(path, "the face element's '" + face->props[0].name.substr(0, 40) +
                                   "' comes before its 'vertex_indices' list (not supported: put the list first)");
    // OpenMesh skips a list it does not read as one value (ASCII) or one
    // item (binary), not as its count and items, and then reads every later
    // record shifted (faces silently wrong); it reads x y z, normals and UVs
    // as floats only, and finds binary data only right after a property or
    // element line. Such layouts are refused rather than misread.
    // (after the size checks, which name a count the file cannot hold first)
    auto layout = [&]() -> Status {
        for (const PlyElement& e : els) {
            if (e.props.empty())
                return makeError(path, "the '" + e.name.substr(0, 40) + "' element has no properties");
            for (size_t k = 0; k < e.props.size(); ++k) {
                const PlyProperty& p = e.props[k];
                if (p.list && !(&e == face && static_cast<int>(k) == face->indexList))
                    return makeError(path, "the '" + e.name.substr(0, 40) + "' element's list '" + p.name.substr(0, 40) +
                                               "' is not supported (OpenMesh misreads the records after it; give UVs "
                                               "as the vertices' s t or u v, or use OBJ)");
                static const char* const floats[] = {"x", "y", "z", "nx", "ny", "nz", "s", "t", "u", "v"};
                if (&e == vert && !p.list && std::find(std::begin(floats), std::end(floats), p.name) != std::end(floats) &&
                    p.type != "float" && p.type != "float32" && p.type != "double" && p.type != "float64")
                    return makeError(path, "vertex property '" + p.name + "' has type '" + p.type.substr(0, 40) +
                                               "' (float or double needed)");
            }
        }
        if (format != "ascii" && binaryDataMisplaced)
            return makeError(path, "a binary PLY's 'end_header' must directly follow a property or element line "
                                   "(no comment, blank line or trailing space before it: OpenMesh would read the data "
                                   "shifted)");
        return okStatus();
    };
    if (format == "ascii") {
        // Each record's properties are at least a token and a separator (2
        // bytes; a record without properties its line's end): an element
        // whose count the file cannot hold is an error, not a loop over
        // records that are not there (fuzz_mesh: an unknown element of
        // 2,030,971,788 records in a 345-byte file kept OpenMesh's reader
        // busy for 27 s under ASan).
        for (const PlyElement& e : els) {
            const size_t props = e.props.size();
            if (static_cast<double>(e.count) * (props ? 2 * props : 1) - 1 > static_cast<double>(fileSize))
                return makeError(path, "header declares " + std::to_string(e.count) + " '" + e.name.substr(0, 40) +
                                           "' records, more than the file's " + std::to_string(fileSize) +
                                           " bytes can hold");
        }
        if (Status st = layout(); !st) return st;
        if (Status st = checkAsciiPly(in, path, line, els, nv); !st) return st;
        return supportedFaceCount(path, face, {"uchar", "uint8", "int"});
    }
    // Binary: the smallest record of each element (a face of 3 indices),
    // times its count, must fit in the file.
    double need = 0;
    for (const PlyElement& e : els) need += static_cast<double>(e.count) * e.smallestBytes();
    if (need > static_cast<double>(fileSize))
        return makeError(path, "header declares " + std::to_string(vert->count) + " vertices and " +
                                   std::to_string(face ? face->count : 0) + " faces, more than the file's " +
                                   std::to_string(fileSize) + " bytes can hold");
    if (Status st = layout(); !st) return st;
    if (Status st = checkBinaryPly(in, path, fileSize, format == "binary_big_endian", els, nv); !st) return st;
    return supportedFaceCount(path, face, {"uchar", "uint8", "uint16", "int"});
}

// ASCII OFF, read here in full (OpenMesh's reader takes no comments, no
// counts on the OFF line and no face colours in plain OFF, and misreads
// them silently): "[ST][C][N]OFF", "VERTICES FACES [EDGES]", vertex lines of
// x y z [normal] [colour] [s t], face lines of n i0 .. i(n-1) [colour].
Status readOffFile(const std::string& path, ControlMesh& mesh) {
    std::ifstream in(path, std::ios::binary);
    std::string s;
    int line = 0;
    bool texcoords = false;
    while (std::getline(in, s)) {
        ++line;
        if (size_t h = s.find('#'); h != std::string::npos) s.resize(h);
        std::vector<std::string> t = tokens(s);
        if (t.empty()) continue;
        size_t k = 0;
        if (t[0].find("OFF") != std::string::npos) {
            if (t.size() > 1 && t[1] == "BINARY")
                return makeError(path, line, "binary OFF is not supported (use ASCII OFF, PLY or OBJ)");
            if (t[0].find("4") != std::string::npos || t[0].find("n") == 0)
                return makeError(path, line, "'" + t[0] + "' (higher-dimensional OFF) is not supported");
            texcoords = t[0].rfind("ST", 0) == 0;
            k = 1;
            if (t.size() == 1) continue;  // the counts on a line of their own
        }
        long long nv, nf, ne = 0;
        if (t.size() - k < 2 || !parseInt(t[k], nv) || !parseInt(t[k + 1], nf) ||
            (t.size() - k > 2 && !parseInt(t[k + 2], ne)) || nv < 0 || nf < 0)
            return makeError(path, line, "expected the counts 'VERTICES FACES [EDGES]' (non-negative integers)");
        return checkOffRecords(in, path, line, nv, nf, mesh, texcoords);
    }
    return makeError(path, "empty OFF file");
}

// PLY through OpenMesh (its readers handle the properties, binary and
// ASCII), after checkPly; the UVs per face corner or per vertex.
Status readPly(const std::string& path, ControlMesh& mesh) {
    VerbatimImporter imp(mesh);
    OpenMesh::IO::Options ropt = OpenMesh::IO::Options::VertexTexCoord | OpenMesh::IO::Options::FaceTexCoord;
    std::error_code ec;
    const uint64_t fileSize = std::filesystem::file_size(path, ec);
    if (ec) return makeError(path, "cannot read file size");
    long long declaredVertices = -1, declaredFaces = -1;
    if (Status s = checkPly(path, fileSize, declaredVertices, declaredFaces); !s) return s.error();
    // OpenMesh prints its complaints on std::cerr and omerr: they are
    // caught, and the first one ends our message instead.
    std::ostringstream said;
    std::streambuf* cerrWas = std::cerr.rdbuf(said.rdbuf());
    omerr().disable();
    omlog().disable();
    bool ok = false;
    try {
        ok = OpenMesh::IO::IOManager().read(path, imp, ropt);
    } catch (...) {
        std::cerr.rdbuf(cerrWas);
        throw;
    }
    std::cerr.rdbuf(cerrWas);
    if (!ok) {
        std::string why = said.str();
        why = why.substr(0, why.find('\n'));
        return makeError(path, "OpenMesh could not parse the file as ply" +
                                   (why.empty() ? " (truncated or malformed data)" : ": " + why));
    }
    if (mesh.numVertices() != declaredVertices || mesh.numFaces() != declaredFaces)
        return makeError(path, "header declares " + std::to_string(declaredVertices) + " vertices and " +
                                   std::to_string(declaredFaces) + " faces but " +
                                   std::to_string(mesh.numVertices()) + " and " +
                                   std::to_string(mesh.numFaces()) + " were read (truncated or malformed file)");
    if (imp.haveFaceUV) {
        for (size_t f = 0; f < imp.faceUV.size(); ++f)
            if (imp.faceUV[f].size() != static_cast<size_t>(mesh.faceSizes[f]))
                return makeError(path, "face " + std::to_string(f) + " has texture coordinates for only some corners");
        for (size_t f = 0; f < imp.faceUV.size(); ++f)
            for (const glm::dvec2& t : imp.faceUV[f]) {
                mesh.faceUVs.push_back(static_cast<int32_t>(mesh.uvs.size()));
                mesh.uvs.push_back(t);
            }
    } else if (imp.haveVertexUV) {
        mesh.uvs = imp.vertexUV;
        mesh.faceUVs = mesh.faceVerts;
    }
    return okStatus();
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
    if (lowerExtension(path) == ".off") {
        if (Status st = readOffFile(path, out.mesh); !st) return st.error();
        if (!out.mesh.uvs.empty()) out.mesh.faceUVs = out.mesh.faceVerts;  // STOFF: per-vertex UVs
    } else if (Status st = readPly(path, out.mesh); !st) {
        return st.error();
    }
    if (out.mesh.faceSizes.empty())
        return makeError(path, out.mesh.positions.empty() ? "empty mesh (no vertices, no faces)" : "mesh has no faces");
    Status st = validate(out.mesh);
    if (!st) return st.error();
    return out;
}

Result<LoadedMesh> readMesh(const std::string& path, const MeshReadOptions& opts) {
    std::string ext = lowerExtension(path);
    if (Status s = checkInputFile(path); !s) return s.error();
    if (ext == ".obj") return readObj(path, opts);
    if (ext == ".ply" || ext == ".off") return readOpenMesh(path, opts);
    return makeError(path, "unknown mesh format '" + ext + "' (expected .obj, .ply or .off)");
}

}  // namespace subdisp
