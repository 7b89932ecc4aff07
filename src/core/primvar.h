// Values of N doubles in the form OpenSubdiv's primvar interfaces want
// (Far::PrimvarRefinerReal, PatchTable::ComputeLocalPointValues, Limit):
// Clear and AddWithWeight. And the level-by-level interpolation through a
// refiner that every user of them repeats.
#pragma once

#include <glm/vec3.hpp>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyRefiner.h>

namespace subdisp {

template <int N>
struct Primvar {
    double v[N] = {};
    void Clear(void* = nullptr) {
        for (double& x : v) x = 0;
    }
    void AddWithWeight(const Primvar& s, double w) {
        for (int k = 0; k < N; ++k) v[k] += w * s.v[k];
    }
    glm::dvec3 xyz() const
        requires(N == 3)
    {
        return {v[0], v[1], v[2]};
    }
};

// `values` holds the vertices of every level of R (GetNumVerticesTotal()),
// level 0 filled in; fills the refined levels. Returns the first vertex of
// the last level.
template <class T>
T* interpolateLevels(const OpenSubdiv::Far::TopologyRefiner& R, T* values) {
    OpenSubdiv::Far::PrimvarRefinerReal<double> pr(R);
    for (int l = 1; l <= R.GetMaxLevel(); ++l) {
        T* dst = values + R.GetLevel(l - 1).GetNumVertices();
        pr.Interpolate(l, values, dst);
        values = dst;
    }
    return values;
}

// The same for the face-varying values of `channel`
// (GetNumFVarValuesTotal(channel) of them).
template <class T>
T* interpolateFaceVaryingLevels(const OpenSubdiv::Far::TopologyRefiner& R, T* values, int channel = 0) {
    OpenSubdiv::Far::PrimvarRefinerReal<double> pr(R);
    for (int l = 1; l <= R.GetMaxLevel(); ++l) {
        T* dst = values + R.GetLevel(l - 1).GetNumFVarValues(channel);
        pr.InterpolateFaceVarying(l, values, dst, channel);
        values = dst;
    }
    return values;
}

}  // namespace subdisp
