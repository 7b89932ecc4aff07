#include "render/render_target.h"

#include <algorithm>
#include <cmath>

#include <epoxy/gl.h>

#include "core/shading_math.h"

namespace subdisp {

namespace {
Result<gl::Texture> texture2D(GLenum format, int w, int h) {
    auto t = gl::createTexture(GL_TEXTURE_2D);
    if (!t) return t.error();
    glTextureStorage2D(t->id(), 1, format, w, h);
    glTextureParameteri(t->id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(t->id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    if (Status s = gl::checkErrors("allocating a " + std::to_string(w) + "x" + std::to_string(h) + " texture"); !s)
        return s.error();
    return std::move(t.value());
}

std::string statusName(GLenum s) {
    switch (s) {
        case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT: return "incomplete attachment";
        case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT: return "missing attachment";
        case GL_FRAMEBUFFER_UNSUPPORTED: return "unsupported format combination";
        case GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE: return "inconsistent multisampling";
        default: return "status " + std::to_string(s);
    }
}
}  // namespace

Result<RenderTarget> RenderTarget::create(int width, int height, int samples) {
    if (width <= 0 || height <= 0) return Error{"render target size must be positive"};
    GLint maxSamples = 1, maxSize = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &maxSamples);
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxSize);
    if (width > maxSize || height > maxSize)
        return Error{"render target " + std::to_string(width) + "x" + std::to_string(height) +
                     " exceeds the driver's maximum " + std::to_string(maxSize)};
    RenderTarget rt;
    rt.width_ = width;
    rt.height_ = height;
    rt.samples_ = std::clamp(samples, 1, std::max(1, maxSamples));
    int ms = rt.samples_ > 1 ? rt.samples_ : 0;
    // Failures name the size and the samples: at sizes the limits allow, the
    // driver may still not have the memory (1 GB of colour, coverage and
    // depth at 11586 x 11586 with 4 samples).
    const std::string what = std::to_string(width) + "x" + std::to_string(height) + " with " +
                             std::to_string(rt.samples_) + (rt.samples_ == 1 ? " sample" : " samples");
    auto failed = [&](const std::string& why) {
        return Error{"cannot make an offscreen image of " + what + " (" + why + "): try a smaller size or fewer samples"};
    };
    auto c = gl::createRenderbuffer(GL_RGBA16F, width, height, ms);
    if (!c) return failed(c.error().message);
    if (ms) {
        // The driver gives the smallest count it has of at least the one asked
        // (llvmpipe: 4 for 2 or 3); the count used is reported, not the one asked.
        GLint got = 0;
        glGetNamedRenderbufferParameteriv(c->id(), GL_RENDERBUFFER_SAMPLES, &got);
        if (got > 1) rt.samples_ = got;
    }
    auto cov = gl::createRenderbuffer(GL_R16F, width, height, ms);
    if (!cov) return failed(cov.error().message);
    auto d = gl::createRenderbuffer(GL_DEPTH_COMPONENT32F, width, height, ms);
    if (!d) return failed(d.error().message);
    auto fb = gl::createFramebuffer();
    if (!fb) return fb.error();
    GLuint f = fb->id();
    glNamedFramebufferRenderbuffer(f, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, c->id());
    glNamedFramebufferRenderbuffer(f, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, cov->id());
    glNamedFramebufferRenderbuffer(f, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, d->id());
    const GLenum bufs[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glNamedFramebufferDrawBuffers(f, 2, bufs);
    GLenum st = glCheckNamedFramebufferStatus(f, GL_DRAW_FRAMEBUFFER);
    if (st != GL_FRAMEBUFFER_COMPLETE) return failed("the framebuffer is not complete: " + statusName(st));

    auto ct = texture2D(GL_RGBA32F, width, height);
    if (!ct) return failed(ct.error().message);
    auto cvt = texture2D(GL_R32F, width, height);
    if (!cvt) return failed(cvt.error().message);
    auto dt = texture2D(GL_DEPTH_COMPONENT32F, width, height);
    if (!dt) return failed(dt.error().message);
    auto rf = gl::createFramebuffer();
    if (!rf) return rf.error();
    GLuint r = rf->id();
    glNamedFramebufferTexture(r, GL_COLOR_ATTACHMENT0, ct->id(), 0);
    glNamedFramebufferTexture(r, GL_COLOR_ATTACHMENT1, cvt->id(), 0);
    glNamedFramebufferTexture(r, GL_DEPTH_ATTACHMENT, dt->id(), 0);
    st = glCheckNamedFramebufferStatus(r, GL_DRAW_FRAMEBUFFER);
    if (st != GL_FRAMEBUFFER_COMPLETE) return failed("the resolve framebuffer is not complete: " + statusName(st));
    if (Status s = gl::checkErrors("creating the offscreen framebuffers"); !s) return failed(s.error().message);
    rt.msColor_ = std::move(c.value());
    rt.msCoverage_ = std::move(cov.value());
    rt.msDepth_ = std::move(d.value());
    rt.drawFbo_ = std::move(fb.value());
    rt.color_ = std::move(ct.value());
    rt.coverage_ = std::move(cvt.value());
    rt.depth_ = std::move(dt.value());
    rt.readFbo_ = std::move(rf.value());
    return rt;
}

void RenderTarget::bind() const {
    glBindFramebuffer(GL_FRAMEBUFFER, drawFbo_.id());
    glViewport(0, 0, width_, height_);
}

Status RenderTarget::resolve() {
    GLuint s = drawFbo_.id(), d = readFbo_.id();
    for (GLenum att : {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1}) {
        glNamedFramebufferReadBuffer(s, att);
        glNamedFramebufferDrawBuffer(d, att);
        glBlitNamedFramebuffer(s, d, 0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
    glBlitNamedFramebuffer(s, d, 0, 0, width_, height_, 0, 0, width_, height_, GL_DEPTH_BUFFER_BIT, GL_NEAREST);
    const GLenum bufs[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glNamedFramebufferDrawBuffers(s, 2, bufs);
    return gl::checkErrors("resolving the offscreen framebuffer");
}

namespace {
Image readTexture(GLuint tex, int w, int h, int channels, GLenum format) {
    Image img;
    img.width = w;
    img.height = h;
    img.channels = channels;
    img.isFloat = true;
    img.bitsPerChannel = 32;
    img.texels.resize(static_cast<size_t>(w) * h * channels);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glGetTextureImage(tex, 0, format, GL_FLOAT, static_cast<GLsizei>(img.texels.size() * sizeof(float)),
                      img.texels.data());
    return img;
}
}  // namespace

Image RenderTarget::readColor() const { return readTexture(color_.id(), width_, height_, 4, GL_RGBA); }
Image RenderTarget::readCoverage() const { return readTexture(coverage_.id(), width_, height_, 1, GL_RED); }
Image RenderTarget::readWindowDepth() const {
    return readTexture(depth_.id(), width_, height_, 1, GL_DEPTH_COMPONENT);
}

Image RenderTarget::readViewDepth(const Camera& cam) const {
    Image img = readWindowDepth();
    double n = cam.znear, f = cam.zfar;
    for (float& z : img.texels) {
        if (z >= 1.0f) {
            z = 0.0f;
            continue;
        }
        double ndc = 2.0 * z - 1.0;  // glDepthRange(0, 1)
        z = static_cast<float>(2.0 * n * f / (f + n - ndc * (f - n)));
    }
    return img;
}

Image toDisplay(const Image& linear, bool encodeSrgb, double exposure) {
    Image out;
    out.width = linear.width;
    out.height = linear.height;
    out.channels = std::min(linear.channels, 3);
    out.bitsPerChannel = 8;
    out.texels.resize(static_cast<size_t>(out.width) * out.height * out.channels);
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x)
            for (int c = 0; c < out.channels; ++c) {
                double v = linear.at(x, y, c);
                v = encodeSrgb ? linearToSrgb(v * exposure) : std::clamp(v, 0.0, 1.0);
                // Quantise here so that what is tested is what is written.
                out.texels[(static_cast<size_t>(y) * out.width + x) * out.channels + c] =
                    static_cast<float>(std::lround(v * 255.0) / 255.0);
            }
    return out;
}

}  // namespace subdisp
