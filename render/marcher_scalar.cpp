// marcher_scalar.cpp -- the scalar reference marcher (the specification of docs/method.md §3-4).
#include <algorithm>
#include <cmath>

#include "geometry/error.h"
#include "render/detail/shading_constants.h"
#include "render/marcher.h"
#include "render/tf_table.h"

namespace lakecast::detail {

PreparedTf::PreparedTf(const TfTable &tf, float maxDepthM) {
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
    buildLut(maxDepthM);
}

void PreparedTf::buildLut(float maxDepthM) {
    TfView &v = m_view;
    const int n = kLutSize;
    const float k = v.depthK;
    int rows = 1;
    float rowScale = 0.f;
    if (k != 0.f) {
        const float dMax = maxDepthM > 0.f ? maxDepthM : 8.f / std::abs(k);
        const float u = std::abs(k) * dMax;
        rows = std::clamp(int(std::ceil(u / kLutRowStep)) + 1, 2, kLutMaxRows);
        rowScale = float(rows - 1) / dMax;
    }
    m_lut.assign(std::size_t(n) * std::size_t(rows), 0.f);
    m_lutRgb.assign(std::size_t(n), 0);
    float *l = m_lut.data();
    for (int e = 0; e < n; ++e) {
        const float ve = (float(e) + 0.5f) / float(n);
        int bin;
        float t;
        tfBin<ScalarMath>(v.bins, ve, bin, t);
        const int q = tfColourIndex<ScalarMath>(v.colBase, v.colSlope, v.bins, v.colours, bin, t);
        m_lutRgb[std::size_t(e)] = packLutColour(v.r[q], v.g[q], v.b[q]);
        const float av =
            tfValueAlpha<ScalarMath>(v.alphaMin, v.alphaMax, v.gamma,
                                     tfWeight<ScalarMath>(v.wBase, v.wSlope, v.bins, bin, t));
        for (int row = 0; row < rows; ++row) {
            const double d = rows > 1 ? double(row) / double(rowScale) : 0.0;
            const double a =
                std::clamp(double(av) * std::exp(-double(k) * d), 0.0, double(kMaxAlpha));
            l[std::size_t(e) * rows + row] = float(std::log1p(-a) * double(v.invRefLength));
        }
    }
    v.lutSize = n;
    v.lutRows = rows;
    v.lutRowScale = rowScale;
    v.invRange = v.hi > v.lo ? 1.f / (v.hi - v.lo) : 0.f;
    v.lutRgb = m_lutRgb.data();
    v.lutL = l;
}

namespace {

/// One ray of marchScalar; kObserve reports each sample to `observer`; kReference samples the
/// model grid and classifies by the closed-form TF (MarchParams::reference).
template <bool kObserve, bool kReference>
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
        const float v = kReference ? sampleVolume(vol, x, y, z) : sampleRender(vol, x, y, z);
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
        float sr, sg, sb, alpha = 0.f, lambda = 0.f;
        if constexpr (kReference)
            classify(tf, v, trueDepth(z, vol.invExaggeration), sr, sg, sb, alpha);
        else
            classifyLut(tf, v, trueDepth(z, vol.invExaggeration), sr, sg, sb, lambda);
        const auto at = [&vol](float px, float py, float pz) {
            return kReference ? sampleVolume(vol, px, py, pz) : sampleRender(vol, px, py, pz);
        };
        if (p.shading) {
            // Gradient by central differences; headlight: L = H = -d
            const float gx = centralDifference(at(x - p.gradH[0], y, z), v,
                                               at(x + p.gradH[0], y, z), p.gradH[0]);
            const float gy = centralDifference(at(x, y - p.gradH[1], z), v,
                                               at(x, y + p.gradH[1], z), p.gradH[1]);
            const float gz = centralDifference(at(x, y, z - p.gradH[2]), v,
                                               at(x, y, z + p.gradH[2]), p.gradH[2]);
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
        const float as =
            kReference ? stepOpacity(alpha, ds, tf.invRefLength) : lutOpacity(lambda, ds);
        const float wgt = (1.f - a) * as;
        cr += wgt * sr;
        cg += wgt * sg;
        cb += wgt * sb;
        a += wgt;
        if constexpr (kObserve) {
            ev.alpha = kReference ? alpha : lutOpacity(lambda, 1.f / tf.invRefLength);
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
        if (p.reference) {
            if (observer)
                marchRay<true, true>(vol, tf, p, rays[r], out[r], observer, r);
            else
                marchRay<false, true>(vol, tf, p, rays[r], out[r], nullptr, r);
        } else if (observer) {
            marchRay<true, false>(vol, tf, p, rays[r], out[r], observer, r);
        } else {
            marchRay<false, false>(vol, tf, p, rays[r], out[r], nullptr, r);
        }
    }
}

}  // namespace lakecast::detail
