# subdisp_core: everything that is not GL. No GL/GLFW/EGL header may appear
# here (tests/test_layout checks it).
add_library(subdisp_core STATIC
  mesh.cpp
  camera.cpp
  scene.cpp
  pipeline.cpp
  param_space.cpp
  accuracy.cpp
  hausdorff.cpp
  baselines.cpp
  silhouette.cpp
  lod.cpp
  io_obj.cpp
  io_mesh.cpp
  io_write.cpp
  image.cpp
  texture.cpp
  subdivision.cpp
  displace.cpp
  tessellate.cpp
)
target_include_directories(subdisp_core PUBLIC ${SUBDISP_SOURCE_DIR}/src)
target_link_libraries(subdisp_core
  PUBLIC OpenSubdiv::osdCPU glm::glm PkgConfig::OIIO TBB::tbb nlohmann_json::nlohmann_json
  PRIVATE OpenMeshCore embree subdisp_warnings subdisp_sanitize)
target_link_libraries(subdisp_core INTERFACE subdisp_sanitize)

# The evaluation hot paths are compiled with -O3 (loop unrolling and
# vectorisation of the patch kernels) in optimised builds, without errno
# from sqrt and without FP-trap semantics, so that the batch kernels'
# loops (sqrt, selects over divisions) vectorise, and without contraction
# into fused multiply-adds, so that the AVX2 copies of those kernels
# (simd_dispatch.h) round like the baseline. No flag changes a value:
# results stay bit-identical to the scalar code (tested).
if(NOT CMAKE_BUILD_TYPE STREQUAL "Debug")
  set_source_files_properties(subdivision.cpp tessellate.cpp displace.cpp accuracy.cpp texture.cpp lod.cpp
                              PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno;-fno-trapping-math;-ffp-contract=off")
endif()
