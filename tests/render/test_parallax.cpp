// Parallax modes against displacement on fields whose answer is known.
//
// * h = midlevel everywhere: the traced surface IS the base surface, so every
//   variant must give the image without parallax.
// * h = c != midlevel everywhere: the surface is the base plane moved by
//   z = scale (c - midlevel) along +N. Steep and POM must then show exactly
//   what a quad displaced by z shows (this pins the sign convention:
//   positive heights come toward the viewer, as in displacement).
// * A displaced render of a zero height map equals the undisplaced render
//   (the OpenSubdiv pipeline end to end).
#include "render_test_support.h"

#include "core/io_mesh.h"
#include "core/subdivision.h"
#include "render/render_target.h"

namespace subdisp {
namespace {

using test::context;
using test::renderer;

constexpr int kSize = 96;

struct Fixture {
    Material material;
    Camera cam = test::lookAt({0.9, 0.6, 2.6}, {0, 0, 0}, 40, kSize, kSize);
    Lights lights;
    Fixture() {
        // A checker albedo so that shifted texture coordinates show.
        Image checker = test::makeImage(64, 64, 3, [](int x, int y, int c) {
            bool odd = ((x / 8) + (y / 8)) % 2;
            return odd ? (c == 0 ? 0.9 : 0.3) : (c == 2 ? 0.8 : 0.2);
        });
        TextureOptions o;
        o.srgb = true;
        material.albedo = std::move(uploadTexture2D(checker, o).value());
        material.params.baseColor = glm::vec3(1);
        material.params.ks = 0.2f;
        lights.direction = {-0.3, 0.5, 0.8};
    }
};

HeightTexture constantHeight(double value, double scale, double midlevel) {
    HeightMap m = HeightMap::fromValues(8, 8, std::vector<float>(64, static_cast<float>(value)));
    auto h = HeightTexture::create(m, scale, midlevel);
    EXPECT_TRUE(h.ok()) << (h.ok() ? "" : h.error().message);
    return std::move(h.value());
}

OffscreenImages render(const Fixture& f, const TessMesh& tm, RenderSettings s, const HeightTexture* h) {
    auto mesh = GpuMesh::upload(tm);
    EXPECT_TRUE(mesh.ok());
    DrawInputs in;
    in.mesh = &mesh.value();
    in.material = &f.material;
    in.height = h;
    in.camera = f.cam;
    in.lights = f.lights;
    OffscreenOptions o;
    o.width = o.height = kSize;
    o.depth = true;
    o.coverage = true;
    auto r = renderOffscreen(renderer(), in, s, o);
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
    return r.ok() ? std::move(r.value()) : OffscreenImages{};
}

// Pixels fully covered in both renders (away from the quad's outline).
std::vector<bool> interior(const OffscreenImages& a, const OffscreenImages& b) {
    std::vector<bool> m(static_cast<size_t>(kSize) * kSize, false);
    for (int y = 1; y + 1 < kSize; ++y)
        for (int x = 1; x + 1 < kSize; ++x) {
            bool all = true;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    all = all && a.coverage.at(x + dx, y + dy, 0) > 0.999f && b.coverage.at(x + dx, y + dy, 0) > 0.999f;
            m[static_cast<size_t>(y) * kSize + x] = all;
        }
    return m;
}

int count(const std::vector<bool>& m) { return static_cast<int>(std::count(m.begin(), m.end(), true)); }

TEST(Parallax, MidlevelFieldGivesTheImageWithoutParallax) {
    ASSERT_TRUE(context());
    Fixture f;
    TessMesh quad = test::quadMesh(4, 0.8);
    HeightTexture h = constantHeight(0.5, 0.2, 0.5);
    RenderSettings plain;
    plain.mode = RenderMode::Displaced;
    OffscreenImages ref = render(f, quad, plain, nullptr);
    Image refShown = toDisplay(ref.color, true);
    for (ParallaxKind k : {ParallaxKind::Offset, ParallaxKind::Steep, ParallaxKind::Occlusion}) {
        RenderSettings s;
        s.mode = RenderMode::Parallax;
        s.parallax = k;
        OffscreenImages got = render(f, quad, s, &h);
        auto mask = interior(ref, got);
        ASSERT_GT(count(mask), 2000);
        test::Diff d = test::diff(toDisplay(got.color, true), refShown, 1.5 / 255, &mask);
        EXPECT_LE(d.maxAbs, 1.0 / 255 + 1e-6) << parallaxKindName(k);
        EXPECT_EQ(d.over, 0) << parallaxKindName(k);
    }
}

TEST(Parallax, ConstantFieldEqualsTheDisplacedPlane) {
    ASSERT_TRUE(context());
    for (bool behind : {false, true})  // from behind: the same plane, seen from its other side
    for (double value : {0.9, 0.1}) {  // above and below the base surface
        Fixture f;
        if (behind) {
            f.cam = test::lookAt({0.9, 0.6, -2.6}, {0, 0, 0}, 40, kSize, kSize);
            f.lights.direction = {-0.3, 0.5, -0.8};
        }
        SCOPED_TRACE(behind ? "seen from behind" : "seen from the front");
        const double scale = 0.25, mid = 0.5;
        double z = scale * (value - mid);
        HeightTexture h = constantHeight(value, scale, mid);
        // Truth: the quad moved by z along its normal (same UVs).
        OffscreenImages truth = render(f, test::quadMesh(4, 0.8, z), RenderSettings{}, nullptr);
        RenderSettings none;
        OffscreenImages base = render(f, test::quadMesh(4, 0.8), none, nullptr);
        Image truthShown = toDisplay(truth.color, true);
        for (ParallaxKind k : {ParallaxKind::Steep, ParallaxKind::Occlusion}) {
            RenderSettings s;
            s.mode = RenderMode::Parallax;
            s.parallax = k;
            OffscreenImages got = render(f, test::quadMesh(4, 0.8), s, &h);
            auto mask = interior(truth, got);
            ASSERT_GT(count(mask), 1500);
            // Checker edges may land one pixel apart after the float trace.
            test::Diff d = test::diff(toDisplay(got.color, true), truthShown, 3.0 / 255, &mask);
            EXPECT_LT(static_cast<double>(d.over) / (3 * count(mask)), 0.01)
                << parallaxKindName(k) << " h=" << value << " max " << d.maxAbs * 255;
            // The traced depth is the displaced plane's depth.
            double worstDepth = 0;
            for (int y = 0; y < kSize; ++y)
                for (int x = 0; x < kSize; ++x)
                    if (mask[static_cast<size_t>(y) * kSize + x])
                        worstDepth = std::max(worstDepth, static_cast<double>(std::abs(got.depth.at(x, y, 0) - truth.depth.at(x, y, 0))));
            EXPECT_LT(worstDepth, 2e-3) << parallaxKindName(k) << " h=" << value;
        }
        // Offset-limited parallax is an approximation, but moves the right way:
        // closer to the truth than no parallax at all.
        RenderSettings s;
        s.mode = RenderMode::Parallax;
        s.parallax = ParallaxKind::Offset;
        OffscreenImages off = render(f, test::quadMesh(4, 0.8), s, &h);
        auto mask = interior(truth, off);
        auto maskBase = interior(truth, base);
        for (size_t i = 0; i < mask.size(); ++i) mask[i] = mask[i] && maskBase[i];
        test::Diff dOff = test::diff(toDisplay(off.color, true), truthShown, 3.0 / 255, &mask);
        test::Diff dBase = test::diff(toDisplay(base.color, true), truthShown, 3.0 / 255, &mask);
        EXPECT_LT(dOff.meanAbs, dBase.meanAbs) << "h=" << value;
    }
}

// The linear search and the secant refinement on a real slab: the field is
// h = 0.3 (z = -0.05, BELOW the base surface) except a thin strip at s ~ 0
// with h = 0.9 (z = +0.1), so the search starts at zTop = 0.1 and walks
// down. Away from the strip the answer is the plane at z = -0.05.
TEST(Parallax, SearchFindsTheFieldBelowTheBaseSurface) {
    ASSERT_TRUE(context());
    Fixture f;
    const double scale = 0.25, mid = 0.5, low = 0.3, high = 0.9;
    std::vector<float> v(64 * 64, static_cast<float>(low));
    for (int y = 0; y < 64; ++y) v[y * 64] = static_cast<float>(high);
    auto h = HeightTexture::create(HeightMap::fromValues(64, 64, v), scale, mid);
    ASSERT_TRUE(h.ok());
    double z = scale * (low - mid);
    OffscreenImages truth = render(f, test::quadMesh(4, 0.8, z), RenderSettings{}, nullptr);
    RenderSettings uvView;
    uvView.debug = DebugView::UV;
    OffscreenImages uv = render(f, test::quadMesh(4, 0.8, z), uvView, nullptr);
    Image truthShown = toDisplay(truth.color, true);
    for (ParallaxKind k : {ParallaxKind::Steep, ParallaxKind::Occlusion}) {
        RenderSettings s;
        s.mode = RenderMode::Parallax;
        s.parallax = k;
        OffscreenImages got = render(f, test::quadMesh(4, 0.8), s, &h.value());
        auto mask = interior(truth, got);
        for (size_t i = 0; i < mask.size(); ++i) {
            float su = uv.color.texels[4 * i];
            mask[i] = mask[i] && su > 0.15f && su < 0.85f;  // away from the strip
        }
        ASSERT_GT(count(mask), 1000);
        test::Diff d = test::diff(toDisplay(got.color, true), truthShown, 3.0 / 255, &mask);
        EXPECT_LT(static_cast<double>(d.over) / (3 * count(mask)), 0.01)
            << parallaxKindName(k) << " max " << d.maxAbs * 255;
    }
}

TEST(Parallax, SelfShadowOnAConstantFieldChangesNothing) {
    ASSERT_TRUE(context());
    Fixture f;
    HeightTexture h = constantHeight(0.8, 0.2, 0.5);
    RenderSettings on, off;
    on.mode = off.mode = RenderMode::Parallax;
    on.parallax = off.parallax = ParallaxKind::Occlusion;
    off.parallaxShadows = false;
    OffscreenImages a = render(f, test::quadMesh(4, 0.8), on, &h);
    OffscreenImages b = render(f, test::quadMesh(4, 0.8), off, &h);
    test::Diff d = test::diff(a.color, b.color, 1e-4);
    EXPECT_EQ(d.over, 0) << "max " << d.maxAbs;
}

TEST(Parallax, ShadowsDarkenBehindARidge) {
    // A ridge across s = 0.5 with light grazing from -s: POM with shadows is
    // darker than without on the far side of the ridge, never brighter.
    ASSERT_TRUE(context());
    Fixture f;
    std::vector<float> v(64 * 64);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) v[y * 64 + x] = std::abs(x - 32) < 3 ? 1.0f : 0.0f;
    auto h = HeightTexture::create(HeightMap::fromValues(64, 64, v), 0.15, 0.0);
    ASSERT_TRUE(h.ok());
    f.lights.direction = {-1.0, 0.0, 0.35};
    f.cam = test::lookAt({0, 0, 2.5}, {0, 0, 0}, 40, kSize, kSize);
    RenderSettings on, off;
    on.mode = off.mode = RenderMode::Parallax;
    off.parallaxShadows = false;
    OffscreenImages a = render(f, test::quadMesh(4, 0.8), on, &h.value());
    OffscreenImages b = render(f, test::quadMesh(4, 0.8), off, &h.value());
    double darker = 0, brighter = 0, darkerLit = 0;  // darkerLit: on the light's side of the ridge
    for (size_t i = 0; i < a.color.texels.size(); i += 4) {
        double da = a.color.texels[i] - b.color.texels[i];
        if (da < 0) darker -= da;
        else brighter += da;
        // (the camera looks down -Z with +X to the right: the ridge, x = 0,
        // is the middle column; the light is toward -X, on the left)
        if (da < 0 && static_cast<int>((i / 4) % kSize) < kSize / 2 - 2) darkerLit -= da;
    }
    EXPECT_GT(darker, 1.0);
    EXPECT_LT(brighter, 1e-3);
    // The shadow falls away from the light, behind the ridge, not before it.
    EXPECT_LT(darkerLit, 0.02 * darker) << darkerLit << " of " << darker;
}

TEST(Parallax, NeedsAHeightMap) {
    ASSERT_TRUE(context());
    auto mesh = GpuMesh::upload(test::quadMesh());
    ASSERT_TRUE(mesh.ok());
    DrawInputs in;
    in.mesh = &mesh.value();
    in.camera = test::lookAt({0, 0, 3}, {0, 0, 0}, 40, 16, 16);
    RenderSettings s;
    s.mode = RenderMode::Parallax;
    OffscreenOptions o;
    o.width = o.height = 16;
    auto r = renderOffscreen(renderer(), in, s, o);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("height map"), std::string::npos);
}

// ---- the OpenSubdiv pipeline ----------------------------------------------------

TEST(Displaced, ZeroHeightMapEqualsTheUndisplacedRender) {
    ASSERT_TRUE(context());
    auto loaded = readMesh(SUBDISP_MODELS "/opensubdiv/catmark_torus.obj");
    ASSERT_TRUE(loaded.ok()) << loaded.error().message;
    auto sd = Subdivision::create(loaded->mesh);
    ASSERT_TRUE(sd.ok()) << sd.error().message;
    TessRates rates = uniformRates(**sd, 8);
    HeightMap zeros = HeightMap::fromValues(16, 16, std::vector<float>(256, 0.0f));
    HeightMap mids = HeightMap::fromValues(16, 16, std::vector<float>(256, 0.37f));
    Displacement none;
    Displacement zero{&zeros, 0.1, 0.0};
    Displacement mid{&mids, 0.1, 0.37};
    Fixture f;
    f.cam = test::lookAt({0.4, 1.2, 2.6}, {0, 0, 0}, 40, kSize, kSize);
    OffscreenImages ref = render(f, tessellate(**sd, rates, none), RenderSettings{}, nullptr);
    for (const Displacement* d : {&zero, &mid}) {
        OffscreenImages got = render(f, tessellate(**sd, rates, *d), RenderSettings{}, nullptr);
        // Equal up to float rounding in the normal computation: at most one
        // 8-bit step, on at most 0.1% of the values.
        test::Diff diff = test::diff(toDisplay(got.color, true), toDisplay(ref.color, true), 0.5 / 255);
        EXPECT_LE(diff.maxAbs, 1.0 / 255 + 1e-6);
        EXPECT_LE(diff.over, kSize * kSize * 3 / 1000) << "max " << diff.maxAbs * 255 << "/255";
    }
}

}  // namespace
}  // namespace subdisp
