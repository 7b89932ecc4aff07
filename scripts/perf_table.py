#!/usr/bin/python3
"""The ratios of docs/performance.md from one Google Benchmark JSON run of
build/benchmarks/subdisp_bench (all numbers from the same run, so machine
noise cancels as far as it can).   usage: perf_table.py hotpaths.json"""
import json
import sys

d = json.load(open(sys.argv[1]))
# With --benchmark_repetitions, the median of each benchmark; else its run.
b = {}
for x in d["benchmarks"]:
    if x.get("aggregate_name") == "median":
        b[x["run_name"]] = x
    elif x.get("run_type", "iteration") == "iteration" and x.get("repetition_index", 0) == 0:
        b.setdefault(x["name"], x)


# Names of runs made before a benchmark took arguments.
RENAMED = {"AdaptiveRule/1/iterations:2/real_time": "AdaptiveRule/iterations:2/real_time",
           "MeasureError/1/iterations:2/real_time": "MeasureError/iterations:2/real_time",
           "OrbitStepIncremental/2/1/real_time": "OrbitStepIncremental/2/real_time"}
for new, old in RENAMED.items():
    if new not in b and old in b:
        b[new] = b[old]


def get(name, key):
    return b[name][key] if name in b else float("nan")


def get_optional(name, key):
    """A counter that older runs do not have: None there."""
    return b[name].get(key) if name in b else None


naive = get("BfrEvaluateNaive/real_time", "items_per_second")
t1 = get("TessellateDisplace/1/real_time", "items_per_second")
t2 = get("TessellateDisplace/2/real_time", "items_per_second")
slow1 = get("TessellateDisplaceBfrOnly/1/real_time", "items_per_second")
pp1 = get("TessellateDisplacePerPoint/1/real_time", "items_per_second")
nofit1 = get("TessellateDisplaceNoFit/1/real_time", "items_per_second")
cached1 = get("TessellateDisplaceCached/1/real_time", "items_per_second")
bw_t2 = get("TessellateDisplace/2/real_time", "bytes_per_second")
memcpy = get("Memcpy/real_time", "bytes_per_second")
full2_ms = get("TessellateDisplace/2/real_time", "real_time")
orbit2_ms = get("OrbitStepIncremental/2/1/real_time", "real_time")
orbit_pts = get("OrbitStepIncremental/2/1/real_time", "points_evaluated")
orbit_v = get("OrbitStepIncremental/2/1/real_time", "vertices")
ctx = d.get("context", {})
# (context.library_build_type is Google Benchmark's own library: Debian ships
# it as "debug"; subdisp itself is built RelWithDebInfo, -O2.)
model = ctx.get("cpu_model")
print(f"Machine: {ctx.get('num_cpus')} CPUs at {ctx.get('mhz_per_cpu')} MHz"
      + (f" ({model}; batch kernels: {ctx.get('batch_kernels')})" if model else "")
      + f", {ctx.get('date', '')}.")
print()
print("| quantity | value | target |")
print("|---|---:|---:|")
print(f"| naive Bfr `Surface::Evaluate` loop (P, Du, Dv), 1 thread | {naive / 1e6:.2f} M points/s | |")
print(f"| tessellate + displace + normals + tangents, 1 thread | {t1 / 1e6:.2f} M vertices/s | |")
print(f"| tessellate + displace + normals + tangents, 2 threads | {t2 / 1e6:.2f} M vertices/s | |")
print(f"| ratio to the naive loop (2 threads / 1 thread) | {t2 / naive:.2f}x / {t1 / naive:.2f}x | >= 8x |")
print(f"| written bandwidth / memcpy bandwidth (2 threads) | {100 * bw_t2 / memcpy:.1f}% ({bw_t2 / 1e9:.2f} of {memcpy / 1e9:.1f} GB/s) | >= 40% |")
idx_bpv = get_optional("TessellateDisplace/2/real_time", "index_bytes_per_vertex")
if idx_bpv:
    bw_all = bw_t2 + t2 * idx_bpv
    print(f"| the same, counting the index stream too ({idx_bpv:.1f} B a vertex) | {100 * bw_all / memcpy:.1f}% "
          f"({bw_all / 1e9:.2f} of {memcpy / 1e9:.1f} GB/s) | |")
print(f"| thread scaling 1 -> 2 threads | {t2 / t1:.2f}x | >= 1.8x |")
print(f"| batch path: before (one evalSurface per point) -> after, 1 thread | {pp1 / 1e6:.2f} -> {t1 / 1e6:.2f} M vertices/s ({t1 / pp1:.2f}x) | |")
print(f"| regular-patch kernels: before (Bfr only, per point) -> after (per point), 1 thread | {slow1 / 1e6:.2f} -> {pp1 / 1e6:.2f} M vertices/s ({pp1 / slow1:.2f}x) | |")
print(f"| boundary patches: before (Bfr's basis) -> after (fitted B-spline points), 1 thread | {nofit1 / 1e6:.2f} -> {t1 / 1e6:.2f} M vertices/s ({t1 / nofit1:.2f}x) | |")
print(f"| one-shot tessellate(): before (cached, copied out) -> after (interiors straight into the output), 1 thread | {cached1 / 1e6:.2f} -> {t1 / 1e6:.2f} M vertices/s ({t1 / cached1:.2f}x) | |")
lim1 = get("TessellateLimit/1/real_time", "real_time")
disp1_ms = get("TessellateDisplace/1/real_time", "real_time")
print(f"| the same rates without displacement (limit surface, its normals and tangents) vs displaced, 1 thread | {lim1:.1f} ms vs {disp1_ms:.1f} ms (displacement {100 * (1 - lim1 / disp1_ms):.0f}% of the time) | |")
sk0 = get("SurfaceBatchKernel/0/real_time", "real_time")
sk1 = get("SurfaceBatchKernel/1/real_time", "real_time")
print(f"| the evaluation kernels alone (evalSurfaceBatch on pre-bound faces, the same points), limit / displaced, 1 thread | {sk0:.2f} / {sk1:.2f} ms "
      f"({100 * sk0 / lim1:.0f}% / {100 * sk1 / disp1_ms:.0f}% of the tessellation's time) | |")
phases = [("prepare", "change detection"), ("bind", "binding faces"), ("number", "numbering, sizing the output"),
          ("evaluate", "evaluating (phases A, B)"), ("write", "writing the rest (phase D)")]
for th in (1, 2):
    name = f"TessellateDisplace/{th}/real_time"
    parts = " + ".join(f"{get(name, 'ms_' + k):.2f} {w}" for k, w in phases)
    print(f"| inside `Tessellator::run`, {th} thread{'s' if th > 1 else ''} (ms) | {parts}; run {get(name, 'ms_run'):.2f} of {get(name, 'real_time'):.2f} | |")
bind0 = get("BindFaces/0/real_time", "real_time")
bind1 = get("BindFaces/1/real_time", "real_time")
print(f"| binding every face (Bfr surfaces, patch points, kernel check): one evaluator / one per face | {bind0:.2f} / {bind1:.2f} ms | |")
for a in (0, 1):
    r1 = get(f"TessellatorRerun/{a}/1/real_time", "real_time")
    r2 = get(f"TessellatorRerun/{a}/2/real_time", "real_time")
    what = "bookkeeping only (same rates: nothing evaluated)" if a == 0 else "every point re-evaluated (surfaces kept)"
    print(f"| Tessellator re-run, {what}, 1 / 2 threads | {r1:.1f} / {r2:.1f} ms | |")
print(f"| 1-degree orbit step, incremental vs full tessellation (2 threads) | {orbit2_ms:.1f} ms vs {full2_ms:.1f} ms ({orbit2_ms / full2_ms:.2f}); "
      f"{orbit_pts:.0f} of {orbit_v:.0f} points re-evaluated | |")
# Paired A/Bs (two options alternating in one loop): time ratio b / a.
for name, what in (("PairedControl/min_time:4.000/real_time", "paired control (equal options: the method's noise)"),
                   ("PairedOrbitPatterns/1/min_time:4.000/real_time", "1-degree orbit step, one pattern per face -> shared and kept, 1 thread"),
                   ("PairedOrbitPatterns/2/min_time:4.000/real_time", "the same, 2 threads")):
    if name in b:
        print(f"| {what} | {get(name, 'ms_a'):.2f} -> {get(name, 'ms_b'):.2f} ms ({get(name, 'ratio'):.3f}x the time) | |")
k0 = get("RegularKernelRows/0/real_time", "items_per_second")
k1 = get("RegularKernelRows/1/real_time", "items_per_second")
print(f"| bicubic kernel (P, Du, Dv, UV) per point: v-pass every point -> row cache, 1 thread | {k0 / 1e6:.1f} -> {k1 / 1e6:.1f} M points/s ({k1 / k0:.2f}x) | |")
for name in ("RateSelection/real_time", "AdaptiveRule/1/iterations:2/real_time", "MeasureError/1/iterations:2/real_time"):
    if name in b:
        extra = f", {b[name]['items_per_second'] / 1e6:.2f} M samples/s" if "items_per_second" in b[name] else ""
        print(f"| {name.split('/')[0]} | {b[name]['real_time']:.0f} ms{extra} | |")
if "AdaptiveRule/0/iterations:2/real_time" in b:
    print(f"| the viewer's preview of a camera move (estimate passes, vertices packed) | {get('AdaptiveRule/0/iterations:2/real_time', 'real_time'):.0f} ms | |")
m0 = get("MeasureError/0/iterations:2/real_time", "real_time")
m1 = get("MeasureError/1/iterations:2/real_time", "real_time")
print(f"| error measurement: before (one evalSurfacePosition per sample) -> after (batches of 64) | {m0:.0f} -> {m1:.0f} ms ({m0 / m1:.2f}x) | |")
rv0 = get("RendererVertices/0/1/real_time", "real_time")
rv1 = get("RendererVertices/1/1/real_time", "real_time")
rv2 = get("RendererVertices/1/2/real_time", "real_time")
print(f"| renderer's vertices from a finished mesh: before (UV scale from the triangles, 1 thread) -> after (analytic, packed on 1 / 2 threads) | "
      f"{rv0:.1f} -> {rv1:.2f} / {rv2:.2f} ms | |")
# Both sides take this run's tessellation, which pays for the analytic UV
# scale (about 1 ms, by A/B): "before" is overstated by that much.
print(f"| tessellation to GPU-ready vertices, 1 thread: before -> after (this run's tessellation on both sides) | "
      f"{disp1_ms + rv0:.1f} -> {disp1_ms + rv1:.1f} ms ({(disp1_ms + rv0) / (disp1_ms + rv1):.2f}x) | |")
