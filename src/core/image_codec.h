// The boundary between subdisp_core and its image module (libsubdisp_image.so,
// image_codec_oiio.cpp), the one place OpenImageIO is linked. Debian's
// OpenImageIO 2.4 brings 261 shared libraries (FFmpeg, OpenCV, DCMTK, ...)
// whose relocations take a third of a second to resolve at start-up; with the
// codec opened by dlopen() at the first image read or write, a run that reads
// no image (a mesh without maps, most tests) does not pay for them.
//
// Internal: image.cpp is the only user. Both sides are built from the same
// sources by the same compiler, so C++ types cross the boundary. A module
// left over from other sources is refused, not called: `version` (first,
// at offset 0 in every version) and then `abi`, a hash of this header and
// image.h that CMake gives both sides (SUBDISP_IMAGE_ABI), and the sizes of
// the types that cross.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "core/image.h"

namespace subdisp::codec {

constexpr int kVersion = 3;  // 2: the layout check (2026-12-18); 3: writable

#ifndef SUBDISP_IMAGE_ABI
#define SUBDISP_IMAGE_ABI "unknown"
#endif

struct Codec;
// What a module and its user must agree on beyond the version.
struct Layout {
    const char* abi;  // SUBDISP_IMAGE_ABI
    size_t image, codec, string, vector;
};
inline Layout thisLayout();

struct Codec {
    int version;  // kVersion; stays the first member
    Layout layout;
    // The size the file declares (header only, nothing decoded). "" or the
    // decoder's message.
    std::string (*probe)(const std::string& path, int& width, int& height, int& channels);
    // Decodes into img (width, height, channels, bitsPerChannel, isFloat,
    // texels as float, rows top first as stored). `accept` sees img with its
    // header fields set and no texels, before anything is allocated; a
    // message from it ends the read. "" or the message, which does not name
    // the file (the caller prefixes it).
    std::string (*decode)(const std::string& path, Image& img,
                          const std::function<std::string(const Image&)>& accept);
    // Encodes img (rows top first) for path's extension, floats kept where
    // floatOut. Where the writer can encode into memory, the file's bytes go
    // to `bytes` and inMemory is set (the caller writes and checks them);
    // otherwise the writer has written the file itself. "" or the message.
    std::string (*encode)(const Image& img, const std::string& path, bool floatOut, std::vector<unsigned char>& bytes,
                          bool& inMemory);
    // Whether encode() has a writer for path's extension (nothing is
    // written). "" or the message.
    std::string (*writable)(const std::string& path);
};

inline Layout thisLayout() {
    return {SUBDISP_IMAGE_ABI, sizeof(Image), sizeof(Codec), sizeof(std::string), sizeof(std::vector<float>)};
}

}  // namespace subdisp::codec

// The module's one exported symbol.
extern "C" const subdisp::codec::Codec* subdisp_image_codec();
