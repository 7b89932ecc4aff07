#version 450 core
// Hardware-tessellation backend, control stage: OpenSubdiv's B-spline
// patch control shader (B-spline -> Bezier points, screen-space factors).
#include "patch_common.glsl"
#include "osd:bspline.tesc"
// OsdGetPatchIndex(gl_PrimitiveID) = the patch index of the points.
int OsdPrimitiveIdBase() { return inpt[0].patchIndex - gl_PrimitiveID; }
