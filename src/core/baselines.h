// What subdisp is compared against in the benchmarks.
//
// * Edge-length dicing, as production renderers do it (Blender Cycles'
//   adaptive subdivision, Arnold's screen-space edge length): every control
//   edge gets rate = ceil(projected length of the UNDISPLACED limit edge /
//   dicing rate in pixels); inner rates are inferred by Bfr from the edge
//   rates; nothing is culled; displacement is ignored by the rule.
// * OpenSubdiv's classic path: Far::TopologyRefiner uniform refinement to
//   level L, PrimvarRefiner::Limit (positions + tangents) and
//   LimitFaceVarying (UVs) at the level-L vertices, displaced along the limit
//   normal, each refined quad split into two triangles.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/camera.h"
#include "core/displace.h"
#include "core/subdivision.h"
#include "core/tessellate.h"

namespace subdisp {

TessRates edgeLengthRates(const Subdivision& sd, const Camera& cam, double dicingPx, int maxRate);

struct FarUniformMesh {
    std::vector<glm::dvec3> P;   // displaced limit positions of the level-L vertices
    std::vector<uint32_t> indices;
    // For measurement: base face and base-face (u,v) of each triangle corner.
    std::vector<int32_t> triFace;
    std::vector<glm::dvec2> cornerParam;  // 3 per triangle
    std::vector<uint8_t> triSeam;         // triangle touches a UV seam with a height jump
    double milliseconds = 0;              // refine + interpolate + limit + displace
};

// `level` >= 1. Uses the refined cage of `base` (Subdivision::refined) only
// for the triangle-to-parameter map; the points come from Far.
FarUniformMesh farUniform(const Subdivision& base, const Subdivision& refinedCage, const Displacement& disp,
                          int level);

}  // namespace subdisp
