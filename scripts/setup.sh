# Sourced by quickstart.sh: installs missing Debian packages, configures and
# builds. SUBDISP_BUILD (default build) and SUBDISP_CMAKE_ARGS may be set.

SUBDISP_PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libosd-dev libopenmesh-dev libglm-dev libopenimageio-dev openimageio-tools libtbb-dev libembree-dev
  libcli11-dev nlohmann-json3-dev
  libepoxy-dev libegl-dev libegl-mesa0 libgl1-mesa-dri libglfw3-dev libimgui-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  xvfb xauth xdotool gnuplot-nox python3-matplotlib python3-pil
  clang libclang-rt-14-dev
)

# The sanitizer build (./quickstart.sh sanitize, tests/fuzz/run.sh, .ci/run):
# clang with ASan + UBSan, the libFuzzer targets, RelWithDebInfo (-O2 keeps
# the suite fast; -g gives line numbers). Renderer, viewer and benchmarks
# are left out: Mesa's llvmpipe (uninstrumented, JIT) is what the GL tests
# exercise, and under ASan it is several times slower and reports its own
# driver allocations; the renderer's CPU-side formulas live in the core and
# are tested there.
SUBDISP_SANITIZE_CMAKE_ARGS="-DCMAKE_BUILD_TYPE=RelWithDebInfo -DSUBDISP_SANITIZE=ON -DSUBDISP_BUILD_FUZZERS=ON \
  -DSUBDISP_BUILD_RENDER=OFF -DSUBDISP_BUILD_VIEWER=OFF -DSUBDISP_BUILD_BENCHMARKS=OFF"

# Under ASan the adaptive pipeline on the five largest regression shapes and
# the two tolerance sweeps of test_lod take 2-4 minutes each (15 of the
# sanitizer run's 25); they run unsanitized in `./quickstart.sh test`, and
# the same code paths run sanitized on every smaller case. Set
# SUBDISP_SANITIZE_SKIP= (empty) to run everything.
SUBDISP_SANITIZE_SLOW='AdaptiveThroughThePipeline/catmark_(pawn|bishop|car|pole360|rook)( |$)|Lod\.LowerToleranceNeverGivesFewerVertices|Lod\.MeasuredErrorMeetsToleranceOnEveryModelAndView'

subdisp_install_packages() {
  local missing=()
  for p in "${SUBDISP_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "subdisp: installing ${missing[*]}" >&2
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  fi
}

subdisp_setup() {
  subdisp_install_packages
  SUBDISP_BUILD="${SUBDISP_BUILD:-build}"
  ${SUBDISP_CMAKE_ENV:-} cmake -S . -B "$SUBDISP_BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo ${SUBDISP_CMAKE_ARGS:-} >/dev/null
  cmake --build "$SUBDISP_BUILD" -j"$(nproc)"
}
