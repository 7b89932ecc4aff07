// libsubdisp_image.so: image decoding and encoding through OpenImageIO, opened
// by image.cpp at the first image read or write (image_codec.h says why).
// Only what needs OpenImageIO is here; the checks before and after a read
// (the file, the OpenEXR header, non-finite texels, the flip) stay in core.
#include "core/image_codec.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

namespace subdisp::codec {
namespace {

// OIIO's message, first line, without the file name some decoders append
// (' ("path")'): the error line names the file already.
std::string decoderMessage(std::string e, const std::string& path) {
    e = e.substr(0, e.find('\n'));
    const std::string tail = " (\"" + path + "\")";
    if (e.size() > tail.size() && e.compare(e.size() - tail.size(), tail.size(), tail) == 0) e.resize(e.size() - tail.size());
    return e;
}

std::unique_ptr<OIIO::ImageInput> openInput(const std::string& path, std::string& error) {
    // Values as stored: without this OIIO premultiplies colour by alpha when
    // a file (PNG with alpha) says its alpha is unassociated.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path, &config);
    if (!in) {
        std::string e = OIIO::geterror();
        error = "cannot read image: " + (e.empty() ? std::string("unreadable image") : decoderMessage(e, path));
    }
    return in;
}

std::string probe(const std::string& path, int& width, int& height, int& channels) {
    std::string error;
    auto in = openInput(path, error);
    if (!in) return error;
    width = in->spec().width;
    height = in->spec().height;
    channels = in->spec().nchannels;
    return {};
}

std::string decode(const std::string& path, Image& img, const std::function<std::string(const Image&)>& accept) {
    std::string error;
    auto in = openInput(path, error);
    if (!in) return error;
    const OIIO::ImageSpec& spec = in->spec();
    img.width = spec.width;
    img.height = spec.height;
    img.channels = spec.nchannels;
    img.bitsPerChannel = static_cast<int>(spec.format.size() * 8);
    img.isFloat = spec.format.is_floating_point();
    if (std::string e = accept(img); !e.empty()) return e;
    img.texels.resize(static_cast<size_t>(img.width) * img.height * img.channels);
    if (!in->read_image(0, 0, 0, img.channels, OIIO::TypeDesc::FLOAT, img.texels.data())) {
        std::string e = in->geterror();
        return "cannot decode image: " + (e.empty() ? std::string("read failed") : decoderMessage(e, path));
    }
    // A decoder may report damage and still succeed: libjpeg fills a
    // truncated or corrupt JPEG with grey, OIIO returns true and keeps the
    // message ("Premature end of JPEG file"); that image is refused too.
    // (Not for bytes after the last scan, "N extraneous bytes before
    // marker": every pixel is there.)
    if (std::string e = in->geterror(); !e.empty() && e.find("extraneous bytes before marker") == std::string::npos)
        return "cannot decode image: " + decoderMessage(e, path);
    in->close();
    return {};
}

std::string encode(const Image& img, const std::string& path, bool floatOut, std::vector<unsigned char>& bytes,
                   bool& inMemory) {
    // The in-memory target first: the writer, destroyed before it, may still
    // close through it on an early return.
    OIIO::Filesystem::IOVecOutput memory(bytes);
    auto out = OIIO::ImageOutput::create(path);
    if (!out) return "no image writer for this extension";
    OIIO::ImageSpec spec(img.width, img.height, img.channels, floatOut ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
    // zlib level 3 for PNG (other writers ignore it), not OpenImageIO's 6:
    // the default scene's 1280 x 720 render is written in 97 instead of
    // 263 ms, for 7% more bytes.
    spec.attribute("png:compressionLevel", 3);
    // Encoded in memory, then written and closed by the caller, which checks
    // the stream: OIIO's PNG writer reports success when its writes fail
    // (disk full, /dev/full). Writers without I/O proxies write directly.
    inMemory = out->supports("ioproxy") && out->set_ioproxy(&memory);
    if (inMemory) {
        // open() must not create the file: the proxy takes the bytes.
        if (!out->open(path, spec)) return "cannot encode image: " + out->geterror();
    } else if (!out->open(path, spec)) {
        return "cannot create image: " + out->geterror();
    }
    if (!out->write_image(OIIO::TypeDesc::FLOAT, img.texels.data())) return "cannot write image: " + out->geterror();
    if (!out->close()) return "cannot finish image: " + out->geterror();
    return {};
}

std::string writable(const std::string& path) {
    // (OIIO picks the writer by the extension alone: nothing is opened.)
    return OIIO::ImageOutput::create(path) ? std::string() : std::string("no image writer for this extension");
}

const Codec kCodec{kVersion, thisLayout(), probe, decode, encode, writable};

}  // namespace
}  // namespace subdisp::codec

extern "C" __attribute__((visibility("default"))) const subdisp::codec::Codec* subdisp_image_codec() {
    return &subdisp::codec::kCodec;
}
