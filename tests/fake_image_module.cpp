// Stand-ins for libsubdisp_image.so that image.cpp must refuse, not call
// (tests/cli/tessellate.cmake): built with FAKE_VERSION, a module of another
// version; built with SUBDISP_IMAGE_ABI set to something else, a module of
// this version built from other sources. Their functions answer with a
// message of their own, so a loader that called them would show it.
#include "core/image_codec.h"

namespace {
std::string probe(const std::string&, int&, int&, int&) { return "the fake image module was called"; }
std::string decode(const std::string&, subdisp::Image&, const std::function<std::string(const subdisp::Image&)>&) {
    return "the fake image module was called";
}
std::string encode(const subdisp::Image&, const std::string&, bool, std::vector<unsigned char>&, bool&) {
    return "the fake image module was called";
}
#ifdef FAKE_VERSION
constexpr int kFakeVersion = subdisp::codec::kVersion + 1;
#else
constexpr int kFakeVersion = subdisp::codec::kVersion;
#endif
std::string writable(const std::string&) { return "the fake image module was called"; }
const subdisp::codec::Codec kFake{kFakeVersion, subdisp::codec::thisLayout(), probe, decode, encode, writable};
}  // namespace

extern "C" __attribute__((visibility("default"))) const subdisp::codec::Codec* subdisp_image_codec() { return &kFake; }
