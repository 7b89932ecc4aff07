#include "core/io_write.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

namespace subdisp {
namespace {

template <class T>
void put(std::string& buf, T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));  // little-endian host (x86-64, aarch64)
    buf.append(b, sizeof(T));
}

Status writeFile(const std::string& path, const std::string& data) {
    std::ofstream out(path, std::ios::binary);
    if (!out) return makeError(path, "cannot create file (" + std::string(std::strerror(errno)) + ")");
    out.write(data.data(), static_cast<std::streamsize>(data.size()));
    out.close();
    if (!out) return makeError(path, "write failed (disk full?)");
    return okStatus();
}

}  // namespace

Status writePly(const TessMesh& m, const std::string& path, const Subdivision* sd) {
    static_assert(std::endian::native == std::endian::little, "PLY writer assumes a little-endian host");
    std::string buf;
    buf.reserve(256 + m.numVertices() * 60 + m.numTriangles() * 13);
    buf += "ply\nformat binary_little_endian 1.0\ncomment subdisp tessellation\n";
    buf += "element vertex " + std::to_string(m.numVertices()) + "\n";
    buf += "property double x\nproperty double y\nproperty double z\n";
    buf += "property float nx\nproperty float ny\nproperty float nz\n";
    buf += "property float s\nproperty float t\n";
    buf += "property int base_face\nproperty double pu\nproperty double pv\n";
    buf += "element face " + std::to_string(m.numTriangles()) + "\n";
    buf += "property list uchar int vertex_indices\nend_header\n";
    for (size_t i = 0; i < m.numVertices(); ++i) {
        put(buf, m.P[i].x); put(buf, m.P[i].y); put(buf, m.P[i].z);
        put(buf, m.N[i].x); put(buf, m.N[i].y); put(buf, m.N[i].z);
        put(buf, m.UV[i].x); put(buf, m.UV[i].y);
        int32_t f = m.face[i];
        glm::dvec2 uv(m.param[i]);
        if (sd && sd->patchLevel() > 0) {
            uv = sd->toBaseParam(f, uv);
            f = sd->baseFaceOf(f);
        }
        put(buf, f);
        put(buf, uv.x); put(buf, uv.y);
    }
    for (size_t t = 0; t < m.numTriangles(); ++t) {
        put(buf, static_cast<uint8_t>(3));
        for (int k = 0; k < 3; ++k) put(buf, static_cast<int32_t>(m.indices[3 * t + k]));
    }
    return writeFile(path, buf);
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

Status writeMesh(const TessMesh& m, const std::string& path, const Subdivision* sd) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".ply") return writePly(m, path, sd);
    if (ext == ".obj") return writeObj(m, path);
    return makeError(path, "unknown output format '" + ext + "' (expected .ply or .obj)");
}

}  // namespace subdisp
