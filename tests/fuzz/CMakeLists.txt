# libFuzzer targets for the loaders (issue 8): OBJ text (parseObj in memory,
# then topology and tessellation for small meshes), scene JSON and images
# through OpenImageIO. clang only:
#   CC=clang CXX=clang++ cmake -B build-fuzz -DSUBDISP_BUILD_FUZZERS=ON -DSUBDISP_SANITIZE=ON ...
# tests/fuzz/run.sh builds them and runs each for a bounded time on the seed
# corpus (tests/fuzz/corpus/<target>/). Crashes become files in
# tests/fuzz/regressions/<target>/, replayed by test_fuzz_corpus in every
# build.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SUBDISP_BUILD_FUZZERS needs clang: configure with CC=clang CXX=clang++")
endif()
# Coverage feedback from our own code (the libraries below are not
# instrumented; their crashes are still caught).
target_compile_options(subdisp_core PRIVATE -fsanitize=fuzzer-no-link)
foreach(t obj scene image mesh)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE subdisp_core subdisp_warnings)
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()
