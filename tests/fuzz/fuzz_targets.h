// The bodies of the libFuzzer targets (tests/fuzz/fuzz_*.cpp), shared with
// test_fuzz_corpus.cpp, which replays the checked-in seed corpus and every
// crash the fuzzers found (tests/fuzz/regressions/) in the ordinary test
// run, with or without clang.
//
// Each body feeds bytes to a loader and checks the loader's contract: it
// returns a value or one Error line (no newline) -- it never crashes,
// throws, or loops. Whatever loads is pushed one stage further on small
// inputs (OBJ: topology and a rate-2 tessellation; images: height map and
// samples) so that the stages behind the loaders see odd input too.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <string_view>

#include <unistd.h>

#include "core/image.h"
#include "core/io_mesh.h"
#include "core/scene.h"
#include "core/subdivision.h"
#include "core/tessellate.h"
#include "core/texture.h"

namespace subdisp::fuzz {

// A broken contract is a crash the fuzzer reports; replayed under gtest
// (SUBDISP_FUZZ_IN_GTEST) it is a test failure.
inline void require(bool ok, const char* what, const std::string& detail = {}) {
    if (ok) return;
#ifdef SUBDISP_FUZZ_IN_GTEST
    ADD_FAILURE() << "fuzz contract broken: " << what << " " << detail;
#else
    std::fprintf(stderr, "fuzz contract broken: %s %s\n", what, detail.c_str());
    std::abort();
#endif
}

inline void oneLine(const Error& e) { require(!e.message.empty() && e.message.find('\n') == std::string::npos, "error is not one line:", e.message); }

// A file of this process only (the loaders under test read paths).
inline std::string scratch(const char* ext) {
    return "/tmp/subdisp_fuzz_" + std::to_string(::getpid()) + ext;
}
inline void writeFile(const std::string& path, const uint8_t* data, size_t size) {
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

// OBJ text. The first byte picks the scheme (so Loop's rules are fuzzed too).
inline void obj(const uint8_t* data, size_t size) {
    MeshReadOptions o;
    if (size > 0) o.scheme = data[0] % 3 == 1 ? Scheme::Loop : data[0] % 3 == 2 ? Scheme::Bilinear : Scheme::Catmark;
    auto r = parseObj(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.obj", o);
    if (!r.ok()) return oneLine(r.error());
    const ControlMesh& m = r->mesh;
    require(validate(m).ok(), "parseObj returned a mesh validate() rejects");
    for (const std::string& w : r->warnings) require(w.find('\n') == std::string::npos, "warning is not one line");
    if (m.numFaces() > 64 || m.faceVerts.size() > 512) return;  // keep each input fast
    auto sd = Subdivision::create(m);
    if (!sd.ok()) return oneLine(sd.error());
    TessMesh tm = tessellate(*sd.value(), uniformRates(*sd.value(), 2), Displacement{});
    require(tm.indices.size() % 3 == 0, "ragged index buffer");
    for (uint32_t i : tm.indices) require(i < tm.P.size(), "index out of range");
}

// A PLY or OFF file (the first byte picks which), through readMesh: the
// checks before OpenMesh (records, counts against the file size), OpenMesh's
// readers, validate(), then a rate-2 tessellation of small meshes.
inline void mesh(const uint8_t* data, size_t size) {
    if (size == 0) return;
    const std::string path = scratch(data[0] % 2 ? ".off" : ".ply");
    writeFile(path, data + 1, size - 1);
    auto r = readMesh(path);
    std::remove(path.c_str());
    if (!r.ok()) return oneLine(r.error());
    const ControlMesh& m = r->mesh;
    require(validate(m).ok(), "readMesh returned a mesh validate() rejects");
    if (m.numFaces() > 64 || m.faceVerts.size() > 512) return;
    auto sd = Subdivision::create(m);
    if (!sd.ok()) return oneLine(sd.error());
    TessMesh tm = tessellate(*sd.value(), uniformRates(*sd.value(), 2), Displacement{});
    for (uint32_t i : tm.indices) require(i < tm.P.size(), "index out of range");
}

// A scene file (JSON).
inline void scene(const uint8_t* data, size_t size) {
    const std::string path = scratch(".json");
    writeFile(path, data, size);
    auto s = loadScene(path);
    std::remove(path.c_str());
    if (!s.ok()) return oneLine(s.error());
    require(s->tolerance > 0 && s->exposure > 0 && s->width > 0 && s->height_px > 0, "scene accepted out-of-range values");
}

// An image file; the first byte picks the extension (OIIO chooses its reader
// by extension first, then by content).
inline void image(const uint8_t* data, size_t size) {
    static const char* ext[] = {".png", ".jpg", ".tif", ".exr", ".hdr", ".pfm", ".ppm", ".bmp", ".tga", ".pgm"};
    if (size == 0) return;
    const std::string path = scratch(ext[data[0] % 10]);
    writeFile(path, data + 1, size - 1);
    // A few bytes can declare a 30000 x 30000 image; loadImage() would then
    // honestly allocate and decode gigabytes (it accepts up to 5.4e8
    // values), which only slows the search down. Skip those. (The header
    // read runs loadImage's checks first: OpenImageIO's own open() would
    // let OpenEXR allocate what a header claims.)
    ImageLoadOptions o;
    o.quietDecoders = false;  // a crash report must not be held back
    if (auto head = readImageHeader(path, o);
        head.ok() && static_cast<double>(head->width) * head->height * head->channels > (1 << 22)) {
        std::remove(path.c_str());
        return;
    }
    auto img = loadImage(path, o);
    std::remove(path.c_str());
    if (!img.ok()) return oneLine(img.error());
    require(img->width > 0 && img->height > 0 && img->channels > 0, "empty image accepted");
    require(img->texels.size() == static_cast<size_t>(img->width) * img->height * img->channels, "texel count");
    auto hm = HeightMap::fromImage(img.value());
    if (!hm.ok()) return oneLine(hm.error());
    for (double s : {-1.5, 0.0, 0.37, 1.0, 7.25}) {
        double h = hm->sample(s, 1 - s);
        HeightSample g = hm->sampleGrad(s, s * 0.5);
        auto [lo, hi] = hm->range(s, 0.1, s + 0.3, 0.6);
        require(std::isfinite(h) && std::isfinite(g.dhds) && std::isfinite(g.dhdt) && lo <= hi, "non-finite height");
    }
}

}  // namespace subdisp::fuzz
