// Silhouette metrics between two renderings of the same view: binary masks
// from coverage, their IoU and symmetric difference, the Hausdorff distance
// between their CONTOURS (not the filled masks) in pixels, and colour
// differences inside the common mask. No GL: masks come from images.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include <glm/vec2.hpp>

#include "core/image.h"

namespace subdisp {

struct Mask {
    int width = 0, height = 0;
    std::vector<uint8_t> v;  // 1 = covered; row-major, same row order as the source image
    bool at(int x, int y) const { return v[static_cast<size_t>(y) * width + x] != 0; }
    int64_t count() const;
};

// Pixels whose coverage (channel 0) is >= threshold.
Mask maskFromCoverage(const Image& coverage, float threshold = 0.5f);

// Contour pixels: covered pixels with a 4-neighbour inside the image that is
// not covered. The image border itself is not a silhouette.
std::vector<glm::ivec2> contourPixels(const Mask& m);

// Exact Euclidean distance (pixels) from every pixel to the nearest pixel of
// `sites` (Felzenszwalb-Huttenlocher squared distance transform); +inf
// everywhere when `sites` is empty.
std::vector<float> distanceTransform(int width, int height, const std::vector<glm::ivec2>& sites);

struct SilhouetteMetrics {
    double iou = 0;                 // |A and B| / |A or B| (1 when both are empty)
    int64_t symmetricDifference = 0;
    double hausdorffMaxPx = 0;      // symmetric, over contour pixels
    double hausdorff95Px = 0;       // 95th percentile of both directed distance sets
    int64_t commonPixels = 0;
    // Colour differences inside A and B: NaN where they are undefined (no
    // pixel in both masks, or no colour images given), not a number that
    // could pass for a measurement.
    double meanAbsColor = std::numeric_limits<double>::quiet_NaN();  // mean |a - b| over RGB in [0,1]
    double psnrDb = std::numeric_limits<double>::quiet_NaN();        // 10 log10(1 / MSE) (inf if identical)
};

// `colorA`/`colorB` (may be null) are display-referred RGB(A) images in
// [0, 1] of the same size as the masks.
SilhouetteMetrics compareSilhouettes(const Mask& a, const Mask& b, const Image* colorA = nullptr,
                                     const Image* colorB = nullptr);

}  // namespace subdisp
