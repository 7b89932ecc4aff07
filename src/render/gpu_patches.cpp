#include "render/gpu_patches.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <epoxy/gl.h>
#include <opensubdiv/far/patchTableFactory.h>
#include <opensubdiv/sdc/crease.h>

#include "core/primvar.h"

namespace subdisp {

namespace {

Result<gl::Texture> textureBuffer(const gl::Buffer& b, GLenum format) {
    auto t = gl::createTexture(GL_TEXTURE_BUFFER);
    if (!t) return t.error();
    glTextureBuffer(t->id(), format, b.id());
    if (Status s = gl::checkErrors("patch texture buffer"); !s) return s.error();
    return t;
}

}  // namespace

Result<GpuPatches> GpuPatches::create(const Subdivision& sd, const GpuPatchesOptions& opts) {
    if (opts.isolation < 1 || opts.isolation > 10)
        return Error{"GPU patches: isolation level " + std::to_string(opts.isolation) + " is outside 1..10"};
    if (sd.mesh().scheme != Scheme::Catmark)
        return Error{std::string("GPU patches: the ") + schemeName(sd.mesh().scheme) +
                     " scheme's patches are not drawn (the GPU backend draws Catmull-Clark B-spline patches; use "
                     "the CPU backend)"};
    auto made = createRefiner(sd.mesh());
    if (!made) return made.error();
    Far::TopologyRefiner& refiner = *made.value();
    const bool hasUV = sd.hasUVs();

    // Semi-sharp features are exact only once their sharpness has decayed to
    // 0: isolate at least ceil(sharpness) levels around them (infinitely
    // sharp ones are boundary patches at any level).
    int isolation = opts.isolation;
    {
        const Far::TopologyLevel& L = refiner.GetLevel(0);
        float sharpest = 0;
        auto consider = [&](float sharpness) {
            if (sharpness < OpenSubdiv::Sdc::Crease::SHARPNESS_INFINITE) sharpest = std::max(sharpest, sharpness);
        };
        for (int e = 0; e < L.GetNumEdges(); ++e) consider(L.GetEdgeSharpness(e));
        for (int v = 0; v < L.GetNumVertices(); ++v) consider(L.GetVertexSharpness(v));
        isolation = std::max(isolation, std::min(10, static_cast<int>(std::ceil(sharpest))));
    }
    Far::TopologyRefiner::AdaptiveOptions ao(isolation);
    ao.useInfSharpPatch = true;
    ao.considerFVarChannels = hasUV;
    refiner.RefineAdaptive(ao);

    Far::PatchTableFactory::Options po(isolation);
    po.SetEndCapType(Far::PatchTableFactory::Options::ENDCAP_BSPLINE_BASIS);
    po.useInfSharpPatch = true;
    po.generateFVarTables = hasUV;
    po.generateFVarLegacyLinearPatches = false;
    std::unique_ptr<Far::PatchTable> table(Far::PatchTableFactory::Create(refiner, po));
    if (!table) return Error{"GPU patches: OpenSubdiv built no patch table"};

    // Patch points: every level's vertices, then the end caps' local points.
    using P3 = Primvar<3>;
    const int nTotal = refiner.GetNumVerticesTotal();
    const int nLocal = table->GetNumLocalPoints();
    std::vector<P3> pts(static_cast<size_t>(nTotal) + nLocal);
    const int n0 = refiner.GetLevel(0).GetNumVertices();
    const double* cp = sd.controlPoints();
    for (int i = 0; i < n0; ++i)
        for (int k = 0; k < 3; ++k) pts[i].v[k] = cp[3 * i + k];
    interpolateLevels(refiner, pts.data());
    if (nLocal > 0) table->ComputeLocalPointValues(pts.data(), pts.data() + nTotal);

    GpuPatches g;
    if (const Bounds3 b = bounds(sd.mesh()); !b.empty()) g.origin_ = b.center();
    // Patches: every array must be 16-point B-splines (one program).
    std::vector<uint32_t> indices;
    std::vector<int32_t> params;
    for (int a = 0; a < table->GetNumPatchArrays(); ++a) {
        const Far::PatchDescriptor d = table->GetPatchArrayDescriptor(a);
        if (d.GetType() != Far::PatchDescriptor::REGULAR)
            return Error{"GPU patches: patch type " + std::to_string(static_cast<int>(d.GetType())) +
                         " is not drawn (only 16-point B-spline patches are)"};
        auto cv = table->GetPatchArrayVertices(a);
        for (int i = 0; i < cv.size(); ++i) indices.push_back(static_cast<uint32_t>(cv[i]));
        auto pp = table->GetPatchParams(a);
        for (int i = 0; i < pp.size(); ++i) {
            params.push_back(static_cast<int32_t>(pp[i].field0));
            params.push_back(static_cast<int32_t>(pp[i].field1));
            params.push_back(0);  // sharpness (no single-crease patches)
        }
    }
    g.numPatches_ = static_cast<int>(params.size() / 3);
    g.numPoints_ = static_cast<int>(pts.size());
    // Every patch gets its own 16 vertices carrying its index (attribute 1):
    // the shaders take the patch index from there, not from gl_PrimitiveID
    // (see shaders/patch_common.glsl).
    struct PatchVertex {
        float x, y, z;
        int32_t patch;
    };
    std::vector<PatchVertex> verts(indices.size());
    for (size_t i = 0; i < indices.size(); ++i) {
        const P3& p = pts[indices[i]];
        verts[i] = {static_cast<float>(p.v[0] - g.origin_.x), static_cast<float>(p.v[1] - g.origin_.y),
                    static_cast<float>(p.v[2] - g.origin_.z), static_cast<int32_t>(i / 16)};
    }

    auto vao = gl::createVertexArray();
    if (!vao) return vao.error();
    g.vao_ = std::move(vao.value());
    auto upload = [](const auto& v, gl::Buffer& dst) -> Status {
        auto b = gl::createBuffer(std::max<size_t>(1, v.size() * sizeof(v[0])), v.empty() ? nullptr : v.data());
        if (!b) return b.error();
        dst = std::move(b.value());
        return okStatus();
    };
    if (Status s = upload(verts, g.points_); !s) return s.error();
    if (Status s = upload(params, g.patchParams_); !s) return s.error();
    auto ppt = textureBuffer(g.patchParams_, GL_RGB32I);
    if (!ppt) return ppt.error();
    g.patchParamTex_ = std::move(ppt.value());
    const GLuint va = g.vao_.id();
    glVertexArrayVertexBuffer(va, 0, g.points_.id(), 0, sizeof(PatchVertex));
    glEnableVertexArrayAttrib(va, 0);
    glVertexArrayAttribFormat(va, 0, 3, GL_FLOAT, GL_FALSE, offsetof(PatchVertex, x));
    glVertexArrayAttribBinding(va, 0, 0);
    glEnableVertexArrayAttrib(va, 1);
    glVertexArrayAttribIFormat(va, 1, 1, GL_INT, offsetof(PatchVertex, patch));
    glVertexArrayAttribBinding(va, 1, 0);

    if (hasUV && table->GetNumFVarChannels() > 0) {
        using P2 = Primvar<2>;
        const int nfTotal = refiner.GetNumFVarValuesTotal(0);
        const int nfLocal = table->GetNumLocalPointsFaceVarying(0);
        std::vector<P2> uv(static_cast<size_t>(nfTotal) + nfLocal);
        const int nf0 = refiner.GetLevel(0).GetNumFVarValues(0);
        const double* uv0 = sd.uvValues();
        for (int i = 0; i < nf0; ++i) uv[i] = {{uv0[2 * i], uv0[2 * i + 1]}};
        interpolateFaceVaryingLevels(refiner, uv.data());
        if (nfLocal > 0) table->ComputeLocalPointValuesFaceVarying(uv.data(), uv.data() + nfTotal, 0);
        const Far::PatchDescriptor fd = table->GetFVarPatchDescriptor(0);
        g.fvarType_ = static_cast<int>(fd.GetType());
        g.fvarStride_ = fd.GetNumControlVertices();
        if (fd.GetType() != Far::PatchDescriptor::REGULAR && fd.GetType() != Far::PatchDescriptor::QUADS)
            return Error{"GPU patches: face-varying patch type " + std::to_string(g.fvarType_) + " is not drawn"};
        std::vector<float> uvf(2 * uv.size());
        for (size_t i = 0; i < uv.size(); ++i) {
            uvf[2 * i] = static_cast<float>(uv[i].v[0]);
            uvf[2 * i + 1] = static_cast<float>(uv[i].v[1]);
        }
        auto fi = table->GetFVarValues(0);
        std::vector<int32_t> fidx(fi.begin(), fi.end());
        auto fp = table->GetFVarPatchParams(0);
        std::vector<int32_t> fparams;
        for (int i = 0; i < fp.size(); ++i) {
            fparams.push_back(static_cast<int32_t>(fp[i].field0));
            fparams.push_back(static_cast<int32_t>(fp[i].field1));
        }
        if (fidx.size() != static_cast<size_t>(g.numPatches_) * g.fvarStride_ ||
            fparams.size() != 2 * static_cast<size_t>(g.numPatches_))
            return Error{"GPU patches: face-varying patches do not match the patches"};
        if (Status s = upload(uvf, g.fvarValues_); !s) return s.error();
        if (Status s = upload(fidx, g.fvarIndices_); !s) return s.error();
        if (Status s = upload(fparams, g.fvarParams_); !s) return s.error();
        auto t1 = textureBuffer(g.fvarIndices_, GL_R32I);
        if (!t1) return t1.error();
        auto t2 = textureBuffer(g.fvarParams_, GL_RG32I);
        if (!t2) return t2.error();
        auto t3 = textureBuffer(g.fvarValues_, GL_RG32F);
        if (!t3) return t3.error();
        g.fvarIndexTex_ = std::move(t1.value());
        g.fvarParamTex_ = std::move(t2.value());
        g.fvarValueTex_ = std::move(t3.value());
    }
    if (Status s = gl::checkErrors("uploading GPU patches"); !s) return s.error();
    return g;
}

// Patches per draw call. llvmpipe (Mesa 22.3) mixes up the patches of one
// draw when it generates many vertices (the default scene at 2 px edges,
// 744k triangles in one call: whole blocks of patches got other patches'
// points and UVs); a few hundred patches per call stay correct.
constexpr int kPatchesPerDraw = 128;

void GpuPatches::draw() const {
    if (numPatches_ == 0) return;
    glBindTextureUnit(8, patchParamTex_.id());
    glBindTextureUnit(9, fvarIndexTex_.id());
    glBindTextureUnit(10, fvarParamTex_.id());
    glBindTextureUnit(11, fvarValueTex_.id());
    glBindVertexArray(vao_.id());
    glPatchParameteri(GL_PATCH_VERTICES, 16);
    for (int first = 0; first < numPatches_; first += kPatchesPerDraw)
        glDrawArrays(GL_PATCHES, 16 * first, 16 * std::min(kPatchesPerDraw, numPatches_ - first));
    glBindVertexArray(0);
    for (GLuint u = 8; u < 12; ++u) glBindTextureUnit(u, 0);
}

}  // namespace subdisp
