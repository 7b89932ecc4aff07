// OBJ / PLY / OFF reading: syntax variants, tags, and rejection of bad input.
#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <sys/resource.h>
#include <unistd.h>

#include <glm/geometric.hpp>

#include "core/io_mesh.h"
#include "core/io_write.h"
#include "core/pipeline.h"
#include "core/scene.h"

using namespace subdisp;

namespace {
ControlMesh parseOk(const std::string& text) {
    auto r = parseObj(text, "test.obj");
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
    return r.ok() ? r.value().mesh : ControlMesh{};
}
std::string parseErr(const std::string& text) {
    auto r = parseObj(text, "test.obj");
    EXPECT_FALSE(r.ok());
    return r.ok() ? "" : r.error().message;
}
std::string tempFile(const std::string& name, const std::string& content) {
    auto p = std::filesystem::temp_directory_path() / ("subdisp_test_" + name);
    std::ofstream(p, std::ios::binary) << content;
    return p.string();
}
}  // namespace

TEST(Obj, FaceIndexForms) {
    ControlMesh m = parseOk(
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
        "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
        "f 1/1/1 2/2/1 3/3/1 4/4/1\n"
        "f -4/-4 -3/-3 -1/-1\n");
    ASSERT_EQ(m.numFaces(), 2);
    EXPECT_EQ(m.faceSizes[0], 4);
    EXPECT_EQ(m.faceSizes[1], 3);
    EXPECT_EQ((std::vector<int32_t>{0, 1, 2, 3, 0, 1, 3}), m.faceVerts);
    EXPECT_EQ((std::vector<int32_t>{0, 1, 2, 3, 0, 1, 3}), m.faceUVs);
    EXPECT_EQ(m.faceLines[0], 10);
    EXPECT_EQ(m.faceLines[1], 11);
}

TEST(Obj, PositionOnlyAndNormalOnlyForms) {
    ControlMesh m = parseOk("v 0 0 0\nv 1 0 0\nv 1 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf 1 2 3\n");
    EXPECT_EQ(m.numFaces(), 2);
    EXPECT_FALSE(m.hasUVs());
    EXPECT_TRUE(m.uvs.empty());
}

// Normal indices are not used, but one that points to no "vn" line is a
// broken file, reported like a vertex index (it was accepted silently);
// forward references to later "vn" lines stay legal.
TEST(Obj, NormalIndicesAreRangeChecked) {
    const std::string tri = "v 0 0 0\nv 1 0 0\nv 1 1 0\n";
    EXPECT_EQ(parseErr(tri + "f 1//1 2//1 3//1\n"), "test.obj:4: normal index 1 out of range (0 defined)");
    EXPECT_EQ(parseErr(tri + "vn 0 0 1\nf 1//1 2//2 3//1\nf 1//3 2//1 3//1\n"),
              "test.obj:6: normal index 3 out of range (1 defined)");
    EXPECT_EQ(parseErr(tri + "vn 0 0 1\nf 1//0 2//1 3//1\n"),
              "test.obj:5: normal index 0 is invalid (OBJ indices start at 1)");
    EXPECT_EQ(parseErr(tri + "vn 0 0 1\nf 1//-2 2//1 3//1\n"),
              "test.obj:5: relative normal index -2 points before the first normal (only 1 defined)");
    EXPECT_EQ(parseErr(tri + "vn 0 0 1\nf 1//x 2//1 3//1\n"), "test.obj:5: unparsable normal index 'x'");
    EXPECT_EQ(parseOk(tri + "f 1//2 2//1 3//2\nvn 0 0 1\nvn 0 0 1\n").numFaces(), 1);
}

TEST(Obj, NgonsCommentsContinuationAndToleratedStatements) {
    ControlMesh m = parseOk(
        "# comment\nmtllib x.mtl\no thing\ng group\ns 1\nusemtl m\n"
        "v 1 0 0 # trailing\nv 0.5 0.866 0\nv -0.5 0.866 0\nv -1 0 0\nv -0.5 -0.866 0\nv 0.5 -0.866 0\r\n"
        "f 1 2 3 \\\n 4 5 6\n");
    ASSERT_EQ(m.numFaces(), 1);
    EXPECT_EQ(m.faceSizes[0], 6);
    EXPECT_EQ(m.positions[1].y, 0.866);
}

TEST(Obj, ExponentsSignsAndVertexColours) {
    ControlMesh m = parseOk("v +1e-3 -2.5E2 .5 1 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    EXPECT_DOUBLE_EQ(m.positions[0].x, 1e-3);
    EXPECT_DOUBLE_EQ(m.positions[0].y, -250.0);
    EXPECT_DOUBLE_EQ(m.positions[0].z, 0.5);
}

TEST(Obj, OpenSubdivTags) {
    ControlMesh m = parseOk(
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
        "f 1 2 3 4\nf 2 5 6 3\n"
        "t crease 2/1/0 1 2 3.5\n"
        "t crease 3/2/0 0 1 4 1.0 2.0\n"
        "t corner 1/1/0 5 10\n"
        "t hole 1/0/0 1\n"
        "t interpolateboundary 1/0/0 2\n");
    ASSERT_EQ(m.creases.size(), 3u);
    EXPECT_EQ(m.creases[0].v0, 1);
    EXPECT_EQ(m.creases[0].v1, 2);
    EXPECT_FLOAT_EQ(m.creases[0].sharpness, 3.5f);
    EXPECT_EQ(m.creases[1].v0, 0);
    EXPECT_EQ(m.creases[2].v1, 4);
    EXPECT_FLOAT_EQ(m.creases[2].sharpness, 2.0f);
    ASSERT_EQ(m.corners.size(), 1u);
    EXPECT_EQ(m.corners[0].v, 5);
    EXPECT_EQ(m.holes, std::vector<int32_t>{1});
    EXPECT_EQ(m.boundary, BoundaryInterp::EdgeOnly);
}

TEST(Obj, InterpolateBoundaryCodes) {
    const std::string base = "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n";
    EXPECT_EQ(parseOk(base + "t interpolateboundary 1/0/0 0\n").boundary, BoundaryInterp::None);
    EXPECT_EQ(parseOk(base + "t interpolateboundary 1/0/0 1\n").boundary, BoundaryInterp::EdgeAndCorner);
    EXPECT_EQ(parseOk(base).boundary, BoundaryInterp::EdgeAndCorner);  // documented default
}

TEST(Obj, ForwardReferencesAreResolvedAtTheEnd) {
    ControlMesh m = parseOk("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
    EXPECT_EQ(m.numFaces(), 1);
}

TEST(Obj, BadInputNamesFileAndLine) {
    EXPECT_EQ(parseErr("v 0 0 0\nv 1 x 0\n"), "test.obj:2: unparsable number 'x'");
    EXPECT_EQ(parseErr("v 0 0\n"), "test.obj:1: vertex needs 3 coordinates");
    EXPECT_EQ(parseErr("v 0 0 0\nv 1 0 0\nf 1 2\n"), "test.obj:3: face has 2 vertices (at least 3 needed)");
    EXPECT_EQ(parseErr("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"), "test.obj:4: vertex index 9 out of range (3 vertices)");
    EXPECT_EQ(parseErr("v nan 0 0\n"), "test.obj:1: vertex coordinate is not finite (nan)");
    EXPECT_EQ(parseErr("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n"), "test.obj:4: vertex index 0 is invalid (OBJ indices start at 1)");
    EXPECT_EQ(parseErr("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nt corner 1/1/0 3 1\n"),
              "test.obj:5: tag vertex index 3 out of range (0-based, 3 vertices)");
    EXPECT_EQ(parseErr("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nt hole 1/0/0 4\n"),
              "test.obj:5: hole face index 4 out of range (1 faces)");
    EXPECT_EQ(parseErr("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nt crease 2/1/0 0 1 -1\n"),
              "test.obj:5: crease sharpness is negative");
    EXPECT_EQ(parseErr(""), "test.obj: empty mesh (no vertices, no faces)");
    EXPECT_EQ(parseErr("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2 3/1\n"),
              "test.obj:5: face gives texture coordinates for only some of its vertices");
    EXPECT_NE(parseErr("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3x\n").find("unparsable vertex index '3x'"), std::string::npos);
}

TEST(Obj, LoopNeedsTriangles) {
    MeshReadOptions o;
    o.scheme = Scheme::Loop;
    auto r = parseObj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n", "q.obj", o);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message, "q.obj:5: face has 4 vertices; the Loop scheme needs an all-triangle mesh");
}

TEST(Obj, MissingFileAndBinaryGarbage) {
    auto r = readMesh("/nonexistent/dir/x.obj");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("/nonexistent/dir/x.obj: no such file"), std::string::npos);
    std::string p = tempFile("garbage.obj", std::string("v 1 2 3\n\0\x01\x02", 11));
    auto g = readMesh(p);
    ASSERT_FALSE(g.ok());
    EXPECT_NE(g.error().message.find("NUL bytes"), std::string::npos);
}

TEST(Obj, RealFilesFromOpenSubdivAndSpot) {
    auto spot = readMesh(SUBDISP_MODELS "/spot/spot_control_mesh.obj");
    ASSERT_TRUE(spot.ok()) << spot.error().message;
    EXPECT_EQ(spot->mesh.numVertices(), 188);
    EXPECT_EQ(spot->mesh.numFaces(), 180);
    EXPECT_TRUE(spot->mesh.hasUVs());
    auto car = readMesh(SUBDISP_MODELS "/opensubdiv/catmark_car.obj");
    ASSERT_TRUE(car.ok()) << car.error().message;
    EXPECT_EQ(car->mesh.numFaces(), 1575);
    EXPECT_EQ(car->mesh.creases.size(), 314u);
}

TEST(OpenMeshIo, PlyAndOffKeepEveryFaceEvenNonManifold) {
    // Three triangles on one edge (0-1): OpenMesh's PolyMesh would refuse the
    // third; our importer keeps all three.
    std::string off = "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n";
    auto r = readMesh(tempFile("fin.off", off));
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r->mesh.numFaces(), 3);
    std::string ply =
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
        "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n3 0 2 3\n";
    auto q = readMesh(tempFile("q.ply", ply));
    ASSERT_TRUE(q.ok()) << q.error().message;
    EXPECT_EQ(q->mesh.numFaces(), 2);
    EXPECT_EQ(q->mesh.faceSizes[0], 4);
    EXPECT_EQ((std::vector<int32_t>{0, 1, 2, 3, 0, 2, 3}), q->mesh.faceVerts);
}

// Binary PLY: the face records are read before OpenMesh is given the file
// (a face count of -1 or 2e9 made it allocate gigabytes). A good file of
// either byte order reads as written; a bad count, index, short face or
// trailing data is one error naming the face.
TEST(OpenMeshIo, BinaryPlyFacesAreChecked) {
    auto q = readMesh(SUBDISP_TEST_DATA "/binary_big_endian_quad.ply");
    ASSERT_TRUE(q.ok()) << q.error().message;
    ASSERT_EQ(q->mesh.numFaces(), 1);
    EXPECT_EQ((std::vector<int32_t>{0, 1, 2, 3}), q->mesh.faceVerts);
    ASSERT_EQ(q->mesh.positions.size(), 4u);
    EXPECT_EQ(q->mesh.positions[2], glm::dvec3(1, 1, 0));
    const std::pair<const char*, const char*> bad[] = {
        {"binary_face_count_negative.ply", "face 0 declares -1 vertices"},
        {"binary_face_count_huge.ply", "face 0 declares 2000000000 vertices, more than the file's 235 bytes can hold"},
        {"binary_face_index_out_of_range.ply", "face 0: vertex index 7 out of range (4 vertices)"},
        {"binary_face_short.ply", "truncated: face 0 lists fewer than its 4 vertices"},
        {"binary_trailing_data.ply", "data after the 4 vertices and 1 faces the header declares"},
    };
    for (const auto& [file, what] : bad) {
        auto r = readMesh(std::string(SUBDISP_TEST_DATA "/bad/") + file);
        ASSERT_FALSE(r.ok()) << file;
        EXPECT_NE(r.error().message.find(what), std::string::npos) << r.error().message;
        EXPECT_NE(r.error().message.find(file), std::string::npos) << r.error().message;
    }
}

TEST(OpenMeshIo, BadPlyAndOff) {
    auto t = readMesh(SUBDISP_TEST_DATA "/bad/truncated.ply");
    EXPECT_FALSE(t.ok());
    auto o = readMesh(SUBDISP_TEST_DATA "/bad/index_out_of_range.off");
    EXPECT_FALSE(o.ok());
    auto e = readMesh(tempFile("empty.off", "OFF\n0 0 0\n"));
    EXPECT_FALSE(e.ok());
}

// A UTF-8 byte order mark before the first statement is skipped (it made the
// first "v" an unknown statement, so every index was off by one), and only
// there: elsewhere the bytes are still an error.
TEST(Obj, ByteOrderMarkIsSkipped) {
    const std::string body = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
    auto plain = parseObj(body, "plain.obj");
    auto bom = parseObj("\xEF\xBB\xBF" + body, "bom.obj");
    ASSERT_TRUE(plain.ok() && bom.ok()) << (bom.ok() ? "" : bom.error().message);
    EXPECT_EQ(bom->mesh.numVertices(), 4);
    EXPECT_EQ(bom->mesh.positions, plain->mesh.positions);
    EXPECT_EQ(bom->mesh.faceVerts, plain->mesh.faceVerts);
    auto late = parseObj("v 0 0 0\n\xEF\xBB\xBFv 1 0 0\nv 1 1 0\nf 1 2 3\n", "late.obj");
    EXPECT_FALSE(late.ok() && late->mesh.numVertices() == 3);
}

// Numbers beyond double's range are numbers: 1e-400 underflows to 0, 1e999
// is reported as not finite (both were "unparsable").
TEST(Obj, OutOfRangeNumbersUnderflowOrAreNotFinite) {
    auto small = parseObj("v 0 0 1e-400\nv 1 0 0\nv 1 1 0\nf 1 2 3\n", "small.obj");
    ASSERT_TRUE(small.ok()) << small.error().message;
    EXPECT_EQ(small->mesh.positions[0].z, 0.0);
    auto big = parseObj("v 0 0 1e999\nv 1 0 0\nv 1 1 0\nf 1 2 3\n", "big.obj");
    ASSERT_FALSE(big.ok());
    EXPECT_NE(big.error().message.find("big.obj:1: vertex coordinate is not finite"), std::string::npos)
        << big.error().message;
}

// ASCII OFF is read by subdisp itself (OpenMesh's reader takes no comments,
// no counts on the OFF line and no face colours in plain OFF, and misread
// them silently). Every variant below is the same quad: 4 vertices, one face
// 0 1 2 3, and for STOFF the UVs from the vertex lines' last two values.
TEST(Off, CommentsColoursAndTheirPlacesReadTheSameQuad) {
    const std::string quad = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
    const std::pair<const char*, std::string> cases[] = {
        {"plain", "OFF\n4 1 0\n" + quad + "4 0 1 2 3\n"},
        {"counts on the OFF line", "OFF 4 1 0\n" + quad + "4 0 1 2 3\n"},
        {"comments", "OFF\n# a comment\n4 1 0 # counts\n0 0 0 # v0\n1 0 0\n# between\n1 1 0\n0 1 0\n4 0 1 2 3 # the face\n"},
        {"face colour", "OFF\n4 1 0\n" + quad + "4 0 1 2 3 200 10 10\n"},
        {"COFF", "COFF\n4 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n1 1 0 0 0 255 255\n0 1 0 9 9 9 255\n4 0 1 2 3\n"},
        {"CRLF", "OFF\r\n4 1 0\r\n0 0 0\r\n1 0 0\r\n1 1 0\r\n0 1 0\r\n4 0 1 2 3\r\n"},
        {"STOFF", "STOFF\n4 1 0\n0 0 0 0 0\n1 0 0 0.5 0\n1 1 0 0.5 0.25\n0 1 0 0 0.25\n4 0 1 2 3\n"},
    };
    for (const auto& [name, text] : cases) {
        auto r = readMesh(tempFile("quad.off", text));
        ASSERT_TRUE(r.ok()) << name << ": " << r.error().message;
        const ControlMesh& m = r->mesh;
        EXPECT_EQ(m.numVertices(), 4) << name;
        ASSERT_EQ(m.numFaces(), 1) << name;
        EXPECT_EQ(m.faceVerts, (std::vector<int32_t>{0, 1, 2, 3})) << name;
        EXPECT_EQ(m.positions[2], glm::dvec3(1, 1, 0)) << name;
        if (std::string(name) == "STOFF") {
            ASSERT_EQ(m.uvs.size(), 4u);
            EXPECT_EQ(m.uvs[2], glm::dvec2(0.5, 0.25));
            EXPECT_EQ(m.faceUVs, m.faceVerts);
        } else {
            EXPECT_TRUE(m.uvs.empty()) << name;
        }
    }
    // A short face is an error with its line, not a face read from the next line.
    auto shortFace = readMesh(tempFile("short.off", "OFF\n4 2 0\n" + quad + "4 0 1 2\n3 0 1 2\n"));
    ASSERT_FALSE(shortFace.ok());
    EXPECT_NE(shortFace.error().message.find("short.off:7: face declares 4 vertices but lists 3"), std::string::npos) << shortFace.error().message;
}

// Every PLY layout is checked record by record, not only "vertex element,
// then a face element of the index list": a face that also carries a UV
// list or a scalar before its indices, and an element besides the two
// (found by the thirteenth session's audit: such files went to OpenMesh
// unchecked, which took "abc" for index 0 and allocated 8 GB for a count
// of 2e9). Valid files of each layout read the same quad; each kind of bad
// record is one error naming it.
namespace {
// A PLY of the unit quad (vertices 0..3, one face 0 1 2 3): `faceProps`
// are the face element's property lines, `face` its record's text (ASCII)
// or bytes (binary); `extra` an element after the faces.
std::string plyQuad(const std::string& format, const std::string& faceProps, const std::string& face,
                    const std::string& extraHeader = "", const std::string& extraData = "") {
    std::string h = "ply\nformat " + format + " 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 1\n" + faceProps + extraHeader + "end_header\n";
    const float xyz[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    if (format == "ascii") {
        for (const auto& v : xyz)
            h += std::to_string(static_cast<int>(v[0])) + " " + std::to_string(static_cast<int>(v[1])) + " 0\n";
        return h + face + "\n" + extraData;
    }
    for (const auto& v : xyz) h.append(reinterpret_cast<const char*>(v), sizeof v);
    return h + face + extraData;
}
template <class T>
std::string bytesOf(std::initializer_list<T> values) {
    std::string b;
    for (T v : values) b.append(reinterpret_cast<const char*>(&v), sizeof v);
    return b;
}
}  // namespace

TEST(Ply, EveryLayoutIsCheckedRecordByRecord) {
    const std::string idx = "property list uchar int vertex_indices\n";
    const std::string uvs = "property list uchar float texcoord\n";
    const std::string flags = "property uchar flags\n";
    const std::string edgeHeader = "element edge 1\nproperty int vertex1\nproperty int vertex2\n";
    const std::string quad = std::string(1, '\4') + bytesOf<int32_t>({0, 1, 2, 3});
    const std::pair<const char*, std::string> good[] = {
        {"ascii, a scalar after", plyQuad("ascii", idx + flags, "4 0 1 2 3 7")},
        {"ascii, an edge element", plyQuad("ascii", idx, "4 0 1 2 3", edgeHeader, "0 1\n")},
        {"binary, a scalar after", plyQuad("binary_little_endian", idx + flags, quad + "\7")},
        {"binary, an edge element", plyQuad("binary_little_endian", idx, quad, edgeHeader, bytesOf<int32_t>({0, 1}))},
        {"binary, uint16 counts", plyQuad("binary_little_endian", "property list uint16 int vertex_indices\n",
                                          bytesOf<uint16_t>({4}) + bytesOf<int32_t>({0, 1, 2, 3}))},
    };
    for (const auto& [name, text] : good) {
        auto r = readMesh(tempFile("layout.ply", text));
        ASSERT_TRUE(r.ok()) << name << ": " << r.error().message;
        EXPECT_EQ(r->mesh.faceVerts, (std::vector<int32_t>{0, 1, 2, 3})) << name;
        EXPECT_EQ(r->mesh.positions[2], glm::dvec3(1, 1, 0)) << name;
    }
    const std::string intCountIdx = "property list int int vertex_indices\n";
    // A file whose header ends after a comment (binary).
    std::string commented = plyQuad("binary_little_endian", idx, quad);
    commented.insert(commented.find("end_header"), "comment the data follows\n");
    const std::pair<std::string, std::string> bad[] = {
        {plyQuad("ascii", idx + flags, "4 0 1 abc 3 7"), ":15: vertex index 'abc' is not an integer"},
        {plyQuad("ascii", idx, "4 0 1 abc 3", edgeHeader, "0 1\n"), ":17: vertex index 'abc' is not an integer"},
        {plyQuad("ascii", idx, "4 0 1 2 3 9", edgeHeader, "0 1\n"), ":17: face declares 4 vertices but the line has 1 more values"},
        {plyQuad("ascii", idx + flags, "4 0 1 2 3"), ":15: face line has 5 values, too few for its properties"},
        {plyQuad("ascii", idx, "4 0 1 2 3", edgeHeader, "0 x\n"), ":18: unparsable number 'x'"},
        {plyQuad("ascii", idx, "4 0 1 2 3", edgeHeader, ""), "truncated: header declares 4 vertices and 1 faces but the file has 4 and 1"},
        {plyQuad("ascii", idx, "4 0 1 2 3", edgeHeader, "0 1\n5 5\n"), ":19: data after the 4 vertices and 1 faces the header declares"},
        {plyQuad("ascii", idx + flags, "4 0 1 2 3 99999999999"), ":15: value 99999999999 does not fit the property's type 'uchar'"},
        {plyQuad("ascii", idx + "property float q\n", "4 0 1 2 3 1e39"), ":15: value 1e39 does not fit the property's type 'float'"},
        {plyQuad("ascii", uvs, "4 0 1 2 3"), "the face element has no 'vertex_indices' list"},
        // Lists OpenMesh does not read (it then misreads every later face).
        {plyQuad("ascii", idx + uvs, "4 0 1 2 3 8 0 0 1 0 1 1 0 1"),
         "the 'face' element's list 'texcoord' is not supported (OpenMesh misreads the records after it"},
        {plyQuad("binary_little_endian", idx + uvs, quad + std::string(1, '\10') + bytesOf<float>({0, 0, 1, 0, 1, 1, 0, 1})),
         "the 'face' element's list 'texcoord' is not supported"},
        {plyQuad("ascii", idx, "4 0 1 2 3", "element edge 1\nproperty list uchar int vids\n", "2 0 1\n"),
         "the 'edge' element's list 'vids' is not supported"},
        {plyQuad("ascii", idx, "4 0 1 2 3", "element foo 3\n", ""), "the 'foo' element has no properties"},
        {plyQuad("binary_little_endian", idx, quad, "element foo 99999999999\n", ""), "the 'foo' element has no properties"},
        {plyQuad("binary_little_endian", "property list int int vertex_indices\n" + flags, bytesOf<int32_t>({-5})),
         "face 0 declares -5 vertices"},
        {plyQuad("binary_little_endian", intCountIdx + flags, bytesOf<int32_t>({2000000000, 0, 1, 2, 3})),
         "face 0 declares 2000000000 vertices, more than the file's"},
        {plyQuad("binary_little_endian", flags + idx, "\7" + quad),
         "the face element's 'flags' comes before its 'vertex_indices' list (not supported: put the list first)"},
        {plyQuad("ascii", flags + idx, "7 4 0 1 2 3"),
         "the face element's 'flags' comes before its 'vertex_indices' list"},
        {plyQuad("binary_little_endian", idx + flags, std::string(1, '\4') + bytesOf<int32_t>({0, 1, 2})),
         "truncated: face 0 lists fewer than its 4 vertices"},
        {plyQuad("binary_little_endian", idx + "property double w\n", quad + "\1\2"), "truncated: face 0 is cut short"},
        {plyQuad("binary_little_endian", idx + flags, std::string(1, '\4') + bytesOf<int32_t>({0, 1, 9, 3}) + "\7"),
         "face 0: vertex index 9 out of range (4 vertices)"},
        {plyQuad("binary_little_endian", idx, quad, edgeHeader, bytesOf<int32_t>({0})),
         "truncated: the 1 'edge' records do not fit in the file"},
        {plyQuad("binary_little_endian", idx, quad, edgeHeader, bytesOf<int32_t>({0, 1, 2})),
         "data after the 4 vertices and 1 faces the header declares"},
        {plyQuad("binary_little_endian", "property list float int vertex_indices\n", quad),
         "the count type of the list 'vertex_indices' must be an integer type (not 'float')"},
        {plyQuad("binary_little_endian", "property list ushort int vertex_indices\n",
                 bytesOf<uint16_t>({4}) + bytesOf<int32_t>({0, 1, 2, 3})),
         "the face list's count type 'ushort' is not supported here (use uchar or uint8 or uint16 or int)"},
        {plyQuad("ascii", "property list short int vertex_indices\n", "4 0 1 2 3"),
         "the face list's count type 'short' is not supported here (use uchar or uint8 or int)"},
        {commented, "a binary PLY's 'end_header' must directly follow a property or element line"},
    };
    for (const auto& [text, what] : bad) {
        auto r = readMesh(tempFile("layout_bad.ply", text));
        ASSERT_FALSE(r.ok()) << what;
        EXPECT_NE(r.error().message.find("layout_bad.ply"), std::string::npos) << r.error().message;
        EXPECT_NE(r.error().message.find(what), std::string::npos) << r.error().message;
    }
    // OpenMesh reads vertex coordinates as floats only: an integer x is refused.
    std::string intX = plyQuad("ascii", idx, "4 0 1 2 3");
    intX.replace(intX.find("property float x"), 16, "property int x");
    auto r = readMesh(tempFile("layout_bad.ply", intX));
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("vertex property 'x' has type 'int' (float or double needed)"), std::string::npos)
        << r.error().message;
}

TEST(Ply, ListPropertyOnVerticesIsRefused) {
    auto r = readMesh(tempFile("vlist.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                            "property float z\nproperty list uchar float extra\nelement face 1\n"
                                            "property list uchar int vertex_indices\nend_header\n"
                                            "0 0 0 0\n1 0 0 1 7\n1 1 0 0\n3 0 1 2\n"));
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("a list property on the vertex element is not supported"), std::string::npos)
        << r.error().message;
}

// A scene's light direction has a sense, not a size: a huge one is scaled
// (it overflowed when normalised, and the light was lost from the image),
// a zero one is an error.
TEST(SceneFile, LightDirectionIsScaledOrRejected) {
    auto big = loadScene(tempFile("light_big.json", R"({"mesh": "m.obj", "light": {"direction": [1e308, -1e308, 5e307]}})"));
    ASSERT_TRUE(big.ok()) << big.error().message;
    const glm::dvec3 d = glm::normalize(big->light.direction);
    EXPECT_NEAR(d.x, 2 / 3.0, 1e-12);
    EXPECT_NEAR(d.y, -2 / 3.0, 1e-12);
    EXPECT_NEAR(d.z, 1 / 3.0, 1e-12);
    auto zero = loadScene(tempFile("light_zero.json", R"({"mesh": "m.obj", "light": {"direction": [0, 0, 0]}})"));
    ASSERT_FALSE(zero.ok());
    EXPECT_NE(zero.error().message.find("'light.direction' is zero"), std::string::npos) << zero.error().message;
}

// A scene's camera is an eye and a target, or neither (framed, with "fov"
// alone allowed): one without the other got the default of the other
// (found by the thirteenth session's audit). And a file nested deeper than
// any scene is refused as it is read (40,000 levels took 10 s and 3 GB).
TEST(SceneFile, PartialCamerasAndDeepNestingAreRefused) {
    for (const char* camera : {R"({"eye": [0, 0, 5]})", R"({"target": [3, 0, 0]})", R"({"up": [1, 0, 0]})",
                               R"({"target": [0, 0, 0], "up": [0, 1, 0]})"}) {
        auto r = loadScene(tempFile("partial_camera.json", std::string(R"({"mesh": "m.obj", "camera": )") + camera + "}"));
        ASSERT_FALSE(r.ok()) << camera;
        EXPECT_NE(r.error().message.find("partial_camera.json: 'camera' needs both 'eye' and 'target'"),
                  std::string::npos) << r.error().message;
    }
    auto framed = loadScene(tempFile("framed_camera.json", R"({"mesh": "m.obj", "camera": {"fov": 30}})"));
    ASSERT_TRUE(framed.ok()) << framed.error().message;
    EXPECT_FALSE(framed->camera.given);
    EXPECT_EQ(framed->camera.fov, 30);
    auto full = loadScene(tempFile("full_camera.json", R"({"mesh": "m.obj", "camera": {"eye": [0, 0, 3], "target": [0, 0, 0]}})"));
    ASSERT_TRUE(full.ok()) << full.error().message;
    EXPECT_TRUE(full->camera.given);
    const std::string deep = std::string(40000, '[') + std::string(40000, ']');
    auto d = loadScene(tempFile("deep.json", deep));
    ASSERT_FALSE(d.ok());
    EXPECT_NE(d.error().message.find("deep.json: invalid JSON: nested more than 64 levels deep"), std::string::npos)
        << d.error().message;
    auto deep65 = loadScene(tempFile("deep65.json", "{\"mesh\": \"m.obj\", \"x\": " + std::string(64, '[') +
                                                       std::string(64, ']') + "}"));
    ASSERT_FALSE(deep65.ok());
    EXPECT_NE(deep65.error().message.find("nested more than 64 levels deep"), std::string::npos)
        << deep65.error().message;
    // 64 levels are still read (and then refused for what they are).
    auto ok64 = loadScene(tempFile("deep64.json", "{\"mesh\": \"m.obj\", \"x\": " + std::string(63, '[') +
                                                     std::string(63, ']') + "}"));
    ASSERT_FALSE(ok64.ok());
    EXPECT_NE(ok64.error().message.find("unknown key 'x'"), std::string::npos) << ok64.error().message;
}

// A key given twice in one object is an error naming where (the last one
// used to win silently); the same key in two objects, or in two elements of
// an array, is not a duplicate.
TEST(SceneFile, DuplicateKeysAreRefused) {
    auto top = loadScene(tempFile("dup_top.json", R"({"mesh": "m.obj", "tolerance": 1, "tolerance": 0.25})"));
    ASSERT_FALSE(top.ok());
    EXPECT_NE(top.error().message.find("dup_top.json: duplicate key 'tolerance'"), std::string::npos) << top.error().message;
    auto nested = loadScene(tempFile("dup_nested.json", R"({"mesh": "m.obj", "camera": {"fov": 40, "eye": [0, 0, 3], "fov": 50}})"));
    ASSERT_FALSE(nested.ok());
    EXPECT_NE(nested.error().message.find("duplicate key 'camera.fov'"), std::string::npos) << nested.error().message;
    auto inArray = loadScene(tempFile("dup_array.json", R"({"mesh": "m.obj", "x": [1, {"a": 1}, [2], {"b": 1, "b": 2}]})"));
    ASSERT_FALSE(inArray.ok());
    EXPECT_NE(inArray.error().message.find("duplicate key 'x[3].b'"), std::string::npos) << inArray.error().message;
    auto distinct = loadScene(tempFile("dup_none.json", R"({"mesh": "m.obj", "camera": {"fov": 40}, "light": {"direction": [0, 0, 1]}})"));
    EXPECT_TRUE(distinct.ok()) << distinct.error().message;
}

// A material map on a mesh without texture coordinates is an error, as a
// height map is (every map was sampled at one point, silently).
TEST(SceneFile, MaterialMapsNeedTextureCoordinates) {
    Scene s;
    s.mesh = SUBDISP_TEST_DATA "/quad.obj";
    ASSERT_TRUE(prepareScene(s).ok());
    s.material.normal = SUBDISP_MODELS "/textures/rocks011/Rocks011_1K-JPG_NormalGL.jpg";
    auto ps = prepareScene(s);
    ASSERT_FALSE(ps.ok());
    EXPECT_EQ(ps.error().message, std::string(SUBDISP_TEST_DATA "/quad.obj") +
                                      ": mesh has no texture coordinates (vt), so the material.normal map " +
                                      s.material.normal + " cannot be applied");
}

// An environment map without its type, or under the other kind's key, is
// an error (it was ignored: no environment, or a cube's 'file' unread).
TEST(SceneFile, EnvironmentKeysMatchTheType) {
    auto err = [](const std::string& name, const std::string& env) {
        auto r = loadScene(tempFile(name, R"({"mesh": "m.obj", "environment": )" + env + "}"));
        return r.ok() ? std::string("accepted") : r.error().message;
    };
    EXPECT_NE(err("env_notype.json", R"({"file": "sky.hdr"})").find("'environment.file' needs 'environment.type'"),
              std::string::npos);
    EXPECT_NE(err("env_cube_file.json", R"({"type": "cube", "file": "sky.hdr", "files": ["a","b","c","d","e","f"]})")
                  .find("a cube environment takes 'environment.files' (6 faces), not 'environment.file'"),
              std::string::npos);
    EXPECT_NE(err("env_sphere_files.json", R"({"type": "sphere", "file": "s.png", "files": ["a","b","c","d","e","f"]})")
                  .find("a sphere environment takes 'environment.file', not 'environment.files'"),
              std::string::npos);
    EXPECT_EQ(err("env_ok.json", R"({"type": "equirect", "file": "sky.hdr"})"), "accepted");
    EXPECT_EQ(err("env_none.json", R"({"intensity": 2})"), "accepted");
}

// A closed mesh wound clockwise seen from outside is said to be inside out
// (culling dropped its visible side silently); the same mesh wound
// counter-clockwise, and an open one, are not.
TEST(SceneFile, InsideOutClosedMeshIsSaid) {
    auto warnings = [](const std::string& name) {
        Scene s;
        s.mesh = std::string(SUBDISP_MODELS) + "/opensubdiv/" + name;
        auto ps = prepareScene(s);
        EXPECT_TRUE(ps.ok()) << name;
        int n = 0;
        for (const std::string& w : ps->warnings) n += w.find("is inside out") != std::string::npos;
        return n;
    };
    EXPECT_EQ(warnings("catmark_lefthanded.obj"), 1);
    EXPECT_EQ(warnings("catmark_cube.obj"), 0);
    EXPECT_EQ(warnings("catmark_torus.obj"), 0);
    // The cube with every face reversed.
    std::string cube = "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
                       "f 1 2 3 4\nf 5 8 7 6\nf 1 5 6 2\nf 3 7 8 4\nf 2 6 7 3\nf 4 8 5 1\n";
    Scene s;
    s.mesh = tempFile("inside_out_cube.obj", cube);
    auto ps = prepareScene(s);
    ASSERT_TRUE(ps.ok());
    ASSERT_EQ(ps->warnings.size(), 1u);
    EXPECT_NE(ps->warnings[0].find("inside_out_cube.obj: the closed mesh is inside out"), std::string::npos) << ps->warnings[0];
}

// A write that fails part way (here: beyond the file-size limit, EFBIG, as a
// full disk fails) leaves the older complete file as it was and no partial
// file beside it; a complete write replaces the file.
TEST(Output, AFailedWriteLeavesTheOldFileAndNoPartialFile) {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("subdisp_test_write_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string path = (dir / "out.ply").string();
    ASSERT_TRUE(writeFile(path, std::string("old and complete")).ok());
    const std::string big(1 << 20, 'x');
    rlimit saved{};
    ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &saved), 0);
    rlimit small = saved;
    small.rlim_cur = 64 * 1024;
    auto oldHandler = std::signal(SIGXFSZ, SIG_IGN);  // (the write then fails with EFBIG instead)
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
    Status s = writeFile(path, big);
    setrlimit(RLIMIT_FSIZE, &saved);
    std::signal(SIGXFSZ, oldHandler);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.error().message.find("out.ply: write failed"), std::string::npos) << s.error().message;
    std::ifstream in(path, std::ios::binary);
    std::string back((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_TRUE(back == "old and complete") << "the old file now has " << back.size() << " bytes";
    int files = 0;
    for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file() ? 1 : 0;
    EXPECT_EQ(files, 1) << "a partial file was left in " << dir;
    fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write);
    ASSERT_TRUE(writeFile(path, big).ok());
    EXPECT_EQ(fs::file_size(path), big.size());
    EXPECT_EQ(fs::status(path).permissions(), fs::perms::owner_read | fs::perms::owner_write) << "the older file's mode";
    // Through a symbolic link: its target is written, the link stays.
    const fs::path link = dir / "link.ply";
    fs::create_symlink(path, link);
    ASSERT_TRUE(writeFile(link.string(), std::string("via the link")).ok());
    EXPECT_TRUE(fs::is_symlink(link));
    EXPECT_EQ(fs::file_size(path), 12u);
    fs::remove_all(dir);
}
