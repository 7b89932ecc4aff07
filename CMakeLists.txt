cmake_minimum_required(VERSION 3.20)
project(subdisp VERSION 0.1.0 LANGUAGES CXX C)

# ---- build options (STYLE.md §11: options, not forks) ---------------------
option(SUBDISP_BUILD_RENDER     "Build the OpenGL renderer (EGL/GLFW)"     ON)
option(SUBDISP_BUILD_VIEWER     "Build the interactive viewer subdisp-view" ON)
option(SUBDISP_BUILD_TESTS      "Build the test suite"                      ON)
option(SUBDISP_BUILD_BENCHMARKS "Build the benchmarks"                      ON)
option(SUBDISP_BUILD_FUZZERS    "Build libFuzzer targets (needs clang)"     OFF)
option(SUBDISP_SANITIZE         "Build with AddressSanitizer + UBSan"       OFF)
option(SUBDISP_WERROR           "Treat warnings as errors"                  OFF)
option(SUBDISP_FULL_DEBUG_INFO  "Full -g debug info in RelWithDebInfo builds (default: line tables only)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
# RelWithDebInfo's -g is followed by -g1 (line tables: what perf annotate,
# backtraces and the sanitizers' reports use; no variable locations), which
# compiles about 30% faster here (cmd_accuracy.cpp: 17.6 s against 24.7 s,
# three runs each): that is a minute of every clean build and of CI. For
# variable-level debugging configure with -DSUBDISP_FULL_DEBUG_INFO=ON or a
# Debug build.
if(NOT SUBDISP_FULL_DEBUG_INFO)
  add_compile_options($<$<CONFIG:RelWithDebInfo>:-g1>)
endif()

# Warnings travel as an interface target so that third-party code is not
# compiled with them.
add_library(subdisp_warnings INTERFACE)
target_compile_options(subdisp_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wnon-virtual-dtor -Wcast-align
  -Woverloaded-virtual -Wno-unused-parameter
  $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local>)  # GCC's spelling; clang (sanitizer/fuzz builds) has no equivalent
if(SUBDISP_WERROR)
  target_compile_options(subdisp_warnings INTERFACE -Werror)
endif()

add_library(subdisp_sanitize INTERFACE)
if(SUBDISP_SANITIZE)
  target_compile_options(subdisp_sanitize INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(subdisp_sanitize INTERFACE -fsanitize=address,undefined)
endif()

include(cmake/Dependencies.cmake)

set(SUBDISP_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
add_subdirectory(src/core)
if(SUBDISP_BUILD_RENDER)
  add_subdirectory(src/render)
endif()
add_subdirectory(src/apps)

if(SUBDISP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SUBDISP_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(SUBDISP_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
