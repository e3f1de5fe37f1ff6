// marcher_simd.cpp -- the Highway marcher: Lanes() rays marched together as SoA, with runtime
// dispatch over every target Highway compiles (foreach_target). The spans of the batch are
// first flattened into tasks (their first grid sample found once, as SampleCursor finds it);
// the lane state (position, direction, span, colour) stays in vector registers; when a lane's
// span is done it takes its ray's next span, or writes its ray's result (spans exhausted or
// alpha >= earlyExit) and takes the next ray, by masked broadcasts into the lane.
// The vector part samples the render grid (four x-adjacent pair gathers, plain trilinear),
// classifies through the TF lookup table (one packed-colour gather, one lambda gather or pair, one
// exp) and composites exactly as marchScalar does; only exp differs (ExpNonPositive, within
// 1.5e-7 of std::exp; the marchers agree within kSimdTolerance, tested per target).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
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
#if HWY_ARCH_X86
#include <immintrin.h>
#endif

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

/// base[idx] and base[idx + 1] of every lane. The sampler's x-neighbours are adjacent in
/// memory (i1 = i0 + 1 always), so on vector targets one 64-bit gather fetches both: half
/// the gathered elements of two 32-bit gathers; the pairs are split by even / odd lanes.
HWY_INLINE void GatherPair(const float *base, VI idx, VF &first, VF &second) {
    const DF df;
#if HWY_TARGET == HWY_SCALAR
    first = hn::GatherIndex(df, base, idx);
    second = hn::GatherIndex(df, base, hn::Add(idx, hn::Set(DI(), 1)));
#elif HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL || HWY_TARGET == HWY_AVX2
    // vpgatherdq with scale 4: the 32-bit float indices address the 64-bit pairs directly
    // (Highway 1.0.3 has no gather of 64-bit lanes by 32-bit indices), which saves the
    // promotion to 64 bits and the shift of every half
    const auto *b64 = reinterpret_cast<const long long *>(base);
#if HWY_TARGET == HWY_AVX2
    const __m128i iLo = _mm256_castsi256_si128(idx.raw);
    const __m128i iHi = _mm256_extracti128_si256(idx.raw, 1);
    const VF lo{_mm256_castsi256_ps(_mm256_i32gather_epi64(b64, iLo, 4))};
    const VF hi{_mm256_castsi256_ps(_mm256_i32gather_epi64(b64, iHi, 4))};
#else
    // (the zero-masked / merge-masked forms: the plain ones start from GCC 12's
    // _mm512_undefined_*, which -Wmaybe-uninitialized reports)
    const __m256i iLo = _mm512_maskz_extracti64x4_epi64(0xF, idx.raw, 0);
    const __m256i iHi = _mm512_maskz_extracti64x4_epi64(0xF, idx.raw, 1);
    const __m512i zero = _mm512_setzero_si512();
    const VF lo{_mm512_castsi512_ps(_mm512_mask_i32gather_epi64(zero, 0xFF, iLo, b64, 4))};
    const VF hi{_mm512_castsi512_ps(_mm512_mask_i32gather_epi64(zero, 0xFF, iHi, b64, 4))};
#endif
    first = hn::ConcatEven(df, hi, lo);
    second = hn::ConcatOdd(df, hi, lo);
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

/// sampleRender, vectorised: NaN where transparent (outside the box or a blank corner).
HWY_INLINE VF SampleRender(const VolumeView &v, VF x, VF y, VF z) {
    const DF df;
    const DI di;
    const VF zero = hn::Zero(df);
    MF ok = hn::And(hn::And(x >= hn::Set(df, v.boxLo[0]), x <= hn::Set(df, v.boxHi[0])),
                    hn::And(y >= hn::Set(df, v.boxLo[1]), y <= hn::Set(df, v.boxHi[1])));
    ok = hn::And(ok, hn::And(z >= hn::Set(df, v.boxLo[2]), z <= hn::Set(df, v.boxHi[2])));
    if (hn::AllFalse(df, ok)) return hn::Set(df, nanValue());
    const VF fi =
        hn::Min(hn::Max(hn::Mul(hn::Sub(x, hn::Set(df, v.x0)), hn::Set(df, v.invDx)), zero),
                hn::Set(df, float(v.nx - 1)));
    const VF fj =
        hn::Min(hn::Max(hn::Mul(hn::Sub(y, hn::Set(df, v.y0)), hn::Set(df, v.invDy)), zero),
                hn::Set(df, float(v.ny - 1)));
    const VF fk = hn::Min(hn::Max(hn::Mul(hn::Neg(z), hn::Set(df, v.invDz)), zero),
                          hn::Set(df, float(v.nz - 1)));
    const VI i0 = hn::Min(hn::ConvertTo(di, fi), hn::Set(di, v.rnx - 2));
    const VI j0 = hn::Min(hn::ConvertTo(di, fj), hn::Set(di, v.rny - 2));
    const VI k0 = hn::Min(hn::ConvertTo(di, fk), hn::Set(di, v.nz - 2));
    const VF ti = hn::Sub(fi, hn::ConvertTo(df, i0));
    const VF tj = hn::Sub(fj, hn::ConvertTo(df, j0));
    const VF tk = hn::Sub(fk, hn::ConvertTo(df, k0));
    const int sj = v.rnx, sk = v.rnx * v.rny;
    const VI base =
        hn::Add(hn::Add(hn::Mul(k0, hn::Set(di, sk)), hn::Mul(j0, hn::Set(di, sj))), i0);
    VF a0, a1, b0, b1, c0, c1, d0, d1;
    GatherPair(v.render, base, a0, a1);
    GatherPair(v.render, hn::Add(base, hn::Set(di, sj)), b0, b1);
    GatherPair(v.render, hn::Add(base, hn::Set(di, sk)), c0, c1);
    GatherPair(v.render, hn::Add(base, hn::Set(di, sk + sj)), d0, d1);
    const VF c00 = hn::Add(a0, hn::Mul(ti, hn::Sub(a1, a0)));
    const VF c01 = hn::Add(b0, hn::Mul(ti, hn::Sub(b1, b0)));
    const VF c10 = hn::Add(c0, hn::Mul(ti, hn::Sub(c1, c0)));
    const VF c11 = hn::Add(d0, hn::Mul(ti, hn::Sub(d1, d0)));
    const VF e0 = hn::Add(c00, hn::Mul(tj, hn::Sub(c01, c00)));
    const VF e1 = hn::Add(c10, hn::Mul(tj, hn::Sub(c11, c10)));
    const VF value = hn::Add(e0, hn::Mul(tk, hn::Sub(e1, e0)));
    return hn::IfThenElse(ok, value, hn::Set(df, nanValue()));
}

/// e^x for x <= 0: x log2(e) = n + f with n an integer and |f| <= 1/2, 2^f by its Taylor
/// polynomial of degree 6, 2^n into the exponent bits; below x = -87 the value at -87 (about
/// 1.6e-38). Against std::exp (checked over 10^-9 <= -x <= 87 in steps of 10^-6 in log10):
/// at most 1.5e-7 absolute, 6.5e-7 relative for x > -10, 3.9e-6 relative near -85 (the
/// rounding of x log2(e)). About half the instructions of hn::Exp, which also handles x > 0.
HWY_INLINE VF ExpNonPositive(VF x) {
    const DF df;
    const DI di;
    const VF t = hn::Mul(hn::Max(x, hn::Set(df, -87.f)), hn::Set(df, 1.44269504088896341f));
    const VF n = hn::Round(t);
    const VF f = hn::Mul(hn::Sub(t, n), hn::Set(df, 0.693147180559945309f));
    VF p = hn::Set(df, 1.f / 720.f);
    p = hn::MulAdd(p, f, hn::Set(df, 1.f / 120.f));
    p = hn::MulAdd(p, f, hn::Set(df, 1.f / 24.f));
    p = hn::MulAdd(p, f, hn::Set(df, 1.f / 6.f));
    p = hn::MulAdd(p, f, hn::Set(df, 0.5f));
    p = hn::MulAdd(p, f, hn::Set(df, 1.f));
    p = hn::MulAdd(p, f, hn::Set(df, 1.f));
    const VI scale = hn::ShiftLeft<23>(hn::Add(hn::ConvertTo(di, n), hn::Set(di, 127)));
    return hn::Mul(p, hn::BitCast(df, scale));
}

/// classifyLut, vectorised: colour and lambda of every lane (x not NaN, depthM >= 0).
HWY_INLINE void ClassifyLut(const TfView &tf, VF x, VF depthM, VF &r, VF &g, VF &b, VF &lambda) {
    const DF df;
    const DI di;
    const VF v =
        tf.invRange > 0.f
            ? hn::Min(hn::Max(hn::Mul(hn::Sub(x, hn::Set(df, tf.lo)), hn::Set(df, tf.invRange)),
                              hn::Zero(df)),
                      hn::Set(df, 1.f))
            : hn::Set(df, 0.5f);
    const VI e = hn::Min(hn::ConvertTo(di, hn::Mul(v, hn::Set(df, float(tf.lutSize)))),
                         hn::Set(di, tf.lutSize - 1));
    {
        // The packed colour word of every lane (one 64-bit gather), unpacked as
        // unpackLutColour does
        const hn::RebindToUnsigned<DF> du;
        VF loF, hiF;
        GatherPair(reinterpret_cast<const float *>(tf.lutRgb), hn::ShiftLeft<1>(e), loF, hiF);
        const auto lo = hn::BitCast(du, loF), hi = hn::BitCast(du, hiF);
        const auto mask = hn::Set(du, kLutColourMask);
        const auto qr = hn::And(lo, mask);
        const auto qg =
            hn::Or(hn::ShiftRight<kLutColourBits>(lo),
                   hn::ShiftLeft<32 - kLutColourBits>(hn::And(hi, hn::Set(du, 0x3ffu))));
        const auto qb = hn::ShiftRight<2 * kLutColourBits - 32>(hi);
        const VF scale = hn::Set(df, kLutColourScale);
        r = hn::Mul(hn::ConvertTo(df, hn::BitCast(di, qr)), scale);
        g = hn::Mul(hn::ConvertTo(df, hn::BitCast(di, qg)), scale);
        b = hn::Mul(hn::ConvertTo(df, hn::BitCast(di, qb)), scale);
    }
    if (tf.lutRows == 1) {
        lambda = hn::GatherIndex(df, tf.lutL, e);
        return;
    }
    const VF u =
        hn::Min(hn::Mul(depthM, hn::Set(df, tf.lutRowScale)), hn::Set(df, float(tf.lutRows - 1)));
    const VI r0 = hn::Min(hn::ConvertTo(di, u), hn::Set(di, tf.lutRows - 2));
    const VF t = hn::Sub(u, hn::ConvertTo(df, r0));
    VF l0, l1;
    GatherPair(tf.lutL, hn::Add(hn::Mul(e, hn::Set(di, tf.lutRows)), r0), l0, l1);
    lambda = hn::Add(l0, hn::Mul(t, hn::Sub(l1, l0)));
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

/// Flattens the spans of the batch into tk (MarchTasks, render/marcher.h).
void PrepareTasks(const MarchParams &p, const MarchRay *rays, int n, MarchTasks &tk) {
    std::size_t most = 0;
    for (int r = 0; r < n; ++r) most += std::size_t(std::max(rays[r].spanCount, 0));
    if (tk.ray.size() < most) {
        tk.f.resize(most * MarchTasks::kFields);
        tk.ray.resize(most);
        tk.last.resize(most);
    }
    tk.firstOfRay.clear();
    tk.rayF.clear();
    tk.empty.clear();
    std::size_t count = 0;
    for (int r = 0; r < n; ++r) {
        const MarchRay &ray = rays[r];
        const std::size_t before = count;
        if (ray.a < p.earlyExit) {
            for (int s = 0; s < ray.spanCount; ++s) {
                const float a = ray.spans[s].t0, b = ray.spans[s].t1;
                int n0 = int(std::ceil((a - ray.tGrid) / p.dt - ray.jitter));
                n0 += int(ray.tGrid + (float(n0) + ray.jitter) * p.dt < a);
                const float tFirst = ray.tGrid + (float(n0) + ray.jitter) * p.dt;
                const bool single = !(tFirst < b);
                // Written without branches on the span (their outcome is data dependent): a
                // span with no sample is written and then overwritten by the next one
                float *f = tk.f.data() + count * MarchTasks::kFields;
                f[MarchTasks::kA] = a, f[MarchTasks::kB] = b, f[MarchTasks::kN0] = float(n0);
                f[MarchTasks::kSingle] = single ? 1.f : 0.f;
                tk.ray[count] = r;
                tk.last[count] = 0;
                count += std::size_t(!single || b > a);
            }
        }
        if (count == before) {  // nothing to march: the result is what is in front
            tk.empty.push_back(r);
            continue;
        }
        tk.last[count - 1] = 1;
        tk.firstOfRay.push_back(int(before));
        const float fields[MarchTasks::kRayFields] = {ray.o.x, ray.o.y, ray.o.z, ray.d.x,
                                                      ray.d.y, ray.d.z, ray.tGrid, ray.jitter,
                                                      ray.c.r, ray.c.g, ray.c.b, ray.a};
        tk.rayF.insert(tk.rayF.end(), fields, fields + MarchTasks::kRayFields);
    }
}

#ifndef LC_REFILL_DIV
#define LC_REFILL_DIV 8
#endif
constexpr std::size_t kRefillDiv = LC_REFILL_DIV;

/// What a refill reads of every lane (its task, colour and sample count), stored once per refill.
struct LaneState {
    HWY_ALIGN float cr[kMaxLanes], cg[kMaxLanes], cb[kMaxLanes], ca[kMaxLanes];
    HWY_ALIGN std::int32_t samples[kMaxLanes], task[kMaxLanes];
};

void MarchSimdImpl(const VolumeView &vol, const TfView &tf, const MarchParams &p,
                   const MarchRay *rays, int n, MarchResult *out, MarchTasks *keep) {
    const DF df;
    const DI di;
    const std::size_t lanes = hn::Lanes(df);
    const std::size_t refillAt = std::max<std::size_t>(1, lanes / kRefillDiv);
    thread_local MarchTasks scratch;
    MarchTasks &tasks = keep ? *keep : scratch;
    // Kept tasks serve while what they were built from is the same (the caller keeps the rays)
    if (!(keep && tasks.valid && tasks.rays == n && tasks.dt == p.dt &&
          tasks.earlyExit == p.earlyExit && tasks.target == std::int64_t(HWY_TARGET))) {
        PrepareTasks(p, rays, n, tasks);
        tasks.valid = keep != nullptr;
        tasks.rays = n;
        tasks.dt = p.dt;
        tasks.earlyExit = p.earlyExit;
        tasks.target = std::int64_t(HWY_TARGET);
    }
    for (const int r : tasks.empty) {  // nothing to march: the result is what is in front
        out[r].c = rays[r].c;
        out[r].a = rays[r].a;
        out[r].samples = 0;
    }
    const float *tf_ = tasks.f.data();
    const float *rayF_ = tasks.rayF.data();
    const int rayCount = int(tasks.firstOfRay.size());
    int nextRay = 0;

    // Lane state, in registers between refills
    HWY_ALIGN LaneState st;
    const VF zero = hn::Zero(df), oneF = hn::Set(df, 1.f);
    VF ox = zero, oy = zero, oz = zero, dX = zero, dY = zero, dZ = zero;
    VF tg = zero, jit = zero, spanA = zero, spanB = zero, nv = zero, singleF = zero;
    VF cr = zero, cg = zero, cb = zero, ca = zero;
    VI samples = hn::Zero(di), task = hn::Set(di, -1);

    // Constants of the sampling and the shading
    const VF lo = hn::Set(df, tf.lo);
    const VF invE = hn::Set(df, vol.invExaggeration);
    const VF dtV = hn::Set(df, p.dt), halfDtV = hn::Set(df, 0.5f * p.dt);
    const VF earlyExitV = hn::Set(df, p.earlyExit);
    const VF negInf = hn::Set(df, -std::numeric_limits<float>::infinity());
    const VF hx = hn::Set(df, p.gradH[0]), hy = hn::Set(df, p.gradH[1]),
             hz = hn::Set(df, p.gradH[2]);

    for (;;) {
        // Next sample of every lane: the next grid point of its span, or the single sample of
        // a short span (the same arithmetic as SampleCursor::next)
        VF tFast = hn::Add(tg, hn::Mul(hn::Add(nv, jit), dtV));
        MF live = hn::RebindMask(df, task > hn::Set(di, -1));
        MF go = hn::And(hn::And(live, ca < earlyExitV), hn::Or(singleF > zero, tFast < spanB));
        // Refill once `refillAt` lanes are idle (or none marches), so the state is spilled
        // less often; idle lanes only skip compositing (their ds is 0). The threshold was
        // measured neutral against refilling at every idle lane (bench/README.md, round 3).
        if (!hn::AllTrue(df, go) &&
            (hn::CountTrue(df, go) + refillAt <= lanes || hn::AllFalse(df, go))) {
            // Refill: a lane whose span is done takes its ray's next span, or, when the ray is
            // done (last span or early exit), writes the result and takes the next ray. Only the
            // refilled lanes change, each by masked broadcasts of its task's fields (a new span
            // of the same ray: its four span fields; a new ray: all of them), so the state
            // stays in registers; what the results need is stored once.
            const MF need = hn::AndNot(go, live);
            if (!hn::AllFalse(df, need) || nextRay < rayCount) {
                hn::Store(task, di, st.task);
                hn::Store(cr, df, st.cr), hn::Store(cg, df, st.cg), hn::Store(cb, df, st.cb);
                hn::Store(ca, df, st.ca);
                hn::Store(samples, di, st.samples);
                HWY_ALIGN std::uint8_t goBits[(kMaxLanes + 7) / 8 + 8] = {};
                hn::StoreMaskBits(df, go, goBits);
                std::uint64_t todo = 0;
                for (std::size_t byte = 0; byte < (lanes + 7) / 8; ++byte)
                    todo |= std::uint64_t(goBits[byte]) << (8 * byte);
                todo = ~todo & (lanes >= 64 ? ~0ull : ((1ull << lanes) - 1));
                const VI iota = hn::Iota(di, 0);
                for (; todo != 0; todo &= todo - 1) {
                    const int l = int(hwy::Num0BitsBelowLS1Bit_Nonzero64(todo));
                    int k = st.task[l];
                    const float *newRay = nullptr;  // its kRayFields
                    if (k >= 0 && (tasks.last[k] || !(st.ca[l] < p.earlyExit))) {
                        MarchResult &res = out[tasks.ray[k]];
                        res.c = glm::vec3(st.cr[l], st.cg[l], st.cb[l]);
                        res.a = st.ca[l];
                        res.samples = std::uint32_t(st.samples[l]);
                        k = -1;
                    } else if (k >= 0) {
                        ++k;  // the ray's next span; the composited colour carries on
                    }
                    const MF lane = hn::RebindMask(df, hn::Eq(iota, hn::Set(di, l)));
                    if (k < 0 && nextRay < rayCount) {
                        k = tasks.firstOfRay[nextRay];
                        newRay = rayF_ + std::size_t(nextRay++) * MarchTasks::kRayFields;
                        cr = hn::IfThenElse(lane, hn::Set(df, newRay[MarchTasks::kCr]), cr);
                        cg = hn::IfThenElse(lane, hn::Set(df, newRay[MarchTasks::kCg]), cg);
                        cb = hn::IfThenElse(lane, hn::Set(df, newRay[MarchTasks::kCb]), cb);
                        ca = hn::IfThenElse(lane, hn::Set(df, newRay[MarchTasks::kCa]), ca);
                        samples = hn::IfThenElse(hn::RebindMask(di, lane), hn::Zero(di), samples);
                    }
                    task = hn::IfThenElse(hn::RebindMask(di, lane), hn::Set(di, k), task);
                    if (k < 0) continue;
                    const float *f = tf_ + std::size_t(k) * MarchTasks::kFields;
                    const auto put = [&](VF &vec, float x) {
                        vec = hn::IfThenElse(lane, hn::Set(df, x), vec);
                    };
                    if (newRay) {
                        put(ox, newRay[MarchTasks::kOx]), put(oy, newRay[MarchTasks::kOy]);
                        put(oz, newRay[MarchTasks::kOz]), put(dX, newRay[MarchTasks::kDx]);
                        put(dY, newRay[MarchTasks::kDy]), put(dZ, newRay[MarchTasks::kDz]);
                        put(tg, newRay[MarchTasks::kTGrid]), put(jit, newRay[MarchTasks::kJitter]);
                    }
                    put(spanA, f[MarchTasks::kA]), put(spanB, f[MarchTasks::kB]);
                    put(nv, f[MarchTasks::kN0]), put(singleF, f[MarchTasks::kSingle]);
                }
                tFast = hn::Add(tg, hn::Mul(hn::Add(nv, jit), dtV));
                live = hn::RebindMask(df, task > hn::Set(di, -1));
                go = hn::And(live, hn::Or(singleF > zero, tFast < spanB));
            }
            if (hn::AllFalse(df, live)) break;
        }

        // (t, ds) of the lanes that march: a grid point's stretch is cut at the span ends; a
        // single sample stands for the whole span
        const MF single = singleF > zero;
        const VF lower =
            hn::IfThenElse(hn::Sub(tFast, dtV) < spanA, spanA, hn::Sub(tFast, halfDtV));
        const VF upper =
            hn::IfThenElse(hn::Add(tFast, dtV) >= spanB, spanB, hn::Add(tFast, halfDtV));
        const VF t =
            hn::IfThenElse(single, hn::Mul(hn::Set(df, 0.5f), hn::Add(spanA, spanB)), tFast);
        const VF ds = hn::IfThenElseZero(
            go, hn::IfThenElse(single, hn::Sub(spanB, spanA), hn::Sub(upper, lower)));
        nv = hn::Add(nv, hn::IfThenElseZero(go, oneF));
        samples = hn::Add(samples, hn::IfThenElseZero(hn::RebindMask(di, go), hn::Set(di, 1)));
        spanB = hn::IfThenElse(single, negInf, spanB);  // a single span is done after its sample
        singleF = zero;

        // Sample at o + t d, then classify (post-classification)
        const VF x = hn::Add(ox, hn::Mul(t, dX));
        const VF y = hn::Add(oy, hn::Mul(t, dY));
        const VF z = hn::Add(oz, hn::Mul(t, dZ));
        const VF v = SampleRender(vol, x, y, z);
        const MF active = hn::And(ds > zero, hn::Not(hn::IsNaN(v)));
        if (hn::AllFalse(df, active)) continue;

        // Inactive lanes classify lo (any valid value) and are not composited
        const VF depthM = hn::Max(hn::Mul(hn::Neg(z), invE), zero);
        VF sr, sg, sb, lambda;
        ClassifyLut(tf, hn::IfThenElse(active, v, lo), depthM, sr, sg, sb, lambda);

        if (p.shading) {
            // Gradient by central differences; headlight: L = H = -d
            const VF gx = CentralDifference(SampleRender(vol, hn::Sub(x, hx), y, z), v,
                                            SampleRender(vol, hn::Add(x, hx), y, z), p.gradH[0]);
            const VF gy = CentralDifference(SampleRender(vol, x, hn::Sub(y, hy), z), v,
                                            SampleRender(vol, x, hn::Add(y, hy), z), p.gradH[1]);
            const VF gz = CentralDifference(SampleRender(vol, x, y, hn::Sub(z, hz)), v,
                                            SampleRender(vol, x, y, hn::Add(z, hz)), p.gradH[2]);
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
        const VF as = hn::Sub(oneF, ExpNonPositive(hn::Mul(ds, lambda)));
        const VF wgt = hn::IfThenElseZero(active, hn::Mul(hn::Sub(oneF, ca), as));
        cr = hn::Add(cr, hn::Mul(wgt, sr));
        cg = hn::Add(cg, hn::Mul(wgt, sg));
        cb = hn::Add(cb, hn::Mul(wgt, sb));
        ca = hn::Add(ca, wgt);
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
               int n, MarchResult *out, MarchTasks *keep) {
    if (p.reference) return marchScalar(vol, tf, p, rays, n, out);
    HWY_DYNAMIC_DISPATCH(MarchSimdImpl)(vol, tf, p, rays, n, out, keep);
}

std::size_t MarchTasks::memoryBytes() const {
    return f.capacity() * sizeof(float) + ray.capacity() * sizeof(int) + last.capacity() +
           (firstOfRay.capacity() + empty.capacity()) * sizeof(int) +
           rayF.capacity() * sizeof(float);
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
