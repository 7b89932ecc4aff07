#include "core/gpu_vertex.h"

#include <utility>
#include <vector>

#include <glm/common.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>

#include "core/threads.h"

namespace subdisp {

PackedVertices packVertices(const TessMesh& m, int threads) {
    PackedVertices out;
    const size_t nv = m.numVertices();
    if (nv == 0) return out;
    std::vector<glm::vec2> estimated;
    const glm::vec2* scales = m.uvScale.data();
    if (m.uvScale.size() != nv) {
        estimated = uvScalesFromTriangles(m);
        scales = estimated.data();
    }
    out.vertices.resize(nv);
    GpuVertex* const dst = out.vertices.data();
    constexpr size_t kGrain = 16384;
    tbb::task_arena arena(workerThreads(threads));
    arena.execute([&] {
        using Box = std::pair<glm::dvec3, glm::dvec3>;
        const Box box = tbb::parallel_reduce(
            tbb::blocked_range<size_t>(0, nv, kGrain), Box{m.P[0], m.P[0]},
            [&](const tbb::blocked_range<size_t>& r, Box b) {
                for (size_t i = r.begin(); i != r.end(); ++i) {
                    b.first = glm::min(b.first, m.P[i]);
                    b.second = glm::max(b.second, m.P[i]);
                }
                return b;
            },
            [](const Box& a, const Box& b) { return Box{glm::min(a.first, b.first), glm::max(a.second, b.second)}; });
        out.origin = 0.5 * (box.first + box.second);
        const glm::dvec3 origin = out.origin;
        const bool hasOffset = m.offset.size() == nv;
        tbb::parallel_for(tbb::blocked_range<size_t>(0, nv, kGrain), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t i = r.begin(); i != r.end(); ++i) {
                GpuVertex& v = dst[i];
                const glm::vec3 p(m.P[i] - origin);
                v.p[0] = p.x, v.p[1] = p.y, v.p[2] = p.z;
                v.n[0] = m.N[i].x, v.n[1] = m.N[i].y, v.n[2] = m.N[i].z;
                v.t[0] = m.T[i].x, v.t[1] = m.T[i].y, v.t[2] = m.T[i].z, v.t[3] = m.T[i].w;
                v.uv[0] = m.UV[i].x, v.uv[1] = m.UV[i].y;
                v.uvScale[0] = scales[i].x, v.uvScale[1] = scales[i].y;
                v.offset = hasOffset ? m.offset[i] : 0.0f;
            }
        });
    });
    return out;
}

}  // namespace subdisp
