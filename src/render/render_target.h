// Offscreen framebuffers and their readback.
//
// A RenderTarget has two colour attachments and a depth buffer, multisampled
// when samples > 1:
//   0: RGBA16F linear colour (what the renderer's surface and background
//      passes write; no sRGB encoding),
//   1: R16F coverage (1 where the surface was drawn, 0 elsewhere: MSAA
//      resolves it to the covered fraction of each pixel),
//   depth: DEPTH_COMPONENT32F.
// resolve() blits them into single-sampled textures, which the read*()
// functions return as Images (row 0 = bottom row, as core/image.h).
#pragma once

#include "core/camera.h"
#include "core/image.h"
#include "core/result.h"
#include "render/gl_objects.h"

namespace subdisp {

class RenderTarget {
public:
    RenderTarget() = default;
    // samples: 0 or 1 = no MSAA; clamped to GL_MAX_SAMPLES. Fails on an
    // incomplete framebuffer or allocation error.
    static Result<RenderTarget> create(int width, int height, int samples);

    // Binds the (multisampled) draw framebuffer and sets the viewport.
    void bind() const;
    // Multisample resolve into the readable single-sampled copy. Depth takes
    // one sample per pixel (depth cannot be averaged).
    Status resolve();

    // After resolve(): linear RGBA float.
    Image readColor() const;
    // Coverage fraction in [0, 1], one channel.
    Image readCoverage() const;
    // Window depth in [0, 1] (1 = nothing drawn), one channel.
    Image readWindowDepth() const;
    // View-space depth along the camera axis, in object units, from the
    // window depth and cam's clip planes; 0 where nothing was drawn.
    Image readViewDepth(const Camera& cam) const;

    GLuint framebuffer() const { return drawFbo_.id(); }
    int width() const { return width_; }
    int height() const { return height_; }
    int samples() const { return samples_; }

private:
    gl::Framebuffer drawFbo_, readFbo_;
    gl::Renderbuffer msColor_, msCoverage_, msDepth_;
    gl::Texture color_, coverage_, depth_;
    int width_ = 0, height_ = 0, samples_ = 1;
};

// 8-bit display image from linear colour: exposure, clamp, sRGB encoding
// (encode = false keeps the values: debug views write data, not light).
// Drops alpha.
Image toDisplay(const Image& linear, bool encodeSrgb, double exposure = 1.0);

}  // namespace subdisp
