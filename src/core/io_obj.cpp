// OBJ reader: v, vt, f (v, v/vt, v/vt/vn, v//vn, negative indices, n-gons),
// OpenSubdiv tag lines, and tolerated-but-ignored statements.
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/io_mesh.h"
#include "core/parse_number.h"

namespace subdisp {
namespace {

struct Cursor {
    std::string_view s;
    size_t i = 0;
    void skipSpace() {
        while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) ++i;
    }
    bool atEnd() {
        skipSpace();
        return i >= s.size();
    }
    std::string_view token() {
        skipSpace();
        size_t b = i;
        while (i < s.size() && s[i] != ' ' && s[i] != '\t' && s[i] != '\r') ++i;
        return s.substr(b, i - b);
    }
};

// Sharpness as Sdc stores it: a float, where 10 and above mean infinitely
// sharp. Clamped first, because a double beyond float's range (1e300) has no
// float value (the conversion is undefined, in practice inf, which validate()
// would reject).
float sharpnessValue(double s) { return static_cast<float>(std::min(s, 10.0)); }

std::string quoted(std::string_view t) { return "'" + std::string(t.substr(0, 40)) + "'"; }

class ObjParser {
public:
    ObjParser(const std::string& name, const MeshReadOptions& opts) : name_(name) {
        out_.mesh.scheme = opts.scheme;
        out_.mesh.sourcePath = name;
        out_.mesh.boundary = BoundaryInterp::EdgeAndCorner;
    }

    Result<LoadedMesh> parse(std::string_view text) {
        // A UTF-8 byte order mark (editors on Windows write one) is not part
        // of the first line: with it, "v" read as an unknown statement and
        // the first vertex was lost.
        size_t pos = text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
        int lineNo = 0;
        std::string joined;
        while (pos < text.size()) {
            size_t end = text.find('\n', pos);
            if (end == std::string_view::npos) end = text.size();
            std::string_view line = text.substr(pos, end - pos);
            pos = end + 1;
            ++lineNo;
            int firstLine = lineNo;
            // Backslash continuation joins the next physical line.
            auto continues = [](std::string_view l) {
                while (!l.empty() && (l.back() == '\r' || l.back() == ' ')) l.remove_suffix(1);
                return !l.empty() && l.back() == '\\';
            };
            if (continues(line)) {
                joined.clear();
                while (continues(line)) {
                    std::string_view l = line;
                    while (!l.empty() && (l.back() == '\r' || l.back() == ' ')) l.remove_suffix(1);
                    l.remove_suffix(1);
                    joined.append(l).push_back(' ');
                    if (pos >= text.size()) { line = {}; break; }
                    end = text.find('\n', pos);
                    if (end == std::string_view::npos) end = text.size();
                    line = text.substr(pos, end - pos);
                    pos = end + 1;
                    ++lineNo;
                }
                joined.append(line);
                line = joined;
            }
            if (!parseLine(line, firstLine)) return std::move(*error_);
        }
        if (!finish()) return std::move(*error_);
        return std::move(out_);
    }

private:
    bool fail(int line, const std::string& what) {
        error_ = makeError(name_, line, what);
        return false;
    }
    void warn(int line, const std::string& what) {
        out_.warnings.push_back(makeError(name_, line, what).message);
    }

    bool parseLine(std::string_view line, int lineNo) {
        if (size_t h = line.find('#'); h != std::string_view::npos) line = line.substr(0, h);
        Cursor c{line};
        std::string_view kw = c.token();
        if (kw.empty()) return true;
        if (kw == "v") return parseVertex(c, lineNo);
        if (kw == "vt") return parseTexCoord(c, lineNo);
        if (kw == "f" || kw == "fo") return parseFace(c, lineNo);
        if (kw == "t") return parseTag(c, lineNo);
        if (kw == "vn") {
            ++normals_;  // the values are not used; faces' normal indices are range-checked
            return true;
        }
        if (kw == "vp" || kw == "o" || kw == "g" || kw == "s" || kw == "usemtl" ||
            kw == "mtllib" || kw == "l" || kw == "p" || kw == "mg" || kw == "cstype" ||
            kw == "deg" || kw == "bmat" || kw == "step" || kw == "curv" || kw == "curv2" ||
            kw == "surf" || kw == "parm" || kw == "trim" || kw == "hole" || kw == "scrv" ||
            kw == "sp" || kw == "end" || kw == "con" || kw == "lod" || kw == "usemap" ||
            kw == "maplib" || kw == "shadow_obj" || kw == "trace_obj" || kw == "ctech" ||
            kw == "stech" || kw == "bevel" || kw == "c_interp" || kw == "d_interp")
            return true;
        if (unknownWarned_ < 5) {
            warn(lineNo, "unknown statement " + quoted(kw) + " ignored");
            ++unknownWarned_;
        }
        return true;
    }

    bool parseVertex(Cursor& c, int lineNo) {
        double x[3];
        for (int k = 0; k < 3; ++k) {
            std::string_view t = c.token();
            if (t.empty()) return fail(lineNo, "vertex needs 3 coordinates");
            if (!parseDouble(t, x[k])) return fail(lineNo, "unparsable number " + quoted(t));
            if (!std::isfinite(x[k])) return fail(lineNo, "vertex coordinate is not finite (" + std::string(t) + ")");
            if (std::abs(x[k]) > kMaxCoordinate) return fail(lineNo, "vertex coordinate " + std::string(t) + " is beyond +-1e30");
        }
        // Optional w or r g b colour: parsed for syntax only.
        while (!c.atEnd()) {
            std::string_view t = c.token();
            double d;
            if (!parseDouble(t, d)) return fail(lineNo, "unparsable number " + quoted(t));
        }
        out_.mesh.positions.push_back({x[0], x[1], x[2]});
        vertexLines_.push_back(lineNo);
        return true;
    }

    bool parseTexCoord(Cursor& c, int lineNo) {
        double x[2] = {0, 0};
        int n = 0;
        while (!c.atEnd()) {
            std::string_view t = c.token();
            double d;
            if (!parseDouble(t, d)) return fail(lineNo, "unparsable number " + quoted(t));
            if (!std::isfinite(d)) return fail(lineNo, "texture coordinate is not finite (" + std::string(t) + ")");
            if (std::abs(d) > kMaxTexCoord) return fail(lineNo, "texture coordinate " + std::string(t) + " is beyond +-1e12");
            if (n < 2) x[n] = d;
            ++n;
        }
        if (n < 1) return fail(lineNo, "vt needs at least 1 coordinate");
        out_.mesh.uvs.push_back({x[0], x[1]});
        return true;
    }

    // Resolves a 1-based (or negative, relative) OBJ index against `count`
    // elements defined so far. Positive indices may point forward; they are
    // range-checked in finish().
    bool resolve(std::string_view t, size_t count, int lineNo, const char* what, int32_t& out) {
        long long v;
        if (!parseInt(t, v)) return fail(lineNo, std::string("unparsable ") + what + " index " + quoted(t));
        if (v == 0) return fail(lineNo, std::string(what) + " index 0 is invalid (OBJ indices start at 1)");
        if (v < 0) {
            long long r = static_cast<long long>(count) + v;
            if (r < 0)
                return fail(lineNo, std::string("relative ") + what + " index " + std::to_string(v) +
                                        " points before the first " + what + " (only " +
                                        std::to_string(count) + " defined)");
            out = static_cast<int32_t>(r);
            return true;
        }
        if (v > INT32_MAX) return fail(lineNo, std::string(what) + " index " + std::string(t) + " is too large");
        out = static_cast<int32_t>(v - 1);
        return true;
    }

    bool parseFace(Cursor& c, int lineNo) {
        ControlMesh& m = out_.mesh;
        size_t start = m.faceVerts.size();
        int n = 0;
        int withUV = 0;
        while (!c.atEnd()) {
            std::string_view t = c.token();
            size_t s1 = t.find('/');
            std::string_view tv = t.substr(0, s1);
            int32_t vi, ti = -1;
            if (!resolve(tv, m.positions.size(), lineNo, "vertex", vi)) return false;
            if (s1 != std::string_view::npos) {
                std::string_view rest = t.substr(s1 + 1);
                size_t s2 = rest.find('/');
                std::string_view tt = rest.substr(0, s2);
                if (!tt.empty()) {
                    if (!resolve(tt, m.uvs.size(), lineNo, "texture coordinate", ti)) return false;
                    ++withUV;
                }
                if (s2 != std::string_view::npos) {
                    // Normals are not used (subdisp computes the limit
                    // surface's), but an index to no "vn" line is a broken
                    // file, as for vertices and texture coordinates.
                    std::string_view tn = rest.substr(s2 + 1);
                    int32_t ni;
                    if (!tn.empty()) {
                        if (!resolve(tn, normals_, lineNo, "normal", ni)) return false;
                        if (ni >= maxNormalRef_) {
                            maxNormalRef_ = ni + 1;
                            maxNormalLine_ = lineNo;
                        }
                    }
                }
            }
            m.faceVerts.push_back(vi);
            faceUVTmp_.push_back(ti);
            ++n;
        }
        if (n < 3) {
            m.faceVerts.resize(start);
            faceUVTmp_.resize(start);
            return fail(lineNo, "face has " + std::to_string(n) + " vertices (at least 3 needed)");
        }
        if (withUV != 0 && withUV != n)
            return fail(lineNo, "face gives texture coordinates for only some of its vertices");
        if (firstFaceHasUV_ < 0) firstFaceHasUV_ = withUV ? 1 : 0;
        else if ((withUV != 0) != (firstFaceHasUV_ == 1))
            return fail(lineNo, withUV ? "face has texture coordinates but earlier faces have none"
                                       : "face has no texture coordinates but earlier faces have them");
        m.faceSizes.push_back(n);
        m.faceLines.push_back(lineNo);
        return true;
    }

    bool parseTag(Cursor& c, int lineNo) {
        std::string_view name = c.token();
        std::string_view counts = c.token();
        long long ni = 0, nf = 0, ns = 0;
        {
            size_t a = counts.find('/');
            size_t b = a == std::string_view::npos ? a : counts.find('/', a + 1);
            if (a == std::string_view::npos || b == std::string_view::npos ||
                !parseInt(counts.substr(0, a), ni) || !parseInt(counts.substr(a + 1, b - a - 1), nf) ||
                !parseInt(counts.substr(b + 1), ns) || ni < 0 || nf < 0 || ns < 0)
                return fail(lineNo, "tag " + quoted(name) + " needs argument counts like 2/1/0, got " + quoted(counts));
        }
        // An empty token is the end of the line: the counts promised more.
        auto tooFew = [&] { return fail(lineNo, "tag " + quoted(name) + " has fewer arguments than its counts say"); };
        std::vector<long long> ints;
        std::vector<double> floats;
        std::vector<std::string_view> strings;
        for (long long k = 0; k < ni; ++k) {
            std::string_view t = c.token();
            long long v;
            if (t.empty()) return tooFew();
            if (!parseInt(t, v)) return fail(lineNo, "tag " + quoted(name) + ": unparsable integer " + quoted(t));
            ints.push_back(v);
        }
        for (long long k = 0; k < nf; ++k) {
            std::string_view t = c.token();
            double v;
            if (t.empty()) return tooFew();
            if (!parseDouble(t, v)) return fail(lineNo, "tag " + quoted(name) + ": unparsable number " + quoted(t));
            if (!std::isfinite(v)) return fail(lineNo, "tag " + quoted(name) + ": value is not finite");
            floats.push_back(v);
        }
        for (long long k = 0; k < ns; ++k) {
            std::string_view t = c.token();
            if (t.empty()) return tooFew();
            strings.push_back(t);
        }
        if (!c.atEnd()) return fail(lineNo, "tag " + quoted(name) + " has more arguments than its counts say");

        ControlMesh& m = out_.mesh;
        auto vertexIndex = [&](long long v, int32_t& out) {
            if (v < 0 || v > INT32_MAX) return fail(lineNo, "tag " + quoted(name) + ": vertex index " + std::to_string(v) + " is invalid");
            out = static_cast<int32_t>(v);
            tagVertexRefs_.push_back({out, lineNo});
            return true;
        };
        if (name == "crease") {
            if (ni < 2 || (nf != 1 && nf != ni - 1))
                return fail(lineNo, "crease tag needs >= 2 vertices and 1 sharpness (or one per edge)");
            for (long long k = 0; k + 1 < ni; ++k) {
                Crease cr;
                if (!vertexIndex(ints[k], cr.v0) || !vertexIndex(ints[k + 1], cr.v1)) return false;
                double s = floats[nf == 1 ? 0 : k];
                if (s < 0) return fail(lineNo, "crease sharpness is negative");
                cr.sharpness = sharpnessValue(s);
                m.creases.push_back(cr);
                creaseLines_.push_back(lineNo);
            }
        } else if (name == "corner") {
            if (ni < 1 || (nf != 1 && nf != ni))
                return fail(lineNo, "corner tag needs >= 1 vertex and 1 sharpness (or one per vertex)");
            for (long long k = 0; k < ni; ++k) {
                Corner co;
                if (!vertexIndex(ints[k], co.v)) return false;
                double s = floats[nf == 1 ? 0 : k];
                if (s < 0) return fail(lineNo, "corner sharpness is negative");
                co.sharpness = sharpnessValue(s);
                m.corners.push_back(co);
            }
        } else if (name == "hole") {
            for (long long f : ints) {
                if (f < 0 || f > INT32_MAX) return fail(lineNo, "hole tag: face index " + std::to_string(f) + " is invalid");
                m.holes.push_back(static_cast<int32_t>(f));
                holeLines_.push_back(lineNo);
            }
        } else if (name == "interpolateboundary") {
            // OpenSubdiv shape convention: 0 none, 1 edge-and-corner, 2 edge-only.
            if (ni != 1 || ints[0] < 0 || ints[0] > 2)
                return fail(lineNo, "interpolateboundary tag needs one integer 0, 1 or 2");
            m.boundary = ints[0] == 0 ? BoundaryInterp::None
                         : ints[0] == 1 ? BoundaryInterp::EdgeAndCorner : BoundaryInterp::EdgeOnly;
        } else if (name == "facevaryinginterpolateboundary" || name == "fvarlinearinterpolation") {
            if (ni != 1 || ints[0] < 0 || ints[0] > 5)
                return fail(lineNo, std::string(name) + " tag needs one integer 0..5");
            m.fvarInterp = static_cast<FVarInterp>(ints[0]);
        } else if (name == "smoothtriangles") {
            m.smoothTriangles = true;
        } else {
            warn(lineNo, "unknown tag " + quoted(name) + " ignored");
        }
        return true;
    }

    bool finish() {
        ControlMesh& m = out_.mesh;
        // Forward references are legal in OBJ; check ranges now.
        size_t k = 0;
        for (size_t f = 0; f < m.faceSizes.size(); ++f) {
            for (int j = 0; j < m.faceSizes[f]; ++j, ++k) {
                if (m.faceVerts[k] >= m.numVertices())
                    return fail(m.faceLines[f], "vertex index " + std::to_string(m.faceVerts[k] + 1) +
                                                    " out of range (" + std::to_string(m.numVertices()) + " vertices)");
                if (faceUVTmp_[k] >= static_cast<int32_t>(m.uvs.size()))
                    return fail(m.faceLines[f], "texture coordinate index " + std::to_string(faceUVTmp_[k] + 1) +
                                                    " out of range (" + std::to_string(m.uvs.size()) + " defined)");
            }
        }
        if (maxNormalRef_ > static_cast<int64_t>(normals_))
            return fail(maxNormalLine_, "normal index " + std::to_string(maxNormalRef_) + " out of range (" +
                                            std::to_string(normals_) + " defined)");
        for (auto [v, line] : tagVertexRefs_)
            if (v >= m.numVertices())
                return fail(line, "tag vertex index " + std::to_string(v) + " out of range (0-based, " +
                                      std::to_string(m.numVertices()) + " vertices)");
        for (size_t h = 0; h < m.holes.size(); ++h)
            if (m.holes[h] >= m.numFaces())
                return fail(holeLines_[h], "hole face index " + std::to_string(m.holes[h]) + " out of range (" +
                                               std::to_string(m.numFaces()) + " faces)");
        for (size_t c = 0; c < m.creases.size(); ++c)
            if (m.creases[c].v0 == m.creases[c].v1)
                return fail(creaseLines_[c], "crease edge from a vertex to itself");
        if (m.faceSizes.empty())
            return fail(0, m.positions.empty() ? "empty mesh (no vertices, no faces)" : "mesh has no faces");
        if (firstFaceHasUV_ == 1) m.faceUVs = std::move(faceUVTmp_);
        else m.uvs.clear();
        Status st = validate(m);
        if (!st) {
            error_ = st.error();
            return false;
        }
        return true;
    }

    std::string name_;
    LoadedMesh out_;
    std::optional<Error> error_;
    std::vector<int32_t> faceUVTmp_;
    std::vector<int> vertexLines_;
    std::vector<std::pair<int32_t, int>> tagVertexRefs_;
    std::vector<int> holeLines_, creaseLines_;
    int firstFaceHasUV_ = -1;
    size_t normals_ = 0;                        // "vn" lines
    int64_t maxNormalRef_ = 0;                  // the largest normal index a face gives (1-based)
    int maxNormalLine_ = 0;                     // ... on this line
    int unknownWarned_ = 0;
};

}  // namespace

Result<LoadedMesh> parseObj(std::string_view text, const std::string& name, const MeshReadOptions& opts) {
    ObjParser p(name, opts);
    return p.parse(text);
}

Result<LoadedMesh> readObj(const std::string& path, const MeshReadOptions& opts) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return makeError(path, "cannot open file (" + std::string(std::strerror(errno)) + ")");
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) return makeError(path, "read error");
    std::string text = std::move(ss).str();
    if (text.find('\0') != std::string::npos)
        return makeError(path, "file contains NUL bytes: not a text OBJ file");
    return parseObj(text, path, opts);
}

}  // namespace subdisp
