// Silhouette metrics on synthetic masks with known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "core/silhouette.h"

using namespace subdisp;

namespace {
Mask disc(int w, int h, double cx, double cy, double r) {
    Mask m;
    m.width = w;
    m.height = h;
    m.v.resize(static_cast<size_t>(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) m.v[static_cast<size_t>(y) * w + x] = std::hypot(x + 0.5 - cx, y + 0.5 - cy) <= r;
    return m;
}
}  // namespace

TEST(Silhouette, IdenticalMasks) {
    Mask a = disc(200, 150, 100, 75, 40);
    SilhouetteMetrics m = compareSilhouettes(a, a);
    EXPECT_DOUBLE_EQ(m.iou, 1.0);
    EXPECT_EQ(m.symmetricDifference, 0);
    EXPECT_DOUBLE_EQ(m.hausdorffMaxPx, 0.0);
    EXPECT_DOUBLE_EQ(m.hausdorff95Px, 0.0);
}

TEST(Silhouette, DisjointMasks) {
    Mask a = disc(200, 100, 50, 50, 20), b = disc(200, 100, 150, 50, 20);
    SilhouetteMetrics m = compareSilhouettes(a, b);
    EXPECT_DOUBLE_EQ(m.iou, 0.0);
    EXPECT_EQ(m.symmetricDifference, a.count() + b.count());
    // The farthest contour points: leftmost of a to the nearest point of b.
    // Farthest: the leftmost point of a (x = 30) to b's nearest contour point (x = 130).
    EXPECT_NEAR(m.hausdorffMaxPx, 100.0, 1.0);
}

TEST(Silhouette, ShiftedDiscHasTheShiftAsHausdorff) {
    for (int shift : {1, 3, 7}) {
        Mask a = disc(300, 200, 150, 100, 60), b = disc(300, 200, 150 + shift, 100, 60);
        SilhouetteMetrics m = compareSilhouettes(a, b);
        EXPECT_NEAR(m.hausdorffMaxPx, shift, 0.5) << shift;
        EXPECT_LE(m.hausdorff95Px, m.hausdorffMaxPx);
        // Most contour points of a shifted disc are about shift * |cos| away:
        // the 95th percentile is close to the shift, not 0.
        EXPECT_GE(m.hausdorff95Px, 0.8 * shift) << shift;
        // IoU of two unit discs shifted by d: lens area / union area.
        double r = 60, d = shift;
        double lens = 2 * r * r * std::acos(d / (2 * r)) - 0.5 * d * std::sqrt(4 * r * r - d * d);
        double iou = lens / (2 * M_PI * r * r - lens);
        EXPECT_NEAR(m.iou, iou, 0.01) << shift;
    }
}

TEST(Silhouette, ContourNotFilledMask) {
    // A disc against the same disc with a small hole at its centre: the
    // filled masks are at most 5 px apart (every pixel of the hole is within
    // 5 px of b's pixels), but b's contour includes the hole's boundary,
    // 55 px from a's only contour, the outer circle.
    Mask a = disc(200, 200, 100, 100, 60), b = a;
    const Mask hole = disc(200, 200, 100, 100, 5);
    for (size_t i = 0; i < b.v.size(); ++i) b.v[i] = b.v[i] && !hole.v[i];
    SilhouetteMetrics m = compareSilhouettes(a, b);
    EXPECT_NEAR(m.hausdorffMaxPx, 55.0, 1.5);
    EXPECT_EQ(m.symmetricDifference, hole.count());
}

TEST(Silhouette, DistanceTransformIsExact) {
    std::vector<glm::ivec2> sites{{3, 4}, {10, 1}};
    std::vector<float> d = distanceTransform(16, 8, sites);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 16; ++x) {
            double e = std::min(std::hypot(x - 3, y - 4), std::hypot(x - 10, y - 1));
            ASSERT_NEAR(d[static_cast<size_t>(y) * 16 + x], e, 1e-4) << x << "," << y;
        }
    std::vector<float> none = distanceTransform(4, 4, {});
    EXPECT_TRUE(std::isinf(none[5]));
}

TEST(Silhouette, ImageBorderIsNotAContour) {
    Mask full;
    full.width = 10;
    full.height = 10;
    full.v.assign(100, 1);
    EXPECT_TRUE(contourPixels(full).empty());
}

namespace {
// A w x h RGB image of one grey.
Image flatImage(int w, int h, float grey) {
    Image im;
    im.width = w;
    im.height = h;
    im.channels = 3;
    im.texels.assign(static_cast<size_t>(w) * h * 3, grey);
    return im;
}
}  // namespace

TEST(Silhouette, ColourDifferenceAndPsnr) {
    Mask a = disc(50, 50, 25, 25, 20);
    Image ca = flatImage(50, 50, 0.5f), cb = flatImage(50, 50, 0.6f);
    SilhouetteMetrics m = compareSilhouettes(a, a, &ca, &cb);
    EXPECT_NEAR(m.meanAbsColor, 0.1, 1e-6);
    EXPECT_NEAR(m.psnrDb, 20.0, 1e-4);  // MSE 0.01
}

// Colour metrics are undefined, not zero, where the masks share no pixel
// (and without colour images): NaN, which the reports write as null.
TEST(Silhouette, ColourMetricsOfDisjointMasksAreUndefined) {
    Mask a = disc(50, 50, 12, 12, 8), b = disc(50, 50, 38, 38, 8);
    Image ca = flatImage(50, 50, 0.5f), cb = flatImage(50, 50, 0.5f);
    SilhouetteMetrics m = compareSilhouettes(a, b, &ca, &cb);
    EXPECT_EQ(m.commonPixels, 0);
    EXPECT_EQ(m.iou, 0.0);
    EXPECT_TRUE(std::isnan(m.meanAbsColor));
    EXPECT_TRUE(std::isnan(m.psnrDb));
    // Identical colours on a common mask: an exact 0 and +inf.
    SilhouetteMetrics same = compareSilhouettes(a, a, &ca, &cb);
    EXPECT_EQ(same.meanAbsColor, 0.0);
    EXPECT_TRUE(std::isinf(same.psnrDb));
    // No colour images: undefined too.
    SilhouetteMetrics masksOnly = compareSilhouettes(a, a);
    EXPECT_TRUE(std::isnan(masksOnly.psnrDb));
    EXPECT_EQ(masksOnly.iou, 1.0);
}
