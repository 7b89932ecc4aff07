include(GoogleTest)

set(SUBDISP_TEST_DATA ${SUBDISP_SOURCE_DIR}/tests/data)
set(SUBDISP_MODELS ${SUBDISP_SOURCE_DIR}/models)

# One gtest executable per module: tests/test_<module>.cpp (core, headless)
# and tests/render/test_<module>.cpp (GL through EGL/llvmpipe).
function(subdisp_gtest name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main subdisp_warnings)
  target_compile_definitions(${name} PRIVATE
    SUBDISP_TEST_DATA="${SUBDISP_TEST_DATA}" SUBDISP_MODELS="${SUBDISP_MODELS}"
    SUBDISP_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST TEST_PREFIX "${name}."
                       PROPERTIES TIMEOUT 600)
endfunction()

file(GLOB CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${CORE_TESTS})
  get_filename_component(name ${src} NAME_WE)
  subdisp_gtest(${name} ${src})
  target_link_libraries(${name} PRIVATE subdisp_core OpenMeshCore)
endforeach()

if(TARGET subdisp_render)
  file(GLOB RENDER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render/test_*.cpp)
  foreach(src ${RENDER_TESTS})
    get_filename_component(name ${src} NAME_WE)
    subdisp_gtest(render_${name} ${src})
    target_link_libraries(render_${name} PRIVATE subdisp_render)
  endforeach()
endif()

# Image modules the loader must refuse (tests/cli/tessellate.cmake).
add_library(fake_image_module_version MODULE fake_image_module.cpp)
target_compile_definitions(fake_image_module_version PRIVATE FAKE_VERSION)
add_library(fake_image_module_abi MODULE fake_image_module.cpp)
target_compile_definitions(fake_image_module_abi PRIVATE SUBDISP_IMAGE_ABI="other sources")
foreach(m fake_image_module_version fake_image_module_abi)
  target_include_directories(${m} PRIVATE ${SUBDISP_SOURCE_DIR}/src)
  target_link_libraries(${m} PRIVATE subdisp_warnings subdisp_sanitize)
endforeach()

# The command-line tools, end to end (tests/cli/*.cmake register them).
set(SUBDISP_CLI $<TARGET_FILE:subdisp>)
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh)
set(BAD ${SUBDISP_TEST_DATA}/bad)
# An invocation that must fail with exit code 1 and one stderr line matching regex.
function(subdisp_cli_error name regex)
  add_test(NAME cli.${name} COMMAND ${EXPECT} 1 "${regex}" -- ${ARGN})
endfunction()
file(GLOB CLI_TEST_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cmake)
foreach(f ${CLI_TEST_FILES})
  include(${f})
endforeach()

add_test(NAME layout.core_has_no_gl
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_core_no_gl.sh ${SUBDISP_SOURCE_DIR}/src/core)
