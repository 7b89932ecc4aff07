#include "core/io_write.h"

#include <atomic>
#include <bit>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <unistd.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/io_mesh.h"
#include "core/no_init.h"

namespace subdisp {

namespace {

// Writes straight into `target` (which the messages call `path`).
Status writeDirect(const std::string& path, const std::string& target, const char* data, size_t size) {
    std::ofstream out(target, std::ios::binary);
    if (!out) return makeError(path, "cannot create file (" + std::string(std::strerror(errno)) + ")");
    out.write(data, static_cast<std::streamsize>(size));
    out.close();
    if (!out) return makeError(path, "write failed (disk full?)");
    return okStatus();
}

}  // namespace

Status writeFile(const std::string& path, const char* data, size_t size) {
    // Into a temporary file beside the destination, renamed over it once
    // complete: a write that fails (a full disk) leaves neither a truncated
    // file nor the loss of an older complete one. Through a symbolic link
    // to its target; special files (/dev/stdout, a FIFO, /dev/full), and
    // directories where no file can be created beside the destination, are
    // written directly.
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path target = path;
    if (fs::is_symlink(fs::symlink_status(target, ec))) target = fs::weakly_canonical(target, ec);
    if (ec) return writeDirect(path, path, data, size);
    const fs::file_status st = fs::status(target, ec);
    if (fs::exists(st) && !fs::is_regular_file(st)) return writeDirect(path, target.string(), data, size);
    static std::atomic<unsigned> serial{0};
    fs::path tmp = target;
    tmp += ".partial-" + std::to_string(::getpid()) + "-" + std::to_string(serial++);
    {
        std::ofstream out(tmp, std::ios::binary);
        if (!out) return writeDirect(path, target.string(), data, size);  // (e.g. a directory without write permission)
        out.write(data, static_cast<std::streamsize>(size));
        out.close();
        if (!out) {
            fs::remove(tmp, ec);
            return makeError(path, "write failed (disk full?)");
        }
    }
    if (fs::exists(st)) fs::permissions(tmp, st.permissions(), ec);  // (the older file's, not the umask's)
    ec.clear();
    fs::rename(tmp, target, ec);
    if (ec) {
        std::error_code ignored;
        fs::remove(tmp, ignored);
        return makeError(path, "cannot replace the file (" + ec.message() + ")");
    }
    return okStatus();
}

namespace {

// Stores v at p (little-endian host, x86-64 and aarch64) and returns p past it.
template <class T>
char* putAt(char* p, T v) {
    std::memcpy(p, &v, sizeof(T));
    return p + sizeof(T);
}

}  // namespace

Status writePly(const TessMesh& m, const std::string& path, const Subdivision* sd) {
    static_assert(std::endian::native == std::endian::little, "PLY writer assumes a little-endian host");
    std::string header;
    header += "ply\nformat binary_little_endian 1.0\ncomment subdisp tessellation\n";
    header += "element vertex " + std::to_string(m.numVertices()) + "\n";
    header += "property double x\nproperty double y\nproperty double z\n";
    header += "property float nx\nproperty float ny\nproperty float nz\n";
    header += "property float s\nproperty float t\n";
    header += "property int base_face\nproperty double pu\nproperty double pv\n";
    // The welded position id: vertices that a UV seam duplicates share it
    // (and their x y z bits), so a reader can weld the mesh by it.
    header += "property int pos_id\n";
    header += "element face " + std::to_string(m.numTriangles()) + "\n";
    header += "property list uchar int vertex_indices\nend_header\n";
    // Fixed-size records, so every vertex and triangle has its place in the
    // buffer and both loops run in parallel (the writer was a serial append
    // per field: 0.2 s of a 1.9 M-vertex tessellation's 0.45 s of writing).
    constexpr size_t kVertex = 3 * 8 + 3 * 4 + 2 * 4 + 4 + 2 * 8 + 4, kFace = 1 + 3 * 4;
    const size_t nv = m.numVertices(), nt = m.numTriangles();
    NoInitVector<char> buf(header.size() + nv * kVertex + nt * kFace);
    std::memcpy(buf.data(), header.data(), header.size());
    char* const vertices = buf.data() + header.size();
    char* const faces = vertices + nv * kVertex;
    const bool toBase = sd && sd->patchLevel() > 0;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, nv, 8192), [&](const tbb::blocked_range<size_t>& r) {
        char* p = vertices + r.begin() * kVertex;
        for (size_t i = r.begin(); i != r.end(); ++i) {
            int32_t f = m.face[i];
            glm::dvec2 uv(m.param[i]);
            if (toBase) {
                uv = sd->toBaseParam(f, uv);
                f = sd->baseFaceOf(f);
            }
            p = putAt(p, m.P[i].x), p = putAt(p, m.P[i].y), p = putAt(p, m.P[i].z);
            p = putAt(p, m.N[i].x), p = putAt(p, m.N[i].y), p = putAt(p, m.N[i].z);
            p = putAt(p, m.UV[i].x), p = putAt(p, m.UV[i].y);
            p = putAt(p, f);
            p = putAt(p, uv.x), p = putAt(p, uv.y);
            p = putAt(p, m.posId[i]);
        }
    });
    tbb::parallel_for(tbb::blocked_range<size_t>(0, nt, 16384), [&](const tbb::blocked_range<size_t>& r) {
        char* p = faces + r.begin() * kFace;
        for (size_t t = r.begin(); t != r.end(); ++t) {
            p = putAt(p, static_cast<uint8_t>(3));
            for (int k = 0; k < 3; ++k) p = putAt(p, static_cast<int32_t>(m.indices[3 * t + k]));
        }
    });
    return writeFile(path, buf.data(), buf.size());
}

Status writeObj(const TessMesh& m, const std::string& path) {
    std::string buf;
    buf.reserve(m.numVertices() * 80 + m.numTriangles() * 40);
    buf += "# subdisp tessellation: " + std::to_string(m.numPositions) + " positions, " +
           std::to_string(m.numVertices()) + " vertices, " + std::to_string(m.numTriangles()) + " triangles\n";
    std::vector<int32_t> firstOfPos(m.numPositions, -1);
    for (size_t i = 0; i < m.numVertices(); ++i)
        if (firstOfPos[m.posId[i]] < 0) firstOfPos[m.posId[i]] = static_cast<int32_t>(i);
    char line[160];
    for (int32_t p = 0; p < m.numPositions; ++p) {
        int32_t i = firstOfPos[p];
        glm::dvec3 P = i >= 0 ? m.P[i] : glm::dvec3(0);
        std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", P.x, P.y, P.z);
        buf += line;
    }
    for (size_t i = 0; i < m.numVertices(); ++i) {
        std::snprintf(line, sizeof line, "vt %.9g %.9g\n", m.UV[i].x, m.UV[i].y);
        buf += line;
    }
    for (size_t i = 0; i < m.numVertices(); ++i) {
        std::snprintf(line, sizeof line, "vn %.7g %.7g %.7g\n", m.N[i].x, m.N[i].y, m.N[i].z);
        buf += line;
    }
    for (size_t t = 0; t < m.numTriangles(); ++t) {
        uint32_t a = m.indices[3 * t], b = m.indices[3 * t + 1], c = m.indices[3 * t + 2];
        std::snprintf(line, sizeof line, "f %d/%u/%u %d/%u/%u %d/%u/%u\n", m.posId[a] + 1, a + 1, a + 1,
                      m.posId[b] + 1, b + 1, b + 1, m.posId[c] + 1, c + 1, c + 1);
        buf += line;
    }
    return writeFile(path, buf);
}

Status checkMeshFormat(const std::string& path) {
    const std::string ext = lowerExtension(path);
    if (ext == ".ply" || ext == ".obj") return okStatus();
    return makeError(path, "unknown output format '" + ext + "' (expected .ply or .obj)");
}

Status writeMesh(const TessMesh& m, const std::string& path, const Subdivision* sd) {
    if (Status s = checkMeshFormat(path); !s) return s;
    if (lowerExtension(path) == ".ply") return writePly(m, path, sd);
    return writeObj(m, path);
}

}  // namespace subdisp
