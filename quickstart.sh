#!/usr/bin/env bash
# subdisp quick start. On a fresh Debian 12 machine, as root:
#   ./quickstart.sh demo   install what is missing, build, run the main job on the default scene (-> out/)
#   ./quickstart.sh test   install what is missing, build, run the whole test suite (ctest)
# Other verbs: build (set-up only), bench (full benchmark sweep -> out/bench/; docs/ holds the published copies), sanitize (ASan+UBSan test run).
set -euo pipefail
cd "$(dirname "$0")"
verb="${1:-demo}"
shift || true
source scripts/setup.sh

case "$verb" in
  build) subdisp_setup ;;
  demo)
    subdisp_setup
    scripts/demo.sh "$@"
    ;;
  test)
    subdisp_setup
    scripts/ctest_costs.sh seed "$SUBDISP_BUILD" test  # the slowest tests first (see the script)
    cd "$SUBDISP_BUILD"
    ctest --output-on-failure -j"$(nproc)" "$@"
    ;;
  sanitize)
    # ASan + UBSan with clang (see SUBDISP_SANITIZE_CMAKE_ARGS in scripts/setup.sh
    # for what is left out and why); SUBDISP_BUILD overrides the directory.
    root=$PWD
    asan_build="${SUBDISP_BUILD:-build-asan}"
    SUBDISP_BUILD="$asan_build" SUBDISP_CMAKE_ENV="env CC=clang CXX=clang++" \
      SUBDISP_CMAKE_ARGS="$SUBDISP_SANITIZE_CMAKE_ARGS" subdisp_setup
    scripts/ctest_costs.sh seed "$asan_build" sanitize
    cd "$asan_build"
    skip="${SUBDISP_SANITIZE_SKIP-$SUBDISP_SANITIZE_SLOW}"
    # intercept_tls_get_addr=0: LLVM 14's __tls_get_addr interceptor can take a
    # dlopen'ed library's dynamic TLS block (OpenImageIO's, since the image
    # module) for a pre-2.25 glibc one and read garbage as its bounds; the leak
    # check's tracer then dies at exit ("Tracer caught signal 11"), after a
    # test has passed (seen once in 515; fixed upstream in LLVM 17).
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:intercept_tls_get_addr=0 \
    LSAN_OPTIONS="suppressions=$root/tests/sanitizers/lsan.supp:print_suppressions=0" \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest --output-on-failure -j"$(nproc)" \
      ${skip:+-E "$skip"} "$@"
    ;;
  bench)
    subdisp_setup
    scripts/bench.sh "$@"
    ;;
  *) echo "usage: $0 demo|test|build|bench|sanitize" >&2; exit 2 ;;
esac
