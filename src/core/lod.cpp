// Error-driven adaptive rates.
//
// 1. Visibility, per base face, from conservative bounds: the face's limit
//    surface lies in the box of its patch points; displacement grows it by
//    the largest |offset| the height map takes over the face's UV box (min/
//    max pyramid). Faces whose displaced box is outside the view frustum are
//    "frustum culled". A face is "back-facing" when the cone of its limit
//    normals (sampled on a 5x5 grid, widened by half its spread plus 2
//    degrees) tilted by the largest normal deviation the displacement can
//    cause (atan(|scale| * max height step per texel * texels per unit
//    length)) faces away from every point of the displaced box.
// 2. Initial rates from the projected size: inner rates from the largest
//    pixel-space parameter derivatives |d px/du|, |d px/dv| on the sample
//    grid (so foreshortened directions get fewer segments), edge rates from
//    the projected length of the edge curve, both aiming at segments of
//    16*sqrt(tolerance) px -- deliberately coarse; the loop refines.
// 3. Estimate-and-raise loop: tessellate, ESTIMATE the screen-space error of
//    every triangle with sparse sampling (accuracy.h with 3..6 subdivisions).
//    Where a face's error exceeds 0.9 * tolerance its inner rates, and the
//    rate of each edge whose adjacent triangles exceed it, are multiplied by
//    clamp(sqrt(err/target), 1.15, 4) (chord error falls as 1/rate^2, so
//    this aims at the target itself). The loop only raises rates, so the
//    step it takes past the smallest sufficient rate stays in the mesh: small
//    steps (the estimate is cheap; up to maxIterations passes) leave a
//    quarter fewer vertices than steps of at least 1.5 did, for the same
//    tolerance.
//    Shared edges take the largest rate their faces ask for. Contour
//    triangles (the undisplaced limit surface changes facing inside them:
//    the band where the silhouette is) count with their
//    error divided by silhouetteFactor (0.5): at a silhouette an error moves
//    the coverage of whole pixels.
//    Triangles touching a UV seam across which the height jumps (accuracy.h)
//    do not drive rates: refinement cannot remove a discontinuity.
// 4. Verify-and-raise: the independent measurement (accuracy.h at full
//    density) of every visible face; faces over the tolerance continue the
//    same loop with the full measurement, in surer steps (clamp(1.15 *
//    sqrt(err/target), 1.5, 4): each pass is costly, and it must converge in
//    maxIterations) until none is over or the rates hit max_rate (those
//    faces are counted: there the bound is not promised).
#include "core/lod.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <opensubdiv/bfr/tessellation.h>
#include <opensubdiv/sdc/crease.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/accuracy.h"
#include "core/threads.h"

namespace subdisp {

const char* cullModeName(CullMode m) {
    switch (m) {
        case CullMode::None: return "none";
        case CullMode::Reduce: return "reduce";
        case CullMode::Drop: return "drop";
    }
    return "?";
}

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

struct FaceInfo {
    uint8_t culled = 0;      // 0 visible, 1 frustum, 2 back-facing
    int innerU = 1, innerV = 1;
    std::vector<int> edgeRequest;  // per face edge
};

// Box entirely outside the frustum (with a one-pixel margin)?
bool outsideFrustum(const glm::dvec3& lo, const glm::dvec3& hi, const Projector& P) {
    const double tanY = 0.5 * P.height / P.focal * (1.0 + 2.0 / P.height);
    const double tanX = 0.5 * P.width / P.focal * (1.0 + 2.0 / P.width);
    int behind = 0, left = 0, right = 0, below = 0, above = 0;
    for (int k = 0; k < 8; ++k) {
        glm::dvec3 q((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z);
        q -= P.eye;
        double z = glm::dot(q, P.fwd), x = glm::dot(q, P.right), y = glm::dot(q, P.upv);
        behind += z <= 0;
        left += x < -tanX * z;
        right += x > tanX * z;
        below += y < -tanY * z;
        above += y > tanY * z;
    }
    return behind == 8 || left == 8 || right == 8 || below == 8 || above == 8;
}

double angleBetween(const glm::dvec3& a, const glm::dvec3& b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

struct Worker {
    explicit Worker(const Subdivision& sd) : ev(sd) {}
    FaceEvaluator ev;
    std::vector<double> coords;
};

// How much a rate measured at `err` px against `target` is multiplied by:
// in the estimate loop, to where the error model meets the target, at least
// 1.15; in the verify loop, past it, at least 1.5 (see the top).
double raiseFactor(double err, double target, bool verify) {
    return verify ? std::clamp(1.15 * std::sqrt(err / target), 1.5, 4.0)
                  : std::clamp(std::sqrt(err / target), 1.15, 4.0);
}

}  // namespace

AdaptiveResult tessellateAdaptive(const Subdivision& sd, const Displacement& disp, const Camera& cam,
                                  const LodOptions& opts) {
    AdaptiveResult R;
    const auto tStart = Clock::now();
    const Far::TopologyLevel& L = sd.base();
    const int nF = sd.numFaces(), nE = sd.numEdges();
    const Projector proj(cam);
    const double tol = opts.tolerancePx;
    const double silFactor = std::clamp(opts.silhouetteFactor, 0.05, 1.0);
    const int maxRate = std::max(1, opts.maxRate);
    const double s0 = std::max(1.0, 16.0 * std::sqrt(tol));
    const double maxStep = disp.active() ? disp.map->maxTexelStep() : 0.0;
    const int texMax = disp.active() ? std::max(disp.map->width(), disp.map->height()) : 0;
    const int threads = workerThreads(opts.threads);
    tbb::task_arena arena(threads);

    // ---- 1 + 2: visibility and initial rates, per face (parallel) ----
    std::vector<FaceInfo> info(nF);
    tbb::enumerable_thread_specific<Worker> workers([&] { return Worker(sd); });
    auto prepareFace = [&](int f) {
        FaceInfo& fi = info[f];
        const int n = L.GetFaceEdges(f).size();
        fi.edgeRequest.assign(n, 1);
        Worker& w = workers.local();
        if (!w.ev.bind(f)) { fi.culled = 1; return; }
        glm::dvec3 lo, hi;
        w.ev.controlBounds(lo, hi);
        double D = 0;
        glm::dvec2 uvLo, uvHi;
        if (disp.active() && w.ev.uvBounds(uvLo, uvHi)) {
            auto [h0, h1] = disp.map->range(uvLo.x, uvLo.y, uvHi.x, uvHi.y);
            D = std::max(std::abs(disp.scale * (h0 - disp.midlevel)), std::abs(disp.scale * (h1 - disp.midlevel)));
        } else if (disp.active()) {
            D = disp.maxAbsOffset();
        }
        lo -= glm::dvec3(D);
        hi += glm::dvec3(D);
        if (opts.cull != CullMode::None && outsideFrustum(lo, hi, proj)) { fi.culled = 1; return; }

        // Sample grid: Bfr's own uniform tessellation coordinates (any face type).
        const Bfr::Parameterization param = w.ev.parameterization();
        Bfr::Tessellation grid(param, 4, Bfr::Tessellation::Options());
        w.coords.resize(2 * static_cast<size_t>(grid.GetNumCoords()));
        grid.GetCoords(w.coords.data());
        glm::dvec3 axis(0);
        std::vector<glm::dvec3> normals;
        normals.reserve(grid.GetNumCoords());
        double dpu = 0, dpv = 0, texelsPerLength = 0;
        for (int c = 0; c < grid.GetNumCoords(); ++c) {
            double u = w.coords[2 * c], v = w.coords[2 * c + 1];
            LimitSample s;
            w.ev.evaluate(u, v, s, true);
            glm::dvec3 nrm = limitNormal(s, param, u, v);
            normals.push_back(nrm);
            axis += nrm;
            glm::dvec2 p0, pu, pv;
            // Pixel-space derivatives by projecting a small step (perspective-exact to first order).
            double hstep = 1e-3;
            if (proj.project(s.P, p0) && proj.project(s.P + hstep * s.Du, pu) && proj.project(s.P + hstep * s.Dv, pv)) {
                dpu = std::max(dpu, glm::length(pu - p0) / hstep);
                dpv = std::max(dpv, glm::length(pv - p0) / hstep);
            }
            if (texMax > 0) {
                double lu = glm::length(s.Du), lv = glm::length(s.Dv);
                if (lu > 0) texelsPerLength = std::max(texelsPerLength, texMax * glm::length(s.uvDu) / lu);
                if (lv > 0) texelsPerLength = std::max(texelsPerLength, texMax * glm::length(s.uvDv) / lv);
            }
        }
        if (opts.cull != CullMode::None && glm::length(axis) > 0) {
            axis = glm::normalize(axis);
            double spread = 0;
            for (const glm::dvec3& nrm : normals) spread = std::max(spread, angleBetween(nrm, axis));
            double alpha = spread * 1.5 + glm::radians(2.0);
            if (disp.active()) alpha += std::atan(std::abs(disp.scale) * maxStep * texelsPerLength);
            glm::dvec3 c = 0.5 * (lo + hi);
            double r = 0.5 * glm::length(hi - lo);
            glm::dvec3 toEye = proj.eye - c;
            double d = glm::length(toEye);
            if (alpha < M_PI / 2 && d > r * 1.000001) {
                double minAngle = angleBetween(axis, toEye) - std::asin(std::min(1.0, r / d));
                if (minAngle > M_PI / 2 + alpha) { fi.culled = 2; return; }
            }
        }
        fi.innerU = std::clamp(static_cast<int>(std::ceil(dpu / s0)), 1, maxRate);
        fi.innerV = std::clamp(static_cast<int>(std::ceil(dpv / s0)), 1, maxRate);
        if (param.GetType() != Bfr::Parameterization::QUAD) fi.innerU = fi.innerV = std::max(fi.innerU, fi.innerV);
        for (int i = 0; i < n; ++i) {
            double len = 0;
            glm::dvec2 prev;
            bool havePrev = false;
            for (int k = 0; k <= 8; ++k) {
                double uv[2];
                param.GetEdgeCoord(i, k / 8.0, uv);
                glm::dvec2 px;
                if (!proj.project(evalSurfacePosition(w.ev, uv[0], uv[1], Displacement{}), px)) { havePrev = false; continue; }
                if (havePrev) len += glm::length(px - prev);
                prev = px;
                havePrev = true;
            }
            fi.edgeRequest[i] = std::clamp(static_cast<int>(std::ceil(len / s0)), 1, maxRate);
        }
    };
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<int>(0, nF, 1), [&](const tbb::blocked_range<int>& r) {
            for (int f = r.begin(); f != r.end(); ++f) prepareFace(f);
        });
    });

    R.faceCulled.resize(nF);
    R.rates.edge.assign(nE, 1);
    R.rates.inner.assign(2 * static_cast<size_t>(nF), 1);
    if (opts.cull == CullMode::Drop) R.rates.drop.assign(nF, 0);
    std::vector<uint8_t> visible(nF, 0);
    for (int f = 0; f < nF; ++f) {
        const FaceInfo& fi = info[f];
        R.faceCulled[f] = fi.culled;
        if (!sd.faceHasLimit(f)) continue;
        if (fi.culled == 1) ++R.lod.facesCulledFrustum;
        if (fi.culled == 2) ++R.lod.facesCulledBackfacing;
        if (fi.culled) {
            if (opts.cull == CullMode::Drop) R.rates.drop[f] = 1;
            continue;
        }
        visible[f] = 1;
        ++R.lod.facesVisible;
        R.rates.inner[2 * f] = fi.innerU;
        R.rates.inner[2 * f + 1] = fi.innerV;
        auto fe = L.GetFaceEdges(f);
        for (int i = 0; i < fe.size(); ++i) R.rates.edge[fe[i]] = std::max(R.rates.edge[fe[i]], fi.edgeRequest[i]);
    }
    R.lod.rateMs = msSince(tStart);

    // ---- 3 + 4: estimate / verify loops ----
    const std::vector<uint32_t> edgeOff = faceEdgeOffsets(sd);
    std::vector<FaceError> faceErr(nF);
    std::vector<float> edgeErr(edgeOff.back(), 0.f);
    std::vector<int> dirty;
    std::vector<std::vector<float>> faceSamples;
    for (int f = 0; f < nF; ++f)
        if (visible[f]) dirty.push_back(f);
    TessOptions to;
    to.threads = opts.threads;
    to.memoryLimitBytes = opts.memoryLimitBytes;
    // The verify measurement keeps every sample's error (for the p99): at
    // least measureBytesPerTriangle(), more where the last verify pass kept
    // more.
    to.callerBytesPerTriangle = measureBytesPerTriangle();
    double tessMs = 0, measureMs = 0;

    // One Tessellator across the passes: faces whose rates a pass did not
    // change keep their evaluated points.
    Tessellator tessellator(sd, disp);
    const TessMesh* cur = nullptr;
    auto retessellate = [&] {
        TessStats ts;
        cur = &tessellator.run(R.rates, to, &ts);
        tessMs += ts.milliseconds;
    };

    static const bool trace = std::getenv("SUBDISP_LOD_TRACE") != nullptr;
    auto measure = [&](bool full, double target) {
        auto t0 = Clock::now();
        if (trace)
            std::fprintf(stderr, "lod: %s pass, %zu faces to measure, %zu vertices\n", full ? "verify" : "estimate",
                         dirty.size(), cur->numVertices());
        MeasureOptions mo;
        mo.threads = opts.threads;
        mo.tolerancePx = target;
        mo.contourWeight = 1.0 / silFactor;
        if (!full) { mo.minSubdiv = 3; mo.maxSubdiv = 6; }
        std::vector<uint8_t> seam = seamVertices(*cur, disp);
        measureFaces(sd, disp, cam, *cur, R.rates, seam, mo, &dirty, faceErr, edgeOff, edgeErr,
                     full ? &faceSamples : nullptr);
        if (full && cur->numTriangles() > 0) {
            size_t kept = 0;
            for (const std::vector<float>& v : faceSamples) kept += v.size();
            to.callerBytesPerTriangle = std::max(to.callerBytesPerTriangle,
                                                 4.0 * static_cast<double>(kept) / cur->numTriangles() + 1);
        }
        const double ms = msSince(t0);
        measureMs += ms;
        if (trace) {
            std::fprintf(stderr, "lod:   measured in %.1f ms\n", ms);
            int worst = -1;
            for (int f : dirty)
                if (worst < 0 || faceErr[f].silhouettePx > faceErr[worst].silhouettePx) worst = f;
            if (worst >= 0)
                std::fprintf(stderr, "lod:   worst contour face %d: max %.3f contour %.3f interior %.3f, inner %d x %d\n", worst,
                             faceErr[worst].maxPx, faceErr[worst].silhouettePx, faceErr[worst].interiorPx,
                             R.rates.inner[2 * worst], R.rates.inner[2 * worst + 1]);
        }
    };
    // Contour triangles answer to the tighter silhouette tolerance.
    auto faceError = [&](int f) { return std::max<double>(faceErr[f].maxPx, faceErr[f].silhouettePx / silFactor); };
    // A face the verify loop raised twice in a row whose measured error each
    // time fell by less than 10% (a 1.5x rate or more cuts a smooth
    // surface's by 2.25x; once can be a transition along an edge, as on
    // Spot) stops being raised: the exact displaced surface does not converge there (it
    // tears along an infinitely sharp crease, where the normal jumps and the
    // shared vertex can follow one side only), and raising it only spent
    // vertices (the rule ran to the rate cap at the same error).
    std::vector<double> raisedAt(nF, -1.0);  // the error at its last raise
    std::vector<uint8_t> flat(nF, 0);  // raises in a row that did not pay
    auto stalled = [&](int f) { return flat[f] >= 2; };
    // Only where the displaced surface can tear: a face with an infinitely
    // sharp (or non-manifold) edge or an infinitely sharp corner, under
    // displacement. (A smooth surface whose bilinear height map has kinks
    // converges slowly, but converges: there the test misfired.)
    std::vector<uint8_t> canTear(nF, 0);
    if (disp.active())
        for (int f = 0; f < nF; ++f) {
            for (int e : L.GetFaceEdges(f))
                canTear[f] |= L.IsEdgeNonManifold(e) ||
                              (!L.IsEdgeBoundary(e) && L.GetEdgeSharpness(e) >= OpenSubdiv::Sdc::Crease::SHARPNESS_INFINITE);
            // (Not a boundary corner: Sdc makes those infinitely sharp too.)
            for (int v : L.GetFaceVertices(f))
                canTear[f] |= !L.IsVertexBoundary(v) &&
                              L.GetVertexSharpness(v) >= OpenSubdiv::Sdc::Crease::SHARPNESS_INFINITE;
        }
    // One raise pass; returns the faces to re-measure (those whose rates changed).
    // (damp < 1: smaller steps, each factor to that power, at least +1.)
    auto raise = [&](double target, bool verify, double damp = 1.0) {
        std::vector<int> edgeNew(R.rates.edge);
        std::vector<uint8_t> faceDirty(nF, 0);
        for (int f = 0; f < nF; ++f) {
            if (!visible[f] || (verify && stalled(f))) continue;
            const double err = faceError(f);
            if (err <= target) continue;
            if (verify) raisedAt[f] = err;
            // Inner rates follow every error of the face: the triangles along
            // an edge are transition triangles whose size is set by the edge
            // rate AND the inner rates.
            double k = std::pow(raiseFactor(err, target, verify), damp);
            for (int j = 0; j < 2; ++j) {
                int& r = R.rates.inner[2 * f + j];
                int nr = std::min(maxRate, std::max(r + 1, static_cast<int>(std::ceil(r * k))));
                if (nr != r) { r = nr; faceDirty[f] = 1; }
            }
            auto fe = L.GetFaceEdges(f);
            for (int i = 0; i < fe.size(); ++i) {
                float ee = edgeErr[edgeOff[f] + i];
                if (ee <= target) continue;
                int r = R.rates.edge[fe[i]];
                int nr = std::min(maxRate, std::max(r + 1, static_cast<int>(std::ceil(
                                                        r * std::pow(raiseFactor(ee, target, verify), damp)))));
                edgeNew[fe[i]] = std::max(edgeNew[fe[i]], nr);
            }
        }
        for (int e = 0; e < nE; ++e)
            if (edgeNew[e] != R.rates.edge[e]) {
                R.rates.edge[e] = edgeNew[e];
                for (int f : L.GetEdgeFaces(e)) faceDirty[f] = 1;
            }
        std::vector<int> out;
        for (int f = 0; f < nF; ++f)
            if (faceDirty[f] && visible[f]) out.push_back(f);
        return out;
    };

    // One raise pass and the tessellation of its rates; `changed` gets the
    // faces whose rates it changed (none: nothing to raise). Rates that would
    // not fit in memory are undone (the Tessellator is as it was before the
    // call, `cur` its last mesh) and the pass tried again with smaller steps
    // (each factor's square root, then its fourth root); false when even
    // those do not fit: the refinement ends there.
    auto raiseAndRetessellate = [&](double target, bool verify, std::vector<int>& changed) {
        const TessRates before = R.rates;
        bool memoryCause = true;
        for (double damp : {1.0, 0.5, 0.25}) {
            changed = raise(target, verify, damp);
            if (changed.empty()) return true;
            try {
                retessellate();
                return true;
            } catch (const TessellationTooLarge& e) {
                R.rates = before;
                R.lod.memoryMessage = e.detail;
                memoryCause = e.memory;
            }
        }
        changed.clear();
        (memoryCause ? R.lod.memoryLimited : R.lod.indexLimited) = true;
        return false;
    };

    arena.execute([&] {
        retessellate();
        if (!opts.measure && opts.maxIterations <= 0) return;
        const double estTarget = 0.9 * tol;
        measure(false, estTarget);
        for (int it = 0; it < opts.maxIterations; ++it) {
            if (!raiseAndRetessellate(estTarget, false, dirty) || dirty.empty()) break;
            ++R.lod.iterations;
            // The verify pass measures every visible face again: the estimate
            // of the last allowed raise would go unread (the preview keeps it:
            // its per-face errors are what the viewer's error overlay shows).
            if (opts.measure && it + 1 == opts.maxIterations) break;
            measure(false, estTarget);
        }
        if (!opts.measure) return;
        // Verify with the full measurement; continue raising where it disagrees.
        dirty.clear();
        for (int f = 0; f < nF; ++f)
            if (visible[f]) dirty.push_back(f);
        measure(true, tol);
        for (int it = 0; it < opts.maxIterations && !R.lod.limited(); ++it) {
            std::vector<int> changed;
            if (!raiseAndRetessellate(tol, true, changed) || changed.empty()) break;
            ++R.lod.iterations;
            dirty = changed;
            measure(true, tol);
            for (int f : changed) {
                if (raisedAt[f] < 0) continue;
                flat[f] = canTear[f] && faceError(f) > tol && faceError(f) > 0.9 * raisedAt[f] ? flat[f] + 1 : 0;
                raisedAt[f] = -1;
            }
        }
    });

    R.mesh = tessellator.takeMesh();

    // ---- results ----
    R.faceErrorPx.assign(nF, 0.f);
    for (int f = 0; f < nF; ++f) {
        if (!visible[f]) continue;
        R.faceErrorPx[f] = faceErr[f].maxPx;
        if (faceErr[f].maxPx > tol) {
            bool atCap = R.rates.inner[2 * f] >= maxRate || R.rates.inner[2 * f + 1] >= maxRate;
            for (int e : L.GetFaceEdges(f)) atCap |= R.rates.edge[e] >= maxRate;
            if (atCap) ++R.lod.facesAtMaxRate;
            else if (stalled(f)) ++R.lod.facesNotConverging;
            else if (opts.measure && !R.lod.limited()) ++R.lod.facesOverAtPassLimit;
        }
    }
    // The verify loop measured every visible face with its final rates.
    if (opts.measure) R.error = summarize(faceErr, visible, &faceSamples);
    R.lod.tessellateMs = tessMs;
    R.lod.measureMs = measureMs;
    return R;
}

std::string toleranceWarning(const AdaptiveResult& r, double tolerancePx) {
    const LodStats& l = r.lod;
    if (l.limited() || !(r.error.maxPx > tolerancePx)) return {};
    std::vector<std::string> why;
    auto part = [&](int n, const char* what) {
        if (n > 0) why.push_back(std::to_string(n) + (n == 1 ? " patch " : " patches ") + what);
    };
    part(l.facesAtMaxRate, "at the max rate (--max-rate)");
    part(l.facesNotConverging,
         "whose error stopped falling as their rates rose (the displaced surface tears there: an infinitely "
         "sharp crease?)");
    part(l.facesOverAtPassLimit, "still over when the refinement passes ran out");
    if (why.empty()) return {};
    char head[96];
    std::snprintf(head, sizeof head, "max error %.3g px is over the %g px tolerance: ", r.error.maxPx, tolerancePx);
    std::string out = head;
    for (size_t i = 0; i < why.size(); ++i) out += (i ? "; " : "") + why[i];
    return out;
}

std::string nothingInViewWarning(const AdaptiveResult& r) {
    const int culled = r.lod.facesCulledFrustum + r.lod.facesCulledBackfacing;
    if (r.lod.facesVisible > 0 || culled == 0) return {};
    return "the camera sees none of the surface (" + std::to_string(r.lod.facesCulledFrustum) + " faces off screen, " +
           std::to_string(r.lod.facesCulledBackfacing) +
           " facing away): there is nothing to measure, so its errors of 0 px say nothing; check the camera";
}

std::string nothingMeasuredWarning(const ErrorStats& e, const TessMesh& m) {
    if (e.samples > 0 || m.numTriangles() == 0) return {};
    return "the camera sees none of the surface (no measured point lands in the image): its errors of 0 px say "
           "nothing; check the camera";
}

std::string memoryLimitWarning(const AdaptiveResult& r, double tolerancePx) {
    if (!r.lod.limited()) return {};
    // (Short of the tolerance, or of the contour's tighter one, or of the
    // estimate's margin: what is measured says which.)
    char head[200];
    if (r.error.maxPx > tolerancePx)
        std::snprintf(head, sizeof head, "refinement stopped at %zu vertices, short of the %g px tolerance (max error %.3g px): its next pass's ",
                      r.mesh.numVertices(), tolerancePx, r.error.maxPx);
    else
        std::snprintf(head, sizeof head, "refinement stopped at %zu vertices: its next pass's ", r.mesh.numVertices());
    return head + r.lod.memoryMessage + " (raise --tolerance, or lower --max-rate or the height scale)";
}

}  // namespace subdisp
