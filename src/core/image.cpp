#include "core/image.h"

#include <cmath>
#include <filesystem>

#include <OpenImageIO/imageio.h>

namespace subdisp {

Result<Image> loadImage(const std::string& path, const ImageLoadOptions& opts) {
    if (!std::filesystem::exists(path)) return makeError(path, "no such file");
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        std::string e = OIIO::geterror();
        if (e.empty()) e = "unreadable image";
        return makeError(path, "cannot read image: " + e.substr(0, e.find('\n')));
    }
    const OIIO::ImageSpec& spec = in->spec();
    Image img;
    img.path = path;
    img.width = spec.width;
    img.height = spec.height;
    img.channels = spec.nchannels;
    img.bitsPerChannel = static_cast<int>(spec.format.size() * 8);
    img.isFloat = spec.format.is_floating_point();
    if (img.width <= 0 || img.height <= 0 || img.channels <= 0)
        return makeError(path, "image has zero size (" + std::to_string(img.width) + "x" +
                                   std::to_string(img.height) + ", " + std::to_string(img.channels) + " channels)");
    if (static_cast<double>(img.width) * img.height * img.channels > 1.0e9)
        return makeError(path, "image is too large (" + std::to_string(img.width) + "x" + std::to_string(img.height) + ")");
    std::vector<float> raw(static_cast<size_t>(img.width) * img.height * img.channels);
    if (!in->read_image(0, 0, 0, img.channels, OIIO::TypeDesc::FLOAT, raw.data())) {
        std::string e = in->geterror();
        if (e.empty()) e = "read failed";
        return makeError(path, "cannot decode image: " + e.substr(0, e.find('\n')));
    }
    in->close();
    // Flip so that row 0 is the bottom row (t = 0).
    img.texels.resize(raw.size());
    size_t rowLen = static_cast<size_t>(img.width) * img.channels;
    for (int y = 0; y < img.height; ++y)
        std::copy_n(raw.data() + static_cast<size_t>(img.height - 1 - y) * rowLen, rowLen,
                    img.texels.data() + static_cast<size_t>(y) * rowLen);
    if (opts.rejectNonFinite) {
        for (size_t i = 0; i < raw.size(); ++i) {
            if (!std::isfinite(raw[i])) {
                size_t px = i / img.channels;
                int x = static_cast<int>(px % img.width), y = static_cast<int>(px / img.width);
                return makeError(path, std::string("texel (") + std::to_string(x) + ", " + std::to_string(y) +
                                           ") channel " + std::to_string(i % img.channels) + " is " +
                                           (std::isnan(raw[i]) ? "NaN" : "infinite") +
                                           " (x from the left, y from the top)");
            }
        }
    }
    return img;
}

Status saveImage(const Image& img, const std::string& path) {
    if (img.empty()) return makeError(path, "cannot write an empty image");
    auto out = OIIO::ImageOutput::create(path);
    if (!out) return makeError(path, "no image writer for this extension");
    std::string ext = std::filesystem::path(path).extension().string();
    bool floatOut = ext == ".exr" || ext == ".hdr" || ext == ".pfm" || ext == ".EXR";
    OIIO::ImageSpec spec(img.width, img.height, img.channels, floatOut ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
    if (!out->open(path, spec)) return makeError(path, "cannot create image: " + out->geterror());
    size_t rowLen = static_cast<size_t>(img.width) * img.channels;
    std::vector<float> flipped(img.texels.size());
    for (int y = 0; y < img.height; ++y)
        std::copy_n(img.texels.data() + static_cast<size_t>(img.height - 1 - y) * rowLen, rowLen,
                    flipped.data() + static_cast<size_t>(y) * rowLen);
    if (!out->write_image(OIIO::TypeDesc::FLOAT, flipped.data()))
        return makeError(path, "cannot write image: " + out->geterror());
    if (!out->close()) return makeError(path, "cannot finish image: " + out->geterror());
    return okStatus();
}

}  // namespace subdisp
