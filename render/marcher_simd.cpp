// marcher_simd.cpp -- the Highway marcher: Lanes() rays marched together as SoA, with runtime
// dispatch over every target Highway compiles (foreach_target). Each step, the per-lane
// bookkeeping (SampleCursor, shared with the scalar marcher) picks the next (t, ds) of each
// lane's ray; a lane whose ray is done (spans exhausted or alpha >= earlyExit) writes its
// result and takes the next ray of the batch. The vector part samples, classifies and
// composites exactly as marchScalar does; only the rounding of exp/log and of fused
// multiply-adds differs (bounded by kSimdTolerance, tested per target).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "render/detail/shading_constants.h"
#include "render/marcher.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/marcher_simd.cpp"
// clang-format off
#include <hwy/foreach_target.h>  // must precede highway.h
// clang-format on

#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace lakecast {
namespace detail {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;
using DF = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<DF>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;
using MF = hn::Mask<DF>;

constexpr std::size_t kMaxLanes = HWY_MAX_BYTES / sizeof(float);

/// The vector backend of classify-inl.h (same formulas as ScalarMath, Lanes() at a time).
struct SimdMath {
    using F = VF;
    using I = VI;
    using M = MF;
    static F set(float x) { return hn::Set(DF(), x); }
    static F min(F a, F b) { return hn::Min(a, b); }
    static F max(F a, F b) { return hn::Max(a, b); }
    static I toInt(F x) { return hn::ConvertTo(DI(), x); }
    static F toFloat(I i) { return hn::ConvertTo(DF(), i); }
    static I minI(I a, int b) { return hn::Min(a, hn::Set(DI(), b)); }
    static F gather(const float *table, I i) { return hn::GatherIndex(DF(), table, i); }
    /// A per-bin table fits one vector when bins <= Lanes(): a lane permute, not a gather.
    static F gatherBin(const float *table, int bins, I i) {
        const DF df;
        if (std::size_t(bins) <= hn::Lanes(df) && hn::Lanes(df) <= std::size_t(kBinStride))
            return hn::TableLookupLanes(hn::LoadU(df, table), hn::IndicesFromVec(df, i));
        return hn::GatherIndex(df, table, i);
    }
    static F exp(F x) { return hn::Exp(DF(), x); }
    static F log(F x) { return hn::Log(DF(), x); }
    static F select(M m, F a, F b) { return hn::IfThenElse(m, a, b); }
};

// clang-format off
#include "render/detail/classify-inl.h"
// clang-format on

/// invertLevels, vectorised. m, the segment holding s, is the number of inner levels
/// levels[1..nk-2] at or below s -- what the scalar table walk finds. For up to kFewLevels
/// layers it is counted with compares against broadcast levels (no gathers); otherwise the
/// same table walk as the scalar code, with a fixed number of forward steps.
constexpr int kFewLevels = 16;

HWY_INLINE VF InvertLevels(const VolumeView &v, VF s) {
    const DF df;
    const DI di;
    if (v.nk <= 1) return hn::Zero(df);
    const VF first = hn::Set(df, v.levels[0]), last = hn::Set(df, v.levels[v.nk - 1]);
    s = hn::Min(hn::Max(s, first), last);
    if (v.nk <= kFewLevels) {
        VF m = hn::Zero(df), l0 = first, l1 = hn::Set(df, v.levels[1]);
        const VF one = hn::Set(df, 1.f);
        for (int q = 1; q <= v.nk - 2; ++q) {
            const MF ge = s >= hn::Set(df, v.levels[q]);
            m = hn::Add(m, hn::IfThenElseZero(ge, one));
            l0 = hn::IfThenElse(ge, hn::Set(df, v.levels[q]), l0);
            l1 = hn::IfThenElse(ge, hn::Set(df, v.levels[q + 1]), l1);
        }
        return hn::Add(m, hn::Div(hn::Sub(s, l0), hn::Sub(l1, l0)));
    }
    VI b = hn::ConvertTo(di, hn::Mul(hn::Sub(s, first), hn::Set(df, v.levelLutScale)));
    b = hn::Min(hn::Max(b, hn::Zero(di)), hn::Set(di, v.levelLutSize - 1));
    VI m = hn::GatherIndex(di, v.levelLut, b);
    const VI one = hn::Set(di, 1), mMax = hn::Set(di, v.nk - 2);
    for (int step = 0; step < v.levelLutExtra; ++step) {
        const VF next = hn::GatherIndex(df, v.levels, hn::Add(m, one));
        const auto inc = hn::And(hn::RebindMask(di, s >= next), m < mMax);
        m = hn::IfThenElse(inc, hn::Add(m, one), m);
    }
    const VF l0 = hn::GatherIndex(df, v.levels, m);
    const VF l1 = hn::GatherIndex(df, v.levels, hn::Add(m, one));
    return hn::Add(hn::ConvertTo(df, m), hn::Div(hn::Sub(s, l0), hn::Sub(l1, l0)));
}

/// base[idx] and base[idx + 1] of every lane. The sampler's x-neighbours are adjacent in
/// memory (i1 = i0 + 1 always), so on vector targets one 64-bit gather fetches both: half
/// the gathered elements of two 32-bit gathers; the pairs are split by even / odd lanes.
HWY_INLINE void GatherPair(const float *base, VI idx, VF &first, VF &second) {
    const DF df;
#if HWY_TARGET == HWY_SCALAR
    first = hn::GatherIndex(df, base, idx);
    second = hn::GatherIndex(df, base, hn::Add(idx, hn::Set(DI(), 1)));
#else
    const hn::Repartition<std::int64_t, DF> d64;
    const hn::Half<DI> dh;
    const auto *b64 = reinterpret_cast<const std::int64_t *>(base);
    // Byte offsets (4 per float) of the lower and upper halves of the lanes
    const auto offLo = hn::ShiftLeft<2>(hn::PromoteTo(d64, hn::LowerHalf(dh, idx)));
    const auto offHi = hn::ShiftLeft<2>(hn::PromoteTo(d64, hn::UpperHalf(dh, idx)));
    const VF lo = hn::BitCast(df, hn::GatherOffset(d64, b64, offLo));
    const VF hi = hn::BitCast(df, hn::GatherOffset(d64, b64, offHi));
    first = hn::ConcatEven(df, hi, lo);
    second = hn::ConcatOdd(df, hi, lo);
#endif
}

/// sampleVolume, vectorised: NaN where transparent.
HWY_INLINE VF SampleVolume(const VolumeView &v, VF x, VF y, VF z) {
    const DF df;
    const DI di;
    const VF zero = hn::Zero(df);
    const VF nan = hn::Set(df, nanValue());
    // Box, then the land column under the point
    MF ok = hn::And(hn::And(x >= hn::Set(df, v.boxLo[0]), x <= hn::Set(df, v.boxHi[0])),
                    hn::And(y >= hn::Set(df, v.boxLo[1]), y <= hn::Set(df, v.boxHi[1])));
    ok = hn::And(ok, hn::And(z >= hn::Set(df, v.boxLo[2]), z <= hn::Set(df, v.boxHi[2])));
    const VF fi =
        hn::Min(hn::Max(hn::Mul(hn::Sub(x, hn::Set(df, v.x0)), hn::Set(df, v.invDx)), zero),
                hn::Set(df, float(v.nx - 1)));
    const VF fj =
        hn::Min(hn::Max(hn::Mul(hn::Sub(y, hn::Set(df, v.y0)), hn::Set(df, v.invDy)), zero),
                hn::Set(df, float(v.ny - 1)));
    const VI nx = hn::Set(di, v.nx);
    const VF half = hn::Set(df, 0.5f);

    // Corner indices and weights in i, j
    const VI one = hn::Set(di, 1);
    const VI i0 = hn::Min(hn::ConvertTo(di, fi), hn::Set(di, std::max(v.nx - 2, 0)));
    const VI i1 = hn::Min(hn::Add(i0, one), hn::Set(di, v.nx - 1));
    const VI j0 = hn::Min(hn::ConvertTo(di, fj), hn::Set(di, std::max(v.ny - 2, 0)));
    const VI j1 = hn::Min(hn::Add(j0, one), hn::Set(di, v.ny - 1));
    const VF ti = hn::Sub(fi, hn::ConvertTo(df, i0)), tj = hn::Sub(fj, hn::ConvertTo(df, j0));
    const VF oneF = hn::Set(df, 1.f);
    const VF wi[2] = {hn::Sub(oneF, ti), ti}, wj[2] = {hn::Sub(oneF, tj), tj};
    const VI r0 = hn::Mul(j0, nx), r1 = hn::Mul(j1, nx);
    const VI col[4] = {hn::Add(r0, i0), hn::Add(r0, i1), hn::Add(r1, i0), hn::Add(r1, i1)};

    // The land test uses the column nearest the point, (int(fi + 0.5), int(fj + 0.5)): one of
    // the four corners (i1 exactly when fi + 0.5 >= i0 + 1), so sigma grids select it from the
    // corner depths they gather anyway.
    VF hc[4];
    VF hNear;
    if (v.sigma) {
        GatherPair(v.depth, col[0], hc[0], hc[1]);
        GatherPair(v.depth, col[2], hc[2], hc[3]);
        const MF nearI = hn::Add(fi, half) >= hn::ConvertTo(df, hn::Add(i0, one));
        const MF nearJ = hn::Add(fj, half) >= hn::ConvertTo(df, hn::Add(j0, one));
        hNear = hn::IfThenElse(nearJ, hn::IfThenElse(nearI, hc[3], hc[2]),
                               hn::IfThenElse(nearI, hc[1], hc[0]));
    } else {
        const VI ci = hn::ConvertTo(di, hn::Add(fi, half));
        const VI cj = hn::ConvertTo(di, hn::Add(fj, half));
        hNear = hn::GatherIndex(df, v.depth, hn::Add(hn::Mul(cj, nx), ci));
    }
    ok = hn::And(ok, hn::Not(hn::IsNaN(hNear)));
    if (hn::AllFalse(df, ok)) return nan;

    // Layer coordinate: sigma = d / H(x, y) (bilinear over the water corners) or depth
    const VF d = hn::Max(hn::Mul(hn::Neg(z), hn::Set(df, v.invExaggeration)), zero);
    VF fk;
    if (v.sigma) {
        VF sum = zero, wsum = zero;
        for (int c = 0; c < 4; ++c) {
            const VF h = hc[c];
            const MF valid = hn::Not(hn::IsNaN(h));
            const VF w = hn::IfThenElseZero(valid, hn::Mul(wi[c & 1], wj[c >> 1]));
            sum = hn::Add(sum, hn::Mul(w, hn::IfThenElseZero(valid, h)));
            wsum = hn::Add(wsum, w);
        }
        const VF h = hn::IfThenElse(wsum > zero, hn::Div(sum, wsum), nan);
        fk = InvertLevels(v, hn::IfThenElse(h > zero, hn::Div(d, h), zero));
    } else {
        fk = InvertLevels(v, d);
    }
    const VI k0 = hn::Min(hn::ConvertTo(di, fk), hn::Set(di, std::max(v.nk - 2, 0)));
    const VI k1 = hn::Min(hn::Add(k0, one), hn::Set(di, v.nk - 1));
    const VF tk = hn::Sub(fk, hn::ConvertTo(df, k0));
    const VF wk[2] = {hn::Sub(oneF, tk), tk};
    const VI plane = hn::Set(di, v.nx * v.ny);
    const VI base[2] = {hn::Mul(k0, plane), hn::Mul(k1, plane)};

    // Trilinear over the non-blank corners (same order as the scalar sampler)
    VF corner[8];
    for (int n = 0; n < 8; n += 2)
        GatherPair(v.values, hn::Add(base[n >> 2], col[n & 3]), corner[n], corner[n + 1]);
    VF sum = zero, wsum = zero;
    for (int n = 0; n < 8; ++n) {
        const VF c = corner[n];
        const MF valid = hn::Not(hn::IsNaN(c));
        const VF w =
            hn::IfThenElseZero(valid, hn::Mul(hn::Mul(wi[n & 1], wj[(n >> 1) & 1]), wk[n >> 2]));
        sum = hn::Add(sum, hn::Mul(w, hn::IfThenElseZero(valid, c)));
        wsum = hn::Add(wsum, w);
    }
    return hn::IfThenElse(hn::And(ok, wsum > zero), hn::Div(sum, wsum), nan);
}

/// centralDifference, vectorised.
HWY_INLINE VF CentralDifference(VF vm, VF v, VF vp, float h) {
    const DF df;
    const MF okP = hn::Not(hn::IsNaN(vp)), okM = hn::Not(hn::IsNaN(vm));
    const VF both = hn::Div(hn::Sub(vp, vm), hn::Set(df, 2.f * h));
    const VF onlyP = hn::Div(hn::Sub(vp, v), hn::Set(df, h));
    const VF onlyM = hn::Div(hn::Sub(v, vm), hn::Set(df, h));
    return hn::IfThenElse(hn::And(okP, okM), both,
                          hn::IfThenElse(okP, onlyP, hn::IfThenElseZero(okM, onlyM)));
}

void MarchSimdImpl(const VolumeView &vol, const TfView &tf, const MarchParams &p,
                   const MarchRay *rays, int n, MarchResult *out) {
    const DF df;
    const DI di;
    const std::size_t lanes = hn::Lanes(df);
    HWY_ALIGN float ox[kMaxLanes], oy[kMaxLanes], oz[kMaxLanes];
    HWY_ALIGN float dxs[kMaxLanes], dys[kMaxLanes], dzs[kMaxLanes];
    HWY_ALIGN float ts[kMaxLanes], dss[kMaxLanes];
    HWY_ALIGN float cr[kMaxLanes], cg[kMaxLanes], cb[kMaxLanes], ca[kMaxLanes];
    // The sample grid of each lane's current span, for the vector fast path: while a lane is
    // `regular` (regF = 1) its next sample is t = tg + (n + jit) dt inside [a, b).
    HWY_ALIGN float tgA[kMaxLanes], jitA[kMaxLanes], nA[kMaxLanes], aA[kMaxLanes], bA[kMaxLanes];
    HWY_ALIGN float regF[kMaxLanes];
    HWY_ALIGN std::int32_t samples[kMaxLanes];
    int rayOf[kMaxLanes];
    SampleCursor cursor[kMaxLanes];
    int nextRay = 0;

    auto assign = [&](std::size_t l) {
        if (nextRay >= n) {
            rayOf[l] = -1;
            regF[l] = 0.f;
            ox[l] = oy[l] = oz[l] = dxs[l] = dys[l] = dzs[l] = 0.f;
            ts[l] = dss[l] = 0.f;
            cr[l] = cg[l] = cb[l] = ca[l] = 0.f;
            samples[l] = 0;
            return;
        }
        const MarchRay &r = rays[nextRay];
        rayOf[l] = nextRay++;
        regF[l] = 0.f;
        ox[l] = r.o.x;
        oy[l] = r.o.y;
        oz[l] = r.o.z;
        dxs[l] = r.d.x;
        dys[l] = r.d.y;
        dzs[l] = r.d.z;
        cr[l] = r.c.r;
        cg[l] = r.c.g;
        cb[l] = r.c.b;
        ca[l] = r.a;
        samples[l] = 0;
        cursor[l] = SampleCursor{};
    };
    for (std::size_t l = 0; l < lanes; ++l) {
        tgA[l] = jitA[l] = nA[l] = aA[l] = bA[l] = 0.f;
        assign(l);
    }

    // Constants of the sampling and the shading
    const VF lo = hn::Set(df, tf.lo);
    const VF zero = hn::Zero(df), oneF = hn::Set(df, 1.f);
    const VF invE = hn::Set(df, vol.invExaggeration);
    const VF dtV = hn::Set(df, p.dt), halfDtV = hn::Set(df, 0.5f * p.dt);
    const VF earlyExitV = hn::Set(df, p.earlyExit);
    const VF hx = hn::Set(df, p.gradH[0]), hy = hn::Set(df, p.gradH[1]),
             hz = hn::Set(df, p.gradH[2]);

    for (;;) {
        // Next sample of every lane. Fast path (vector): the next grid point of a regular lane
        // inside its current span, the same arithmetic as SampleCursor::next.
        const VF nv = hn::Load(df, nA), bv = hn::Load(df, bA), spanA = hn::Load(df, aA);
        const VF tFast = hn::Add(hn::Load(df, tgA), hn::Mul(hn::Add(nv, hn::Load(df, jitA)), dtV));
        const MF fast =
            hn::And(hn::And(hn::Load(df, regF) > zero, tFast < bv), hn::Load(df, ca) < earlyExitV);
        const VF lower =
            hn::IfThenElse(hn::Sub(tFast, dtV) < spanA, spanA, hn::Sub(tFast, halfDtV));
        const VF upper = hn::IfThenElse(hn::Add(tFast, dtV) >= bv, bv, hn::Add(tFast, halfDtV));
        hn::Store(hn::IfThenElse(fast, tFast, hn::Load(df, ts)), df, ts);
        hn::Store(hn::IfThenElse(fast, hn::Sub(upper, lower), hn::Load(df, dss)), df, dss);
        hn::Store(hn::Add(nv, hn::IfThenElseZero(fast, oneF)), df, nA);
        const auto fastI = hn::RebindMask(di, fast);
        hn::Store(hn::Add(hn::Load(di, samples), hn::IfThenElseZero(fastI, hn::Set(di, 1))), di,
                  samples);
        bool any = !hn::AllFalse(df, fast);
        if (!hn::AllTrue(df, fast)) {
            // Slow path (scalar): span changes, spans too short for a grid point, early exit;
            // a finished ray writes its result and the lane takes the next ray. Only the
            // lanes off the fast path are visited (a bit mask of them).
            HWY_ALIGN std::uint8_t fastBits[(kMaxLanes + 7) / 8 + 8] = {};
            hn::StoreMaskBits(df, fast, fastBits);
            std::uint64_t slow = 0;
            for (std::size_t byte = 0; byte < (lanes + 7) / 8; ++byte)
                slow |= std::uint64_t(fastBits[byte]) << (8 * byte);
            slow = ~slow & (lanes >= 64 ? ~0ull : ((1ull << lanes) - 1));
            for (; slow != 0; slow &= slow - 1) {
                const std::size_t l = std::size_t(hwy::Num0BitsBelowLS1Bit_Nonzero64(slow));
                if (regF[l] != 0.f) cursor[l].n = int(nA[l]);
                while (rayOf[l] >= 0) {
                    const MarchRay &ray = rays[rayOf[l]];
                    float t, ds;
                    if (ca[l] < p.earlyExit && cursor[l].next(ray, p.dt, t, ds)) {
                        ts[l] = t;
                        dss[l] = ds;
                        ++samples[l];
                        any = true;
                        if (!cursor[l].fresh) {  // a grid point: the fast path continues
                            regF[l] = 1.f;
                            nA[l] = float(cursor[l].n);
                            aA[l] = ray.spans[cursor[l].span].t0;
                            bA[l] = ray.spans[cursor[l].span].t1;
                            tgA[l] = ray.tGrid;
                            jitA[l] = ray.jitter;
                        } else {
                            regF[l] = 0.f;
                        }
                        break;
                    }
                    MarchResult &res = out[rayOf[l]];
                    res.c = glm::vec3(cr[l], cg[l], cb[l]);
                    res.a = ca[l];
                    res.samples = std::uint32_t(samples[l]);
                    assign(l);
                }
                if (rayOf[l] < 0) dss[l] = 0.f;
            }
        }
        if (!any) break;

        // Sample at o + t d, then classify (post-classification)
        const VF t = hn::Load(df, ts), ds = hn::Load(df, dss);
        const VF dX = hn::Load(df, dxs), dY = hn::Load(df, dys), dZ = hn::Load(df, dzs);
        const VF x = hn::Add(hn::Load(df, ox), hn::Mul(t, dX));
        const VF y = hn::Add(hn::Load(df, oy), hn::Mul(t, dY));
        const VF z = hn::Add(hn::Load(df, oz), hn::Mul(t, dZ));
        const VF v = SampleVolume(vol, x, y, z);
        const MF active = hn::And(ds > zero, hn::Not(hn::IsNaN(v)));
        if (hn::AllFalse(df, active)) continue;

        // Inactive lanes classify lo (any valid value) and are not composited
        const VF depthM = hn::Max(hn::Mul(hn::Neg(z), invE), zero);
        VF sr, sg, sb, alpha;
        HWY_NAMESPACE::classifyWith<SimdMath>(tf, hn::IfThenElse(active, v, lo), depthM, sr, sg, sb,
                                              alpha);

        if (p.shading) {
            // Gradient by central differences; headlight: L = H = -d
            const VF gx = CentralDifference(SampleVolume(vol, hn::Sub(x, hx), y, z), v,
                                            SampleVolume(vol, hn::Add(x, hx), y, z), p.gradH[0]);
            const VF gy = CentralDifference(SampleVolume(vol, x, hn::Sub(y, hy), z), v,
                                            SampleVolume(vol, x, hn::Add(y, hy), z), p.gradH[1]);
            const VF gz = CentralDifference(SampleVolume(vol, x, y, hn::Sub(z, hz)), v,
                                            SampleVolume(vol, x, y, hn::Add(z, hz)), p.gradH[2]);
            const VF len2 = hn::Add(hn::Add(hn::Mul(gx, gx), hn::Mul(gy, gy)), hn::Mul(gz, gz));
            const MF lit = len2 > zero;
            const VF inv = hn::Div(oneF, hn::Sqrt(hn::IfThenElse(lit, len2, oneF)));
            const VF dot = hn::Add(hn::Add(hn::Mul(gx, dX), hn::Mul(gy, dY)), hn::Mul(gz, dZ));
            const VF ndl = hn::Abs(hn::Mul(dot, inv));
            VF spec = hn::Mul(ndl, ndl);
            spec = hn::Mul(spec, spec);
            spec = hn::Mul(spec, spec);
            spec = hn::Mul(spec, spec);
            const VF diffuse =
                hn::Add(hn::Set(df, kShadeAmbient), hn::Mul(hn::Set(df, kShadeDiffuse), ndl));
            const VF hl = hn::Mul(hn::Set(df, kShadeSpecular), spec);
            sr = hn::IfThenElse(lit, hn::Add(hn::Mul(sr, diffuse), hl), sr);
            sg = hn::IfThenElse(lit, hn::Add(hn::Mul(sg, diffuse), hl), sg);
            sb = hn::IfThenElse(lit, hn::Add(hn::Mul(sb, diffuse), hl), sb);
        }

        // Opacity correction for the sample's length, then composite front to back
        const VF as = HWY_NAMESPACE::stepOpacityWith<SimdMath>(alpha, ds, tf.invRefLength);
        const VF a = hn::Load(df, ca);
        const VF wgt = hn::IfThenElseZero(active, hn::Mul(hn::Sub(oneF, a), as));
        hn::Store(hn::Add(hn::Load(df, cr), hn::Mul(wgt, sr)), df, cr);
        hn::Store(hn::Add(hn::Load(df, cg), hn::Mul(wgt, sg)), df, cg);
        hn::Store(hn::Add(hn::Load(df, cb), hn::Mul(wgt, sb)), df, cb);
        hn::Store(hn::Add(a, wgt), df, ca);
    }
}

/// classifyWith over arrays, Lanes() at a time (the tail padded with lo).
void ClassifyImpl(const TfView &tf, const float *x, const float *depthM, int n, float *r, float *g,
                  float *b, float *alpha) {
    const DF df;
    const std::size_t lanes = hn::Lanes(df);
    HWY_ALIGN float xs[kMaxLanes], ds[kMaxLanes], rs[kMaxLanes], gs[kMaxLanes], bs[kMaxLanes],
        as[kMaxLanes];
    for (int base = 0; base < n; base += int(lanes)) {
        const int m = std::min(int(lanes), n - base);
        for (std::size_t l = 0; l < lanes; ++l) {
            xs[l] = int(l) < m ? x[base + l] : tf.lo;
            ds[l] = int(l) < m ? depthM[base + l] : 0.f;
        }
        VF vr, vg, vb, va;
        HWY_NAMESPACE::classifyWith<SimdMath>(tf, hn::Load(df, xs), hn::Load(df, ds), vr, vg, vb,
                                              va);
        hn::Store(vr, df, rs);
        hn::Store(vg, df, gs);
        hn::Store(vb, df, bs);
        hn::Store(va, df, as);
        for (int l = 0; l < m; ++l) {
            r[base + l] = rs[l];
            g[base + l] = gs[l];
            b[base + l] = bs[l];
            alpha[base + l] = as[l];
        }
    }
}

/// stepOpacityWith over arrays.
void StepOpacityImpl(const float *alpha, const float *ds, float invRefLength, int n, float *out) {
    const DF df;
    const std::size_t lanes = hn::Lanes(df);
    HWY_ALIGN float as[kMaxLanes], dss[kMaxLanes], os[kMaxLanes];
    for (int base = 0; base < n; base += int(lanes)) {
        const int m = std::min(int(lanes), n - base);
        for (std::size_t l = 0; l < lanes; ++l) {
            as[l] = int(l) < m ? alpha[base + l] : 0.f;
            dss[l] = int(l) < m ? ds[base + l] : 0.f;
        }
        hn::Store(HWY_NAMESPACE::stepOpacityWith<SimdMath>(hn::Load(df, as), hn::Load(df, dss),
                                                           invRefLength),
                  df, os);
        for (int l = 0; l < m; ++l) out[base + l] = os[l];
    }
}

std::int64_t TargetBits() { return HWY_TARGET; }

}  // namespace HWY_NAMESPACE
}  // namespace detail
}  // namespace lakecast
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace lakecast {
namespace detail {

HWY_EXPORT(MarchSimdImpl);
HWY_EXPORT(TargetBits);
HWY_EXPORT(ClassifyImpl);
HWY_EXPORT(StepOpacityImpl);

void classifySimd(const TfView &tf, const float *x, const float *depthM, int n, float *r, float *g,
                  float *b, float *alpha) {
    HWY_DYNAMIC_DISPATCH(ClassifyImpl)(tf, x, depthM, n, r, g, b, alpha);
}

void stepOpacitySimd(const float *alpha, const float *ds, float invRefLength, int n, float *out) {
    HWY_DYNAMIC_DISPATCH(StepOpacityImpl)(alpha, ds, invRefLength, n, out);
}

void marchSimd(const VolumeView &vol, const TfView &tf, const MarchParams &p, const MarchRay *rays,
               int n, MarchResult *out) {
    HWY_DYNAMIC_DISPATCH(MarchSimdImpl)(vol, tf, p, rays, n, out);
}

std::vector<std::int64_t> supportedSimdTargets() { return hwy::SupportedAndGeneratedTargets(); }

std::string simdTargetName(std::int64_t target) { return hwy::TargetName(target); }

ScopedSimdTarget::ScopedSimdTarget(std::int64_t target) { hwy::SetSupportedTargetsForTest(target); }
ScopedSimdTarget::~ScopedSimdTarget() { hwy::SetSupportedTargetsForTest(0); }

}  // namespace detail

std::string simdTargetName() { return hwy::TargetName(HWY_DYNAMIC_DISPATCH(detail::TargetBits)()); }

std::vector<std::string> compiledSimdTargets() {
    std::vector<std::string> names;
    for (std::int64_t targets = HWY_TARGETS; targets != 0; targets &= targets - 1)
        names.push_back(hwy::TargetName(targets & ~(targets - 1)));
    return names;
}

}  // namespace lakecast
#endif  // HWY_ONCE
