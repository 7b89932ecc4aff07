// Replays the fuzzers' seed corpus (tests/fuzz/corpus/<target>/) and every
// input a fuzzer ever crashed on (tests/fuzz/regressions/<target>/) through
// the same bodies the libFuzzer targets run (tests/fuzz/fuzz_targets.h), in
// every build: a regression stays fixed without clang. The regressions also
// get their specific outcome checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include <sys/resource.h>

#define SUBDISP_FUZZ_IN_GTEST 1
#include "fuzz/fuzz_targets.h"

using namespace subdisp;
namespace fs = std::filesystem;

namespace {
const std::string kFuzzDir = SUBDISP_TEST_DATA "/../fuzz";

std::vector<uint8_t> bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Runs `body` on every file of corpus/<target> and regressions/<target>;
// returns how many there were.
int replay(const std::string& target, void (*body)(const uint8_t*, size_t)) {
    int n = 0;
    for (const char* kind : {"corpus", "regressions"}) {
        fs::path d = fs::path(kFuzzDir) / kind / target;
        if (!fs::exists(d)) continue;
        for (const auto& e : fs::directory_iterator(d)) {
            if (!e.is_regular_file() || e.path().filename().string()[0] == '.') continue;
            SCOPED_TRACE(e.path().string());
            std::vector<uint8_t> b = bytes(e.path());
            body(b.data(), b.size());
            ++n;
        }
    }
    return n;
}
}  // namespace

TEST(FuzzCorpus, Obj) { EXPECT_GE(replay("obj", fuzz::obj), 30); }
TEST(FuzzCorpus, Scene) { EXPECT_GE(replay("scene", fuzz::scene), 10); }
TEST(FuzzCorpus, Image) { EXPECT_GE(replay("image", fuzz::image), 15); }
TEST(FuzzCorpus, Mesh) { EXPECT_GE(replay("mesh", fuzz::mesh), 20); }

// fuzz_scene: a number beyond double (1e999 and the like) made nlohmann throw
// out_of_range, not parse_error, and loadScene() let it escape: std::terminate,
// `subdisp tessellate --scene` died with SIGABRT.
TEST(FuzzRegressions, SceneNumberOverflowIsOneError) {
    auto r = loadScene(kFuzzDir + "/regressions/scene/number_overflow_terminate.json");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("number_overflow_terminate.json: invalid JSON: number overflow parsing"),
              std::string::npos)
        << r.error().message;
}

// Found by fuzz_scene: an unknown key holding a newline ("r\n") was quoted
// verbatim, so the error was two lines. makeError() now escapes control
// characters in every message.
TEST(FuzzRegressions, ControlCharactersInAQuotedKeyAreEscaped) {
    auto r = loadScene(kFuzzDir + "/regressions/scene/unknown_key_with_newline.json");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("unknown_key_with_newline.json: unknown key 'r\\n\\x01x'"), std::string::npos)
        << r.error().message;
    EXPECT_EQ(r.error().message.find('\n'), std::string::npos);
    EXPECT_EQ(makeError("a\tb.obj", 3, "x\x7f").message, "a\\tb.obj:3: x\\x7f");
    // Bytes that are not well-formed UTF-8 are escaped too (a 0xff in a
    // scene file reached the terminal raw; the thirteenth session's audit);
    // well-formed UTF-8 is not: a 2-, 3- and 4-byte character, then a lone
    // continuation byte, a truncated sequence, an overlong form, a surrogate.
    EXPECT_EQ(makeError("mod\xc3\xa8le.obj", "\xe2\x82\xac \xf0\x9f\x98\x80 \xff\xfe").message,
              "mod\xc3\xa8le.obj: \xe2\x82\xac \xf0\x9f\x98\x80 \\xff\\xfe");
    EXPECT_EQ(makeError("", "\x80 \xe2\x82 \xc0\xaf \xed\xa0\x80").message,
              "\\x80 \\xe2\\x82 \\xc0\\xaf \\xed\\xa0\\x80");
    // ... and so are the characters that would still break or reorder the
    // line: a C1 control (NEL), the line separator, a bidi override.
    EXPECT_EQ(makeError("", "a\xc2\x85 b\xe2\x80\xa8 c\xe2\x80\xae d\xc2\xa0").message,
              "a\\xc2\\x85 b\\xe2\\x80\\xa8 c\\xe2\\x80\\xae d\xc2\xa0");
}

// Found while fuzzing fuzz_obj: a sharpness beyond float's range (1e300) was
// converted to float (undefined; inf in practice) and then rejected with the
// wrong message "crease references a vertex out of range". Sharpness >= 10
// means infinitely sharp, so it is clamped to 10.
TEST(FuzzRegressions, SharpnessBeyondFloatIsInfinitelySharp) {
    auto r = readMesh(kFuzzDir + "/regressions/obj/sharpness_beyond_float.obj");
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_EQ(r->mesh.creases.size(), 1u);
    EXPECT_EQ(r->mesh.creases[0].sharpness, 10.0f);
    ASSERT_EQ(r->mesh.corners.size(), 1u);
    EXPECT_EQ(r->mesh.corners[0].sharpness, 10.0f);
    ControlMesh m = r->mesh;
    m.creases[0].sharpness = std::numeric_limits<float>::infinity();
    Status st = validate(m);
    ASSERT_FALSE(st.ok());
    EXPECT_NE(st.error().message.find("crease sharpness is negative or not finite"), std::string::npos);
}

// Found by fuzz_obj: a tag's string count far beyond its arguments
// (1/0/02540378443837) made the parser append empty strings until malloc
// failed (out of memory after ~13 s under ASan). Now one error line.
TEST(FuzzRegressions, TagCountsBeyondTheArgumentsAreOneError) {
    auto r = readMesh(kFuzzDir + "/regressions/obj/tag_string_count_huge.obj");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("tag_string_count_huge.obj:8: tag 'interpolateboundary' has fewer arguments than its counts say"),
              std::string::npos)
        << r.error().message;
    EXPECT_EQ(r.error().message.find('\n'), std::string::npos);
    // The same for integers and numbers.
    for (const char* text : {"v 0 0 0\nt corner 3/1/0 0 1\n", "v 0 0 0\nt corner 1/2/0 0 1\n"}) {
        auto p = parseObj(text, "short.obj", {});
        ASSERT_FALSE(p.ok());
        EXPECT_NE(p.error().message.find("short.obj:2: tag 'corner' has fewer arguments than its counts say"),
                  std::string::npos)
            << p.error().message;
    }
}

// Found by fuzz_obj: one `vt` value used at every corner of two quads around
// a valence-2 vertex made OpenSubdiv 3.5.0's Bfr read outside the UV array
// (SEGV in Surface::GatherControlPoints). A value shared between vertices is
// now split into one per vertex (splitSharedUVs) before Far sees it. (The
// fuzzer's own input, shared_uv_valence2_segv.obj, has NUL bytes readMesh
// refuses; FuzzCorpus.Obj replays it through parseObj.)
TEST(FuzzRegressions, AUVValueSharedBetweenVerticesIsSplit) {
    for (const char* name : {"shared_uv_valence2_minimal.obj"}) {
        auto r = readMesh(kFuzzDir + "/regressions/obj/" + name);
        ASSERT_TRUE(r.ok()) << r.error().message;
        auto sd = Subdivision::create(r->mesh);
        ASSERT_TRUE(sd.ok()) << sd.error().message;
        const ControlMesh& m = sd.value()->mesh();
        // One value per vertex, and every corner still sees the file's UV.
        std::vector<int32_t> owner(m.uvs.size(), -1);
        for (size_t c = 0; c < m.faceUVs.size(); ++c) {
            int32_t& o = owner[m.faceUVs[c]];
            if (o < 0) o = m.faceVerts[c];
            EXPECT_EQ(o, m.faceVerts[c]) << name << " corner " << c;
            EXPECT_EQ(m.uvs[m.faceUVs[c]], r->mesh.uvs[r->mesh.faceUVs[c]]);
        }
        std::vector<int32_t> used(m.faceVerts.begin(), m.faceVerts.end());
        std::sort(used.begin(), used.end());
        EXPECT_EQ(m.uvs.size(), static_cast<size_t>(std::unique(used.begin(), used.end()) - used.begin()))
            << name;  // one value for each vertex a face uses
        TessMesh tm = tessellate(*sd.value(), uniformRates(*sd.value(), 3), Displacement{});
        EXPECT_GT(tm.numTriangles(), 0u);
        EXPECT_TRUE(allFinite(tm)) << name;
    }
    // The common case is left alone: a value per vertex already.
    auto q0 = readMesh(std::string(SUBDISP_MODELS) + "/opensubdiv/catmark_fvar_bound1.obj");
    ASSERT_TRUE(q0.ok());
    ControlMesh q = q0->mesh;
    const auto uvs = q.uvs;
    EXPECT_EQ(splitSharedUVs(q), 0);
    EXPECT_EQ(q.uvs, uvs);
}

// Found by fuzz_obj: two faces sharing both edges at a corner inside a
// non-manifold vertex (a valence-2 fan; the vertex as a whole has four
// edges), with a boundary and creases on those edges, made OpenSubdiv
// 3.5.0's Bfr crash (SEGV in Vtr::Level::findEdge under
// IrregularPatchBuilder::Build) -- the valence-2 bug bfrUnsafeFaces()
// already refuses, which now also looks for such fans. One error line.
TEST(FuzzRegressions, AValence2FanInANonManifoldVertexIsRefused) {
    auto r = readMesh(kFuzzDir + "/regressions/obj/val2_fan_nonmanifold_crease_minimal.obj");
    ASSERT_TRUE(r.ok()) << r.error().message;
    auto sd = Subdivision::create(r->mesh);
    ASSERT_FALSE(sd.ok());
    EXPECT_NE(sd.error().message.find("val2_fan_nonmanifold_crease_minimal.obj: faces 1, 2: a valence-2"),
              std::string::npos)
        << sd.error().message;
    EXPECT_EQ(sd.error().message.find('\n'), std::string::npos);
    // Without the creases Bfr evaluates it, and it is accepted.
    ControlMesh m = r->mesh;
    m.creases.clear();
    auto ok = Subdivision::create(m);
    ASSERT_TRUE(ok.ok()) << ok.error().message;
    TessMesh tm = tessellate(*ok.value(), uniformRates(*ok.value(), 3), Displacement{});
    EXPECT_TRUE(allFinite(tm));
    EXPECT_GT(tm.numTriangles(), 0u);
}

// Found by fuzz_mesh (libFuzzer: timeout, 27 s under ASan): an ASCII PLY
// whose header declares, besides its vertices, an unknown element 'fac/' of
// 2,030,971,788 records in a 345-byte file. Only vertex-then-face files had
// their records checked, so OpenMesh's reader looped over the missing
// records. Every ASCII element's count is now bounded by the file's size
// (a property is at least a token and a separator): one error line.
TEST(FuzzRegressions, AnAsciiPlyCannotDeclareMoreRecordsThanTheFileHolds) {
    std::vector<uint8_t> b = bytes(kFuzzDir + "/regressions/mesh/ply_ascii_unknown_element_huge_count_slow.ply");
    ASSERT_GT(b.size(), 1u);
    ASSERT_EQ(b[0] % 2, 0);  // the fuzz target's extension byte: .ply
    const std::string path = (fs::temp_directory_path() / "subdisp_ply_huge_element.ply").string();
    auto write = [&](const char* data, size_t n) {
        std::ofstream out(path, std::ios::binary);
        out.write(data, static_cast<std::streamsize>(n));
    };
    write(reinterpret_cast<const char*>(b.data()) + 1, b.size() - 1);
    auto r = readMesh(path);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("subdisp_ply_huge_element.ply: header declares 2030971788 'fac/' records, more "
                                     "than the file's 345 bytes can hold"),
              std::string::npos)
        << r.error().message;
    EXPECT_EQ(r.error().message.find('\n'), std::string::npos);
    // The bound is one no real file breaks: the tightest ASCII records (one
    // character a value, one separator, no newline at the end) read, and one
    // record more than the file holds does not.
    const std::string header = "ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
                               "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    const std::string records = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2";
    char h[256];
    std::snprintf(h, sizeof h, header.c_str(), 3);
    const std::string tight = h + records;
    write(tight.data(), tight.size());
    auto ok = readMesh(path);
    ASSERT_TRUE(ok.ok()) << ok.error().message;
    EXPECT_EQ(ok->mesh.numVertices(), 3);
    EXPECT_EQ(ok->mesh.numFaces(), 1);
    std::snprintf(h, sizeof h, header.c_str(), static_cast<int>(tight.size()));  // 6 bytes a record claimed
    const std::string claims = h + records;
    write(claims.data(), claims.size());
    auto bad = readMesh(path);
    std::remove(path.c_str());
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().message.find("'vertex' records, more than the file's"), std::string::npos)
        << bad.error().message;
}

// Found by fuzz_image (libFuzzer: out-of-memory, 2.2 GB): 631 bytes of
// OpenEXR whose header declares a string attribute of 1.9 GB. OpenEXR 3.1
// allocates a string attribute's declared size before reading it, inside
// OpenImageIO's open(). checkImageHeader(), which loadImage() runs first,
// refuses the header: one error line, and nothing near the claim allocated.
TEST(FuzzRegressions, AnExrHeaderCannotClaimMoreThanTheFileHolds) {
    std::vector<uint8_t> b = bytes(kFuzzDir + "/regressions/image/exr_string_attribute_claims_1.9gb.bin");
    ASSERT_GT(b.size(), 9u);
    ASSERT_EQ(b[0] % 10, 3);  // the fuzz target's extension byte: .exr
    const std::string path = (fs::temp_directory_path() / "subdisp_exr_claims.exr").string();
    {
        std::ofstream out(path, std::ios::binary);
        out.write(reinterpret_cast<const char*>(b.data()) + 1, static_cast<std::streamsize>(b.size() - 1));
    }
    rusage before{}, after{};
    getrusage(RUSAGE_SELF, &before);
    auto img = loadImage(path);
    // readImageHeader (the fuzz target's size check before loadImage) makes
    // the same refusal, before OpenImageIO's open() sees the file.
    auto head = readImageHeader(path);
    getrusage(RUSAGE_SELF, &after);
    std::remove(path.c_str());
    ASSERT_FALSE(img.ok());
    ASSERT_FALSE(head.ok());
    for (const std::string& msg : {img.error().message, head.error().message}) {
        EXPECT_NE(msg.find("subdisp_exr_claims.exr: malformed OpenEXR header: attribute '"), std::string::npos) << msg;
        EXPECT_NE(msg.find("bytes, the file has "), std::string::npos) << msg;
        EXPECT_EQ(msg.find('\n'), std::string::npos);
    }
    EXPECT_LT(after.ru_maxrss - before.ru_maxrss, 256 * 1024) << "KiB more peak memory";  // the claim: 1.9 GB
}

// A well-formed OpenEXR file passes the header check and reads back.
TEST(FuzzRegressions, AWellFormedExrPassesTheHeaderCheck) {
    Image img;
    img.width = 8;
    img.height = 4;
    img.channels = 3;
    img.texels.resize(8 * 4 * 3);
    for (size_t i = 0; i < img.texels.size(); ++i) img.texels[i] = 0.25f * static_cast<float>(i % 7);
    const std::string path = (fs::temp_directory_path() / "subdisp_exr_ok.exr").string();
    ASSERT_TRUE(saveImage(img, path).ok());
    EXPECT_TRUE(checkImageHeader(path).ok());
    auto back = loadImage(path);
    std::remove(path.c_str());
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(back->texels, img.texels);
    // Cut inside its header, it is refused by the check, not by the decoder.
    std::vector<uint8_t> whole;
    {
        ASSERT_TRUE(saveImage(img, path).ok());
        whole = bytes(path);
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(whole.data()), 40);
    }
    auto cut = checkImageHeader(path);
    std::remove(path.c_str());
    ASSERT_FALSE(cut.ok());
    EXPECT_NE(cut.error().message.find("malformed OpenEXR header"), std::string::npos) << cut.error().message;
}
