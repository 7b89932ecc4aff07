#include "core/io_mesh.h"
#include "core/input_file.h"
#include "core/parse_number.h"

#include <algorithm>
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

std::string lowerExt(const std::string& path) {
    std::string e = std::filesystem::path(path).extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
    return e;
}

// OpenMesh's PLY and OFF readers trust the header (a count of 1e9 reserves
// gigabytes), stop silently at a face line with extra or missing indices,
// take "abc" for 0, repeat the last record at the end of a short file, and
// hang on some malformed headers (fuzz_mesh). So:
//   OFF (ASCII) is read here, record by record (readOffFile); binary OFF is
//     not supported;
//   PLY is checked before OpenMesh reads it (checkPly): a strict header
//     (printable lines, one format line, one vertex element then at most
//     one face element); ASCII: every data line parses -- a vertex line as
//     finite numbers, a face line as its count then that many indices in
//     [0, vertices) -- and the file has exactly the declared records;
//     binary: the declared records fit in the file (at their smallest);
//     for a vertex element of scalars then a face element of the index
//     list (then scalars), every face's count and indices are read: a count
//     is not negative and its indices fit in the file, an index is in
//     [0, vertices), and the file ends with the last face (OpenMesh takes
//     a count of -1 or 2e9 at its word and allocates gigabytes).
// The first problem, with its line, is the error.
struct PlyElement {
    std::string name;
    long long count = 0;
    int scalars = 0, scalarBytes = 0;  // scalar properties, their bytes
    bool faceList = false;             // a list property (face indices)
    int otherLists = 0;                // list properties besides the face indices
    int listCountBytes = 0, listIndexBytes = 0;
    std::string listCountType, listIndexType;
};

int plyTypeBytes(const std::string& t) {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
    if (t == "double" || t == "float64") return 8;
    return 0;
}

std::vector<std::string> tokens(const std::string& line) {
    std::vector<std::string> t;
    std::istringstream ls(line);
    for (std::string w; ls >> w;) t.push_back(w);
    return t;
}

// Checks the data lines [vertices, then faces] of an ASCII file; `line` is
// the line number of the first data line minus one, `vertexTokens` the exact
// token count of a vertex line (-1: at least 3), `exactFace` whether a face
// line holds its indices only. With `mesh`, the records are also stored
// there (positions: a vertex line's first three values; with `texcoords`, its
// last two are the vertex's UV; faces with their line numbers).
Status checkAsciiRecords(std::istream& in, const std::string& path, int line, long long nv, long long nf,
                         int vertexTokens, bool exactFace, const char* commentChars, ControlMesh* mesh = nullptr,
                         bool texcoords = false) {
    std::string s;
    long long vertices = 0, faces = 0;
    while (std::getline(in, s)) {
        ++line;
        if (size_t h = s.find_first_of(commentChars); h != std::string::npos) s.resize(h);
        std::vector<std::string> t = tokens(s);
        if (t.empty()) continue;
        if (vertices < nv) {
            if (vertexTokens >= 0 ? static_cast<int>(t.size()) != vertexTokens : t.size() < 3)
                return makeError(path, line, "vertex line has " + std::to_string(t.size()) + " values, expected " +
                                                 (vertexTokens >= 0 ? std::to_string(vertexTokens) : "3 or more"));
            if (texcoords && t.size() < 5) return makeError(path, line, "vertex line needs x y z ... s t");
            double x[3], st[2] = {0, 0};
            for (size_t k = 0; k < t.size(); ++k) {
                double d;
                if (!parseDouble(t[k], d)) return makeError(path, line, "unparsable number '" + t[k].substr(0, 40) + "'");
                if (!std::isfinite(d)) return makeError(path, line, "vertex value " + t[k].substr(0, 40) + " is not finite");
                if (k < 3) x[k] = d;
                if (texcoords && k + 2 >= t.size()) st[k + 2 - t.size()] = d;
            }
            if (mesh) {
                mesh->positions.push_back({x[0], x[1], x[2]});
                if (texcoords) mesh->uvs.push_back({st[0], st[1]});
            }
            ++vertices;
        } else if (faces < nf) {
            long long n;
            if (!parseInt(t[0], n) || n < 0)
                return makeError(path, line, "face vertex count '" + t[0].substr(0, 40) + "' is not a count");
            if (static_cast<long long>(t.size()) - 1 < n)
                return makeError(path, line, "face declares " + std::to_string(n) + " vertices but lists " +
                                                 std::to_string(t.size() - 1));
            if (exactFace && static_cast<long long>(t.size()) - 1 > n)
                return makeError(path, line, "face declares " + std::to_string(n) + " vertices but the line has " +
                                                 std::to_string(t.size() - 1 - n) + " more values");
            for (long long k = 1; k <= n; ++k) {
                long long v;
                if (!parseInt(t[k], v)) return makeError(path, line, "vertex index '" + t[k].substr(0, 40) + "' is not an integer");
                if (v < 0 || v >= nv)
                    return makeError(path, line, "vertex index " + std::to_string(v) + " out of range (" +
                                                     std::to_string(nv) + " vertices)");
                if (mesh) mesh->faceVerts.push_back(static_cast<int32_t>(v));
            }
            if (mesh) {
                mesh->faceSizes.push_back(static_cast<int32_t>(n));
                mesh->faceLines.push_back(line);
            }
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

bool plyIntegerType(const std::string& t, bool& isSigned) {
    isSigned = t == "char" || t == "int8" || t == "short" || t == "int16" || t == "int" || t == "int32";
    return isSigned || t == "uchar" || t == "uint8" || t == "ushort" || t == "uint16" || t == "uint" || t == "uint32";
}

// The binary face records (see above); `in` is at the first data byte.
Status checkBinaryFaces(std::istream& in, const std::string& path, uint64_t fileSize, bool bigEndian,
                        const PlyElement& vert, const PlyElement& face) {
    bool countSigned = false, indexSigned = false;
    const bool countInteger = plyIntegerType(face.listCountType, countSigned);
    if (!countInteger || !plyIntegerType(face.listIndexType, indexSigned))
        return makeError(path, "the face list's count and index types must be integer types (not '" +
                                   (countInteger ? face.listIndexType : face.listCountType).substr(0, 40) + "')");
    const std::streamoff start = in.tellg();
    if (start < 0) return makeError(path, "cannot find the data after the PLY header");
    uint64_t pos = static_cast<uint64_t>(start) + static_cast<uint64_t>(vert.count) * vert.scalarBytes;
    if (pos > fileSize) return makeError(path, "truncated: the " + std::to_string(vert.count) + " vertices do not fit in the file");
    in.seekg(static_cast<std::streamoff>(pos));
    // Buffered reads: a face is a few bytes.
    std::vector<unsigned char> buf(size_t(1) << 16);
    size_t have = 0, at = 0;
    auto take = [&](int bytes, bool isSigned, long long& out) {
        if (at + bytes > have) {
            std::copy(buf.begin() + at, buf.begin() + have, buf.begin());
            have -= at;
            at = 0;
            in.read(reinterpret_cast<char*>(buf.data() + have), static_cast<std::streamsize>(buf.size() - have));
            have += static_cast<size_t>(in.gcount());
            if (at + bytes > have) return false;
        }
        uint64_t v = 0;
        for (int k = 0; k < bytes; ++k) {
            const uint64_t byte = buf[at + (bigEndian ? k : bytes - 1 - k)];
            v = (v << 8) | byte;
        }
        at += bytes;
        if (isSigned && bytes < 8 && (v >> (8 * bytes - 1)) & 1) v |= ~uint64_t(0) << (8 * bytes);
        out = static_cast<long long>(v);
        return true;
    };
    for (long long f = 0; f < face.count; ++f) {
        long long n = 0, idx = 0, unused = 0;
        if (!take(face.listCountBytes, countSigned, n))
            return makeError(path, "truncated: face " + std::to_string(f) + " of " + std::to_string(face.count) + " is missing");
        if (n < 0) return makeError(path, "face " + std::to_string(f) + " declares " + std::to_string(n) + " vertices");
        const uint64_t bytes = static_cast<uint64_t>(n) * face.listIndexBytes + face.scalarBytes;
        if (bytes > fileSize)
            return makeError(path, "face " + std::to_string(f) + " declares " + std::to_string(n) +
                                       " vertices, more than the file's " + std::to_string(fileSize) + " bytes can hold");
        for (long long k = 0; k < n; ++k) {
            if (!take(face.listIndexBytes, indexSigned, idx))
                return makeError(path, "truncated: face " + std::to_string(f) + " lists fewer than its " + std::to_string(n) +
                                           " vertices");
            if (idx < 0 || idx >= vert.count)
                return makeError(path, "face " + std::to_string(f) + ": vertex index " + std::to_string(idx) +
                                           " out of range (" + std::to_string(vert.count) + " vertices)");
        }
        for (int k = 0; k < face.scalarBytes; ++k)
            if (!take(1, false, unused)) return makeError(path, "truncated: face " + std::to_string(f) + " is cut short");
    }
    if (at < have || in.peek() != std::char_traits<char>::eof())
        return makeError(path, "data after the " + std::to_string(vert.count) + " vertices and " +
                                   std::to_string(face.count) + " faces the header declares");
    return okStatus();
}

Status checkPly(const std::string& path, uint64_t fileSize, long long& nv, long long& nf) {
    std::ifstream in(path, std::ios::binary);
    std::string s;
    int line = 0;
    if (!std::getline(in, s) || (s != "ply" && s != "ply\r")) return makeError(path, 1, "not a PLY file (no 'ply' line)");
    ++line;
    std::string format;
    std::vector<PlyElement> els;
    bool ended = false;
    while (std::getline(in, s)) {
        ++line;
        // Header lines are printable text (OpenMesh's header parser never
        // returned on one with a NUL byte; found by fuzz_mesh).
        for (unsigned char c : s)
            if ((c < 0x20 && c != '\t' && c != '\r') || c > 0x7e)
                return makeError(path, line, "PLY header line holds a byte that is not printable text");
        std::vector<std::string> t = tokens(s);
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
            if (t.size() == 5 && t[1] == "list") {
                const int cb = plyTypeBytes(t[2]), ib = plyTypeBytes(t[3]);
                if (!cb || !ib) return makeError(path, line, "unknown property type '" + (cb ? t[3] : t[2]).substr(0, 40) + "'");
                if (e.name == "face" && !e.faceList && e.scalars == 0) {
                    e.faceList = true;
                    e.listCountBytes = cb;
                    e.listIndexBytes = ib;
                    e.listCountType = t[2];
                    e.listIndexType = t[3];
                } else {
                    ++e.otherLists;  // the record's size is then unknown
                }
            } else if (t.size() == 3) {
                const int b = plyTypeBytes(t[1]);
                if (!b) return makeError(path, line, "unknown property type '" + t[1] + "'");
                e.scalars += 1;
                e.scalarBytes += b;
            } else {
                return makeError(path, line, "bad property line (expected 'property TYPE NAME' or 'property list TYPE TYPE NAME')");
            }
        } else if (t[0] == "end_header") {
            ended = true;
            break;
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
    if (vert->otherLists) return makeError(path, "a list property on the vertex element is not supported");
    if (format == "ascii") {
        // Each record's properties are at least a token and a separator (2
        // bytes; a record without properties its line's end): an element
        // whose count the file cannot hold is an error, not a loop over
        // records that are not there (fuzz_mesh: an unknown element of
        // 2,030,971,788 records in a 345-byte file kept OpenMesh's reader
        // busy for 27 s under ASan).
        for (const PlyElement& e : els) {
            const int props = e.scalars + (e.faceList ? 1 : 0) + e.otherLists;
            if (static_cast<double>(e.count) * (props ? 2 * props : 1) - 1 > static_cast<double>(fileSize))
                return makeError(path, "header declares " + std::to_string(e.count) + " '" + e.name.substr(0, 40) +
                                           "' records, more than the file's " + std::to_string(fileSize) +
                                           " bytes can hold");
        }
        // Only vertex then face elements are checked record by record.
        if (els.size() > 2 || els[0].name != "vertex" || vert->otherLists || (face && (!face->faceList || face->otherLists)))
            return okStatus();
        return checkAsciiRecords(in, path, line, vert->count, face ? face->count : 0, vert->scalars,
                                 face && face->scalars == 0 && !face->otherLists, "");
    }
    // Binary: the smallest record of each element (a face of 3 indices),
    // times its count, must fit in the file.
    double need = 0;
    for (const PlyElement& e : els)
        need += static_cast<double>(e.count) * ((e.otherLists ? 1 : e.scalarBytes) +
                                                (e.faceList ? e.listCountBytes + 3 * e.listIndexBytes : 0));
    if (need > static_cast<double>(fileSize))
        return makeError(path, "header declares " + std::to_string(vert->count) + " vertices and " +
                                   std::to_string(face ? face->count : 0) + " faces, more than the file's " +
                                   std::to_string(fileSize) + " bytes can hold");
    if (els.size() == 2 && els[0].name == "vertex" && face && face->faceList && !face->otherLists)
        return checkBinaryFaces(in, path, fileSize, format == "binary_big_endian", *vert, *face);
    return okStatus();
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
        return checkAsciiRecords(in, path, line, nv, nf, -1, false, "#", &mesh, texcoords);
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
    if (lowerExt(path) == ".off") {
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
    std::string ext = lowerExt(path);
    if (Status s = checkInputFile(path); !s) return s.error();
    if (ext == ".obj") return readObj(path, opts);
    if (ext == ".ply" || ext == ".off") return readOpenMesh(path, opts);
    return makeError(path, "unknown mesh format '" + ext + "' (expected .obj, .ply or .off)");
}

}  // namespace subdisp
