#version 450 core
// Hardware-tessellation backend, vertex stage: OpenSubdiv's B-spline patch
// vertex shader (passes the patch points through).
#include "patch_common.glsl"
#include "osd:bspline.vert"
int OsdPrimitiveIdBase() { return 0; }  // (not called here)
