// Per-triangle values for the debug views (RenderSettings::debug = Rates),
// computed on the CPU from a tessellation.
#pragma once

#include <vector>

#include "core/lod.h"
#include "core/subdivision.h"
#include "core/tessellate.h"

namespace subdisp {

struct TriangleValues {
    std::vector<float> values;  // one per triangle of the mesh
    float min = 0, max = 1;     // range for the colour ramp
};

// log2 of the tessellation rate of each triangle's face: the largest of the
// face's edge and inner rates when `rates` belongs to `sd` (sizes match),
// else estimated from the triangle count (a quad at rate R has 2 R^2
// triangles, so R = sqrt(n / 2)). Range [0, log2(maxRate)].
TriangleValues rateValues(const Subdivision& sd, const TessRates& rates, const TessMesh& mesh, int maxRate);

}  // namespace subdisp
