#include "core/image.h"
#include "core/image_codec.h"
#include "core/input_file.h"
#include "core/io_write.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>

#include <dlfcn.h>
#include <unistd.h>

// The module's path in the build tree (set by src/core/CMakeLists.txt).
#ifndef SUBDISP_IMAGE_MODULE_PATH
#define SUBDISP_IMAGE_MODULE_PATH ""
#endif

namespace subdisp {
namespace {

// The most texel values an image may have (see loadImage).
constexpr double kMaxImageValues = 16384.0 * 8192.0 * 4.0;

// A little-endian int32 (OpenEXR's byte order).
int32_t le32(const unsigned char* b) {
    return static_cast<int32_t>(static_cast<uint32_t>(b[0]) | (static_cast<uint32_t>(b[1]) << 8) |
                                (static_cast<uint32_t>(b[2]) << 16) | (static_cast<uint32_t>(b[3]) << 24));
}

// libpng prints "libpng error: ..." on stderr before OIIO turns the failure
// into its error string (OIIO's handler records the message and returns;
// libpng then calls its default handler, which prints). Our Error already
// carries that text, and a tool prints one line per failure, so while OIIO
// reads, stderr goes to a temporary file whose lines are passed on
// afterwards -- except libpng's error lines. stderr is process-wide, hence
// the lock.
class LibpngErrorFilter {
public:
    explicit LibpngErrorFilter(bool on) {
        if (!on) return;
        lock_ = std::unique_lock<std::mutex>(mutex());
        std::fflush(stderr);
        tmp_ = std::tmpfile();
        saved_ = tmp_ ? ::dup(2) : -1;
        if (saved_ < 0 || ::dup2(::fileno(tmp_), 2) < 0) {
            if (saved_ >= 0) ::close(saved_);
            if (tmp_) std::fclose(tmp_);
            tmp_ = nullptr;
            saved_ = -1;
        }
    }
    ~LibpngErrorFilter() {
        if (saved_ < 0) return;
        std::fflush(stderr);
        ::dup2(saved_, 2);
        ::close(saved_);
        std::rewind(tmp_);
        char line[1024];
        bool dropping = false;
        while (std::fgets(line, sizeof line, tmp_)) {
            bool start = !dropping;
            if (start) dropping = std::strncmp(line, "libpng error: ", 14) == 0;
            if (!dropping) std::fputs(line, stderr);
            if (std::strchr(line, '\n')) dropping = false;  // a long line continues
        }
        std::fclose(tmp_);
    }
    LibpngErrorFilter(const LibpngErrorFilter&) = delete;
    LibpngErrorFilter& operator=(const LibpngErrorFilter&) = delete;

private:
    static std::mutex& mutex() {
        static std::mutex m;
        return m;
    }
    std::unique_lock<std::mutex> lock_;
    std::FILE* tmp_ = nullptr;
    int saved_ = -1;
};

}  // namespace

Status checkImageHeader(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return makeError(path, "cannot open file");
    std::error_code ec;
    const uint64_t fileSize = std::filesystem::file_size(path, ec);
    if (ec) return makeError(path, "cannot read file size");
    unsigned char head[8];
    if (!in.read(reinterpret_cast<char*>(head), 8)) return okStatus();  // too short to be OpenEXR
    if (!(head[0] == 0x76 && head[1] == 0x2f && head[2] == 0x31 && head[3] == 0x01)) return okStatus();
    const bool multipart = (head[5] & 0x10) != 0;  // version flags, bit 12
    // Headers: attributes (name\0 type\0 int32 size, size bytes), each header
    // ended by an empty name; a multi-part file ends with an empty header.
    uint64_t pos = 8;
    auto readString = [&](std::string& s) {
        s.clear();
        for (char c; in.get(c);) {
            ++pos;
            if (c == '\0') return true;
            if (s.size() >= 255) return false;
            s += c;
        }
        return false;
    };
    // (readString fails at the end of the file and past 255 bytes alike.)
    const char* const kBadName = "malformed OpenEXR header: an attribute name is cut off or longer than 255 bytes";
    std::string name, type;
    int attrs = 0, dataWindows = 0;
    for (int header = 0;; ++header) {
        if (!readString(name)) return makeError(path, kBadName);
        if (name.empty()) {
            if (header == 0) return makeError(path, "malformed OpenEXR header: the first header is empty");
            break;  // a multi-part file's list of headers ends here
        }
        do {
            if (++attrs > 100000) return makeError(path, "malformed OpenEXR header: more than 100000 attributes");
            unsigned char sz[4];
            if (!readString(type) || !in.read(reinterpret_cast<char*>(sz), 4))
                return makeError(path, "malformed OpenEXR header: attribute '" + name +
                                           "': its type is cut off or longer than 255 bytes, or its size is cut off");
            pos += 4;
            const int32_t size = le32(sz);
            if (size < 0 || static_cast<uint64_t>(size) > fileSize - pos)
                return makeError(path, "malformed OpenEXR header: attribute '" + name + "' declares " +
                                           std::to_string(size) + " bytes, the file has " +
                                           std::to_string(fileSize - pos) + " left");
            // The values OpenEXR sizes its buffers by: the data window and the
            // channels (a malformed channel list made it allocate 2 GB for a
            // 511-byte file; found by fuzz_image).
            if (name == "dataWindow" && type == "box2i" && size == 16) {
                int32_t w[4];
                unsigned char b[16];
                if (!in.read(reinterpret_cast<char*>(b), 16)) return makeError(path, "malformed OpenEXR header: dataWindow is cut off");
                for (int i = 0; i < 4; ++i) w[i] = le32(b + 4 * i);
                const double width = double(w[2]) - w[0] + 1, height = double(w[3]) - w[1] + 1;
                if (!(width >= 1 && height >= 1) || width * height > kMaxImageValues)
                    return makeError(path, "OpenEXR dataWindow of " + std::to_string(static_cast<long long>(width)) + " x " +
                                               std::to_string(static_cast<long long>(height)) + " pixels is empty or too large");
                dataWindows++;
            } else if (name == "channels" && type == "chlist") {
                // Entries: name\0, int32 pixel type, uchar pLinear, 3 reserved,
                // int32 xSampling, int32 ySampling; an empty name ends the list.
                std::string list(static_cast<size_t>(size), '\0');
                if (!in.read(list.data(), size)) return makeError(path, "malformed OpenEXR header: channels are cut off");
                size_t p = 0;
                int channels = 0;
                while (p < list.size() && list[p] != '\0') {
                    const size_t end = list.find('\0', p);
                    if (end == std::string::npos || end + 17 > list.size())
                        return makeError(path, "malformed OpenEXR header: a channel entry is cut off");
                    auto i32 = [&](size_t at) { return le32(reinterpret_cast<const unsigned char*>(list.data()) + at); };
                    const int32_t pixelType = i32(end + 1), xs = i32(end + 9), ys = i32(end + 13);
                    if (pixelType < 0 || pixelType > 2 || xs < 1 || ys < 1 || xs > 1 << 16 || ys > 1 << 16)
                        return makeError(path, "malformed OpenEXR header: channel '" + list.substr(p, std::min<size_t>(end - p, 40)) +
                                                   "' has pixel type " + std::to_string(pixelType) + " and sampling " +
                                                   std::to_string(xs) + " x " + std::to_string(ys));
                    if (++channels > 1024) return makeError(path, "malformed OpenEXR header: more than 1024 channels");
                    p = end + 17;
                }
            } else {
                in.seekg(size, std::ios::cur);
            }
            pos += static_cast<uint64_t>(size);
            if (!readString(name)) return makeError(path, kBadName);
        } while (!name.empty());  // an empty name ends the header
        if (dataWindows < header + 1) return makeError(path, "malformed OpenEXR header: no dataWindow");
        if (!multipart) break;
    }
    return okStatus();
}

namespace {
struct CodecLoad {
    const codec::Codec* codec = nullptr;
    std::string error;
};

// The module named by SUBDISP_IMAGE_MODULE (a path, as dlopen takes it: a
// name without '/' is looked up in the library path; empty means unset),
// else the first of: beside the executable, in the build tree. Opened once
// per process (a function-local static: threads wait for the first), never
// closed.
CodecLoad openCodec() {
    std::vector<std::string> candidates;
    const char* env = std::getenv("SUBDISP_IMAGE_MODULE");
    const bool named = env && *env;
    if (named) {
        candidates.push_back(env);
    } else {
        std::error_code ec;
        const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
        if (!ec) candidates.push_back((exe.parent_path() / "libsubdisp_image.so").string());
        if (*SUBDISP_IMAGE_MODULE_PATH) candidates.push_back(SUBDISP_IMAGE_MODULE_PATH);
    }
    std::string why = "no libsubdisp_image.so beside the executable or in the build tree";
    for (const std::string& p : candidates) {
        std::error_code ec;
        if (!named && !std::filesystem::exists(p, ec)) continue;
        void* h = ::dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!h) {
            const char* e = ::dlerror();
            why = e ? e : p + ": dlopen failed";
            continue;
        }
        auto entry = reinterpret_cast<const codec::Codec* (*)()>(::dlsym(h, "subdisp_image_codec"));
        const codec::Codec* c = entry ? entry() : nullptr;
        if (!c) {
            why = p + ": not a subdisp image module";
        } else if (c->version != codec::kVersion) {
            why = p + ": a module of version " + std::to_string(c->version) + ", this program needs " +
                  std::to_string(codec::kVersion) + " (rebuild it)";
        } else {
            const codec::Layout want = codec::thisLayout(), got = c->layout;
            if (std::strcmp(got.abi, want.abi) == 0 && got.image == want.image && got.codec == want.codec &&
                got.string == want.string && got.vector == want.vector)
                return {c, {}};
            why = p + ": a module built from other sources (rebuild it)";
        }
        ::dlclose(h);
    }
    return {nullptr, "the image module (OpenImageIO) did not load: " + why +
                         (named ? " (SUBDISP_IMAGE_MODULE)" : "")};
}

const codec::Codec* imageCodec(std::string& error) {
    static const CodecLoad load = openCodec();
    error = load.error;
    return load.codec;
}
}  // namespace

namespace {
// What every read checks before a decoder sees the file: the file itself,
// an OpenEXR header's claims, and the module.
Result<const codec::Codec*> codecToRead(const std::string& path) {
    if (Status s = checkInputFile(path); !s) return s.error();
    if (Status s = checkImageHeader(path); !s) return s.error();
    std::string e;
    const codec::Codec* c = imageCodec(e);
    if (!c) return makeError(path, "cannot read image: " + e);
    return c;
}
}  // namespace

Result<ImageHeader> readImageHeader(const std::string& path, const ImageLoadOptions& opts) {
    auto c = codecToRead(path);
    if (!c) return c.error();
    ImageHeader h;
    std::string e;
    {
        LibpngErrorFilter quiet(opts.quietDecoders);
        e = c.value()->probe(path, h.width, h.height, h.channels);
    }
    if (!e.empty()) return makeError(path, e);
    return h;
}

Result<Image> loadImage(const std::string& path, const ImageLoadOptions& opts) {
    auto c = codecToRead(path);
    if (!c) return c.error();
    std::string e;
    Image img;
    img.path = path;
    {
        LibpngErrorFilter quiet(opts.quietDecoders);
        e = c.value()->decode(path, img, [](const Image& h) -> std::string {
            if (h.width <= 0 || h.height <= 0 || h.channels <= 0)
                return "image has zero size (" + std::to_string(h.width) + "x" + std::to_string(h.height) + ", " +
                       std::to_string(h.channels) + " channels)";
            // The decoded texels are 4 bytes a value: 5.4e8 values (a 16384 x
            // 8192 RGBA environment, 16384 x 16384 in two channels) is 2.1 GB.
            // A small file can declare far more (a 30000 x 30000 PNG of 875
            // KB: 9e8 values in one channel, 3.6 GB; in RGB 10.8 GB).
            if (static_cast<double>(h.width) * h.height * h.channels > kMaxImageValues)
                return "image is too large (" + std::to_string(h.width) + "x" + std::to_string(h.height) + ", " +
                       std::to_string(h.channels) + " channels: more than 16384 x 8192 x 4 values)";
            return {};
        });
    }
    if (!e.empty()) return makeError(path, e);
    std::vector<float>& raw = img.texels;
    if (opts.rejectNonFinite) {  // before the flip: y counts from the top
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
    // Flip in place so that row 0 is the bottom row (t = 0).
    const size_t rowLen = static_cast<size_t>(img.width) * img.channels;
    for (int y = 0; y < img.height / 2; ++y)
        std::swap_ranges(raw.begin() + static_cast<ptrdiff_t>(y * rowLen),
                         raw.begin() + static_cast<ptrdiff_t>((y + 1) * rowLen),
                         raw.begin() + static_cast<ptrdiff_t>((img.height - 1 - y) * rowLen));
    return img;
}

Status checkImageWritable(const std::string& path) {
    std::string e;
    const codec::Codec* c = imageCodec(e);
    if (!c) return makeError(path, "cannot write image: " + e);
    if (e = c->writable(path); !e.empty()) return makeError(path, e);
    return okStatus();
}

Status saveImage(const Image& img, const std::string& path) {
    if (img.empty()) return makeError(path, "cannot write an empty image");
    std::string e;
    const codec::Codec* c = imageCodec(e);
    if (!c) return makeError(path, "cannot write image: " + e);
    const std::string ext = lowerExtension(path);  // x.Exr is an EXR
    const bool floatOut = ext == ".exr" || ext == ".hdr" || ext == ".pfm";
    Image flipped;  // rows top first, as files store them
    flipped.width = img.width;
    flipped.height = img.height;
    flipped.channels = img.channels;
    flipped.texels.resize(img.texels.size());
    const size_t rowLen = static_cast<size_t>(img.width) * img.channels;
    for (int y = 0; y < img.height; ++y)
        std::copy_n(img.texels.data() + static_cast<size_t>(img.height - 1 - y) * rowLen, rowLen,
                    flipped.texels.data() + static_cast<size_t>(y) * rowLen);
    std::vector<unsigned char> encoded;
    bool inMemory = false;
    if (e = c->encode(flipped, path, floatOut, encoded, inMemory); !e.empty()) return makeError(path, e);
    // Written and closed here, with the stream checked: OIIO's PNG writer
    // reports success when its writes fail (disk full, /dev/full).
    if (inMemory) return writeFile(path, reinterpret_cast<const char*>(encoded.data()), encoded.size());
    return okStatus();
}

}  // namespace subdisp
