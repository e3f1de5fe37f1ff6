// marcher_simd.cpp -- the Highway marcher: Lanes() rays marched together as SoA, with runtime
// dispatch over every target Highway compiles (foreach_target). The spans of the batch are
// first flattened into tasks (their first grid sample found once, as SampleCursor finds it);
// the lane state (position, direction, span, colour) stays in vector registers while the lanes
// step, and only when a lane's span is done is it spilled: the lane takes its ray's next span,
// or writes its ray's result (spans exhausted or alpha >= earlyExit) and takes the next ray.
// The vector part samples, classifies and composites exactly as marchScalar does; only the
// rounding of exp/log and of fused multiply-adds differs (bounded by kSimdTolerance, tested
// per target).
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
#ifdef LC_EXP_FAKE
    if (v.nx > 0) return hn::Add(hn::Mul(x, hn::Set(df, 1e-4f)), hn::Set(df, 20.f));
#endif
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

/// The spans of a batch flattened into "tasks" (one per span that yields a sample), in SoA so
/// that lanes refill from them with plain loads. A task's first sample index n0 is found once,
/// as SampleCursor does it; a span too short for a grid point is a `single` task (one sample
/// at its middle, of length b - a); a span that yields no sample is dropped.
struct MarchTasks {
    std::vector<float> f;            // kFields floats per task
    std::vector<int> ray;            // ray of each task
    std::vector<std::uint8_t> last;  // the last task of its ray
    std::vector<int> firstOfRay;     // first task of each ray that has one, in ray order
    enum { kOx, kOy, kOz, kDx, kDy, kDz, kTg, kJit, kA, kB, kN0, kSingle, kFields };
};

void PrepareTasks(const MarchParams &p, const MarchRay *rays, int n, MarchResult *out,
                  MarchTasks &tk) {
    std::size_t most = 0;
    for (int r = 0; r < n; ++r) most += std::size_t(std::max(rays[r].spanCount, 0));
    if (tk.ray.size() < most) {
        tk.f.resize(most * MarchTasks::kFields);
        tk.ray.resize(most);
        tk.last.resize(most);
    }
    tk.firstOfRay.clear();
    std::size_t count = 0;
    for (int r = 0; r < n; ++r) {
        const MarchRay &ray = rays[r];
        const std::size_t before = count;
        if (ray.a < p.earlyExit) {
            for (int s = 0; s < ray.spanCount; ++s) {
                const float a = ray.spans[s].t0, b = ray.spans[s].t1;
                int n0 = int(std::ceil((a - ray.tGrid) / p.dt - ray.jitter));
                if (ray.tGrid + (float(n0) + ray.jitter) * p.dt < a) ++n0;
                const float tFirst = ray.tGrid + (float(n0) + ray.jitter) * p.dt;
                const bool single = !(tFirst < b);
                if (single && !(b > a)) continue;  // no sample in this span
                float *f = tk.f.data() + count * MarchTasks::kFields;
                f[MarchTasks::kOx] = ray.o.x, f[MarchTasks::kOy] = ray.o.y;
                f[MarchTasks::kOz] = ray.o.z, f[MarchTasks::kDx] = ray.d.x;
                f[MarchTasks::kDy] = ray.d.y, f[MarchTasks::kDz] = ray.d.z;
                f[MarchTasks::kTg] = ray.tGrid, f[MarchTasks::kJit] = ray.jitter;
                f[MarchTasks::kA] = a, f[MarchTasks::kB] = b, f[MarchTasks::kN0] = float(n0);
                f[MarchTasks::kSingle] = single ? 1.f : 0.f;
                tk.ray[count] = r;
                tk.last[count] = 0;
                ++count;
            }
        }
        if (count == before) {  // nothing to march: the result is what is in front
            out[r].c = ray.c;
            out[r].a = ray.a;
            out[r].samples = 0;
            continue;
        }
        tk.last[count - 1] = 1;
        tk.firstOfRay.push_back(int(before));
    }
}

#ifndef LC_REFILL_DIV
#define LC_REFILL_DIV 8
#endif
constexpr std::size_t kRefillDiv = LC_REFILL_DIV;

/// The state of every lane, spilled to memory only when lanes change rays.
struct LaneState {
    HWY_ALIGN float ox[kMaxLanes], oy[kMaxLanes], oz[kMaxLanes];
    HWY_ALIGN float dx[kMaxLanes], dy[kMaxLanes], dz[kMaxLanes];
    HWY_ALIGN float tg[kMaxLanes], jit[kMaxLanes], a[kMaxLanes], b[kMaxLanes], n[kMaxLanes];
    HWY_ALIGN float single[kMaxLanes];
    HWY_ALIGN float cr[kMaxLanes], cg[kMaxLanes], cb[kMaxLanes], ca[kMaxLanes];
    HWY_ALIGN std::int32_t samples[kMaxLanes], task[kMaxLanes];
};

void MarchSimdImpl(const VolumeView &vol, const TfView &tf, const MarchParams &p,
                   const MarchRay *rays, int n, MarchResult *out) {
    const DF df;
    const DI di;
    const std::size_t lanes = hn::Lanes(df);
    const std::size_t refillAt = std::max<std::size_t>(1, lanes / kRefillDiv);
    thread_local MarchTasks tasks;
    PrepareTasks(p, rays, n, out, tasks);
    const float *tf_ = tasks.f.data();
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
        // Refill once `refillAt` lanes are idle (or none marches): spilling the state costs
        // about as much as a few idle lanes.
        if (!hn::AllTrue(df, go) &&
            (hn::CountTrue(df, go) + refillAt <= lanes || hn::AllFalse(df, go))) {
            // Refill: a lane whose span is done takes its ray's next span, or, when the ray is
            // done (last span or early exit), writes the result and takes the next ray.
            const MF need = hn::AndNot(go, live);
            hn::Store(task, di, st.task);
            if (!hn::AllFalse(df, need) || nextRay < rayCount) {
                hn::Store(ox, df, st.ox), hn::Store(oy, df, st.oy), hn::Store(oz, df, st.oz);
                hn::Store(dX, df, st.dx), hn::Store(dY, df, st.dy), hn::Store(dZ, df, st.dz);
                hn::Store(tg, df, st.tg), hn::Store(jit, df, st.jit);
                hn::Store(spanA, df, st.a), hn::Store(spanB, df, st.b), hn::Store(nv, df, st.n);
                hn::Store(singleF, df, st.single);
                hn::Store(cr, df, st.cr), hn::Store(cg, df, st.cg), hn::Store(cb, df, st.cb);
                hn::Store(ca, df, st.ca);
                hn::Store(samples, di, st.samples);
                HWY_ALIGN std::uint8_t goBits[(kMaxLanes + 7) / 8 + 8] = {};
                hn::StoreMaskBits(df, go, goBits);
                std::uint64_t todo = 0;
                for (std::size_t byte = 0; byte < (lanes + 7) / 8; ++byte)
                    todo |= std::uint64_t(goBits[byte]) << (8 * byte);
                todo = ~todo & (lanes >= 64 ? ~0ull : ((1ull << lanes) - 1));
                for (; todo != 0; todo &= todo - 1) {
                    const std::size_t l = std::size_t(hwy::Num0BitsBelowLS1Bit_Nonzero64(todo));
                    int k = st.task[l];
                    if (k >= 0 && (tasks.last[k] || !(st.ca[l] < p.earlyExit))) {
                        MarchResult &res = out[tasks.ray[k]];
                        res.c = glm::vec3(st.cr[l], st.cg[l], st.cb[l]);
                        res.a = st.ca[l];
                        res.samples = std::uint32_t(st.samples[l]);
                        k = -1;
                    } else if (k >= 0) {
                        ++k;  // the ray's next span; the composited colour carries on
                    }
                    if (k < 0 && nextRay < rayCount) {
                        k = tasks.firstOfRay[nextRay++];
                        const MarchRay &r = rays[tasks.ray[k]];
                        st.cr[l] = r.c.r, st.cg[l] = r.c.g, st.cb[l] = r.c.b, st.ca[l] = r.a;
                        st.samples[l] = 0;
                    }
                    st.task[l] = k;
                    if (k < 0) continue;
                    const float *f = tf_ + std::size_t(k) * MarchTasks::kFields;
                    st.ox[l] = f[MarchTasks::kOx], st.oy[l] = f[MarchTasks::kOy];
                    st.oz[l] = f[MarchTasks::kOz], st.dx[l] = f[MarchTasks::kDx];
                    st.dy[l] = f[MarchTasks::kDy], st.dz[l] = f[MarchTasks::kDz];
                    st.tg[l] = f[MarchTasks::kTg], st.jit[l] = f[MarchTasks::kJit];
                    st.a[l] = f[MarchTasks::kA], st.b[l] = f[MarchTasks::kB];
                    st.n[l] = f[MarchTasks::kN0], st.single[l] = f[MarchTasks::kSingle];
                }
                ox = hn::Load(df, st.ox), oy = hn::Load(df, st.oy), oz = hn::Load(df, st.oz);
                dX = hn::Load(df, st.dx), dY = hn::Load(df, st.dy), dZ = hn::Load(df, st.dz);
                tg = hn::Load(df, st.tg), jit = hn::Load(df, st.jit);
                spanA = hn::Load(df, st.a), spanB = hn::Load(df, st.b), nv = hn::Load(df, st.n);
                singleF = hn::Load(df, st.single);
                cr = hn::Load(df, st.cr), cg = hn::Load(df, st.cg), cb = hn::Load(df, st.cb);
                ca = hn::Load(df, st.ca);
                samples = hn::Load(di, st.samples), task = hn::Load(di, st.task);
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
