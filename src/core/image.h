// Images in memory and their loading through OpenImageIO. No GL here: the
// renderer uploads these, the core samples height maps from them.
// OpenImageIO itself is in a module of its own, libsubdisp_image.so, opened
// at the first read or write (image_codec.h): a run that touches no image
// does not load it. It is looked for beside the executable, then in the
// build tree; SUBDISP_IMAGE_MODULE (a path; empty means unset) names another
// copy instead. Where none loads, every read and write fails with a message
// that says so.
#pragma once

#include <string>
#include <vector>

#include "core/result.h"

namespace subdisp {

// Row-major float texels, `channels` interleaved. Row 0 is the BOTTOM row of
// the picture (t = 0 in OBJ/OpenGL texture coordinates), i.e. files are
// flipped on load so that texel (x, y) sits at s = (x+0.5)/width,
// t = (y+0.5)/height. Values are as stored in the file, converted to float:
// 8/16-bit integer formats map to [0, 1]; no colour-space conversion, and
// colour is not multiplied by alpha (alpha is just another channel).
struct Image {
    int width = 0, height = 0, channels = 0;
    std::vector<float> texels;
    std::string path;     // for messages
    int bitsPerChannel = 0;  // of the source file (8, 16, 32, ...)
    bool isFloat = false;    // source stored floating-point texels

    float at(int x, int y, int c) const {
        return texels[(static_cast<size_t>(y) * width + x) * channels + c];
    }
    bool empty() const { return width <= 0 || height <= 0; }
};

struct ImageLoadOptions {
    // Reject NaN/Inf texels (with the position of the first one). Height maps
    // and every texture the renderer samples want this.
    bool rejectNonFinite = true;
    // Keep decoders' own complaints off stderr while reading (libpng prints
    // "libpng error: ..." before OIIO reports the same text, which the Error
    // carries). stderr is redirected to a temporary file meanwhile and its
    // other lines are passed on; turn off where a crash report written
    // during the read must not be held back (fuzzing).
    bool quietDecoders = true;
};

// PNG (8/16-bit), JPEG, TIFF, EXR, HDR, PFM, ... whatever OpenImageIO reads.
// Runs checkImageHeader() first.
Result<Image> loadImage(const std::string& path, const ImageLoadOptions& opts = {});

// The size a file declares, from its header (after the checks loadImage
// makes first); nothing is decoded or allocated. opts.quietDecoders as for
// loadImage (rejectNonFinite does not apply).
struct ImageHeader {
    int width = 0, height = 0, channels = 0;
};
Result<ImageHeader> readImageHeader(const std::string& path, const ImageLoadOptions& opts = {});

// What a decoder would trust before reading: for an OpenEXR file (by its
// magic number, whatever the extension), every header attribute's declared
// size must fit in the file. OpenEXR 3.1 allocates a string attribute's
// declared size before reading it, so 631 bytes can claim 1.9 GB (found by
// fuzz_image). Other formats pass. The error names the file and the
// attribute.
Status checkImageHeader(const std::string& path);

// Writes 8-bit PNG (or any format OIIO picks from the extension; .exr keeps
// floats). Row 0 of `img` is the bottom row (flipped back on write).
Status saveImage(const Image& img, const std::string& path);
// Whether saveImage() has a writer for path's extension, checked before the
// work that makes the image (nothing is written). The error names the file.
Status checkImageWritable(const std::string& path);

}  // namespace subdisp
