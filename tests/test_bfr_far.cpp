// Bfr limit surfaces (what subdisp evaluates: Subdivision + FaceEvaluator)
// against Far's adaptive patch table (Far::PatchTableFactory, PatchMap,
// PatchTable::EvaluateBasis), as OpenSubdiv's regression/bfr_evaluate does:
// limit positions, first derivatives and UVs at a grid of points in every
// face of every hard case and regression shape. Far is built with the same
// approximation levels as Bfr (sharp 6, smooth Subdivision::kApproxLevelSmooth)
// and Gregory-basis end caps, so where both are right they agree to rounding.
//
// Every face is put in one class by its neighbourhood; each class has a
// stated tolerance. Where 3.5.0 is known to diverge, the class carries the
// measured bound instead, so a change either way is noticed. The table of
// measured values is printed (and docs/hard_cases.md quotes it):
//   build/tests/test_bfr_far --gtest_filter='BfrVsFarPatches.*'
#include <algorithm>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <opensubdiv/far/patchMap.h>
#include <opensubdiv/far/patchTableFactory.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/ptexIndices.h>
#include <opensubdiv/far/stencilTable.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include "hardcases/hard_support.h"
#include "test_support.h"

using namespace subdisp;
using namespace subdisp::hard;

namespace {

using test::V3;

// Far's adaptive patches for a mesh, in double, with UVs when it has them.
class FarPatches {
public:
    explicit FarPatches(const ControlMesh& mesh) {
        auto rr = createRefiner(mesh);
        EXPECT_TRUE(rr.ok());
        if (!rr.ok()) return;
        refiner_ = std::move(rr.value());
        Far::PatchTableFactory::Options po(6);  // Bfr's default ApproxLevelSharp
        po.SetPatchPrecision<double>();
        po.SetFVarPatchPrecision<double>();
        po.useInfSharpPatch = true;
        po.generateLegacySharpCornerPatches = false;
        po.shareEndCapPatchPoints = false;
        po.endCapType = Far::PatchTableFactory::Options::ENDCAP_GREGORY_BASIS;
        const bool uv = mesh.hasUVs();
        int channel = 0;
        po.generateFVarTables = uv;
        po.numFVarChannels = uv ? 1 : 0;
        po.fvarChannelIndices = &channel;
        po.generateFVarLegacyLinearPatches = false;
        po.generateVaryingTables = false;
        Far::TopologyRefiner::AdaptiveOptions ro = po.GetRefineAdaptiveOptions();
        ro.isolationLevel = 6;
        ro.secondaryLevel = Subdivision::kApproxLevelSmooth;
        refiner_->RefineAdaptive(ro);
        table_.reset(Far::PatchTableFactory::Create(*refiner_, po));
        map_ = std::make_unique<Far::PatchMap>(*table_);
        ptex_ = std::make_unique<Far::PtexIndices>(*refiner_);

        const int nBase = refiner_->GetLevel(0).GetNumVertices();
        const int nRefined = refiner_->GetNumVerticesTotal() - nBase;
        pos_.resize(nBase + nRefined + table_->GetNumLocalPoints());
        for (int i = 0; i < nBase; ++i)
            for (int k = 0; k < 3; ++k) pos_[i].v[k] = mesh.positions[i][k];
        int nUVBase = 0, nUVRefined = 0;
        if (uv) {
            nUVBase = refiner_->GetLevel(0).GetNumFVarValues(0);
            nUVRefined = refiner_->GetNumFVarValuesTotal(0) - nUVBase;
            uv_.resize(nUVBase + nUVRefined + table_->GetNumLocalPointsFaceVarying(0));
            for (int i = 0; i < nUVBase; ++i) {
                uv_[i].v[0] = mesh.uvs[i].x;
                uv_[i].v[1] = mesh.uvs[i].y;
            }
        }
        Far::PrimvarRefinerReal<double> pr(*refiner_);
        V3* src = pos_.data();
        V3* usrc = uv ? uv_.data() : nullptr;
        for (int l = 1; l < refiner_->GetNumLevels(); ++l) {
            V3* dst = src + refiner_->GetLevel(l - 1).GetNumVertices();
            pr.Interpolate(l, src, dst);
            src = dst;
            if (uv) {
                V3* udst = usrc + refiner_->GetLevel(l - 1).GetNumFVarValues(0);
                pr.InterpolateFaceVarying(l, usrc, udst, 0);
                usrc = udst;
            }
        }
        if (table_->GetNumLocalPoints())
            table_->GetLocalPointStencilTable<double>()->UpdateValues(pos_.data(), pos_.data() + nBase + nRefined);
        if (uv && table_->GetNumLocalPointsFaceVarying(0))
            table_->GetLocalPointFaceVaryingStencilTable<double>(0)->UpdateValues(uv_.data(),
                                                                                 uv_.data() + nUVBase + nUVRefined);
    }

    bool ok() const { return table_ != nullptr; }

    // Limit at Bfr parameter (u, v) of base face f; derivatives with respect
    // to Bfr's (u, v). (Sub-faces of n-gons span half a unit of Bfr's (u, v)
    // and are a whole ptex face for Far, but Far's patch parameterization of a
    // sub-face counts it as depth 1 below the n-gon, so its derivatives are
    // already with respect to Bfr's coordinates -- no factor 2.)
    bool evaluate(int f, double u, double v, glm::dvec3& P, glm::dvec3& Du, glm::dvec3& Dv, glm::dvec2& UV) const {
        const int n = refiner_->GetLevel(0).GetFaceVertices(f).size();
        Bfr::Parameterization param(refiner_->GetSchemeType(), n);
        double st[2] = {u, v};
        int patchFace = ptex_->GetFaceId(f);
        if (param.HasSubFaces()) patchFace += param.ConvertCoordToNormalizedSubFace(st, st);
        const Far::PatchTable::PatchHandle* h = map_->FindPatch(patchFace, st[0], st[1]);
        if (!h) return false;
        double wP[20], wDu[20], wDv[20];
        table_->EvaluateBasis(*h, st[0], st[1], wP, wDu, wDv);
        V3 p, du, dv;
        Far::ConstIndexArray cvs = table_->GetPatchVertices(*h);
        for (int i = 0; i < cvs.size(); ++i) {
            p.AddWithWeight(pos_[cvs[i]], wP[i]);
            du.AddWithWeight(pos_[cvs[i]], wDu[i]);
            dv.AddWithWeight(pos_[cvs[i]], wDv[i]);
        }
        P = p.xyz();
        Du = du.xyz();
        Dv = dv.xyz();
        UV = glm::dvec2(0);
        if (!uv_.empty()) {
            double wUV[20];
            table_->EvaluateBasisFaceVarying(*h, st[0], st[1], wUV, nullptr, nullptr, nullptr, nullptr, nullptr, 0);
            V3 t;
            Far::ConstIndexArray fvs = table_->GetPatchFVarValues(*h, 0);
            for (int i = 0; i < fvs.size(); ++i) t.AddWithWeight(uv_[fvs[i]], wUV[i]);
            UV = {t.v[0], t.v[1]};
        }
        return true;
    }

private:
    std::unique_ptr<Far::TopologyRefiner> refiner_;
    std::unique_ptr<Far::PatchTable> table_;
    std::unique_ptr<Far::PatchMap> map_;
    std::unique_ptr<Far::PtexIndices> ptex_;
    std::vector<V3> pos_, uv_;
};

// Classes of faces, by what is in the face's neighbourhood (the first that
// applies). Tolerances: position and derivative errors relative to the
// model's diagonal and its largest first derivative, UV errors relative to
// the UV extent.
enum Class { Regular, Smooth, NGon, SharpBoundary, NonManifold, FarFromOrigin, Dart, SemiSharp, Valence2, NumClasses };
const char* className(int c) {
    static const char* n[] = {"regular patch", "extraordinary, smooth", "n-gon (quad sub-faces)",
                              "inf-sharp crease / boundary / corner", "non-manifold",
                              "any, model >= 1e3 sizes from the origin", "dart (inf-sharp crease end)",
                              "semi-sharp crease or corner", "valence-2 vertex"};
    return n[c];
}
// Tolerances. Positions are compared relative to the model's diagonal, first
// derivatives relative to its largest |Du|, |Dv|, away from face corners;
// both get a rounding allowance for models far from the origin, whose sums
// carry the coordinates' magnitude M (64 eps M for positions, 1024 eps M for
// derivatives). At (sub-)face corners the parametric derivatives of the two
// constructions legitimately differ (the Gregory patches that both put at an
// extraordinary or sharp vertex scale their corner tangents differently), so
// there the unit normals are compared -- where Du x Dv is not degenerate
// (sin of the angle between Du and Dv above 1e-3; at sharp corners it often
// is, and limitNormal() has its own fallback). Where OpenSubdiv 3.5.0 is
// known to diverge the bound is the measured value with some headroom.
struct Tol { double pos, deriv, normal, uv; };
const Tol kTol[NumClasses] = {
    {1e-13, 1e-11, 1e-9, 1e-12},  // regular: rounding
    {1e-13, 1e-11, 2e-3, 1e-12},  // smooth extraordinary: normals at the EV (9e-4 on catmark_car)
    {1e-13, 1e-11, 2e-3, 1e-12},  // n-gon: the centre is an EV of valence n
    {1e-13, 1e-11, 2e-3, 1e-12},  // inf-sharp / boundary: normals at sharp EVs (1e-4 on catmark_car)
    {1e-13, 1e-11, 1e-9, 1e-12},  // non-manifold: rounding
    {1e-13, 1e-11, 2e-3, 1e-12},  // far from the origin: as above, plus the rounding allowance
    {1e-4, 1e-11, 5e-2, 1e-12},   // dart: measured 4.2e-5 / 0.027 (catmark_inf_crease0; dart_pole5 agrees)
    {5e-5, 1e-11, 2e-2, 1e-12},   // semi-sharp: measured 1.7e-5 / 0.01 (crease_loop_pole6_semi)
    {1e-13, 1e-11, 1e-9, 1e-12},  // valence-2: rounding (the configuration Bfr 3.5.0 gets wrong is refused)
};

struct Measured {
    double pos = 0, deriv = 0, normal = 0, uv = 0;
    int faces = 0;
    int64_t samples = 0;
    std::string worstCase, where;  // where: "face F (u, v)" of the worst derivative
    std::string worstPos, worstNormal;
    void add(const Measured& m, const std::string& name) {
        if (m.deriv > deriv || (m.deriv == deriv && m.pos > pos)) {
            worstCase = name;
            where = m.where;
        }
        if (m.pos > pos) worstPos = name;
        if (m.normal > normal) worstNormal = name;
        pos = std::max(pos, m.pos);
        deriv = std::max(deriv, m.deriv);
        normal = std::max(normal, m.normal);
        uv = std::max(uv, m.uv);
        faces += m.faces;
        samples += m.samples;
    }
};

int classify(const Subdivision& sd, int f, bool regular) {
    const Far::TopologyLevel& L = sd.base();
    auto fv = L.GetFaceVertices(f);
    bool nonman = false, semi = false, val2 = false, sharp = false, dart = false;
    const int regSize = sd.mesh().scheme == Scheme::Loop ? 3 : 4;
    for (int v : fv) {
        nonman |= L.IsVertexNonManifold(v);
        float vs = L.GetVertexSharpness(v);
        semi |= vs > 0 && vs < 10;
        sharp |= vs >= 10 || L.IsVertexBoundary(v);
        val2 |= !L.IsVertexBoundary(v) && L.GetVertexEdges(v).size() == 2;
        int infSharp = 0;
        for (int e : L.GetVertexEdges(v)) infSharp += L.GetEdgeSharpness(e) >= 10;
        dart |= !L.IsVertexBoundary(v) && infSharp == 1;
        for (int e : L.GetVertexEdges(v)) {
            float es = L.GetEdgeSharpness(e);
            semi |= es > 0 && es < 10;
            sharp |= es >= 10 || L.IsEdgeBoundary(e);
            nonman |= L.IsEdgeNonManifold(e);
        }
    }
    if (val2) return Valence2;
    if (nonman) return NonManifold;
    if (semi) return SemiSharp;
    if (dart) return Dart;
    if (regular) return Regular;
    if (fv.size() != regSize) return NGon;
    if (sharp) return SharpBoundary;
    return Smooth;
}

// Sample points of face f: a 5x5 grid on quads, the same grid clipped to
// u + v <= 1 on triangles, per sub-face on n-gons (all inside the domain).
// `corner` marks the corners of the (sub-)patch: vertices of the face, and
// for sub-faces also the n-gon's centre and edge midpoints.
struct Sample {
    glm::dvec2 uv;
    bool corner;
};
std::vector<Sample> samples(const Bfr::Parameterization& p) {
    std::vector<Sample> out;
    const double g[] = {0.0, 0.25, 0.5, 0.75, 1.0};
    auto isCorner = [](double a, double b) { return (a == 0 || a == 1) && (b == 0 || b == 1); };
    if (p.GetType() == Bfr::Parameterization::QUAD_SUBFACES) {
        for (int k = 0; k < p.GetFaceSize(); ++k)
            for (double s : g)
                for (double t : g) {
                    double st[2] = {s, t}, uv[2];
                    p.ConvertNormalizedSubFaceToCoord(k, st, uv);
                    out.push_back({{uv[0], uv[1]}, isCorner(s, t)});
                }
        return out;
    }
    for (double u : g)
        for (double v : g)
            if (p.GetType() != Bfr::Parameterization::TRI || u + v <= 1.0)
                out.push_back({{u, v}, isCorner(u, v) || (p.GetType() == Bfr::Parameterization::TRI && u + v == 1 &&
                                                          (u == 0 || v == 0))});
    return out;
}

struct CaseResult {
    Measured byClass[NumClasses];
    int unmatched = 0;                      // samples Far has no patch for
    double posSlack = 0, derivSlack = 0;    // rounding allowance (see Tol)
};

CaseResult compareCase(const ControlMesh& mesh, const std::set<int>& skipFaces = {}) {
    CaseResult r;
    auto sdr = Subdivision::create(mesh);
    EXPECT_TRUE(sdr.ok());
    if (!sdr.ok()) return r;
    const Subdivision& sd = *sdr.value();
    FarPatches far(mesh);
    if (!far.ok()) return r;
    const Bounds3 b = bounds(mesh);
    const double diag = b.diagonal();
    double uvExtent = 0;
    if (mesh.hasUVs()) {
        glm::dvec2 lo(1e300), hi(-1e300);
        for (const glm::dvec2& t : mesh.uvs) { lo = glm::min(lo, t); hi = glm::max(hi, t); }
        uvExtent = std::max(1e-300, glm::length(hi - lo));
    }
    // First pass: the largest first derivative (the scale of derivative errors).
    FaceEvaluator ev(sd);
    double dscale = 0, maxCoord = 0;
    for (const glm::dvec3& p : mesh.positions)
        maxCoord = std::max({maxCoord, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    struct S { int f; glm::dvec2 uv; bool corner; LimitSample s; };
    std::vector<S> all;
    for (int f = 0; f < sd.numFaces(); ++f) {
        if (skipFaces.count(f) || !ev.bind(f)) continue;
        for (Sample smp : samples(ev.parameterization())) {
            S s{f, smp.uv, smp.corner, {}};
            ev.evaluate(smp.uv.x, smp.uv.y, s.s, false);
            dscale = std::max({dscale, glm::length(s.s.Du), glm::length(s.s.Dv)});
            all.push_back(s);
        }
    }
    dscale = std::max(dscale, 1e-300);
    const double eps = std::numeric_limits<double>::epsilon();
    r.posSlack = 64 * eps * maxCoord / diag;
    r.derivSlack = 1024 * eps * maxCoord / dscale;
    // A UV channel with a single value: Far's face-varying patches evaluate
    // it to garbage (7.9e283 on uv_zero_area) -- a fault of the reference,
    // so Bfr is held to the constant instead.
    const bool constantUV = mesh.hasUVs() && std::all_of(mesh.uvs.begin(), mesh.uvs.end(),
                                                         [&](const glm::dvec2& t) { return t == mesh.uvs[0]; });
    std::vector<Measured> perFace(sd.numFaces());
    std::vector<int> cls(sd.numFaces(), -1);
    for (const S& s : all) {
        if (cls[s.f] < 0) {
            ev.bind(s.f);
            cls[s.f] = maxCoord > 1e3 * diag ? FarFromOrigin : classify(sd, s.f, ev.isRegular());
        }
        glm::dvec3 P, Du, Dv;
        glm::dvec2 UV;
        if (!far.evaluate(s.f, s.uv.x, s.uv.y, P, Du, Dv, UV)) {
            ++r.unmatched;
            continue;
        }
        Measured& m = perFace[s.f];
        m.pos = std::max(m.pos, glm::length(P - s.s.P) / diag);
        if (s.corner) {
            glm::dvec3 nb = glm::cross(s.s.Du, s.s.Dv), nf = glm::cross(Du, Dv);
            auto sound = [](const glm::dvec3& n, const glm::dvec3& du, const glm::dvec3& dv) {
                return glm::length(n) > 1e-3 * glm::length(du) * glm::length(dv);
            };
            if (sound(nb, s.s.Du, s.s.Dv) && sound(nf, Du, Dv))
                m.normal = std::max(m.normal, glm::length(glm::normalize(nb) - glm::normalize(nf)));
        } else {
            double d = std::max(glm::length(Du - s.s.Du), glm::length(Dv - s.s.Dv)) / dscale;
            if (d >= m.deriv) {
                char buf[64];
                std::snprintf(buf, sizeof buf, "face %d (%.3g, %.3g)", s.f, s.uv.x, s.uv.y);
                m.where = buf;
            }
            m.deriv = std::max(m.deriv, d);
        }
        if (constantUV) m.uv = std::max(m.uv, glm::length(mesh.uvs[0] - s.s.uv) / std::max(1.0, glm::length(mesh.uvs[0])));
        else if (mesh.hasUVs()) m.uv = std::max(m.uv, glm::length(UV - s.s.uv) / uvExtent);
        ++m.samples;
    }
    for (int f = 0; f < sd.numFaces(); ++f) {
        if (cls[f] < 0) continue;
        perFace[f].faces = 1;
        r.byClass[cls[f]].add(perFace[f], "");
        r.byClass[cls[f]].where = perFace[f].deriv >= r.byClass[cls[f]].deriv ? perFace[f].where : r.byClass[cls[f]].where;
    }
    return r;
}

struct Row {
    Measured m[NumClasses];
    double posSlack = 0, derivSlack = 0;
};

const std::map<std::string, Row>& allResults() {
    static const std::map<std::string, Row> results = [] {
        std::map<std::string, Row> out;
        for (const json& c : manifest()["meshes"]) {
            if (c["expect"] != "ok") continue;
            std::string name = c["name"].get<std::string>();
            // (catmark_val2_interior is refused by Subdivision::create: its faces
            // 48 and 49 crash Bfr 3.5.0; val2_interior_uncreased stands in.)
            std::set<int> skip;
            CaseResult r = compareCase(loadCase(c), skip);
            EXPECT_EQ(r.unmatched, 0) << name;
            Row row;
            for (int k = 0; k < NumClasses; ++k) row.m[k] = r.byClass[k];
            row.posSlack = r.posSlack;
            row.derivSlack = r.derivSlack;
            out[name] = row;
        }
        return out;
    }();
    return results;
}

}  // namespace

TEST(BfrVsFarPatches, EveryClassWithinItsTolerance) {
    ASSERT_FALSE(manifest().empty());
    Measured total[NumClasses];
    for (const auto& [name, row] : allResults())
        for (int k = 0; k < NumClasses; ++k) {
            if (!row.m[k].faces) continue;
            total[k].add(row.m[k], name);
            EXPECT_LE(row.m[k].pos, kTol[k].pos + row.posSlack) << name << ": " << className(k) << " positions";
            EXPECT_LE(row.m[k].deriv, kTol[k].deriv + row.derivSlack) << name << ": " << className(k) << " derivatives";
            EXPECT_LE(row.m[k].normal, kTol[k].normal + row.derivSlack) << name << ": " << className(k) << " corner normals";
            EXPECT_LE(row.m[k].uv, kTol[k].uv) << name << ": " << className(k) << " UVs";
        }
    std::printf("%-38s %6s %8s %10s %10s %10s %10s  worst case\n", "class", "faces", "samples", "position", "Du/Dv",
                "normal@crn", "UV");
    for (int k = 0; k < NumClasses; ++k)
        std::printf("%-38s %6d %8lld %10.2g %10.2g %10.2g %10.2g  %s %s\n", className(k), total[k].faces,
                    static_cast<long long>(total[k].samples), total[k].pos, total[k].deriv, total[k].normal, total[k].uv,
                    total[k].worstCase.c_str(), total[k].where.c_str());
    // The same table for docs/hard_cases.md: values at rounding level are
    // shown as a bound (their last digits depend on the build).
    std::ostringstream doc;
    doc << "| class | faces | samples | position / diagonal | Du, Dv / max (off corners) | normal at corners | "
           "UV / extent | tolerance (pos, deriv, normal, UV) | worst case |\n|---|---|---|---|---|---|---|---|---|\n";
    auto cell = [](double v, double floor) {
        char b[32];
        if (v < floor) std::snprintf(b, sizeof b, "< %.0e", floor);
        else std::snprintf(b, sizeof b, "%.2g", v);
        return std::string(b);
    };
    for (int k = 0; k < NumClasses; ++k) {
        char tol[128];
        std::snprintf(tol, sizeof tol, "%.0e, %.0e, %.0e, %.0e%s", kTol[k].pos, kTol[k].deriv, kTol[k].normal, kTol[k].uv,
                      k == FarFromOrigin ? " + rounding (64 / 1024 eps M)" : "");
        const bool measured = total[k].pos >= 1e-13 || total[k].deriv >= 1e-11 || total[k].normal >= 1e-9;
        doc << "| " << className(k) << " | " << total[k].faces << " | " << total[k].samples << " | "
            << cell(total[k].pos, 1e-13) << " | " << cell(total[k].deriv, 1e-11) << " | " << cell(total[k].normal, 1e-9)
            << " | " << cell(total[k].uv, 1e-12) << " | " << tol << " | "
            << (!measured                  ? std::string("-")
                : total[k].pos >= 1e-13    ? "`" + total[k].worstPos + "` (position)"
                : total[k].deriv >= 1e-11  ? "`" + total[k].worstCase + "` (derivatives)"
                                           : "`" + total[k].worstNormal + "` (normal)")
            << " |\n";
    }
    EXPECT_TRUE(docsSection("bfr-far", doc.str()));
    std::printf("per case, the classes with measured bounds:\n");
    for (const auto& [name, row] : allResults())
        for (int k = Dart; k < NumClasses; ++k)
            if (row.m[k].faces)
                std::printf("  %-26s %-30s %3d faces: pos %.2g deriv %.2g normal %.2g uv %.2g\n", name.c_str(),
                            className(k), row.m[k].faces, row.m[k].pos, row.m[k].deriv, row.m[k].normal, row.m[k].uv);
    for (const auto& [name, row] : allResults())
        for (int k = 0; k < NumClasses; ++k)
            if (row.m[k].faces && (row.m[k].deriv > kTol[k].deriv + row.derivSlack || row.m[k].pos > kTol[k].pos + row.posSlack ||
                                   row.m[k].uv > kTol[k].uv || row.m[k].normal > kTol[k].normal + row.derivSlack))
                std::printf("  over: %-26s %-38s pos %.2g deriv %.2g normal %.2g uv %.2g at %s\n", name.c_str(),
                            className(k), row.m[k].pos, row.m[k].deriv, row.m[k].normal, row.m[k].uv,
                            row.m[k].where.c_str());
}
