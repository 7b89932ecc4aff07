// OpenSubdiv's GLSL patch code, configured for subdisp's hardware-
// tessellation backend (render/gpu_patches.h). Included by patch.vert,
// patch.tesc and patch.tese after #version and the variant defines.
//
// * Tessellation factors are screen-space (OSD_ENABLE_SCREENSPACE_
//   TESSELLATION): OpenSubdiv projects the bounding sphere of each limit
//   boundary curve and asks for OsdTessLevel() segments per unit of NDC
//   height; the renderer sets u_tessLevel = viewport height / (2 * target
//   edge length in pixels), so an edge is cut into pieces of about that
//   many pixels (at most gl_MaxTessGenLevel / 2 per patch edge).
// * Patches whose control hull (grown by u_cullMargin, the largest
//   displacement) lies wholly outside one clip plane are given zero
//   factors (OSD_ENABLE_PATCH_CULL): what is off screen generates nothing.
//   The limit surface lies inside the hull and the displaced surface
//   within u_cullMargin of it, so nothing visible is culled.
// * Positions are relative to the patches' origin; u_modelView includes
//   the translation back (GpuPatches::origin()).
#define OSD_ENABLE_SCREENSPACE_TESSELLATION
#define OSD_COMPUTE_NORMAL_DERIVATIVES
#define OSD_ENABLE_PATCH_CULL

uniform mat4 u_modelView;
uniform mat4 u_projection;
uniform float u_tessLevel = 1.0;
uniform float u_cullMargin = 0.0;  // object units

mat4 OsdModelViewMatrix() { return u_modelView; }
mat4 OsdProjectionMatrix() { return u_projection; }
mat4 OsdModelViewProjectionMatrix() { return u_projection * u_modelView; }
float OsdTessLevel() { return u_tessLevel; }
int OsdGregoryQuadOffsetBase() { return 0; }
int OsdBaseVertex() { return 0; }

// The patch index travels with the patch points (render/gpu_patches.h:
// every patch has its own 16 vertices, attribute 1 its index), not as
// gl_PrimitiveID: llvmpipe's tessellation stages number primitives per
// batch of a few dozen patches, not per draw. Each stage defines
// OsdPrimitiveIdBase() (the control stage as patchIndex - gl_PrimitiveID,
// so OpenSubdiv's OsdGetPatchIndex(gl_PrimitiveID) is the true index).
#define OSD_USER_VARYING_ATTRIBUTE_DECLARE layout(location = 1) in int a_patchIndex;
#define OSD_USER_VARYING_DECLARE int patchIndex;
#define OSD_USER_VARYING_PER_VERTEX() outpt.patchIndex = a_patchIndex
#define OSD_USER_VARYING_PER_CONTROL_POINT(ID_OUT, ID_IN) outpt[ID_OUT].patchIndex = inpt[ID_IN].patchIndex

#include "osd:common"

// OpenSubdiv's clip flags of a patch point, with the margin: a point moved
// by at most d changes clip x, y, z by at most d |row| and w by d |row 3|.
#undef OSD_PATCH_CULL_COMPUTE_CLIPFLAGS
#define OSD_PATCH_CULL_COMPUTE_CLIPFLAGS(P) \
    mat4 mvp_ = OsdModelViewProjectionMatrix(); \
    vec4 clipPos = mvp_ * P; \
    mat4 rows_ = transpose(mvp_); \
    float mw_ = u_cullMargin * length(rows_[3].xyz); \
    vec3 m_ = u_cullMargin * vec3(length(rows_[0].xyz), length(rows_[1].xyz), length(rows_[2].xyz)) + mw_; \
    bvec3 clip0 = lessThan(clipPos.xyz - m_, vec3(clipPos.w)); \
    bvec3 clip1 = greaterThan(clipPos.xyz + m_, -vec3(clipPos.w)); \
    outpt.v.clipFlag = ivec3(clip0) + 2 * ivec3(clip1);
