// Object-space distance between two triangle meshes, Metro-style: points
// sampled on one surface (every vertex plus area-weighted random points with
// a fixed seed), distance to the closest point of the other surface, found
// with Embree's BVH point queries. Single precision inside Embree, with the
// coordinates re-centred first, so meshes far from the origin keep digits.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

namespace subdisp {

class ClosestPointQuery {
public:
    // `center` is subtracted from every point (use the scene's bbox centre).
    ClosestPointQuery(std::span<const glm::dvec3> points, std::span<const uint32_t> indices, glm::dvec3 center);
    ~ClosestPointQuery();
    ClosestPointQuery(const ClosestPointQuery&) = delete;
    ClosestPointQuery& operator=(const ClosestPointQuery&) = delete;
    bool valid() const;
    // Distance from q to the surface (infinity for an empty mesh). Thread-safe.
    double distance(const glm::dvec3& q) const;

    struct Impl;  // Embree device/scene and the float copy of the mesh

private:
    std::unique_ptr<Impl> impl_;
};

struct DistanceStats {
    double max = 0, mean = 0, rms = 0;
    int64_t samples = 0;
};

// Distances from samples on mesh A to mesh B. `keep` (may be empty) filters
// sample points by position and unit normal of A there (the triangle's for
// random samples, the area-weighted average of the incident triangles' at
// vertices), e.g. "in view and facing the camera".
DistanceStats sampleDistance(std::span<const glm::dvec3> aP, std::span<const uint32_t> aIdx,
                             const ClosestPointQuery& b, int64_t randomSamples, uint64_t seed,
                             const std::function<bool(const glm::dvec3& p, const glm::dvec3& n)>& keep = {});

}  // namespace subdisp
