// Micro-benchmarks of the hot paths, on the bundled default scene seen by its
// camera at 1280x720 (rates from the adaptive rule at 1 px):
//   BfrEvaluateNaive     - a plain loop of Bfr Surface::Evaluate (P, Du, Dv)
//                          at the same points the tessellator evaluates: the
//                          baseline the issue names
//   TessellateDisplace   - tessellate + displace + normals + tangents
//                          (PerPoint: without the batch path; BfrOnly:
//                          without subdisp's patch kernels; NoFit: boundary
//                          patches on Bfr, as before they were fitted;
//                          Cached: through Tessellator::run, which caches)
//   Paired...            - two options alternating in one loop (A/B at the
//                          same machine state; Control: equal options;
//                          OrbitPatterns: the orbit step, patterns on/off)
//   TessellateLimit      - the same rates, limit surface only (no displacement)
//   TessellatorRerun     - the same split: bookkeeping only / evaluation
//   SurfaceBatchKernel   - evalSurfaceBatch alone on bound faces (the floor)
//   HeightSampleBatch    - the height map's batch sampler alone
//   RegularKernelRows    - the scalar bicubic code with and without row-cache hits
//   BindFaces            - binding every face (Bfr surfaces, patch points,
//                          the kernels' check against Bfr)
//   RateSelection        - the adaptive rule's initial estimate (no loop)
//   AdaptiveRule         - the whole rule (estimate + verify loops), and the
//                          viewer's preview (estimate loops, packed vertices)
//   MeasureError         - the independent error measurement (per sample /
//                          in batches)
//   P99OfSamples         - the measurement's p99 over its per-face sample
//                          lists (gathered for std::nth_element / counted in
//                          place by kthSmallest)
//   RendererVertices     - the renderer's packed vertices from a finished mesh
//                          (UV scale estimated from triangles, or analytic)
//   Memcpy               - write bandwidth of this machine, for the ratio
// Items processed are output vertices (or evaluated points); bytes are the
// bytes written per output vertex.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <fstream>
#include <span>
#include <string>

#include <glm/trigonometric.hpp>

#include <opensubdiv/bfr/tessellation.h>

#include "core/accuracy.h"
#include "core/gpu_vertex.h"
#include "core/lod.h"
#include "core/order_stat.h"
#include "core/pipeline.h"

using namespace subdisp;

namespace {

struct Fixture {
    PreparedScene ps;
    const Subdivision* sd = nullptr;
    Camera cam;
    AdaptiveResult adaptive;
    std::vector<std::pair<int, glm::dvec2>> points;  // every (face, u, v) the tessellator evaluates
};

Fixture& fixture() {
    static Fixture* f = [] {
        auto* fx = new Fixture;
        auto scene = loadScene(SUBDISP_MODELS "/default_scene.json");
        if (!scene) { std::fprintf(stderr, "%s\n", scene.error().message.c_str()); std::exit(1); }
        auto ps = prepareScene(scene.value());
        if (!ps) { std::fprintf(stderr, "%s\n", ps.error().message.c_str()); std::exit(1); }
        fx->ps = std::move(ps.value());
        fx->sd = fx->ps.patches(autoPatchLevel(*fx->ps.subdivision)).value();
        fx->cam = sceneCamera(fx->ps).value();
        LodOptions lo;
        lo.tolerancePx = 1.0;
        lo.maxRate = fx->ps.scene.maxRate;
        fx->adaptive = tessellateAdaptive(*fx->sd, fx->ps.displacement(), fx->cam, lo);
        const TessMesh& m = fx->adaptive.mesh;
        for (size_t i = 0; i < m.numVertices(); ++i) fx->points.push_back({m.face[i], glm::dvec2(m.param[i])});
        return fx;
    }();
    return *f;
}

constexpr double kBytesPerVertex = TessMesh::kBytesPerVertex;

void BfrEvaluateNaive(benchmark::State& state) {
    Fixture& fx = fixture();
    const Subdivision& sd = *fx.sd;
    Bfr::Surface<double> surf;
    std::vector<double> patch;
    double sink = 0;
    for (auto _ : state) {
        int bound = -1;
        for (auto& [f, uv] : fx.points) {
            if (f != bound) {
                bound = f;
                sd.factory().InitVertexSurface(f, &surf);
                patch.resize(3 * static_cast<size_t>(surf.GetNumPatchPoints()));
                surf.PreparePatchPoints(sd.controlPoints(), 3, patch.data(), 3);
            }
            double P[3], Du[3], Dv[3], c[2] = {uv.x, uv.y};
            surf.Evaluate(c, patch.data(), 3, P, Du, Dv);
            sink += P[0] + Du[1] + Dv[2];
        }
    }
    benchmark::DoNotOptimize(sink);
    state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(fx.points.size()));
}
BENCHMARK(BfrEvaluateNaive)->Unit(benchmark::kMillisecond)->UseRealTime();

// A fresh tessellate() per iteration; items are output vertices.
void tessellateLoop(benchmark::State& state, const Subdivision& sd, const TessOptions& to, bool displace = true) {
    Fixture& fx = fixture();
    const Displacement disp = displace ? fx.ps.displacement() : Displacement{};
    size_t nv = 0, nt = 0;
    TessStats sum;
    for (auto _ : state) {
        TessStats st;
        TessMesh m = tessellate(sd, fx.adaptive.rates, disp, to, &st);
        nv = m.numVertices();
        nt = m.numTriangles();
        benchmark::DoNotOptimize(m.P.data());
        sum.msPrepare += st.msPrepare, sum.msBind += st.msBind, sum.msNumber += st.msNumber;
        sum.msEvaluate += st.msEvaluate, sum.msWrite += st.msWrite, sum.milliseconds += st.milliseconds;
    }
    state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(nv));
    state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * nv * kBytesPerVertex));
    // The index stream the same run writes, per vertex (3 x 4 B a triangle;
    // bytes_per_second counts the vertex streams only).
    state.counters["index_bytes_per_vertex"] = nv ? 12.0 * static_cast<double>(nt) / static_cast<double>(nv) : 0.0;
    // Where Tessellator::run's time went, per tessellation (ms; the rest of
    // the iteration is constructing and destroying the Tessellator).
    const double it = static_cast<double>(state.iterations());
    state.counters["ms_prepare"] = sum.msPrepare / it;
    state.counters["ms_bind"] = sum.msBind / it;
    state.counters["ms_number"] = sum.msNumber / it;
    state.counters["ms_evaluate"] = sum.msEvaluate / it;
    state.counters["ms_write"] = sum.msWrite / it;
    state.counters["ms_run"] = sum.milliseconds / it;
}

void TessellateDisplace(benchmark::State& state) {
    TessOptions to;
    to.threads = static_cast<int>(state.range(0));
    tessellateLoop(state, *fixture().sd, to);
}
BENCHMARK(TessellateDisplace)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same rates on the limit surface alone (no height sampling, no
// displaced frame): what the displacement costs.
void TessellateLimit(benchmark::State& state) {
    TessOptions to;
    to.threads = static_cast<int>(state.range(0));
    tessellateLoop(state, *fixture().sd, to, false);
}
BENCHMARK(TessellateLimit)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// Before/after the batch path: one evalSurface call per point.
void TessellateDisplacePerPoint(benchmark::State& state) {
    TessOptions to;
    to.threads = static_cast<int>(state.range(0));
    to.batch = false;
    tessellateLoop(state, *fixture().sd, to);
}
BENCHMARK(TessellateDisplacePerPoint)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// The fixture's patch-level subdivision refined again, with one of its
// evaluation switches off: the "before" of a benchmark pair.
std::unique_ptr<Subdivision> withSwitchOff(void (Subdivision::*set)(bool)) {
    Fixture& fx = fixture();
    auto s = Subdivision::refined(*fx.ps.subdivision, fx.sd->patchLevel());
    (s.value().get()->*set)(false);
    return std::move(s.value());
}

// A/B in one process: every iteration runs side 0 and side 1 in turn,
// setup(side) untimed, then timed(side) timed, so both sides see the same
// machine state (this VM's speed drifts by up to 25% within minutes, and
// separate benchmarks, even interleaved, sample it half a second apart):
// the counters are each side's mean time and their ratio b / a.
template <class Setup, class Timed>
void pairedLoop(benchmark::State& state, Setup&& setup, Timed&& timed) {
    double ms[2] = {0, 0};
    for (auto _ : state)
        for (int side = 0; side < 2; ++side) {
            setup(side);
            const auto t0 = std::chrono::steady_clock::now();
            timed(side);
            ms[side] += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        }
    const double it = static_cast<double>(state.iterations());
    state.counters["ms_a"] = ms[0] / it;
    state.counters["ms_b"] = ms[1] / it;
    state.counters["ratio"] = ms[1] / ms[0];
}
// Two TessOptions, a fresh tessellation each. The control pairs equal options.
void pairedTessellations(benchmark::State& state, const TessOptions& a, const TessOptions& b) {
    Fixture& fx = fixture();
    const Displacement disp = fx.ps.displacement();
    size_t nv = 0;
    pairedLoop(state, [](int) {}, [&](int side) {
        TessMesh m = tessellate(*fx.sd, fx.adaptive.rates, disp, side ? b : a);
        benchmark::DoNotOptimize(m.P.data());
        nv = m.numVertices();
    });
    state.SetItemsProcessed(state.iterations() * 2 * static_cast<int64_t>(nv));
}
void PairedControl(benchmark::State& state) {
    TessOptions to;
    to.threads = 1;
    pairedTessellations(state, to, to);
}
BENCHMARK(PairedControl)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(4);

// Before/after the regular-patch kernels: the per-point tessellation with
// every point through Bfr's general evaluation.
void TessellateDisplaceBfrOnly(benchmark::State& state) {
    static std::unique_ptr<Subdivision> slow = withSwitchOff(&Subdivision::setFastEvaluation);
    TessOptions to;
    to.threads = static_cast<int>(state.range(0));
    to.batch = false;  // per point, as TessellateDisplacePerPoint: only the kernels differ
    tessellateLoop(state, *slow, to);
}
BENCHMARK(TessellateDisplaceBfrOnly)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// Before/after the one-shot path of tessellate() (interiors straight into
// the output): the same fresh tessellation through Tessellator::run, which
// caches every point for later runs and copies it out.
void TessellateDisplaceCached(benchmark::State& state) {
    Fixture& fx = fixture();
    TessOptions to;
    to.threads = static_cast<int>(state.range(0));
    size_t nv = 0;
    for (auto _ : state) {
        Tessellator t(*fx.sd, fx.ps.displacement());
        nv = t.run(fx.adaptive.rates, to).numVertices();
        benchmark::DoNotOptimize(t.mesh().P.data());
    }
    state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(nv));
}
BENCHMARK(TessellateDisplaceCached)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// Before/after fitting plain B-spline points to the regular patches Bfr
// evaluates with a boundary basis (the default scene's UV seams: 188 faces).
void TessellateDisplaceNoFit(benchmark::State& state) {
    static std::unique_ptr<Subdivision> noFit = withSwitchOff(&Subdivision::setFitRegularPatches);
    TessOptions to;
    to.threads = static_cast<int>(state.range(0));
    tessellateLoop(state, *noFit, to);
}
BENCHMARK(TessellateDisplaceNoFit)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// The fixture's rates after a 1-degree orbit of the camera about its target.
const TessRates& orbitStepRates() {
    Fixture& fx = fixture();
    static TessRates stepped = [&] {
        Camera c = fx.cam;
        glm::dvec3 d = c.eye - c.target;
        double a = glm::radians(1.0);
        c.eye = c.target + glm::dvec3(std::cos(a) * d.x + std::sin(a) * d.z, d.y, -std::sin(a) * d.x + std::cos(a) * d.z);
        LodOptions lo;
        lo.tolerancePx = 1.0;
        lo.maxRate = fx.ps.scene.maxRate;
        return tessellateAdaptive(*fx.sd, fx.ps.displacement(), c, lo).rates;
    }();
    return stepped;
}

// A small orbit step (1 degree about the target): the incremental
// Tessellator re-evaluates only faces whose rates changed; compare with a
// full tessellation of the same rates (TessellateDisplace). Args: threads,
// and shared tessellation patterns (TessOptions::patterns) 1 or 0.
void OrbitStepIncremental(benchmark::State& state) {
    Fixture& fx = fixture();
    const TessRates& stepped = orbitStepRates();
    TessOptions to;
    to.threads = static_cast<int>(state.range(0));
    to.patterns = state.range(1) != 0;
    Tessellator t(*fx.sd, fx.ps.displacement());
    int64_t evaluated = 0;
    size_t nv = 0;
    for (auto _ : state) {
        state.PauseTiming();
        t.run(fx.adaptive.rates, to);  // the view before the step
        state.ResumeTiming();
        TessStats st;
        nv = t.run(stepped, to, &st).numVertices();
        evaluated = st.pointsEvaluated;
    }
    state.counters["points_evaluated"] = static_cast<double>(evaluated);
    state.counters["vertices"] = static_cast<double>(nv);
}
BENCHMARK(OrbitStepIncremental)->Args({1, 1})->Args({2, 1})->Args({1, 0})->Args({2, 0})->Unit(benchmark::kMillisecond)->UseRealTime();

// The orbit step's A/B of the tessellation patterns, by pairedLoop:
// two Tessellators (a: one pattern per face and run, b: shared patterns
// kept across runs) take the step in turn. Arg: threads.
void PairedOrbitPatterns(benchmark::State& state) {
    Fixture& fx = fixture();
    const TessRates& stepped = orbitStepRates();
    TessOptions opt[2];
    opt[0].threads = opt[1].threads = static_cast<int>(state.range(0));
    opt[0].patterns = false;
    Tessellator t0(*fx.sd, fx.ps.displacement()), t1(*fx.sd, fx.ps.displacement());
    Tessellator* t[2] = {&t0, &t1};
    pairedLoop(state, [&](int side) { t[side]->run(fx.adaptive.rates, opt[side]); },  // the view before the step
               [&](int side) { benchmark::DoNotOptimize(t[side]->run(stepped, opt[side]).P.data()); });
}
BENCHMARK(PairedOrbitPatterns)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(4);

// The evaluation kernels alone: evalSurfaceBatch over the fixture's points
// in their output order (each face's interior in rows), 64 at a time, on
// evaluators bound beforehand (one per face), with nothing else of a
// tessellation around them (no Bfr::Tessellation, numbering, output
// streams): the floor a tessellation's evaluation could reach. Arg: 0 the
// limit surface, 1 displaced.
void SurfaceBatchKernel(benchmark::State& state) {
    Fixture& fx = fixture();
    const Displacement disp = state.range(0) ? fx.ps.displacement() : Displacement{};
    std::deque<FaceEvaluator> evs;
    std::vector<FaceEvaluator*> byFace(fx.sd->numFaces(), nullptr);
    struct Run {
        const FaceEvaluator* ev;
        size_t begin, end;
    };
    std::vector<Run> runs;
    std::vector<double> us, vs;
    for (size_t i = 0; i < fx.points.size(); ++i) {
        const int f = fx.points[i].first;
        if (!byFace[f]) {
            evs.emplace_back(*fx.sd);
            if (!evs.back().bind(f)) { state.SkipWithError("face does not bind"); return; }
            byFace[f] = &evs.back();
        }
        if (runs.empty() || runs.back().ev != byFace[f] || runs.back().end - runs.back().begin == SurfaceBatch::kMax)
            runs.push_back({byFace[f], i, i});
        ++runs.back().end;
        us.push_back(fx.points[i].second.x);
        vs.push_back(fx.points[i].second.y);
    }
    SurfaceBatch b;
    double sink = 0;
    for (auto _ : state) {
        for (const Run& r : runs) {
            const int n = static_cast<int>(r.end - r.begin);
            evalSurfaceBatch(*r.ev, us.data() + r.begin, vs.data() + r.begin, n, disp, b);
            sink += b.P[0][0] + b.N[1][n - 1] + b.T[2][n / 2];
        }
    }
    benchmark::DoNotOptimize(sink);
    state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(fx.points.size()));
    state.counters["points_per_batch"] = static_cast<double>(fx.points.size()) / static_cast<double>(runs.size());
}
BENCHMARK(SurfaceBatchKernel)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// The height map's batch sampler alone (value and gradient, Catmull-Rom) at
// the UVs of every vertex of the fixture's tessellation, 64 at a time in the
// output's order: /0 on the scene's map, /1 on the same map reduced 4x per
// axis (a quarter of the texels), which shows how much of the fetch is
// waiting on memory; /2 the scene's map with the bilinear filter (the
// default of a scene that names none), /3 the same one point at a time
// (sampleGrad: what the batch sampler did for it before it had a bilinear
// path).
void HeightSampleBatch(benchmark::State& state) {
    Fixture& fx = fixture();
    const HeightMap* full = fx.ps.displacement().map;
    HeightMap small;
    const HeightMap* map = full;
    if (state.range(0) >= 2) {
        std::vector<float> v(static_cast<size_t>(full->width()) * full->height());
        for (int y = 0; y < full->height(); ++y)
            for (int x = 0; x < full->width(); ++x) v[static_cast<size_t>(y) * full->width() + x] = full->texel(x, y);
        small = HeightMap::fromValues(full->width(), full->height(), std::move(v), full->wrap(), HeightFilter::Bilinear);
        map = &small;
    } else if (state.range(0)) {
        const int w = full->width() / 4, h = full->height() / 4;
        std::vector<float> v(static_cast<size_t>(w) * h);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) v[static_cast<size_t>(y) * w + x] = full->texel(4 * x, 4 * y);
        small = HeightMap::fromValues(w, h, std::move(v), full->wrap(), full->filter());
        map = &small;
    }
    const TessMesh& m = fx.adaptive.mesh;
    std::vector<double> s(m.numVertices()), t(m.numVertices());
    for (size_t i = 0; i < m.numVertices(); ++i) {
        s[i] = m.UV[i].x;
        t[i] = m.UV[i].y;
    }
    constexpr int K = HeightMap::kBatch;
    double h[K], hs[K], ht[K], sink = 0;
    for (auto _ : state) {
        for (size_t i0 = 0; i0 < s.size(); i0 += K) {
            const int n = static_cast<int>(std::min<size_t>(K, s.size() - i0));
            if (state.range(0) == 3)
                for (int k = 0; k < n; ++k) {
                    const HeightSample r = map->sampleGrad(s[i0 + k], t[i0 + k]);
                    h[k] = r.h, hs[k] = r.dhds, ht[k] = r.dhdt;
                }
            else
                map->sampleGradBatch(s.data() + i0, t.data() + i0, n, h, hs, ht);
            sink += h[0] + hs[n - 1] + ht[n / 2];
        }
    }
    benchmark::DoNotOptimize(sink);
    state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(s.size()));
}
BENCHMARK(HeightSampleBatch)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond)->UseRealTime();

// The scalar B-spline code's row cache (FaceEvaluator::evaluate; the batch
// kernels, which a tessellation uses, keep none): a 17x17 grid on every
// fast-path face of the fixture, visited row by row (constant v: the v-pass
// is computed once per row) or column by column (v changes at every point:
// the cache never hits, which is the cost before it landed).
void RegularKernelRows(benchmark::State& state) {
    Fixture& fx = fixture();
    const bool rows = state.range(0) != 0;
    FaceEvaluator ev(*fx.sd);
    std::vector<int> faces;
    for (int f = 0; f < fx.sd->numFaces() && faces.size() < 4000; ++f)
        if (ev.bind(f) && ev.fastPositions()) faces.push_back(f);
    constexpr int n = 17;
    double sink = 0;
    for (auto _ : state) {
        for (int f : faces) {
            ev.bind(f);
            LimitSample s;
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j) {
                    double a = i / double(n - 1), b = j / double(n - 1);
                    if (rows) ev.evaluate(b, a, s, false);
                    else ev.evaluate(a, b, s, false);
                    sink += s.P.x + s.Du.y + s.uv.x;
                }
        }
    }
    benchmark::DoNotOptimize(sink);
    state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(faces.size()) * n * n);
}
BENCHMARK(RegularKernelRows)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// Binding every face of the fixture (Bfr surfaces, patch points, the fast
// kernels' check against Bfr): /0 one evaluator rebound face after face,
// /1 a fresh evaluator per face, as a fresh Tessellator holds them. Items
// are faces.
void BindFaces(benchmark::State& state) {
    Fixture& fx = fixture();
    const bool fresh = state.range(0) != 0;
    const int nF = fx.sd->numFaces();
    FaceEvaluator shared(*fx.sd);
    int fast = 0, uvBfr = 0;
    for (auto _ : state) {
        fast = uvBfr = 0;
        if (fresh) {
            std::vector<std::unique_ptr<FaceEvaluator>> evs(nF);
            for (int f = 0; f < nF; ++f) {
                evs[f] = std::make_unique<FaceEvaluator>(*fx.sd);
                fast += evs[f]->bind(f) && evs[f]->fastPositions();
                uvBfr += evs[f]->uvKernel() == 0;
            }
        } else {
            for (int f = 0; f < nF; ++f) {
                fast += shared.bind(f) && shared.fastPositions();
                uvBfr += shared.uvKernel() == 0;
            }
        }
    }
    state.counters["fast_faces"] = fast;     // positions by the B-spline kernel
    state.counters["uv_bfr_faces"] = uvBfr;  // UVs through Bfr's general path
    state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(nF));
}
BENCHMARK(BindFaces)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void RateSelection(benchmark::State& state) {
    Fixture& fx = fixture();
    LodOptions lo;
    lo.measure = false;
    lo.maxIterations = 0;
    lo.maxRate = fx.ps.scene.maxRate;
    for (auto _ : state) benchmark::DoNotOptimize(tessellateAdaptive(*fx.sd, fx.ps.displacement(), fx.cam, lo).rates.edge.data());
}
BENCHMARK(RateSelection)->Unit(benchmark::kMillisecond)->UseRealTime();

// /1: the whole rule (estimate, refine, verify), as `subdisp tessellate`;
// /0: the viewer's preview of a camera move (the estimate passes, no
// verification) and the renderer's vertices packed, as its LOD worker.
void AdaptiveRule(benchmark::State& state) {
    Fixture& fx = fixture();
    LodOptions lo;
    lo.maxRate = fx.ps.scene.maxRate;
    lo.measure = state.range(0) != 0;
    for (auto _ : state) {
        AdaptiveResult r = tessellateAdaptive(*fx.sd, fx.ps.displacement(), fx.cam, lo);
        if (!lo.measure) benchmark::DoNotOptimize(packVertices(r.mesh).vertices.data());
        benchmark::DoNotOptimize(r.rates.edge.data());
    }
}
BENCHMARK(AdaptiveRule)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

// /1: samples evaluated and measured 64 at a time (the default); /0: one
// evalSurfacePosition call per sample, as before the batches.
void MeasureError(benchmark::State& state) {
    Fixture& fx = fixture();
    MeasureOptions mo;
    mo.batch = state.range(0) != 0;
    int64_t samples = 0;
    for (auto _ : state) {
        ErrorStats e = measureError(*fx.sd, fx.ps.displacement(), fx.cam, fx.adaptive.mesh, fx.adaptive.rates, mo);
        samples = e.samples;
    }
    state.SetItemsProcessed(state.iterations() * samples);
}
BENCHMARK(MeasureError)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

// Where a full tessellation's time goes, on one Tessellator whose faces'
// Bfr surfaces stay bound: /0/T re-runs the same rates (nothing evaluated:
// change detection, output numbering and gather only), /1/T re-evaluates
// every point (cache cleared, surfaces kept). T = threads.
void TessellatorRerun(benchmark::State& state) {
    Fixture& fx = fixture();
    TessOptions to;
    to.threads = static_cast<int>(state.range(1));
    Tessellator t(*fx.sd, fx.ps.displacement());
    t.run(fx.adaptive.rates, to);
    const bool evaluate = state.range(0) != 0;
    size_t nv = 0;
    for (auto _ : state) {
        if (evaluate) {
            state.PauseTiming();
            t.clearCache();
            state.ResumeTiming();
        }
        nv = t.run(fx.adaptive.rates, to).numVertices();
    }
    state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(nv));
}
BENCHMARK(TessellatorRerun)->Args({0, 1})->Args({0, 2})->Args({1, 1})->Args({1, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

// The renderer's vertices from a finished tessellation (what the viewer's
// worker and `subdisp render` do after tessellating, before the GL copy).
// /0: as before this session's change -- the UV scale estimated from each
// vertex's triangles, then the packing on one thread (the old
// GpuMesh::upload); /1/T: the tessellator's analytic UV scale, packed on T
// threads (packVertices).
void RendererVertices(benchmark::State& state) {
    Fixture& fx = fixture();
    TessOptions to;
    to.threads = 1;
    const TessMesh m = tessellate(*fx.sd, fx.adaptive.rates, fx.ps.displacement(), to);
    TessMesh noScale = m;
    noScale.uvScale.clear();  // packVertices then estimates it, as the old upload did
    const bool analytic = state.range(0) != 0;
    const int threads = analytic ? static_cast<int>(state.range(1)) : 1;
    for (auto _ : state) {
        PackedVertices pv = packVertices(analytic ? m : noScale, threads);
        benchmark::DoNotOptimize(pv.vertices.data());
    }
    state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(m.numVertices()));
}
BENCHMARK(RendererVertices)->Args({0, 1})->Args({1, 1})->Args({1, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

// The p99 of the full measurement's kept samples of the default view (one
// list per face, as the adaptive rule keeps them): /0 gathers them into one
// vector for std::nth_element, as summarize() did before 2026-12-17's fourth
// session; /1 counts them where they lie (kthSmallest, what it does now).
void P99OfSamples(benchmark::State& state) {
    Fixture& fx = fixture();
    static const std::vector<std::vector<float>> samples = [&] {
        const Displacement disp = fx.ps.displacement();
        std::vector<FaceError> faces;
        std::vector<float> edges;
        std::vector<std::vector<float>> s;
        measureFaces(*fx.sd, disp, fx.cam, fx.adaptive.mesh, fx.adaptive.rates, seamVertices(fx.adaptive.mesh, disp),
                     MeasureOptions{}, nullptr, faces, faceEdgeOffsets(*fx.sd), edges, &s);
        return s;
    }();
    size_t n = 0;
    for (const std::vector<float>& f : samples) n += f.size();
    const size_t k = quantileRank(n, 0.99);
    float p99 = 0;
    for (auto _ : state) {
        if (state.range(0) == 0) {
            std::vector<float> all;
            for (const std::vector<float>& f : samples) all.insert(all.end(), f.begin(), f.end());
            std::nth_element(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(k), all.end());
            p99 = all[k];
        } else {
            p99 = kthSmallest([&](auto&& visit) {
                for (const std::vector<float>& f : samples) visit(std::span<const float>(f));
            }, k);
        }
        benchmark::DoNotOptimize(p99);
    }
    state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(n));
    state.counters["samples"] = static_cast<double>(n);
    state.counters["p99_px"] = p99;
}
BENCHMARK(P99OfSamples)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void Memcpy(benchmark::State& state) {
    const size_t n = 256u << 20;  // 256 MiB, well beyond the caches
    std::vector<char> a(n, 1), b(n, 0);
    for (auto _ : state) {
        std::memcpy(b.data(), a.data(), n);
        benchmark::ClobberMemory();
    }
    state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * n));
}
BENCHMARK(Memcpy)->Unit(benchmark::kMillisecond)->UseRealTime();

// The CPU's model name (/proc/cpuinfo), for the run's context: these
// machines change from session to session, and a ratio is only comparable
// with one measured on the same CPU.
std::string cpuModel() {
    std::ifstream in("/proc/cpuinfo");
    for (std::string line; std::getline(in, line);)
        if (line.rfind("model name", 0) == 0) {
            const size_t c = line.find(':');
            return c == std::string::npos ? line : line.substr(line.find_first_not_of(' ', c + 1));
        }
    return "unknown";
}

// Which copy of the batch kernels the loader picks (simd_dispatch.h).
const char* kernelCopy() {
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
    if (__builtin_cpu_supports("x86-64-v4")) return "x86-64-v4 (AVX-512, fused multiply-adds)";
    if (__builtin_cpu_supports("x86-64-v3")) return "x86-64-v3 (AVX2, fused multiply-adds)";
#endif
    return "baseline (no FMA)";
}

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::AddCustomContext("cpu_model", cpuModel());
    benchmark::AddCustomContext("batch_kernels", kernelCopy());
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
