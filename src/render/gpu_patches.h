// The optional hardware-tessellation backend: the limit surface as
// OpenSubdiv patches on the GPU, tessellated by the tessellation stages.
//
// GpuPatches::create() refines the control mesh adaptively (Far, feature
// isolation to `isolation` levels), builds a Far::PatchTable with B-spline
// end caps -- so every patch, irregular ones included, is a 16-point
// bicubic B-spline and one shader program draws them all -- and uploads:
//   * the patches' points (control, refined and end-cap local points), 16
//     vertices per patch (GL_PATCHES of 16, drawn without an index buffer)
//     of float positions RELATIVE TO origin(), like GpuMesh, and the patch
//     index (llvmpipe's gl_PrimitiveID cannot be trusted in these stages);
//   * the patches' Far::PatchParam as a texture buffer (OpenSubdiv's
//     OsdPatchParamBuffer);
//   * the face-varying UV patches (indices, PatchParams, values), evaluated
//     in the evaluation shader for the height lookup and the tangent frame.
// The shaders (shaders/patch.*) are OpenSubdiv's GLSL patch code
// (Osd::GLSLPatchShaderSource: its B-spline vertex and control shaders,
// screen-space tessellation factors) and an evaluation shader of subdisp's
// that displaces p + s(h - m) n and computes the displaced normal and the
// tangent frame the way core/displace.h does. The Renderer draws them when
// DrawInputs::patches is set. The CPU path stays the default and the one
// the accuracy numbers are about; this backend is compared against it by
// `subdisp silhouette --methods ...,gpu` and by tests on llvmpipe.
#pragma once

#include <glm/vec3.hpp>

#include "core/result.h"
#include "core/subdivision.h"
#include "render/gl_objects.h"

namespace subdisp {

struct GpuPatchesOptions {
    // Adaptive refinement levels around irregular features (1..10); raised
    // to ceil(sharpness) of the sharpest semi-sharp crease or corner.
    int isolation = 3;
};

class GpuPatches {
public:
    GpuPatches() = default;
    // Fails on a patch type the shaders do not draw (it cannot happen with
    // B-spline end caps on a Catmull-Clark mesh, but is checked), on a bad
    // isolation level and on GL allocation errors. Needs a current context.
    static Result<GpuPatches> create(const Subdivision& sd, const GpuPatchesOptions& opts = {});

    // Binds the VAO and the patch / face-varying buffers to the texture
    // units the patch shaders read (see shaders/patch_common.glsl) and
    // draws every patch; the caller has the program bound.
    void draw() const;

    glm::dvec3 origin() const { return origin_; }
    int numPatches() const { return numPatches_; }
    int numPoints() const { return numPoints_; }
    bool hasUVs() const { return fvarStride_ > 0; }
    // OSD_PATCH_DESCRIPTOR_* of the UV patches (REGULAR = 6, QUADS = 3) and
    // their number of points.
    int fvarPatchType() const { return fvarType_; }
    int fvarStride() const { return fvarStride_; }

private:
    gl::VertexArray vao_;
    gl::Buffer points_, patchParams_, fvarIndices_, fvarParams_, fvarValues_;
    gl::Texture patchParamTex_, fvarIndexTex_, fvarParamTex_, fvarValueTex_;
    glm::dvec3 origin_{0};
    int numPatches_ = 0, numPoints_ = 0, fvarType_ = 0, fvarStride_ = 0;
};

}  // namespace subdisp
