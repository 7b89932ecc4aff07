// Small helpers shared by the core tests.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <span>
#include <unordered_map>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "core/io_mesh.h"
#include "core/primvar.h"
#include "core/subdivision.h"

namespace subdisp::test {

// A double 3-vector as Far's PrimvarRefiner and Limit want it (Clear,
// AddWithWeight), for refining and limiting positions and UVs in tests.
using V3 = Primvar<3>;

inline ControlMesh loadMesh(const std::string& path, Scheme scheme = Scheme::Catmark) {
    MeshReadOptions o;
    o.scheme = scheme;
    auto r = readMesh(path, o);
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
    return r.ok() ? r.value().mesh : ControlMesh{};
}

inline std::unique_ptr<Subdivision> makeSubdivision(const ControlMesh& m) {
    auto r = Subdivision::create(m);
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
    return r.ok() ? std::move(r.value()) : nullptr;
}

// Nearest-point lookup in a point set by hashing into a grid of cell `cell`.
class PointGrid {
public:
    PointGrid(std::span<const glm::dvec3> pts, double cell) : pts_(pts), cell_(cell) {
        for (size_t i = 0; i < pts.size(); ++i) grid_[key(cellOf(pts[i]))].push_back(static_cast<int>(i));
    }
    // Distance to the nearest point within one cell (infinity if none).
    double nearest(const glm::dvec3& p, int* index = nullptr) const {
        glm::ivec3 c = cellOf(p);
        double best = std::numeric_limits<double>::infinity();
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    auto it = grid_.find(key(c + glm::ivec3(dx, dy, dz)));
                    if (it == grid_.end()) continue;
                    for (int i : it->second) {
                        double d = glm::length(pts_[i] - p);
                        if (d < best) {
                            best = d;
                            if (index) *index = i;
                        }
                    }
                }
        return best;
    }

private:
    glm::ivec3 cellOf(const glm::dvec3& p) const { return glm::ivec3(glm::floor(p / cell_)); }
    static uint64_t key(glm::ivec3 c) {
        return (static_cast<uint64_t>(c.x & 0x1FFFFF) << 42) | (static_cast<uint64_t>(c.y & 0x1FFFFF) << 21) |
               static_cast<uint64_t>(c.z & 0x1FFFFF);
    }
    std::span<const glm::dvec3> pts_;
    double cell_;
    std::unordered_map<uint64_t, std::vector<int>> grid_;
};

}  // namespace subdisp::test
