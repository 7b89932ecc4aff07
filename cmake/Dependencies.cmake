# Every dependency is a Debian 12 package (scripts/setup.sh installs them).

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)

# OpenSubdiv: Debian's OpenSubdivConfig.cmake names static archives that the
# package does not ship, so locate the shared library and headers directly.
find_path(OSD_INCLUDE_DIR opensubdiv/version.h REQUIRED)
find_library(OSD_CPU_LIBRARY NAMES osdCPU REQUIRED)
add_library(OpenSubdiv::osdCPU UNKNOWN IMPORTED)
set_target_properties(OpenSubdiv::osdCPU PROPERTIES
  IMPORTED_LOCATION "${OSD_CPU_LIBRARY}"
  INTERFACE_INCLUDE_DIRECTORIES "${OSD_INCLUDE_DIR}")
find_library(OSD_GPU_LIBRARY NAMES osdGPU)
if(OSD_GPU_LIBRARY)
  # The GLSL patch shader sources of the hardware-tessellation backend.
  add_library(OpenSubdiv::osdGPU UNKNOWN IMPORTED)
  set_target_properties(OpenSubdiv::osdGPU PROPERTIES
    IMPORTED_LOCATION "${OSD_GPU_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${OSD_INCLUDE_DIR}")
endif()

find_package(OpenMesh REQUIRED)          # OpenMeshCore target
find_package(glm REQUIRED)
# OpenImageIO: Debian's CMake config drags in Imath python targets and
# /usr/include/opencv4, neither of which ships with libopenimageio-dev; its
# pkg-config file is sound.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(embree 3 REQUIRED)

if(SUBDISP_BUILD_RENDER)
  if(NOT OSD_GPU_LIBRARY)
    message(FATAL_ERROR "libosdGPU (Debian package libosd-dev) is needed by the renderer")
  endif()
  pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
  pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
  find_package(glfw3 REQUIRED)
endif()
if(SUBDISP_BUILD_VIEWER)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
endif()
if(SUBDISP_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(SUBDISP_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
