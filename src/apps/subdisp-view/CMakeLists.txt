# subdisp-view: the interactive LOD viewer (docs/viewer.md).
#
# subdisp_view_lib: the viewer's pieces without a window (orbit camera,
# overlay geometry, the LOD worker, dropped-file handling) -- tested headless
# by tests/view/. subdisp-view: the GLFW + Dear ImGui application on top.
add_library(subdisp_view_lib STATIC
  orbit_camera.cpp
  overlay_geometry.cpp
  lod_worker.cpp
  scene_edit.cpp
)
target_include_directories(subdisp_view_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# subdisp_render for its CPU helpers (render/debug_values.h rateValues,
# perTriangle); nothing in the library calls GL.
target_link_libraries(subdisp_view_lib PUBLIC subdisp_core subdisp_render Threads::Threads
                      PRIVATE subdisp_warnings)

# Debian's libimgui-dev ships the GLFW and OpenGL 3 backends compiled into
# libimgui.a (headers under backends/), so nothing is compiled here.
add_executable(subdisp-view
  main.cpp
  viewer.cpp
  viewer_panel.cpp
  viewer_options.cpp
)
target_link_libraries(subdisp-view PRIVATE subdisp_view_lib subdisp_cli_options subdisp_render PkgConfig::IMGUI glfw
                      CLI11::CLI11 nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS} subdisp_warnings)
