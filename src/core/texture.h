// Height maps: a single-channel view of an Image with bilinear sampling (the
// exact height function h(s,t) that "the displaced surface" means throughout
// subdisp), its analytic gradient, a mip pyramid for filtered lookups and a
// min/max pyramid for conservative range queries.
//
// Coordinates: s to the right, t up; t = 0 is the bottom row of the picture.
// Texel (x, y) has its centre at ((x+0.5)/W, (y+0.5)/H).
#pragma once

#include <utility>
#include <vector>

#include "core/image.h"
#include "core/result.h"

namespace subdisp {

enum class Wrap { Repeat, Clamp };

// How texels become the height function h(s,t):
// * Bilinear: C0, exact texel values at texel centres (the default).
// * CatmullRom: bicubic Catmull-Rom interpolation, C1, also exact at texel
//   centres. A C1 height field has continuous displaced normals and makes
//   the piecewise-linear tessellation error fall as 1/rate^2 instead of
//   1/rate at texel borders, which is what a dense reference needs. It can
//   overshoot the texel range by up to 28% of the local range (negative
//   weights); range() and the global min/max account for that.
enum class HeightFilter { Bilinear, CatmullRom };

struct HeightSample {
    double h = 0;
    double dhds = 0, dhdt = 0;  // per unit of s and t (not per texel)
};

class HeightMap {
public:
    HeightMap() = default;

    // Channel choice: images with 1 or 2 channels use channel 0; images with
    // 3 or more use the Rec. 709 luminance of RGB (grey RGB maps give their
    // grey value). Fails on an empty image.
    static Result<HeightMap> fromImage(const Image& img, Wrap wrap = Wrap::Repeat,
                                       HeightFilter filter = HeightFilter::Bilinear);
    // A W x H map from row-major values, row 0 at t = 0 (tests, synthetic maps).
    static HeightMap fromValues(int width, int height, std::vector<float> values, Wrap wrap = Wrap::Repeat,
                                HeightFilter filter = HeightFilter::Bilinear);
    HeightFilter filter() const { return filter_; }

    bool empty() const { return levels_.empty(); }
    int width() const { return levels_.empty() ? 0 : levels_[0].w; }
    int height() const { return levels_.empty() ? 0 : levels_[0].h; }
    int numLevels() const { return static_cast<int>(levels_.size()); }
    Wrap wrap() const { return wrap_; }
    double minValue() const { return min_; }
    double maxValue() const { return max_; }

    // The exact height function at level 0 (bilinear or Catmull-Rom).
    double sample(double s, double t) const;
    // Value and its analytic gradient (bilinear: piecewise constant across
    // texel cells, one-sided at cell borders, consistently toward +s/+t).
    HeightSample sampleGrad(double s, double t) const;
    // sampleGrad(s[k], t[k]) for k < n <= kBatch, to rounding (the filter's
    // AVX2 and AVX-512 copies fuse multiply-adds), into h, dhds,
    // dhdt: the texel fetches first, then the filter arithmetic in a loop
    // over points that vectorises.
    static constexpr int kBatch = 64;
    void sampleGradBatch(const double* s, const double* t, int n, double* h, double* dhds, double* dhdt) const;
    // The values alone, h[k] == sampleGradBatch's h[k] to the bit: what the
    // error measurement and the seam check need (no gradient arithmetic).
    void sampleBatch(const double* s, const double* t, int n, double* h) const;
    // Level-0 texel (x, y) with the wrap mode applied to out-of-range indices.
    float texel(int x, int y) const;
    // Trilinear lookup for a footprint of `texels` level-0 texels across.
    double sampleFiltered(double s, double t, double texels) const;
    // Conservative [min, max] of h over the rectangle [s0,s1] x [t0,t1]
    // (bilinear values never leave the range of the texels they blend).
    std::pair<double, double> range(double s0, double t0, double s1, double t1) const;

    // Largest |h(x+1) - h(x)| between neighbouring texels at level 0: bounds
    // the slope of the bilinear function, in height per texel.
    double maxTexelStep() const { return maxStep_; }

private:
    struct Level {
        int w = 0, h = 0;
        std::vector<float> v, lo, hi;
    };
    int wrapIndex(int i, int n) const;
    double bilinear(const Level& L, double s, double t) const;
    // The 2x2 texels of the bilinear cell at texel (x0, y0) of level L,
    // wrapped or clamped: columns xa, xb, rows ya, yb.
    void bilinearTexels(const Level& L, int x0, int y0, int& xa, int& xb, int& ya, int& yb) const;
    // The sample's cell on level L: x, y in texel centres, the fractions and
    // the 2x2 texels around it.
    struct BilinearCell {
        double x, y, fx, fy;
        float h00, h10, h01, h11;
    };
    BilinearCell bilinearCell(const Level& L, double s, double t) const;
    HeightSample bilinearGrad(double s, double t) const;
    void bilinearGradBatch(const double* s, const double* t, int n, double* h, double* dhds, double* dhdt) const;

    HeightSample catmullRom(double s, double t) const;
    // The 4x4 texel indices around cell (cx, cy), wrapped or clamped.
    void catmullRomTexels(double cx, double cy, int xs[4], int ys[4]) const;
    // The cells and the 4x4 texel blocks of a Catmull-Rom batch.
    void catmullRomFetchBatch(const double* s, const double* t, int n, double* fxs, double* fys,
                              float (*tex)[kBatch]) const;
    // Cell (cx, cy) as texel (x0, y0), one period over for Repeat; true when
    // its 4x4 block [x0 - 1, x0 + 2] x [y0 - 1, y0 + 2] needs no wrapping.
    bool catmullRomInside(double cx, double cy, int& x0, int& y0) const;

    std::vector<Level> levels_;
    Wrap wrap_ = Wrap::Repeat;
    HeightFilter filter_ = HeightFilter::Bilinear;
    double min_ = 0, max_ = 0, maxStep_ = 0;
};

}  // namespace subdisp
