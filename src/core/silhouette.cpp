#include "core/silhouette.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/order_stat.h"

namespace subdisp {

int64_t Mask::count() const {
    int64_t n = 0;
    for (uint8_t b : v) n += b != 0;
    return n;
}

Mask maskFromCoverage(const Image& c, float threshold) {
    Mask m;
    m.width = c.width;
    m.height = c.height;
    m.v.resize(static_cast<size_t>(c.width) * c.height);
    for (size_t i = 0; i < m.v.size(); ++i) m.v[i] = c.texels[i * c.channels] >= threshold ? 1 : 0;
    return m;
}

std::vector<glm::ivec2> contourPixels(const Mask& m) {
    std::vector<glm::ivec2> out;
    for (int y = 0; y < m.height; ++y)
        for (int x = 0; x < m.width; ++x) {
            if (!m.at(x, y)) continue;
            bool edge = (x > 0 && !m.at(x - 1, y)) || (x + 1 < m.width && !m.at(x + 1, y)) ||
                        (y > 0 && !m.at(x, y - 1)) || (y + 1 < m.height && !m.at(x, y + 1));
            if (edge) out.push_back({x, y});
        }
    return out;
}

namespace {

// 1D squared distance transform of f (Felzenszwalb & Huttenlocher 2012).
void dt1d(const float* f, int n, float* d, int* v, float* z) {
    const float inf = std::numeric_limits<float>::infinity();
    int k = 0;
    v[0] = 0;
    z[0] = -inf;
    z[1] = inf;
    for (int q = 1; q < n; ++q) {
        if (f[q] == inf) continue;
        if (f[v[k]] == inf) {  // no parabola yet
            v[k] = q;
            continue;
        }
        float s;
        while (true) {
            s = ((f[q] + static_cast<float>(q) * q) - (f[v[k]] + static_cast<float>(v[k]) * v[k])) / (2.0f * (q - v[k]));
            if (s <= z[k] && k > 0) --k;
            else break;
        }
        if (s <= z[k]) {  // k == 0 and the new parabola dominates
            v[0] = q;
            z[1] = inf;
            continue;
        }
        ++k;
        v[k] = q;
        z[k] = s;
        z[k + 1] = inf;
    }
    if (f[v[0]] == inf) {
        std::fill(d, d + n, inf);
        return;
    }
    k = 0;
    for (int q = 0; q < n; ++q) {
        while (z[k + 1] < q) ++k;
        float dq = static_cast<float>(q - v[k]);
        d[q] = dq * dq + f[v[k]];
    }
}

}  // namespace

std::vector<float> distanceTransform(int w, int h, const std::vector<glm::ivec2>& sites) {
    const float inf = std::numeric_limits<float>::infinity();
    std::vector<float> g(static_cast<size_t>(w) * h, inf);
    for (const glm::ivec2& s : sites) g[static_cast<size_t>(s.y) * w + s.x] = 0.f;
    if (sites.empty()) return g;
    int n = std::max(w, h);
    std::vector<float> f(n), d(n), z(n + 1);
    std::vector<int> v(n);
    for (int x = 0; x < w; ++x) {  // columns
        for (int y = 0; y < h; ++y) f[y] = g[static_cast<size_t>(y) * w + x];
        dt1d(f.data(), h, d.data(), v.data(), z.data());
        for (int y = 0; y < h; ++y) g[static_cast<size_t>(y) * w + x] = d[y];
    }
    for (int y = 0; y < h; ++y) {  // rows
        float* row = g.data() + static_cast<size_t>(y) * w;
        std::copy(row, row + w, f.begin());
        dt1d(f.data(), w, d.data(), v.data(), z.data());
        for (int x = 0; x < w; ++x) row[x] = std::sqrt(d[x]);
    }
    return g;
}

SilhouetteMetrics compareSilhouettes(const Mask& a, const Mask& b, const Image* ca, const Image* cb) {
    SilhouetteMetrics m;
    int64_t inter = 0, uni = 0;
    for (size_t i = 0; i < a.v.size(); ++i) {
        bool x = a.v[i] != 0, y = b.v[i] != 0;
        inter += x && y;
        uni += x || y;
    }
    m.iou = uni ? static_cast<double>(inter) / uni : 1.0;
    m.symmetricDifference = uni - inter;
    m.commonPixels = inter;

    std::vector<glm::ivec2> ea = contourPixels(a), eb = contourPixels(b);
    if (ea.empty() && eb.empty()) {
        m.hausdorffMaxPx = m.hausdorff95Px = 0;
    } else if (ea.empty() || eb.empty()) {
        m.hausdorffMaxPx = m.hausdorff95Px = std::hypot(a.width, a.height);  // one silhouette is missing
    } else {
        std::vector<float> da = distanceTransform(a.width, a.height, ea), db = distanceTransform(b.width, b.height, eb);
        std::vector<float> dists;
        dists.reserve(ea.size() + eb.size());
        for (const glm::ivec2& p : ea) dists.push_back(db[static_cast<size_t>(p.y) * b.width + p.x]);
        for (const glm::ivec2& p : eb) dists.push_back(da[static_cast<size_t>(p.y) * a.width + p.x]);
        m.hausdorffMaxPx = *std::max_element(dists.begin(), dists.end());
        const size_t k = quantileRank(dists.size(), 0.95);
        std::nth_element(dists.begin(), dists.begin() + k, dists.end());
        m.hausdorff95Px = dists[k];
    }
    if (ca && cb && inter > 0) {
        double sumAbs = 0, sumSq = 0;
        int64_t n = 0;
        for (size_t i = 0; i < a.v.size(); ++i) {
            if (!a.v[i] || !b.v[i]) continue;
            for (int c = 0; c < 3; ++c) {
                double d = ca->texels[i * ca->channels + std::min(c, ca->channels - 1)] -
                           cb->texels[i * cb->channels + std::min(c, cb->channels - 1)];
                sumAbs += std::abs(d);
                sumSq += d * d;
                ++n;
            }
        }
        m.meanAbsColor = sumAbs / n;
        double mse = sumSq / n;
        m.psnrDb = mse > 0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
    }
    return m;
}

}  // namespace subdisp
