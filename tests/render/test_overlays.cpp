// The viewer's overlay passes (render/overlays.h) and the per-map switches
// of RenderSettings, headless:
// * lines land on the pixels their endpoints project to, respect the depth
//   the surface left (or, hiddenOnly, show only behind it);
// * the triangle tint colours exactly the triangles with a category, leaves
//   the others and the coverage attachment as they were;
// * useAlbedo = false renders what a material without an albedo map renders.
#include "render_test_support.h"

#include "render/overlays.h"
#include "render/render_target.h"

namespace subdisp {
namespace {

using test::context;
using test::renderer;

constexpr int kW = 64, kH = 48;

OverlayRenderer& overlays() {
    static std::unique_ptr<OverlayRenderer> o;
    if (!o) {
        context();
        auto made = OverlayRenderer::create();
        if (!made) {
            ADD_FAILURE() << made.error().message;
            std::abort();
        }
        o = std::make_unique<OverlayRenderer>(std::move(made.value()));
    }
    return *o;
}

// Makes the context current too (every test starts with it).
Camera frontCamera() {
    context();
    return test::lookAt({0, 0, 3}, {0, 0, 0}, 40, kW, kH);
}

// A world point on the plane z that projects to the centre of pixel (px, py).
glm::dvec3 onPixel(const Camera& cam, int px, int py, double z) {
    glm::dvec3 d = test::pixelRay(cam, px, py);
    double t = (z - cam.eye.z) / d.z;
    return cam.eye + t * d;
}

struct Target {
    RenderTarget rt;
    Target() {
        auto r = RenderTarget::create(kW, kH, 1);
        EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
        rt = std::move(r.value());
        rt.bind();
    }
    Image color() {
        EXPECT_TRUE(rt.resolve().ok());
        return rt.readColor();
    }
};

// Clears (renderer pass without a mesh) or draws `mesh` flat-shaded.
void drawBase(const Camera& cam, const GpuMesh* mesh) {
    DrawInputs in;
    in.mesh = mesh;
    in.camera = cam;
    RenderSettings s;
    s.mode = RenderMode::Flat;
    s.clearColor = glm::vec3(0.0f, 0.0f, 0.25f);
    ASSERT_TRUE(renderer().draw(in, s).ok());
}

bool isRed(const Image& img, int px, int py) {
    return test::pixel(img, px, py, 0) > 0.9f && test::pixel(img, px, py, 1) < 0.1f && test::pixel(img, px, py, 2) < 0.1f;
}

TEST(Overlays, LinesLandWhereTheyProject) {
    Camera cam = frontCamera();
    Target t;
    drawBase(cam, nullptr);
    const int row = 10;
    glm::dvec3 a = onPixel(cam, 8, row, 0.0), b = onPixel(cam, 40, row, 0.0);
    std::vector<glm::dvec3> pts = {a, b};
    std::vector<glm::vec4> cols(2, glm::vec4(1, 0, 0, 1));
    auto lines = GpuLines::upload(pts, cols);
    ASSERT_TRUE(lines.ok()) << lines.error().message;
    EXPECT_EQ(lines->numSegments(), 1u);
    ASSERT_TRUE(overlays().drawLines(lines.value(), cam, LineStyle{}, OverlaySettings{}).ok());
    Image img = t.color();
    int onLine = 0, offLine = 0;
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            bool red = isRed(img, x, y);
            bool expected = y == row && x > 8 && x < 40;  // inner pixels of the segment's row
            bool allowed = std::abs(y - row) <= 1 && x >= 7 && x <= 41;
            onLine += expected && red;
            offLine += red && !allowed;
        }
    EXPECT_GE(onLine, 28) << "the segment's row should be red between its ends";
    EXPECT_EQ(offLine, 0) << "red pixels away from the segment";
    // Background untouched far from the line.
    EXPECT_NEAR(test::pixel(img, 5, 40, 2), 0.25f, 1e-3f);
}

TEST(Overlays, LinesRespectTheSurfaceDepth) {
    Camera cam = frontCamera();
    auto quad = GpuMesh::upload(test::quadMesh(2, 0.4, 0.5));  // in front of the line, covering the centre
    ASSERT_TRUE(quad.ok());
    glm::dvec3 a = onPixel(cam, 4, kH / 2, -0.5), b = onPixel(cam, kW - 5, kH / 2, -0.5);
    std::vector<glm::dvec3> pts = {a, b};
    std::vector<glm::vec4> cols(2, glm::vec4(1, 0, 0, 1));
    auto lines = GpuLines::upload(pts, cols);
    ASSERT_TRUE(lines.ok());
    glm::dvec2 q;
    ASSERT_TRUE(cam.project({0.4, 0, 0.5}, q));  // right edge of the quad in pixels
    int quadRight = static_cast<int>(q.x);
    for (bool hiddenOnly : {false, true}) {
        Target t;
        drawBase(cam, &quad.value());
        LineStyle st;
        st.hiddenOnly = hiddenOnly;
        ASSERT_TRUE(overlays().drawLines(lines.value(), cam, st, OverlaySettings{}).ok());
        Image img = t.color();
        // Centre: behind the quad. Near the left end: in front of the empty background.
        EXPECT_EQ(isRed(img, kW / 2, kH / 2), hiddenOnly) << "hiddenOnly " << hiddenOnly;
        EXPECT_EQ(isRed(img, quadRight + 4, kH / 2), !hiddenOnly) << "hiddenOnly " << hiddenOnly;
    }
}

TEST(Overlays, TintColoursExactlyTheTaggedTriangles) {
    Camera cam = frontCamera();
    TessMesh tm = test::quadMesh(1, 0.8, 0.0);  // two triangles: 0 lower-right, 1 upper-left of the diagonal
    ASSERT_EQ(tm.numTriangles(), 2u);
    auto mesh = GpuMesh::upload(tm);
    ASSERT_TRUE(mesh.ok());
    Target plain;
    drawBase(cam, &mesh.value());
    Image before = plain.color();
    Image coverBefore = plain.rt.readCoverage();

    Target t;
    drawBase(cam, &mesh.value());
    std::vector<float> cat = {1.0f, 0.0f};
    auto tint = TriangleTint::upload(cat);
    ASSERT_TRUE(tint.ok());
    std::array<glm::vec4, 4> palette = {glm::vec4(1, 0, 0, 1), glm::vec4(0, 1, 0, 1), glm::vec4(0), glm::vec4(0)};
    ASSERT_TRUE(overlays().drawTint(mesh.value(), tint.value(), cam, palette, OverlaySettings{}).ok());
    Image after = t.color();
    Image coverAfter = t.rt.readCoverage();
    // Triangle 0 is (-h,-h) (h,-h) (h,h): below the diagonal in the picture's
    // lower right. Sample well inside each triangle.
    glm::dvec2 p0, p1;
    ASSERT_TRUE(cam.project({0.5, -0.5, 0}, p0));
    ASSERT_TRUE(cam.project({-0.5, 0.5, 0}, p1));
    int x0 = static_cast<int>(p0.x), y0 = static_cast<int>(p0.y), x1 = static_cast<int>(p1.x), y1 = static_cast<int>(p1.y);
    EXPECT_TRUE(isRed(after, x0, y0));
    EXPECT_FALSE(isRed(before, x0, y0));
    for (int c = 0; c < 3; ++c) EXPECT_EQ(test::pixel(after, x1, y1, c), test::pixel(before, x1, y1, c));
    // Outside the quad nothing changes, and coverage is as the surface wrote it.
    EXPECT_EQ(test::pixel(after, 1, 1, 2), test::pixel(before, 1, 1, 2));
    EXPECT_EQ(coverAfter.texels, coverBefore.texels);

    auto wrong = TriangleTint::upload(std::vector<float>{1.0f});
    ASSERT_TRUE(wrong.ok());
    EXPECT_FALSE(overlays().drawTint(mesh.value(), wrong.value(), cam, palette, OverlaySettings{}).ok());
}

TEST(Overlays, UploadRejectsBadSizes) {
    context();
    std::vector<glm::dvec3> pts(3);
    std::vector<glm::vec4> cols(3);
    EXPECT_FALSE(GpuLines::upload(pts, cols).ok());
    pts.resize(2);
    EXPECT_FALSE(GpuLines::upload(pts, cols).ok());
    auto empty = GpuLines::upload({}, {});
    ASSERT_TRUE(empty.ok());
    EXPECT_EQ(empty->numSegments(), 0u);
}

TEST(RenderSettingsMaps, SwitchedOffAlbedoEqualsNoAlbedoMap) {
    context();
    Camera cam = test::lookAt({0.3, 0.2, 2.5}, {0, 0, 0}, 40, kW, kH);
    auto mesh = GpuMesh::upload(test::quadMesh(4, 0.8, 0.0));
    ASSERT_TRUE(mesh.ok());
    Image checker = test::makeImage(16, 16, 3, [](int x, int y, int c) {
        return ((x / 4 + y / 4) % 2) ? (c == 0 ? 0.9 : 0.2) : 0.4;
    });
    Material withMap, without;
    TextureOptions o;
    o.srgb = true;
    withMap.albedo = std::move(uploadTexture2D(checker, o).value());
    auto draw = [&](const Material& m, bool useAlbedo) {
        DrawInputs in;
        in.mesh = &mesh.value();
        in.material = &m;
        in.camera = cam;
        RenderSettings s;
        s.useAlbedo = useAlbedo;
        OffscreenOptions oo;
        oo.width = kW;
        oo.height = kH;
        auto img = renderOffscreen(renderer(), in, s, oo);
        EXPECT_TRUE(img.ok());
        return img->color;
    };
    Image off = draw(withMap, false), none = draw(without, true), on = draw(withMap, true);
    EXPECT_EQ(off.texels, none.texels);
    EXPECT_NE(on.texels, none.texels);
}

}  // namespace
}  // namespace subdisp
