// Overlays drawn after Renderer::draw, into the same framebuffer with the
// same camera and viewport (the viewer's frustum, edge-rate curves, frame
// glyphs and culled-face tint):
//
// * GpuLines: coloured line segments. Like GpuMesh, positions are stored as
//   floats relative to origin() (the centre of their bounds, in double), and
//   the view matrix folds the origin back in.
// * TriangleTint: one category per triangle of a GpuMesh (0 = untouched,
//   1..4 = palette entry), drawn as an alpha-blended pass over the surface
//   with the surface's own vertex shader, so it lands on the same pixels.
//
// Colours are linear RGB + alpha; like the wireframe they are not scaled by
// exposure, and are sRGB-encoded in the shader when encodeSrgb is set.
// Blending touches colour attachment 0 only (coverage stays as the surface
// wrote it). Shaders: shaders/lines.vert, lines.frag, tint.frag.
#pragma once

#include <array>
#include <span>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "core/camera.h"
#include "core/result.h"
#include "render/gl_objects.h"
#include "render/gpu_mesh.h"
#include "render/renderer.h"

namespace subdisp {

class GpuLines {
public:
    GpuLines() = default;
    // Segment k is points[2k] -> points[2k+1]. Contract: points.size() is
    // even and colors.size() == points.size(). Empty input uploads and draws
    // nothing. Fails on a size mismatch or a GL allocation error.
    static Result<GpuLines> upload(std::span<const glm::dvec3> points, std::span<const glm::vec4> colors);

    size_t numSegments() const { return numSegments_; }
    glm::dvec3 origin() const { return origin_; }
    // Binds the VAO and draws GL_LINES.
    void draw() const;

private:
    gl::VertexArray vao_;
    gl::Buffer vertices_;
    glm::dvec3 origin_{0};
    size_t numSegments_ = 0;
};

class TriangleTint {
public:
    TriangleTint() = default;
    // One value per triangle: 0 = no tint, 1..4 = palette entry (other
    // values: no tint). Fails on a GL allocation error.
    static Result<TriangleTint> upload(std::span<const float> categories);
    size_t size() const { return size_; }
    const gl::Buffer& buffer() const { return buffer_; }

private:
    gl::Buffer buffer_;
    size_t size_ = 0;
};

struct OverlaySettings {
    bool encodeSrgb = false;       // as RenderSettings::encodeSrgb
    float exposure = 1.0f;         // only to cancel the shaders' exposure (overlay colours are as given)
    glm::ivec2 viewport{0, 0};     // 0 = leave the current viewport
};

struct LineStyle {
    float alpha = 1.0f;            // multiplies every vertex alpha
    bool depthTest = true;         // against the depth the surface left
    bool hiddenOnly = false;       // draw only where the lines are BEHIND the surface (depth GREATER)
    float depthBias = 2e-4f;       // toward the eye, fraction of clip w (see lines.vert)
};

class OverlayRenderer {
public:
    // Compiles the line and tint programs now (errors name FILE:LINE).
    // Needs a current context, which must outlive the OverlayRenderer.
    static Result<OverlayRenderer> create(const RendererOptions& opts = {});

    // Draws the segments with cam (its width/height give the aspect, as in
    // Renderer::draw). Fails on GL errors.
    Status drawLines(const GpuLines& lines, const Camera& cam, const LineStyle& style, const OverlaySettings& s);

    // Tints mesh's triangles by category; tint.size() must equal
    // mesh.numTriangles() (else an Error). Depth test LEQUAL with a small
    // polygon offset toward the eye, so it draws over the surface pass.
    Status drawTint(const GpuMesh& mesh, const TriangleTint& tint, const Camera& cam,
                    const std::array<glm::vec4, 4>& palette, const OverlaySettings& s);

private:
    gl::Program lines_, tint_;
};

}  // namespace subdisp
