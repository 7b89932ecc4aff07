# Google Benchmark micro-benchmarks of the hot paths (`./quickstart.sh bench`
# runs them and writes JSON next to the accuracy sweep).
add_executable(subdisp_bench bench_hotpaths.cpp)
target_link_libraries(subdisp_bench PRIVATE subdisp_core benchmark::benchmark subdisp_warnings)
target_compile_definitions(subdisp_bench PRIVATE SUBDISP_MODELS="${SUBDISP_SOURCE_DIR}/models")
