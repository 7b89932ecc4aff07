#include "core/hausdorff.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <embree3/rtcore.h>
#include <glm/geometric.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

namespace subdisp {

struct ClosestPointQuery::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    std::vector<float> verts;      // x y z (w pad) per vertex
    std::vector<uint32_t> tris;
    glm::dvec3 center{0};
};

namespace {

// Closest point on triangle (a, b, c) to p (Ericson, Real-Time Collision Detection 5.1.5).
glm::vec3 closestOnTriangle(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    glm::vec3 ab = b - a, ac = c - a, ap = p - a;
    float d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return a;
    glm::vec3 bp = p - b;
    float d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return b;
    float vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
    glm::vec3 cp = p - c;
    float d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return c;
    float vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
    float va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    float denom = 1.0f / (va + vb + vc);
    return a + ab * (vb * denom) + ac * (vc * denom);
}

struct QueryState {
    const ClosestPointQuery::Impl* impl;
    float best;
};

bool pointQueryCallback(RTCPointQueryFunctionArguments* args) {
    auto* st = static_cast<QueryState*>(args->userPtr);
    const uint32_t* t = st->impl->tris.data() + 3 * static_cast<size_t>(args->primID);
    const float* v = st->impl->verts.data();
    glm::vec3 a(v[4 * t[0]], v[4 * t[0] + 1], v[4 * t[0] + 2]);
    glm::vec3 b(v[4 * t[1]], v[4 * t[1] + 1], v[4 * t[1] + 2]);
    glm::vec3 c(v[4 * t[2]], v[4 * t[2] + 1], v[4 * t[2] + 2]);
    glm::vec3 p(args->query->x, args->query->y, args->query->z);
    float d = glm::length(closestOnTriangle(p, a, b, c) - p);
    if (d < st->best) {
        st->best = d;
        args->query->radius = d;
        return true;
    }
    return false;
}

}  // namespace

ClosestPointQuery::ClosestPointQuery(std::span<const glm::dvec3> points, std::span<const uint32_t> indices,
                                     glm::dvec3 center)
    : impl_(std::make_unique<Impl>()) {
    impl_->center = center;
    impl_->device = rtcNewDevice(nullptr);
    if (!impl_->device) return;
    impl_->scene = rtcNewScene(impl_->device);
    impl_->verts.resize(4 * points.size() + 4);
    for (size_t i = 0; i < points.size(); ++i) {
        glm::dvec3 q = points[i] - center;
        impl_->verts[4 * i] = static_cast<float>(q.x);
        impl_->verts[4 * i + 1] = static_cast<float>(q.y);
        impl_->verts[4 * i + 2] = static_cast<float>(q.z);
    }
    impl_->tris.assign(indices.begin(), indices.end());
    RTCGeometry g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, impl_->verts.data(), 0,
                               4 * sizeof(float), points.size());
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, impl_->tris.data(), 0,
                               3 * sizeof(uint32_t), indices.size() / 3);
    rtcCommitGeometry(g);
    rtcAttachGeometry(impl_->scene, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(impl_->scene);
}

ClosestPointQuery::~ClosestPointQuery() {
    if (impl_->scene) rtcReleaseScene(impl_->scene);
    if (impl_->device) rtcReleaseDevice(impl_->device);
}

bool ClosestPointQuery::valid() const { return impl_->scene != nullptr; }

double ClosestPointQuery::distance(const glm::dvec3& q) const {
    if (!impl_->scene || impl_->tris.empty()) return std::numeric_limits<double>::infinity();
    glm::dvec3 p = q - impl_->center;
    RTCPointQuery query;
    query.x = static_cast<float>(p.x);
    query.y = static_cast<float>(p.y);
    query.z = static_cast<float>(p.z);
    query.radius = std::numeric_limits<float>::infinity();
    query.time = 0.f;
    RTCPointQueryContext ctx;
    rtcInitPointQueryContext(&ctx);
    QueryState st{impl_.get(), std::numeric_limits<float>::infinity()};
    rtcPointQuery(impl_->scene, &query, &ctx, pointQueryCallback, &st);
    return st.best;
}

DistanceStats sampleDistance(std::span<const glm::dvec3> aP, std::span<const uint32_t> aIdx,
                             const ClosestPointQuery& b, int64_t randomSamples, uint64_t seed,
                             const std::function<bool(const glm::dvec3&, const glm::dvec3&)>& keep) {
    // Sample points: the vertices (every vertex, or every k-th when there are
    // more than randomSamples of them, k the ratio), then area-weighted points.
    const size_t stride = randomSamples > 0 ? std::max<size_t>(1, aP.size() / static_cast<size_t>(randomSamples)) : 1;
    std::vector<glm::dvec3> nrm;  // only when filtering
    if (keep) nrm.assign(aP.size(), glm::dvec3(0));
    const size_t nt = aIdx.size() / 3;
    std::vector<double> cdf(nt);
    double total = 0;
    for (size_t t = 0; t < nt; ++t) {
        const glm::dvec3 &p0 = aP[aIdx[3 * t]], &p1 = aP[aIdx[3 * t + 1]], &p2 = aP[aIdx[3 * t + 2]];
        const glm::dvec3 c = glm::cross(p1 - p0, p2 - p0);
        total += 0.5 * glm::length(c);
        cdf[t] = total;
        if (keep)
            for (int j = 0; j < 3; ++j) nrm[aIdx[3 * t + j]] += c;  // area-weighted
    }
    auto unit = [](const glm::dvec3& v) {
        double l = glm::length(v);
        return l > 0 && std::isfinite(l) ? v / l : glm::dvec3(0);
    };
    std::vector<glm::dvec3> pts;
    pts.reserve(aP.size() / stride + 1 + static_cast<size_t>(std::max<int64_t>(0, randomSamples)));
    std::vector<glm::dvec3> ptN;
    for (size_t i = 0; i < aP.size(); i += stride) {
        pts.push_back(aP[i]);
        if (keep) ptN.push_back(unit(nrm[i]));
    }
    nrm = std::move(ptN);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    if (total > 0)
        for (int64_t k = 0; k < randomSamples; ++k) {
            size_t t = std::lower_bound(cdf.begin(), cdf.end(), U(rng) * total) - cdf.begin();
            t = std::min(t, nt - 1);
            double r1 = std::sqrt(U(rng)), r2 = U(rng);
            const glm::dvec3 &p0 = aP[aIdx[3 * t]], &p1 = aP[aIdx[3 * t + 1]], &p2 = aP[aIdx[3 * t + 2]];
            pts.push_back((1 - r1) * p0 + r1 * (1 - r2) * p1 + r1 * r2 * p2);
            if (keep) nrm.push_back(unit(glm::cross(p1 - p0, p2 - p0)));
        }
    struct Acc {
        double max = 0, sum = 0, sq = 0;
        int64_t n = 0;
    };
    Acc acc = tbb::parallel_reduce(
        tbb::blocked_range<size_t>(0, pts.size(), 2048), Acc{},
        [&](const tbb::blocked_range<size_t>& r, Acc a) {
            for (size_t i = r.begin(); i != r.end(); ++i) {
                if (keep && !keep(pts[i], nrm[i])) continue;
                double d = b.distance(pts[i]);
                a.max = std::max(a.max, d);
                a.sum += d;
                a.sq += d * d;
                ++a.n;
            }
            return a;
        },
        [](Acc x, const Acc& y) {
            x.max = std::max(x.max, y.max);
            x.sum += y.sum;
            x.sq += y.sq;
            x.n += y.n;
            return x;
        });
    DistanceStats s;
    s.max = acc.max;
    s.samples = acc.n;
    s.mean = acc.n ? acc.sum / acc.n : 0;
    s.rms = acc.n ? std::sqrt(acc.sq / acc.n) : 0;
    return s;
}

}  // namespace subdisp
