add_subdirectory(subdisp)
if(SUBDISP_BUILD_VIEWER AND SUBDISP_BUILD_RENDER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/subdisp-view/CMakeLists.txt)
  add_subdirectory(subdisp-view)
endif()
