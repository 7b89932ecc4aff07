#include "render/debug_values.h"

#include <algorithm>
#include <cmath>

#include "render/gpu_mesh.h"

namespace subdisp {

TriangleValues rateValues(const Subdivision& sd, const TessRates& rates, const TessMesh& mesh, int maxRate) {
    size_t nf = mesh.faceTriStart.empty() ? 0 : mesh.faceTriStart.size() - 1;
    std::vector<float> perFace(nf, 0.0f);
    bool fromRates = static_cast<int>(nf) == sd.numFaces() && static_cast<int>(rates.edge.size()) == sd.numEdges();
    for (size_t f = 0; f < nf; ++f) {
        double rate = 1;
        if (fromRates) {
            auto edges = sd.base().GetFaceEdges(static_cast<int>(f));
            for (int i = 0; i < edges.size(); ++i) rate = std::max<double>(rate, rates.edge[edges[i]]);
            if (rates.inner.size() == 2 * nf)
                rate = std::max<double>({rate, static_cast<double>(rates.inner[2 * f]),
                                         static_cast<double>(rates.inner[2 * f + 1])});
        } else {
            double n = mesh.faceTriStart[f + 1] - mesh.faceTriStart[f];
            rate = std::max(1.0, std::sqrt(n / 2.0));
        }
        perFace[f] = static_cast<float>(std::log2(rate));
    }
    TriangleValues v;
    v.values = perTriangle(mesh, perFace);
    v.min = 0;
    v.max = static_cast<float>(std::log2(std::max(2, maxRate)));
    return v;
}

}  // namespace subdisp
