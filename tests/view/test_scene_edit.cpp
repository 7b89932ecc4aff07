// Dropped files (src/apps/subdisp-view/scene_edit.h): what each kind of file
// changes in the scene, and the one-line errors for the others.
#include <gtest/gtest.h>

#include "scene_edit.h"

namespace subdisp::view {
namespace {

TEST(SceneEdit, ClassifiesByExtension) {
    EXPECT_EQ(classifyDrop("a/b/torus.obj"), DropKind::Mesh);
    EXPECT_EQ(classifyDrop("X.PLY"), DropKind::Mesh);
    EXPECT_EQ(classifyDrop("h.Jpeg"), DropKind::Image);
    EXPECT_EQ(classifyDrop("h.exr"), DropKind::Image);
    EXPECT_EQ(classifyDrop("s.json"), DropKind::Scene);
    EXPECT_EQ(classifyDrop("notes.txt"), DropKind::Unknown);
    EXPECT_EQ(classifyDrop("noext"), DropKind::Unknown);
    // Only the formats readMesh() reads (.stl and .om were called meshes,
    // then refused by the reader).
    EXPECT_EQ(classifyDrop("part.stl"), DropKind::Unknown);
    EXPECT_EQ(classifyDrop("part.om"), DropKind::Unknown);
}

TEST(SceneEdit, MeshDropKeepsEverythingElse) {
    Scene s;
    s.height.map = "/some/height.png";
    s.height.scale = 0.3;
    auto r = sceneWithDrop(s, SUBDISP_MODELS "/opensubdiv/catmark_cube.obj", Bounds3{});
    ASSERT_TRUE(r.ok());
    EXPECT_NE(r->mesh.find("catmark_cube.obj"), std::string::npos);
    EXPECT_EQ(r->mesh.front(), '/');
    EXPECT_EQ(r->height.map, s.height.map);
    EXPECT_EQ(r->height.scale, 0.3);
}

TEST(SceneEdit, ImageDropOnAnUndisplacedSceneGetsAScale) {
    Bounds3 b;
    b.extend({0, 0, 0});
    b.extend({3, 4, 0});  // diagonal 5
    Scene s;
    const std::string img = SUBDISP_MODELS "/textures/rocks011/Rocks011_1K-JPG_Displacement.jpg";
    auto r = sceneWithDrop(s, img, b);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->height.map, img);
    EXPECT_DOUBLE_EQ(r->height.scale, 0.1);
    EXPECT_EQ(r->height.midlevel, 0.5);
    s.height.map = "/old.png";
    s.height.scale = 0.07;
    s.height.midlevel = 0.2;
    auto k = sceneWithDrop(s, img, b);
    ASSERT_TRUE(k.ok());
    EXPECT_EQ(k->height.scale, 0.07);
    EXPECT_EQ(k->height.midlevel, 0.2);
}

TEST(SceneEdit, ErrorsNameTheFile) {
    auto missing = sceneWithDrop(Scene{}, "/nonexistent/x.obj", Bounds3{});
    ASSERT_FALSE(missing.ok());
    EXPECT_EQ(missing.error().message, "/nonexistent/x.obj: no such file");
    auto unknown = sceneWithDrop(Scene{}, SUBDISP_MODELS "/LICENSES.md", Bounds3{});
    ASSERT_FALSE(unknown.ok());
    EXPECT_NE(unknown.error().message.find("LICENSES.md: not a mesh (.obj .ply .off), an image"), std::string::npos)
        << unknown.error().message;
    auto scene = sceneWithDrop(Scene{}, SUBDISP_MODELS "/default_scene.json", Bounds3{});
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    EXPECT_NE(scene->mesh.find("catmark_torus.obj"), std::string::npos);
}

}  // namespace
}  // namespace subdisp::view
