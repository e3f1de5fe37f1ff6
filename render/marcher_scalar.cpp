// marcher_scalar.cpp -- the scalar reference marcher (the specification of docs/method.md §3-4).
#include <algorithm>
#include <cmath>

#include "geometry/error.h"
#include "render/detail/shading_constants.h"
#include "render/marcher.h"
#include "render/tf_table.h"

namespace lakecast::detail {

PreparedTf::PreparedTf(const TfTable &tf) {
    const int bins = tf.bins;
    const int colours = int(tf.coloursLinear.size());
    if (bins < 1 || tf.colBase.size() != std::size_t(bins) ||
        tf.colSlope.size() != std::size_t(bins) || tf.wBase.size() != std::size_t(bins) ||
        tf.wSlope.size() != std::size_t(bins))
        throw Error("transfer function table: expected " + std::to_string(bins) +
                    " entries per bin array");
    if (colours < 1) throw Error("transfer function table: no colours");
    if (!(tf.refLength > 0.f)) throw Error("transfer function table: refLength must be > 0");
    // Bin arrays padded to kBinStride floats (zeros), so a vector backend may load each whole
    const int stride = std::max(bins, kBinStride);
    m_data.assign(std::size_t(4 * stride + 3 * colours), 0.f);
    float *p = m_data.data();
    std::copy(tf.colBase.begin(), tf.colBase.end(), p);
    std::copy(tf.colSlope.begin(), tf.colSlope.end(), p + stride);
    std::copy(tf.wBase.begin(), tf.wBase.end(), p + 2 * stride);
    std::copy(tf.wSlope.begin(), tf.wSlope.end(), p + 3 * stride);
    float *c = p + 4 * stride;
    for (int q = 0; q < colours; ++q) {
        c[q] = tf.coloursLinear[q].r;
        c[colours + q] = tf.coloursLinear[q].g;
        c[2 * colours + q] = tf.coloursLinear[q].b;
    }
    m_view.lo = tf.lo;
    m_view.hi = tf.hi;
    m_view.bins = bins;
    m_view.colBase = p;
    m_view.colSlope = p + stride;
    m_view.wBase = p + 2 * stride;
    m_view.wSlope = p + 3 * stride;
    m_view.r = c;
    m_view.g = c + colours;
    m_view.b = c + 2 * colours;
    m_view.colours = colours;
    m_view.alphaMin = tf.alphaMin;
    m_view.alphaMax = tf.alphaMax;
    m_view.gamma = tf.gamma;
    m_view.depthK = tf.depthK;
    m_view.invRefLength = 1.f / tf.refLength;
}

namespace {

/// One ray of marchScalar; kObserve reports each sample to `observer`.
template <bool kObserve>
void marchRay(const VolumeView &vol, const TfView &tf, const MarchParams &p, const MarchRay &ray,
              MarchResult &out, SampleObserver *observer, int rayIndex) {
    float cr = ray.c.r, cg = ray.c.g, cb = ray.c.b, a = ray.a;
    std::uint32_t samples = 0;
    SampleCursor cursor;
    float t, ds;
    while (a < p.earlyExit && cursor.next(ray, p.dt, t, ds)) {
        // Sample, then classify (post-classification)
        const float x = ray.o.x + t * ray.d.x;
        const float y = ray.o.y + t * ray.d.y;
        const float z = ray.o.z + t * ray.d.z;
        const float v = sampleVolume(vol, x, y, z);
        ++samples;
        SampleEvent ev;
        if constexpr (kObserve) {
            ev.index = int(samples) - 1;
            ev.t = t;
            ev.ds = ds;
            ev.p = glm::vec3(x, y, z);
            ev.value = v;
            ev.depthM = trueDepth(z, vol.invExaggeration);
            ev.c = glm::vec3(cr, cg, cb);
            ev.a = a;
        }
        if (v != v) {
            if constexpr (kObserve) observer->sample(rayIndex, ev);
            continue;
        }
        float sr, sg, sb, alpha;
        classify(tf, v, trueDepth(z, vol.invExaggeration), sr, sg, sb, alpha);
        if (p.shading) {
            // Gradient by central differences; headlight: L = H = -d
            const float gx = centralDifference(sampleVolume(vol, x - p.gradH[0], y, z), v,
                                               sampleVolume(vol, x + p.gradH[0], y, z), p.gradH[0]);
            const float gy = centralDifference(sampleVolume(vol, x, y - p.gradH[1], z), v,
                                               sampleVolume(vol, x, y + p.gradH[1], z), p.gradH[1]);
            const float gz = centralDifference(sampleVolume(vol, x, y, z - p.gradH[2]), v,
                                               sampleVolume(vol, x, y, z + p.gradH[2]), p.gradH[2]);
            const float len2 = gx * gx + gy * gy + gz * gz;
            if (len2 > 0.f) {
                const float inv = 1.f / std::sqrt(len2);
                const float ndl = std::abs((gx * ray.d.x + gy * ray.d.y + gz * ray.d.z) * inv);
                float spec = ndl * ndl;
                spec *= spec;
                spec *= spec;
                spec *= spec;
                const float diffuse = kShadeAmbient + kShadeDiffuse * ndl;
                sr = sr * diffuse + kShadeSpecular * spec;
                sg = sg * diffuse + kShadeSpecular * spec;
                sb = sb * diffuse + kShadeSpecular * spec;
            }
        }
        // Opacity correction for the sample's length, then composite front to back
        const float as = stepOpacity(alpha, ds, tf.invRefLength);
        const float wgt = (1.f - a) * as;
        cr += wgt * sr;
        cg += wgt * sg;
        cb += wgt * sb;
        a += wgt;
        if constexpr (kObserve) {
            ev.alpha = alpha;
            ev.alphaS = as;
            ev.colour = glm::vec3(sr, sg, sb);
            ev.c = glm::vec3(cr, cg, cb);
            ev.a = a;
            observer->sample(rayIndex, ev);
        }
    }
    out.c = glm::vec3(cr, cg, cb);
    out.a = a;
    out.samples = samples;
}

}  // namespace

void marchScalar(const VolumeView &vol, const TfView &tf, const MarchParams &p,
                 const MarchRay *rays, int n, MarchResult *out, SampleObserver *observer) {
    for (int r = 0; r < n; ++r) {
        if (observer)
            marchRay<true>(vol, tf, p, rays[r], out[r], observer, r);
        else
            marchRay<false>(vol, tf, p, rays[r], out[r], nullptr, r);
    }
}

}  // namespace lakecast::detail
