// Contexts, RAII objects, shader loading and the errors a user can meet:
// a missing texture, a shader that does not compile (with FILE:LINE after
// #include resolution), a broken shader folder. (No GL context at all is a
// CLI test, tests/cli/render.cmake: it needs a process without EGL.)
#include "render_test_support.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "render/render_target.h"
#include "render/shader.h"

namespace subdisp {
namespace {

namespace fs = std::filesystem;
using test::context;

std::string readFile(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}
void writeFile(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }

// A private copy of the shader folder, to break.
fs::path shaderCopy(const std::string& name) {
    fs::path dir = fs::path(SUBDISP_BINARY_DIR) / "tests" / ("shaders_" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    for (const auto& e : fs::directory_iterator(shaderDirectory())) fs::copy_file(e.path(), dir / e.path().filename());
    return dir;
}

// Line number (1-based) of the first line containing `needle`.
int lineOf(const std::string& text, const std::string& needle) {
    std::istringstream in(text);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n)
        if (line.find(needle) != std::string::npos) return n;
    return -1;
}

TEST(Context, HeadlessGives45Core) {
    GLContext* ctx = context();
    ASSERT_TRUE(ctx);
    EXPECT_NE(ctx->info().backend.find("egl"), std::string::npos);
    EXPECT_GE(epoxy_gl_version(), 45);
    EXPECT_EQ(ctx->window(), nullptr);
}

TEST(GlObjects, MoveOnlyAndEmptyAfterMove) {
    ASSERT_TRUE(context());
    static_assert(!std::is_copy_constructible_v<gl::Buffer>);
    static_assert(!std::is_copy_assignable_v<gl::Texture>);
    static_assert(std::is_nothrow_move_constructible_v<gl::Program>);
    auto b = gl::createBuffer(16, nullptr);
    ASSERT_TRUE(b.ok());
    GLuint name = b->id();
    EXPECT_TRUE(glIsBuffer(name));
    gl::Buffer moved = std::move(b.value());
    EXPECT_EQ(moved.id(), name);
    EXPECT_FALSE(b.value());  // NOLINT: the moved-from owner is empty
    moved.reset();
    EXPECT_FALSE(glIsBuffer(name));
    // A failed allocation is an error, not a half-made object.
    auto rb = gl::createRenderbuffer(GL_RGBA8, 1 << 20, 1 << 20, 0);
    EXPECT_FALSE(rb.ok());
    gl::takeErrors();
}

TEST(RenderTarget, ClearReadbackAndCoverage) {
    ASSERT_TRUE(context());
    auto rt = RenderTarget::create(8, 4, 4);
    ASSERT_TRUE(rt.ok()) << rt.error().message;
    rt->bind();
    const float c[4] = {0.25f, 0.5f, 0.75f, 1.0f};
    glClearBufferfv(GL_COLOR, 0, c);
    ASSERT_TRUE(rt->resolve().ok());
    Image img = rt->readColor();
    EXPECT_EQ(img.width, 8);
    EXPECT_EQ(img.height, 4);
    EXPECT_NEAR(img.at(3, 2, 1), 0.5f, 1e-3);
    EXPECT_FALSE(RenderTarget::create(0, 4, 1).ok());
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

// The samples a target reports are those the driver allocated, which may be
// more than asked (the smallest count it has of at least that many:
// llvmpipe gives 4 for 2 or 3), not the number asked for; a failure names
// the size and the samples.
TEST(RenderTarget, ReportsTheSamplesTheDriverGave) {
    ASSERT_TRUE(context());
    GLint maxSamples = 1;
    glGetIntegerv(GL_MAX_SAMPLES, &maxSamples);
    for (int asked = 2; asked <= std::min(maxSamples, 8); ++asked) {
        auto rb = gl::createRenderbuffer(GL_RGBA16F, 8, 4, asked);
        ASSERT_TRUE(rb.ok());
        GLint driver = 0;
        glGetNamedRenderbufferParameteriv(rb->id(), GL_RENDERBUFFER_SAMPLES, &driver);
        auto rt = RenderTarget::create(8, 4, asked);
        ASSERT_TRUE(rt.ok()) << rt.error().message;
        EXPECT_EQ(rt->samples(), driver) << "asked for " << asked;
        EXPECT_GE(rt->samples(), asked);
    }
    auto one = RenderTarget::create(8, 4, 1);
    ASSERT_TRUE(one.ok());
    EXPECT_EQ(one->samples(), 1);
    GLint maxSize = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxSize);
    auto huge = RenderTarget::create(maxSize + 1, 4, 1);
    ASSERT_FALSE(huge.ok());
    gl::takeErrors();
}

TEST(ShaderSource, IncludesAreResolvedOnceWithLineDirectives) {
    fs::path dir = fs::path(SUBDISP_BINARY_DIR) / "tests" / "shader_src";
    fs::remove_all(dir);
    fs::create_directories(dir);
    writeFile(dir / "main.frag", "#version 450 core\n#include \"a.glsl\"\n#include \"a.glsl\"\nvoid main() {}\n");
    writeFile(dir / "a.glsl", "float a() { return 1.0; }\n#include \"b.glsl\"\n");
    writeFile(dir / "b.glsl", "#include \"a.glsl\"\nfloat b() { return 2.0; }\n");
    auto src = loadShaderSource(dir.string(), "main.frag", {{"FOO", "3"}, {"BAR", ""}});
    ASSERT_TRUE(src.ok()) << src.error().message;
    const std::string& t = src->text;
    EXPECT_EQ(t.rfind("#version 450 core\n#define FOO 3\n#define BAR\n#line 2 0\n", 0), 0u) << t;
    EXPECT_EQ(src->files.size(), 3u);  // main, a, b: each once (cycle a -> b -> a is harmless)
    EXPECT_NE(t.find("#line 1 1\nfloat a()"), std::string::npos) << t;
    EXPECT_NE(t.find("#line 1 2\n"), std::string::npos);
    size_t first = t.find("float a()");
    ASSERT_NE(first, std::string::npos) << t;
    EXPECT_EQ(t.find("float a()", first + 1), std::string::npos) << "a.glsl included twice";
    // Back in main.frag after the include: line 3.
    EXPECT_NE(t.find("#line 3 0\n"), std::string::npos) << t;

    writeFile(dir / "bad.frag", "#version 450 core\n\n#include \"missing.glsl\"\n");
    auto bad = loadShaderSource(dir.string(), "bad.frag", {});
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().message.find("bad.frag:3: cannot include \"missing.glsl\""), std::string::npos)
        << bad.error().message;

    writeFile(dir / "noversion.frag", "void main() {}\n");
    auto nv = loadShaderSource(dir.string(), "noversion.frag", {});
    ASSERT_FALSE(nv.ok());
    EXPECT_NE(nv.error().message.find("noversion.frag:1: the first directive must be #version"), std::string::npos)
        << nv.error().message;
}

TEST(ShaderSource, LogPositionsMapToFiles) {
    ShaderSource s;
    s.files = {"/x/surface.frag", "/x/parallax.glsl"};
    EXPECT_EQ(mapShaderLog("1:17(3): error: syntax error", s), "/x/parallax.glsl:17: error: syntax error");
    EXPECT_EQ(mapShaderLog("0(5) : error C1008: undefined variable", s),
              "/x/surface.frag:5: error C1008: undefined variable");
    EXPECT_EQ(mapShaderLog("no position here", s), "no position here");
}

// A compile error inside an included file is reported at that file's line.
TEST(ShaderErrors, BrokenIncludeNamesFileAndLine) {
    ASSERT_TRUE(context());
    fs::path dir = shaderCopy("broken_include");
    std::string text = readFile(dir / "shading_blinn_phong.glsl");
    int line = lineOf(text, "vec3 blinnPhongLight(");
    ASSERT_GT(line, 0);
    // Break the line after the function's opening line.
    std::istringstream in(text);
    std::string out, l;
    for (int n = 1; std::getline(in, l); ++n) out += (n == line + 1 ? "    this is not glsl;" : l) + "\n";
    writeFile(dir / "shading_blinn_phong.glsl", out);
    RendererOptions o;
    o.shaderDir = dir.string();
    auto r = Renderer::create(o);
    ASSERT_FALSE(r.ok());
    std::string want = (dir / "shading_blinn_phong.glsl").string() + ":" + std::to_string(line + 1) + ":";
    EXPECT_NE(r.error().message.find(want), std::string::npos) << r.error().message << "\nwanted " << want;
    EXPECT_EQ(r.error().message.find('\n'), std::string::npos) << "one line";
}

// The environment variable moves the shader folder (relocated installs).
TEST(ShaderErrors, EnvironmentVariableSelectsTheFolder) {
    ASSERT_TRUE(context());
    fs::path dir = shaderCopy("broken_main");
    std::string text = readFile(dir / "background.frag");
    int line = lineOf(text, "void main()");
    ASSERT_GT(line, 0);
    writeFile(dir / "background.frag", text + "\nundefined_function_here();\n");
    int bad = lineOf(readFile(dir / "background.frag"), "undefined_function_here");
    const char* old = std::getenv("SUBDISP_SHADER_DIR");
    std::string saved = old ? old : "";
    setenv("SUBDISP_SHADER_DIR", dir.c_str(), 1);
    EXPECT_EQ(shaderDirectory(), dir.string());
    auto r = Renderer::create();
    if (old) setenv("SUBDISP_SHADER_DIR", saved.c_str(), 1);
    else unsetenv("SUBDISP_SHADER_DIR");
    ASSERT_FALSE(r.ok());
    std::string want = (dir / "background.frag").string() + ":" + std::to_string(bad) + ":";
    EXPECT_NE(r.error().message.find(want), std::string::npos) << r.error().message << "\nwanted " << want;
    // A folder without the shaders says so.
    RendererOptions o;
    o.shaderDir = (dir / "nowhere").string();
    auto missing = Renderer::create(o);
    ASSERT_FALSE(missing.ok());
    EXPECT_NE(missing.error().message.find("cannot read shader"), std::string::npos) << missing.error().message;
}

TEST(AssetErrors, MissingTextureNamesFileAndRole) {
    ASSERT_TRUE(context());
    SceneMaterial m;
    m.albedo = SUBDISP_MODELS "/textures/rocks011/Rocks011_1K-JPG_Color.jpg";
    m.normal = "/nonexistent/normal.png";
    auto mat = Material::load(m);
    ASSERT_FALSE(mat.ok());
    EXPECT_EQ(mat.error().message, "/nonexistent/normal.png: no such file (material.normal)");
    SceneEnvironment e;
    e.type = "equirect";
    e.file = "/nonexistent/sky.hdr";
    auto env = Environment::load(e);
    ASSERT_FALSE(env.ok());
    EXPECT_EQ(env.error().message, "/nonexistent/sky.hdr: no such file (environment.file)");
    // Cube faces must be square and alike.
    std::array<Image, 6> faces;
    for (int k = 0; k < 6; ++k) faces[k] = test::makeImage(8, k == 3 ? 4 : 8, 3, [](int, int, int) { return 0.5; });
    auto cube = Environment::fromCube(faces, {});
    ASSERT_FALSE(cube.ok());
    EXPECT_NE(cube.error().message.find("square"), std::string::npos);
}

// A grey picture is not a normal map: it spread into (g, g, g) normals.
TEST(AssetErrors, GreyNormalMapIsRefused) {
    ASSERT_TRUE(context());
    const std::string path = (std::filesystem::temp_directory_path() / "subdisp_grey_normal.png").string();
    Image grey = test::makeImage(4, 4, 1, [](int, int, int) { return 0.5; });
    ASSERT_TRUE(saveImage(grey, path).ok());
    SceneMaterial m;
    m.normal = path;
    auto mat = Material::load(m);
    ASSERT_FALSE(mat.ok());
    EXPECT_EQ(mat.error().message, path + ": a normal map needs 3 channels (RGB: x, y, z), this one has 1 (material.normal)");
}

TEST(Window, GlfwWithoutDisplayFailsCleanly) {
    // Only meaningful without an X server; with one (Xvfb) a window is made.
    if (std::getenv("DISPLAY") && *std::getenv("DISPLAY")) GTEST_SKIP() << "DISPLAY is set";
    WindowOptions w;
    w.visible = false;
    auto win = createWindowContext(w);
    ASSERT_FALSE(win.ok());
    EXPECT_NE(win.error().message.find("GLFW"), std::string::npos);
    context()->makeCurrent();
}

}  // namespace
}  // namespace subdisp
