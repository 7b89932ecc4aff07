# subdisp_render: the only place that talks to GL.
file(GLOB SUBDISP_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(SUBDISP_RENDER_SOURCES)
  add_library(subdisp_render STATIC ${SUBDISP_RENDER_SOURCES})
  target_include_directories(subdisp_render PUBLIC ${SUBDISP_SOURCE_DIR}/src)
  target_link_libraries(subdisp_render PUBLIC subdisp_core PkgConfig::EPOXY PkgConfig::EGL glfw OpenSubdiv::osdGPU
                        PRIVATE subdisp_warnings)
  target_compile_definitions(subdisp_render PUBLIC SUBDISP_SHADER_DIR="${SUBDISP_SOURCE_DIR}/shaders")
endif()
