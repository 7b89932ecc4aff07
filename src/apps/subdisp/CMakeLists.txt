file(GLOB SUBDISP_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# Commands that need the renderer are named cmd_render*.cpp / cmd_silhouette*.cpp.
if(NOT TARGET subdisp_render)
  list(FILTER SUBDISP_CLI_SOURCES EXCLUDE REGEX "cmd_(render|silhouette)[^/]*\\.cpp$")
endif()
# The flags and checks both programs share (options.cpp), compiled once for
# subdisp and subdisp-view.
list(FILTER SUBDISP_CLI_SOURCES EXCLUDE REGEX "/options\\.cpp$")
add_library(subdisp_cli_options STATIC options.cpp)
target_include_directories(subdisp_cli_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(subdisp_cli_options PUBLIC subdisp_core CLI11::CLI11 PRIVATE subdisp_warnings)
add_executable(subdisp ${SUBDISP_CLI_SOURCES})
target_link_libraries(subdisp PRIVATE subdisp_cli_options subdisp_core CLI11::CLI11 subdisp_warnings)
set_source_files_properties(cmd_accuracy.cpp PROPERTIES COMPILE_DEFINITIONS SUBDISP_SOURCE_DIR_STR="${SUBDISP_SOURCE_DIR}")
if(TARGET subdisp_render)
  target_link_libraries(subdisp PRIVATE subdisp_render)
  target_compile_definitions(subdisp PRIVATE SUBDISP_HAVE_RENDER=1)
endif()
