#include "core/texture.h"

#include <algorithm>
#include <cmath>

#include "core/simd_dispatch.h"

#ifdef __SSE2__
#include <xmmintrin.h>
#endif

namespace subdisp {

HeightMap HeightMap::fromValues(int width, int height, std::vector<float> values, Wrap wrap, HeightFilter filter) {
    HeightMap m;
    m.wrap_ = wrap;
    m.filter_ = filter;
    Level L0;
    L0.w = width;
    L0.h = height;
    L0.v = std::move(values);
    L0.lo = L0.v;
    L0.hi = L0.v;
    m.levels_.push_back(std::move(L0));
    // Box-filtered pyramid (odd sizes round up; edge texels repeat).
    while (m.levels_.back().w > 1 || m.levels_.back().h > 1) {
        const Level& P = m.levels_.back();
        Level L;
        L.w = std::max(1, (P.w + 1) / 2);
        L.h = std::max(1, (P.h + 1) / 2);
        L.v.resize(static_cast<size_t>(L.w) * L.h);
        L.lo.resize(L.v.size());
        L.hi.resize(L.v.size());
        for (int y = 0; y < L.h; ++y)
            for (int x = 0; x < L.w; ++x) {
                double sum = 0;
                float lo = 1e30f, hi = -1e30f;
                for (int dy = 0; dy < 2; ++dy)
                    for (int dx = 0; dx < 2; ++dx) {
                        int px = std::min(2 * x + dx, P.w - 1), py = std::min(2 * y + dy, P.h - 1);
                        size_t i = static_cast<size_t>(py) * P.w + px;
                        sum += P.v[i];
                        lo = std::min(lo, P.lo[i]);
                        hi = std::max(hi, P.hi[i]);
                    }
                size_t o = static_cast<size_t>(y) * L.w + x;
                L.v[o] = static_cast<float>(sum * 0.25);
                L.lo[o] = lo;
                L.hi[o] = hi;
            }
        m.levels_.push_back(std::move(L));
    }
    const Level& top = m.levels_.back();
    m.min_ = top.lo[0];
    m.max_ = top.hi[0];
    if (filter == HeightFilter::CatmullRom) {
        // Tensor Catmull-Rom weights sum to 1 with |w| summing to at most
        // 1.5625 (1.25 per axis), so values stay within 28.125% of the texel
        // range beyond it.
        double r = m.max_ - m.min_;
        m.min_ -= 0.28125 * r;
        m.max_ += 0.28125 * r;
    }
    const Level& B = m.levels_[0];
    double step = 0;
    for (int y = 0; y < B.h; ++y)
        for (int x = 0; x < B.w; ++x) {
            float c = B.v[static_cast<size_t>(y) * B.w + x];
            int xn = m.wrapIndex(x + 1, B.w), yn = m.wrapIndex(y + 1, B.h);
            step = std::max(step, static_cast<double>(std::abs(B.v[static_cast<size_t>(y) * B.w + xn] - c)));
            step = std::max(step, static_cast<double>(std::abs(B.v[static_cast<size_t>(yn) * B.w + x] - c)));
        }
    // Catmull-Rom slopes: the derivative weights combine neighbouring texel
    // differences with |weights| summing to at most 1.5, times 1.25 for the
    // tensor with the other axis' weights.
    m.maxStep_ = filter == HeightFilter::CatmullRom ? 1.875 * step : step;
    return m;
}

Result<HeightMap> HeightMap::fromImage(const Image& img, Wrap wrap, HeightFilter filter) {
    if (img.empty() || img.channels <= 0) return makeError(img.path, "height map is empty");
    std::vector<float> v(static_cast<size_t>(img.width) * img.height);
    for (size_t i = 0; i < v.size(); ++i) {
        const float* t = img.texels.data() + i * img.channels;
        v[i] = img.channels >= 3 ? 0.2126f * t[0] + 0.7152f * t[1] + 0.0722f * t[2] : t[0];
    }
    return fromValues(img.width, img.height, std::move(v), wrap, filter);
}

int HeightMap::wrapIndex(int i, int n) const {
    if (wrap_ == Wrap::Clamp) return std::clamp(i, 0, n - 1);
    int r = i % n;
    return r < 0 ? r + n : r;
}

namespace {
// The cell of a sample along one axis, for both filters: x = s n - 1/2 (in
// texel centres), the texel below it (as a double, clamped so that its int
// conversion stays in range for absurd coordinates) and the fraction past
// it.
SUBDISP_ALWAYS_INLINE void texelCell(double s, int n, double& x, double& cell, double& frac) {
    x = s * n - 0.5;
    cell = std::clamp(std::floor(x), -2e9, 2e9);
    frac = x - std::floor(x);
}
}  // namespace

SUBDISP_ALWAYS_INLINE void HeightMap::bilinearTexels(const Level& L, int x0, int y0, int& xa, int& xb, int& ya,
                                                     int& yb) const {
    if (wrap_ == Wrap::Repeat) {  // the same texels one period over: tiled UVs take the fast path below
        x0 = wrapIndex(x0, L.w);
        y0 = wrapIndex(y0, L.h);
    }
    if (x0 >= 0 && x0 + 1 < L.w && y0 >= 0 && y0 + 1 < L.h) {  // inside: no wrapping (no divisions)
        xa = x0; xb = x0 + 1; ya = y0; yb = y0 + 1;
    } else {
        xa = wrapIndex(x0, L.w); xb = wrapIndex(x0 + 1, L.w);
        ya = wrapIndex(y0, L.h); yb = wrapIndex(y0 + 1, L.h);
    }
}

SUBDISP_ALWAYS_INLINE HeightMap::BilinearCell HeightMap::bilinearCell(const Level& L, double s, double t) const {
    BilinearCell c;
    double cx, cy;
    texelCell(s, L.w, c.x, cx, c.fx);
    texelCell(t, L.h, c.y, cy, c.fy);
    int xa, xb, ya, yb;
    bilinearTexels(L, static_cast<int>(cx), static_cast<int>(cy), xa, xb, ya, yb);
    const float* r0 = L.v.data() + static_cast<size_t>(ya) * L.w;
    const float* r1 = L.v.data() + static_cast<size_t>(yb) * L.w;
    c.h00 = r0[xa], c.h10 = r0[xb], c.h01 = r1[xa], c.h11 = r1[xb];
    return c;
}

double HeightMap::bilinear(const Level& L, double s, double t) const {
    const BilinearCell c = bilinearCell(L, s, t);
    double a = c.h00 + (c.h10 - c.h00) * c.fx;
    double b = c.h01 + (c.h11 - c.h01) * c.fx;
    return a + (b - a) * c.fy;
}

float HeightMap::texel(int x, int y) const {
    const Level& L = levels_[0];
    return L.v[static_cast<size_t>(wrapIndex(y, L.h)) * L.w + wrapIndex(x, L.w)];
}

namespace {
// Catmull-Rom weights for the 4 texels around t in [0,1) and their derivatives.
SUBDISP_ALWAYS_INLINE void crWeights(double t, double w[4], double d[4]) {
    const double t2 = t * t, t3 = t2 * t;
    w[0] = -0.5 * t3 + t2 - 0.5 * t;
    w[1] = 1.5 * t3 - 2.5 * t2 + 1.0;
    w[2] = -1.5 * t3 + 2.0 * t2 + 0.5 * t;
    w[3] = 0.5 * t3 - 0.5 * t2;
    d[0] = -1.5 * t2 + 2.0 * t - 0.5;
    d[1] = 4.5 * t2 - 5.0 * t;
    d[2] = -4.5 * t2 + 4.0 * t + 0.5;
    d[3] = 1.5 * t2 - t;
}
}  // namespace

namespace {
// The cell of catmullRom() along one axis (texelCell without x).
SUBDISP_ALWAYS_INLINE void crCell(double s, int n, double& cell, double& frac) {
    double x;
    texelCell(s, n, x, cell, frac);
}
// The filter: h and its gradient in texels from the 4x4 texels texel(i, j).
template <class Texel>
SUBDISP_ALWAYS_INLINE void crFilter(double fx, double fy, Texel&& texel, double& h, double& gx, double& gy) {
    double wx[4], dx[4], wy[4], dy[4];
    crWeights(fx, wx, dx);
    crWeights(fy, wy, dy);
    h = 0, gx = 0, gy = 0;
    for (int j = 0; j < 4; ++j) {
        double r = 0, rd = 0;
        for (int i = 0; i < 4; ++i) {
            r += wx[i] * texel(i, j);
            rd += dx[i] * texel(i, j);
        }
        h += wy[j] * r;
        gx += wy[j] * rd;
        gy += dy[j] * r;
    }
}
}  // namespace

SUBDISP_ALWAYS_INLINE bool HeightMap::catmullRomInside(double cx, double cy, int& x0, int& y0) const {
    const Level& L = levels_[0];
    x0 = static_cast<int>(cx);
    y0 = static_cast<int>(cy);
    if (wrap_ == Wrap::Repeat) {  // as in bilinear(): one period over, same texels (no division where in range)
        if (x0 < 0 || x0 >= L.w) x0 = wrapIndex(x0, L.w);
        if (y0 < 0 || y0 >= L.h) y0 = wrapIndex(y0, L.h);
    }
    return x0 >= 1 && x0 + 2 < L.w && y0 >= 1 && y0 + 2 < L.h;
}

SUBDISP_ALWAYS_INLINE void HeightMap::catmullRomTexels(double cx, double cy, int xs[4], int ys[4]) const {
    const Level& L = levels_[0];
    int x0, y0;
    if (catmullRomInside(cx, cy, x0, y0)) {  // inside: no wrapping (no divisions)
        for (int i = 0; i < 4; ++i) { xs[i] = x0 - 1 + i; ys[i] = y0 - 1 + i; }
    } else {
        for (int i = 0; i < 4; ++i) { xs[i] = wrapIndex(x0 - 1 + i, L.w); ys[i] = wrapIndex(y0 - 1 + i, L.h); }
    }
}

HeightSample HeightMap::catmullRom(double s, double t) const {
    const Level& L = levels_[0];
    double cx, cy, fx, fy;
    crCell(s, L.w, cx, fx);
    crCell(t, L.h, cy, fy);
    int xs[4], ys[4];
    catmullRomTexels(cx, cy, xs, ys);
    const float* rows[4];
    for (int j = 0; j < 4; ++j) rows[j] = L.v.data() + static_cast<size_t>(ys[j]) * L.w;
    double h, gx, gy;
    crFilter(fx, fy, [&](int i, int j) { return rows[j][xs[i]]; }, h, gx, gy);
    HeightSample out;
    out.h = h;
    out.dhds = gx * L.w;
    out.dhdt = gy * L.h;
    return out;
}

namespace {
// crFilter per point, on fetched 4x4 texel blocks.
SUBDISP_BATCH_KERNEL void catmullRomFilter(const double* __restrict fxs, const double* __restrict fys,
                                           const float (*__restrict tex)[HeightMap::kBatch], int n, double w, double hh,
                                           double* __restrict h, double* __restrict dhds, double* __restrict dhdt) {
    for (int k = 0; k < n; ++k) {
        double hv, gx, gy;
        crFilter(fxs[k], fys[k], [&](int i, int j) { return tex[4 * j + i][k]; }, hv, gx, gy);
        h[k] = hv;
        dhds[k] = gx * w;
        dhdt[k] = gy * hh;
    }
}
// The value alone: crFilter's h, the same operations in the same order.
SUBDISP_BATCH_KERNEL void catmullRomValues(const double* __restrict fxs, const double* __restrict fys,
                                           const float (*__restrict tex)[HeightMap::kBatch], int n,
                                           double* __restrict h) {
    for (int k = 0; k < n; ++k) {
        double wx[4], dx[4], wy[4], dy[4];
        crWeights(fxs[k], wx, dx);
        crWeights(fys[k], wy, dy);
        double hv = 0;
        for (int j = 0; j < 4; ++j) {
            double r = 0;
            for (int i = 0; i < 4; ++i) r += wx[i] * tex[4 * j + i][k];
            hv += wy[j] * r;
        }
        h[k] = hv;
    }
}
// crCell per point (floor() is an instruction in the AVX2 copy, a library
// call in the baseline one).
SUBDISP_BATCH_KERNEL void catmullRomCells(const double* __restrict s, const double* __restrict t, int n, int w, int h,
                                          double* __restrict fxs, double* __restrict fys, double* __restrict cx,
                                          double* __restrict cy) {
    for (int k = 0; k < n; ++k) {
        crCell(s[k], w, cx[k], fxs[k]);
        crCell(t[k], h, cy[k], fys[k]);
    }
}
}  // namespace

void HeightMap::catmullRomFetchBatch(const double* s, const double* t, int n, double* __restrict fxs,
                                     double* __restrict fys, float (*__restrict tex)[kBatch]) const {
    const Level& L = levels_[0];
    double cx[kBatch], cy[kBatch];
    catmullRomCells(s, t, n, L.w, L.h, fxs, fys, cx, cy);
    auto fetch = [&](int k) {
        int xs[4], ys[4];
        catmullRomTexels(cx[k], cy[k], xs, ys);
        for (int j = 0; j < 4; ++j) {
            const float* row = L.v.data() + static_cast<size_t>(ys[j]) * L.w;
            for (int i = 0; i < 4; ++i) tex[4 * j + i][k] = row[xs[i]];
        }
    };
    int k = 0;
#ifdef __SSE2__
    // Four points at a time where all four blocks lie inside the map (no
    // wrapping): each row of a block is 4 consecutive texels, one load; the
    // 4 x 4 transpose puts texel i of the four points side by side, one
    // store per texel index (instead of 16 scalar loads and stores per point).
    for (; k + 4 <= n; k += 4) {
        int x0[4], y0[4];
        bool inside = true;
        for (int q = 0; q < 4; ++q) inside = catmullRomInside(cx[k + q], cy[k + q], x0[q], y0[q]) && inside;
        if (!inside) {
            for (int q = 0; q < 4; ++q) fetch(k + q);
            continue;
        }
        const float* rows[4];  // each block's top-left texel
        for (int q = 0; q < 4; ++q) rows[q] = L.v.data() + static_cast<size_t>(y0[q] - 1) * L.w + (x0[q] - 1);
        for (int j = 0; j < 4; ++j) {
            __m128 a = _mm_loadu_ps(rows[0] + static_cast<size_t>(j) * L.w);
            __m128 b = _mm_loadu_ps(rows[1] + static_cast<size_t>(j) * L.w);
            __m128 c = _mm_loadu_ps(rows[2] + static_cast<size_t>(j) * L.w);
            __m128 d = _mm_loadu_ps(rows[3] + static_cast<size_t>(j) * L.w);
            _MM_TRANSPOSE4_PS(a, b, c, d);
            _mm_store_ps(&tex[4 * j][k], a);
            _mm_store_ps(&tex[4 * j + 1][k], b);
            _mm_store_ps(&tex[4 * j + 2][k], c);
            _mm_store_ps(&tex[4 * j + 3][k], d);
        }
    }
#endif
    for (; k < n; ++k) fetch(k);
}

void HeightMap::sampleGradBatch(const double* s, const double* t, int n, double* __restrict h,
                                double* __restrict dhds, double* __restrict dhdt) const {
    if (levels_.empty()) {
        for (int k = 0; k < n; ++k) h[k] = dhds[k] = dhdt[k] = 0.0;
        return;
    }
    if (filter_ != HeightFilter::CatmullRom) return bilinearGradBatch(s, t, n, h, dhds, dhdt);
    // catmullRom() in three passes: cells, texel fetch, filter.
    double fxs[kBatch], fys[kBatch];
    alignas(16) float tex[16][kBatch];
    catmullRomFetchBatch(s, t, n, fxs, fys, tex);
    catmullRomFilter(fxs, fys, tex, n, levels_[0].w, levels_[0].h, h, dhds, dhdt);
}

void HeightMap::sampleBatch(const double* s, const double* t, int n, double* __restrict h) const {
    if (levels_.empty()) {
        for (int k = 0; k < n; ++k) h[k] = 0.0;
        return;
    }
    if (filter_ != HeightFilter::CatmullRom) {
        double ds[kBatch], dt[kBatch];  // (the bilinear gradient is a few operations: no kernel of its own)
        return bilinearGradBatch(s, t, n, h, ds, dt);
    }
    double fxs[kBatch], fys[kBatch];
    alignas(16) float tex[16][kBatch];
    catmullRomFetchBatch(s, t, n, fxs, fys, tex);
    catmullRomValues(fxs, fys, tex, n, h);
}

double HeightMap::sample(double s, double t) const {
    if (levels_.empty()) return 0.0;
    if (filter_ == HeightFilter::CatmullRom) return catmullRom(s, t).h;
    return bilinear(levels_[0], s, t);
}

HeightSample HeightMap::sampleGrad(double s, double t) const {
    if (levels_.empty()) return HeightSample{};
    return filter_ == HeightFilter::CatmullRom ? catmullRom(s, t) : bilinearGrad(s, t);
}

namespace {
// The bilinear value and its gradient (per unit of s and t) from the cell's
// 2x2 texels; a clamped map is flat outside its outermost texel centres.
template <bool CLAMP>
SUBDISP_ALWAYS_INLINE void bilinearFilter(double h00, double h10, double h01, double h11, double fx, double fy,
                                          double x, double y, int w, int hh, double& h, double& gx, double& gy) {
    const double a = h00 + (h10 - h00) * fx, b = h01 + (h11 - h01) * fx;
    h = a + (b - a) * fy;
    gx = ((h10 - h00) * (1 - fy) + (h11 - h01) * fy) * w;
    gy = (b - a) * hh;
    if (CLAMP) {  // one select per comparison (what GCC vectorises)
        gx = x < 0 ? 0.0 : gx;
        gx = x >= w - 1 ? 0.0 : gx;
        gy = y < 0 ? 0.0 : gy;
        gy = y >= hh - 1 ? 0.0 : gy;
    }
}
SUBDISP_BATCH_KERNEL void bilinearCells(const double* __restrict s, const double* __restrict t, int n, int w, int h,
                                        double* __restrict x, double* __restrict y, double* __restrict cx,
                                        double* __restrict cy, double* __restrict fx, double* __restrict fy) {
    for (int k = 0; k < n; ++k) {
        texelCell(s[k], w, x[k], cx[k], fx[k]);
        texelCell(t[k], h, y[k], cy[k], fy[k]);
    }
}
template <bool CLAMP>
SUBDISP_ALWAYS_INLINE void bilinearFiltersOf(const float (*__restrict tex)[HeightMap::kBatch],
                                             const double* __restrict fx, const double* __restrict fy,
                                             const double* __restrict x, const double* __restrict y, int n, int w,
                                             int hh, double* __restrict h, double* __restrict dhds,
                                             double* __restrict dhdt) {
    for (int k = 0; k < n; ++k) {
        double hv, gx, gy;
        bilinearFilter<CLAMP>(tex[0][k], tex[1][k], tex[2][k], tex[3][k], fx[k], fy[k], x[k], y[k], w, hh, hv, gx,
                              gy);
        h[k] = hv;
        dhds[k] = gx;
        dhdt[k] = gy;
    }
}
SUBDISP_BATCH_KERNEL void bilinearFiltersRepeat(const float (*__restrict tex)[HeightMap::kBatch],
                                                const double* __restrict fx, const double* __restrict fy,
                                                const double* __restrict x, const double* __restrict y, int n, int w,
                                                int hh, double* __restrict h, double* __restrict dhds,
                                                double* __restrict dhdt) {
    bilinearFiltersOf<false>(tex, fx, fy, x, y, n, w, hh, h, dhds, dhdt);
}
SUBDISP_BATCH_KERNEL void bilinearFiltersClamp(const float (*__restrict tex)[HeightMap::kBatch],
                                               const double* __restrict fx, const double* __restrict fy,
                                               const double* __restrict x, const double* __restrict y, int n, int w,
                                               int hh, double* __restrict h, double* __restrict dhds,
                                               double* __restrict dhdt) {
    bilinearFiltersOf<true>(tex, fx, fy, x, y, n, w, hh, h, dhds, dhdt);
}
}  // namespace

HeightSample HeightMap::bilinearGrad(double s, double t) const {
    const Level& L = levels_[0];
    const BilinearCell c = bilinearCell(L, s, t);
    HeightSample r;
    if (wrap_ == Wrap::Clamp)
        bilinearFilter<true>(c.h00, c.h10, c.h01, c.h11, c.fx, c.fy, c.x, c.y, L.w, L.h, r.h, r.dhds, r.dhdt);
    else
        bilinearFilter<false>(c.h00, c.h10, c.h01, c.h11, c.fx, c.fy, c.x, c.y, L.w, L.h, r.h, r.dhds, r.dhdt);
    return r;
}

// bilinearGrad() in three passes: cells, texel fetch, filter.
void HeightMap::bilinearGradBatch(const double* s, const double* t, int n, double* __restrict h,
                                  double* __restrict dhds, double* __restrict dhdt) const {
    const Level& L = levels_[0];
    double x[kBatch], y[kBatch], cx[kBatch], cy[kBatch], fx[kBatch], fy[kBatch];
    float tex[4][kBatch];
    bilinearCells(s, t, n, L.w, L.h, x, y, cx, cy, fx, fy);
    for (int k = 0; k < n; ++k) {
        int xa, xb, ya, yb;
        bilinearTexels(L, static_cast<int>(cx[k]), static_cast<int>(cy[k]), xa, xb, ya, yb);
        const float* r0 = L.v.data() + static_cast<size_t>(ya) * L.w;
        const float* r1 = L.v.data() + static_cast<size_t>(yb) * L.w;
        tex[0][k] = r0[xa];
        tex[1][k] = r0[xb];
        tex[2][k] = r1[xa];
        tex[3][k] = r1[xb];
    }
    if (wrap_ == Wrap::Clamp) bilinearFiltersClamp(tex, fx, fy, x, y, n, L.w, L.h, h, dhds, dhdt);
    else bilinearFiltersRepeat(tex, fx, fy, x, y, n, L.w, L.h, h, dhds, dhdt);
}

double HeightMap::sampleFiltered(double s, double t, double texels) const {
    if (levels_.empty()) return 0.0;
    double lod = texels > 1 ? std::log2(texels) : 0.0;
    lod = std::min(lod, static_cast<double>(levels_.size() - 1));
    int l0 = static_cast<int>(std::floor(lod));
    double f = lod - l0;
    double a = bilinear(levels_[l0], s, t);
    if (f <= 0 || l0 + 1 >= numLevels()) return a;
    return a + (bilinear(levels_[l0 + 1], s, t) - a) * f;
}

std::pair<double, double> HeightMap::range(double s0, double t0, double s1, double t1) const {
    if (levels_.empty()) return {0.0, 0.0};
    const Level& B = levels_[0];
    // Level-0 texels whose filter support touches the rectangle (one more
    // ring for Catmull-Rom's 4x4 footprint).
    const double ring = filter_ == HeightFilter::CatmullRom ? 1.0 : 0.0;
    double x0 = std::floor(std::min(s0, s1) * B.w - 0.5) - ring, x1 = std::floor(std::max(s0, s1) * B.w - 0.5) + 1 + ring;
    double y0 = std::floor(std::min(t0, t1) * B.h - 0.5) - ring, y1 = std::floor(std::max(t0, t1) * B.h - 0.5) + 1 + ring;
    if (!std::isfinite(x0 + x1 + y0 + y1)) return {min_, max_};
    if (wrap_ == Wrap::Clamp) {
        x0 = std::clamp(x0, 0.0, B.w - 1.0); x1 = std::clamp(x1, 0.0, B.w - 1.0);
        y0 = std::clamp(y0, 0.0, B.h - 1.0); y1 = std::clamp(y1, 0.0, B.h - 1.0);
    } else if (x1 - x0 + 1 >= B.w || y1 - y0 + 1 >= B.h) {
        return {min_, max_};  // a whole period in some direction
    }
    // Walk the coarsest level where the rectangle spans at most ~4 texels per
    // axis; with Repeat, only levels whose blocks tile the period exactly.
    double span = std::max(x1 - x0 + 1, y1 - y0 + 1);
    int level = std::clamp(static_cast<int>(std::ceil(std::log2(std::max(1.0, span / 4.0)))), 0, numLevels() - 1);
    if (wrap_ == Wrap::Repeat)
        while (level > 0 && ((B.w % (1 << level)) != 0 || (B.h % (1 << level)) != 0)) --level;
    const Level& L = levels_[level];
    const long long k = 1LL << level;
    auto fdiv = [](long long a, long long b) { return a >= 0 ? a / b : -((-a + b - 1) / b); };
    long long lx0 = fdiv(static_cast<long long>(x0), k), lx1 = fdiv(static_cast<long long>(x1), k);
    long long ly0 = fdiv(static_cast<long long>(y0), k), ly1 = fdiv(static_cast<long long>(y1), k);
    if ((lx1 - lx0 + 1) * (ly1 - ly0 + 1) > 4096) return {min_, max_};
    double lo = 1e300, hi = -1e300;
    for (long long y = ly0; y <= ly1; ++y)
        for (long long x = lx0; x <= lx1; ++x) {
            long long ix = ((x % L.w) + L.w) % L.w, iy = ((y % L.h) + L.h) % L.h;
            if (wrap_ == Wrap::Clamp) { ix = std::clamp<long long>(x, 0, L.w - 1); iy = std::clamp<long long>(y, 0, L.h - 1); }
            size_t i = static_cast<size_t>(iy) * L.w + static_cast<size_t>(ix);
            lo = std::min(lo, static_cast<double>(L.lo[i]));
            hi = std::max(hi, static_cast<double>(L.hi[i]));
        }
    if (filter_ == HeightFilter::CatmullRom) {
        double r = hi - lo;
        lo -= 0.28125 * r;
        hi += 0.28125 * r;
    }
    return {lo, hi};
}

}  // namespace subdisp
