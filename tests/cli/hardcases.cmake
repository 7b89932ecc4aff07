# The hard-case suite (issue 8): tests/hardcases/generate.py writes the meshes,
# height maps and manifest into ${CMAKE_BINARY_DIR}/hardcases at configure
# time (standard-library Python only); test_hardcases checks them through the
# library, and the tests below run every case through `subdisp tessellate`
# (uniform and adaptive, with and without --height): exit 0 with finite,
# correctly closed output, or exit 1 with exactly one stderr line that matches
# the manifest -- never a signal.
# The system interpreter directly (a pyenv shim costs a bash start per test).
find_program(SUBDISP_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SUBDISP_PYTHON)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  set(SUBDISP_PYTHON ${Python3_EXECUTABLE})
endif()
set(SUBDISP_HARD ${CMAKE_BINARY_DIR}/hardcases)
set(SUBDISP_HARD_GEN ${SUBDISP_SOURCE_DIR}/tests/hardcases/generate.py)
set_property(DIRECTORY ${SUBDISP_SOURCE_DIR} APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SUBDISP_HARD_GEN})
execute_process(COMMAND ${SUBDISP_PYTHON} ${SUBDISP_HARD_GEN} ${SUBDISP_HARD} ${SUBDISP_MODELS}
                RESULT_VARIABLE hard_rc ERROR_VARIABLE hard_err)
if(NOT hard_rc EQUAL 0)
  message(FATAL_ERROR "tests/hardcases/generate.py failed: ${hard_err}")
endif()

file(STRINGS ${SUBDISP_HARD}/cases.txt hard_cases)
foreach(line ${hard_cases})
  string(REPLACE " " ";" parts "${line}")
  list(GET parts 0 kind)
  list(GET parts 1 name)
  add_test(NAME hard.cli.${name}
           COMMAND ${SUBDISP_PYTHON} ${SUBDISP_SOURCE_DIR}/tests/hardcases/check_cli.py
                   ${SUBDISP_CLI} ${SUBDISP_HARD} ${kind} ${name})
  set_tests_properties(hard.cli.${name} PROPERTIES TIMEOUT 300 LABELS hard)
  list(LENGTH parts nparts)
  if(nparts GREATER 2)  # "disabled": a known crash outside our code (manifest says which)
    set_tests_properties(hard.cli.${name} PROPERTIES DISABLED TRUE)
  endif()
endforeach()

# Subdivision::refined() used to segfault on Loop meshes, so the default
# adaptive mode (auto patch level) died on any Loop input
# (HardFixedBugs.LoopPatchesDoNotCrash).
add_test(NAME hard.cli.loop_adaptive_patches
         COMMAND ${EXPECT} 0 "watertight" -- ${SUBDISP_CLI} tessellate --mesh ${SUBDISP_HARD}/meshes/tris_loop.obj
                 --scheme loop --size 160x120 --no-measure)
set_tests_properties(hard.cli.loop_adaptive_patches PROPERTIES LABELS hard)
