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
  gpu_vertex.cpp
)
target_include_directories(subdisp_core PUBLIC ${SUBDISP_SOURCE_DIR}/src)
target_link_libraries(subdisp_core
  PUBLIC OpenSubdiv::osdCPU glm::glm TBB::tbb nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS}
  PRIVATE OpenMeshCore embree subdisp_warnings subdisp_sanitize)

# OpenImageIO in a module of its own, opened by image.cpp at the first image
# read or write (image_codec.h: its 261 shared libraries cost a third of a
# second at every start-up otherwise). Nothing else links OpenImageIO.
add_library(subdisp_image MODULE image_codec_oiio.cpp)
target_include_directories(subdisp_image PRIVATE ${SUBDISP_SOURCE_DIR}/src)
target_link_libraries(subdisp_image PRIVATE PkgConfig::OIIO subdisp_warnings subdisp_sanitize)
set_target_properties(subdisp_image PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# The module and its user must come from the same sources: both get a hash
# of the two headers they share (configure runs again when either changes),
# and image.cpp refuses a module whose hash differs.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS image.h image_codec.h)
file(READ image.h _image_h)
file(READ image_codec.h _image_codec_h)
string(SHA1 SUBDISP_IMAGE_ABI "${_image_h}${_image_codec_h}")
target_compile_definitions(subdisp_image PRIVATE SUBDISP_IMAGE_ABI="${SUBDISP_IMAGE_ABI}")
target_compile_definitions(subdisp_core PRIVATE SUBDISP_IMAGE_MODULE_PATH="$<TARGET_FILE:subdisp_image>"
                                                SUBDISP_IMAGE_ABI="${SUBDISP_IMAGE_ABI}")
add_dependencies(subdisp_core subdisp_image)
target_link_libraries(subdisp_core INTERFACE subdisp_sanitize)

# The evaluation hot paths are compiled with -O3 (loop unrolling and
# vectorisation of the patch kernels) in optimised builds, without errno
# from sqrt and without FP-trap semantics, so that the batch kernels'
# loops (sqrt, selects over divisions) vectorise, and with contraction into
# fused multiply-adds. The files are built for the x86-64 baseline, which has
# no FMA, so only the batch kernels' AVX2 and AVX-512 copies
# (simd_dispatch.h) fuse, and the B-spline batch kernels evaluate in power
# form in v: they agree with the scalar code to rounding
# (1e-12 of a value's size, tested), and a run's output depends only on the
# rates and the CPU's instruction set (1 vs 2 threads, cached vs fresh:
# bit-identical, tested).
if(NOT CMAKE_BUILD_TYPE STREQUAL "Debug")
  set_source_files_properties(subdivision.cpp tessellate.cpp displace.cpp accuracy.cpp texture.cpp lod.cpp
                              PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno;-fno-trapping-math;-ffp-contract=fast")
endif()
