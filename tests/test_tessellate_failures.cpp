// The incremental Tessellator when a run fails part way (out of memory at
// every allocation in turn), when rates fall again, and when the evaluation
// switches between batch and per-point: every later run is a fresh
// tessellation's bits, and the cache gives memory back.
//
// This binary replaces the global operator new so that the k-th allocation
// of an armed run throws std::bad_alloc (any thread: TBB's workers too).
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <random>

#include "core/displace.h"
#include "core/tessellate.h"
#include "core/texture.h"
#include "test_support.h"

namespace {
std::atomic<long> g_allocsLeft{-1};  // < 0: disarmed
}  // namespace

void* operator new(std::size_t n) {
    if (g_allocsLeft.load(std::memory_order_relaxed) >= 0 && g_allocsLeft.fetch_sub(1) == 0) throw std::bad_alloc();
    if (void* p = std::malloc(n ? n : 1)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return ::operator new(n); }
// (Not inlined: GCC would see free() of what operator new returned, not
// knowing this operator new is malloc, and warn -Wmismatched-new-delete.)
__attribute__((noinline)) void operator delete(void* p) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete[](void* p) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete(void* p, std::size_t) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace subdisp;

namespace {

void expectSameBits(const TessMesh& a, const TessMesh& b, const std::string& what) {
    ASSERT_EQ(a.numVertices(), b.numVertices()) << what;
    EXPECT_EQ(0, std::memcmp(a.P.data(), b.P.data(), a.P.size() * sizeof(a.P[0]))) << what;
    EXPECT_EQ(0, std::memcmp(a.N.data(), b.N.data(), a.N.size() * sizeof(a.N[0]))) << what;
    EXPECT_EQ(0, std::memcmp(a.T.data(), b.T.data(), a.T.size() * sizeof(a.T[0]))) << what;
    EXPECT_EQ(0, std::memcmp(a.UV.data(), b.UV.data(), a.UV.size() * sizeof(a.UV[0]))) << what;
    EXPECT_EQ(a.posId, b.posId) << what;
    EXPECT_EQ(a.indices, b.indices) << what;
}

// A height map with detail at every texel (so that displaced points differ
// from face to face and a stale one shows).
Displacement bumpyDisplacement(std::shared_ptr<HeightMap>& keep) {
    const int n = 64;
    std::vector<float> v(static_cast<size_t>(n) * n);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) v[static_cast<size_t>(y) * n + x] = 0.5f + 0.5f * std::sin(0.7f * x) * std::cos(0.45f * y);
    keep = std::make_shared<HeightMap>(HeightMap::fromValues(n, n, std::move(v), Wrap::Repeat, HeightFilter::CatmullRom));
    Displacement d;
    d.map = keep.get();
    d.scale = 0.05;
    d.midlevel = 0.5;
    return d;
}

// Rates 2 everywhere but face f's edges (and so its interior) at `high`.
TessRates oneFaceHigh(const Subdivision& sd, int f, int high) {
    TessRates r = uniformRates(sd, 2);
    for (int e : sd.base().GetFaceEdges(f)) r.edge[e] = high;
    if (!r.inner.empty()) r.inner[2 * f] = r.inner[2 * f + 1] = high;
    return r;
}

}  // namespace

// Allocation k of a run at high rates throws, for every k until the run gets
// through: the run's exception reaches the caller, and the runs after it (at
// the old rates, which the cache held, and at the new ones) are a fresh
// tessellation's bits, finite. (Before, placed blocks and new counts stayed
// behind flags that called the old contents valid: the rerun at the old rates
// gave 1,273 vertices instead of 153, some not finite.)
TEST(TessellatorFailure, AnAllocationThatThrowsMidRunLeavesNoStaleCache) {
    ControlMesh m = test::loadMesh(SUBDISP_MODELS "/opensubdiv/catmark_torus.obj");
    auto sd = test::makeSubdivision(m);
    std::shared_ptr<HeightMap> keep;
    const Displacement disp = bumpyDisplacement(keep);
    const TessRates low = uniformRates(*sd, 2), high = uniformRates(*sd, 7);
    const TessMesh freshLow = tessellate(*sd, low, disp), freshHigh = tessellate(*sd, high, disp);
    TessOptions opts;
    opts.threads = 2;
    int threw = 0;
    bool completed = false;
    for (long k = 0; k < 5000 && !completed; ++k) {
        Tessellator t(*sd, disp);
        t.run(low, opts);
        g_allocsLeft = k;
        try {
            t.run(high, opts);
            completed = true;
        } catch (const std::bad_alloc&) {
            ++threw;
        }
        g_allocsLeft = -1;
        if (!completed) {
            EXPECT_EQ(0, t.mesh().numVertices()) << "k " << k << ": the failed run's mesh is left";
        }
        expectSameBits(t.run(low, opts), freshLow, "low after a failure at allocation " + std::to_string(k));
        EXPECT_TRUE(allFinite(t.mesh())) << k;
        expectSameBits(t.run(high, opts), freshHigh, "high after a failure at allocation " + std::to_string(k));
        if (::testing::Test::HasFailure()) break;
    }
    EXPECT_TRUE(completed) << "no run got through 5000 allocations";
    EXPECT_GT(threw, 20) << "the sweep met too few allocations to test anything";
    std::printf("%d allocations of the run at rate 7 threw in turn\n", threw);
}

// A camera that comes close to every face in turn (one face at rate 48, the
// rest at 2): the cache follows the rates down again -- it holds about what
// the current view needs, not every face's largest block -- and
// clearCache() frees it. (Before: 74,368 points held at the end for a view
// of 153 vertices, and as many after clearCache().)
TEST(TessellatorFailure, FallingRatesGiveTheCacheBack) {
    ControlMesh m = test::loadMesh(SUBDISP_MODELS "/opensubdiv/catmark_torus.obj");
    auto sd = test::makeSubdivision(m);
    Tessellator t(*sd, Displacement{});
    size_t largest = 0;
    for (int f = 0; f < sd->numFaces(); ++f) {
        const TessRates r = oneFaceHigh(*sd, f, 48);
        const TessMesh& a = t.run(r);
        largest = std::max(largest, a.numVertices());
        EXPECT_LE(t.cachedPoints(), 3 * largest + 4096) << "face " << f;
    }
    const TessRates low = uniformRates(*sd, 2);
    const TessMesh& a = t.run(low);
    expectSameBits(a, tessellate(*sd, low, Displacement{}), "back to rate 2");
    // One compaction after the rates fell: at most the live blocks (each
    // face's interior and edges at rate 2) and the 1.5x slack compact() allows.
    t.run(low);
    EXPECT_LE(t.cachedPoints(), 3 * a.numVertices() + 8192);
    EXPECT_LE(t.cachedPoints(), largest) << "the cache holds more than the largest view needed";
    t.clearCache();
    EXPECT_EQ(0u, t.cachedPoints());
    expectSameBits(t.run(low), tessellate(*sd, low, Displacement{}), "after clearCache");
    EXPECT_EQ(static_cast<int64_t>(t.mesh().numVertices()), t.lastEvaluated())
        << "after clearCache every point is evaluated again";
}

// Batch and per-point evaluation agree to rounding only: a Tessellator that
// switches gives the bits of a fresh run with the new setting (before, the
// points of the other setting were reused: 147 of 3,405 positions differed on
// Spot).
TEST(TessellatorFailure, SwitchingBatchEvaluationStartsAfresh) {
    ControlMesh m = test::loadMesh(SUBDISP_MODELS "/spot/spot_control_mesh.obj");
    auto sd = test::makeSubdivision(m);
    std::shared_ptr<HeightMap> keep;
    const Displacement disp = bumpyDisplacement(keep);
    std::mt19937 rng(5);
    Tessellator t(*sd, disp);
    TessRates r = uniformRates(*sd, 3);
    for (int step = 0; step < 6; ++step) {
        for (int& e : r.edge)
            if (rng() % 4 == 0) e = 1 + static_cast<int>(rng() % 9);
        TessOptions o;
        o.batch = step % 2 == 0;
        TessOptions fresh = o;
        expectSameBits(t.run(r, o), tessellate(*sd, r, disp, fresh), "step " + std::to_string(step));
    }
}
