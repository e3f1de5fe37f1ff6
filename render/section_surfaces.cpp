// section_surfaces.cpp -- curtains, slices and solid cut faces as opaque surfaces inside the
// volume (docs/method.md §8).
#include "render/section_surfaces.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "render/tf_table.h"
#include "render/volume.h"

namespace lakecast {

bool operator==(const ClipPlane &a, const ClipPlane &b) { return a.n == b.n && a.w == b.w; }

bool operator==(const SectionSurfaces &a, const SectionSurfaces &b) {
    return a.curtain == b.curtain && a.slice == b.slice && a.sliceDepth == b.sliceDepth &&
           a.sliceLayer == b.sliceLayer && a.clipPlanes == b.clipPlanes &&
           a.solidCut == b.solidCut && a.layerLines == b.layerLines && a.outline == b.outline &&
           a.curtainFrontOpacity == b.curtainFrontOpacity;
}

bool clipToPlanes(const std::vector<ClipPlane> &planes, glm::vec3 o, glm::vec3 d, float &c0,
                  float &c1, int *entry) {
    if (entry) *entry = -1;
    for (std::size_t k = 0; k < planes.size(); ++k) {
        const ClipPlane &pl = planes[k];
        const float num = pl.w - glm::dot(pl.n, o);  // >= 0: the origin is kept
        const float den = glm::dot(pl.n, d);
        if (std::abs(den) < 1e-12f) {
            if (num < 0.f) return false;  // parallel and outside
            continue;
        }
        const float t = num / den;
        if (den > 0.f) {
            c1 = std::min(c1, t);  // leaves the half-space at t
        } else if (t > c0) {
            c0 = t;  // enters it at t
            if (entry) *entry = int(k);
        }
        if (c0 > c1) return false;
    }
    return true;
}

namespace {

bool keptByPlanes(const std::vector<ClipPlane> &planes, glm::vec3 p, float tol) {
    for (const ClipPlane &pl : planes)
        if (glm::dot(pl.n, p) > pl.w + tol) return false;
    return true;
}

bool insideSpans(const detail::MarchSpan *spans, int n, float t) {
    for (int k = 0; k < n; ++k)
        if (t >= spans[k].t0 && t <= spans[k].t1) return true;
    return false;
}

/// The depth (true metres) of layer k's centre at a column of depth h.
float layerDepth(const Volume &vol, int k, float h) {
    const GridGeometry &g = vol.grid();
    return g.vertical == VerticalKind::Sigma ? g.levels[k] * h : g.levels[k];
}

}  // namespace

bool inSectionWater(const Volume &vol, const std::vector<ClipPlane> &planes, glm::vec3 p,
                    float tol) {
    const float h = vol.depthAt(p.x, p.y);
    if (!(h > 0.f) || p.z > tol || p.z < -h * vol.exaggeration() - tol) return false;
    return keptByPlanes(planes, p, tol);
}

bool nearestSectionSurface(const Volume &vol, const SectionSurfaces &s, glm::vec3 o, glm::vec3 d,
                           const detail::MarchSpan *spans, int spanCount, float &tHit,
                           glm::vec3 &normal) {
    if (spanCount <= 0) return false;
    const float E = vol.exaggeration();
    float best = INFINITY;
    glm::vec3 bestN(0.f, 0.f, 1.f);
    auto consider = [&](float t, glm::vec3 n) {
        if (!(t < best) || !insideSpans(spans, spanCount, t)) return;
        best = t;
        bestN = n;
    };
    // The curtain: one vertical plane per segment
    for (std::size_t k = 0; k + 1 < s.curtain.size(); ++k) {
        const glm::vec2 a = s.curtain[k], b = s.curtain[k + 1];
        const glm::vec2 ab = b - a;
        const float len2 = glm::dot(ab, ab);
        if (!(len2 > 0.f)) continue;
        const glm::vec2 m(-ab.y, ab.x);
        const float den = glm::dot(m, glm::vec2(d));
        if (std::abs(den) < 1e-9f * std::sqrt(len2)) continue;
        const float t = glm::dot(m, a - glm::vec2(o)) / den;
        const glm::vec3 p = o + t * d;
        const float u = glm::dot(glm::vec2(p) - a, ab) / len2;
        if (u < 0.f || u > 1.f) continue;
        const float h = vol.depthAt(p.x, p.y);
        if (!(h > 0.f)) continue;
        consider(t, glm::normalize(glm::vec3(m, 0.f)));
    }
    // The slice
    if (s.slice == SectionSurfaces::Slice::Depth ||
        (s.slice == SectionSurfaces::Slice::Layer && vol.grid().vertical == VerticalKind::ZLevel)) {
        const float depth = s.slice == SectionSurfaces::Slice::Depth
                                ? s.sliceDepth
                                : vol.grid().levels[std::clamp(s.sliceLayer, 0, vol.grid().nk - 1)];
        const float z = -depth * E;
        if (std::abs(d.z) > 1e-12f) {
            const float t = (z - o.z) / d.z;
            const glm::vec3 p = o + t * d;
            const float h = vol.depthAt(p.x, p.y);
            if (h > 0.f && h >= depth) consider(t, glm::vec3(0.f, 0.f, 1.f));
        }
    } else if (s.slice == SectionSurfaces::Slice::Layer) {
        // A sigma layer follows the bed: z = -sigma_k * H(x, y) * E. Search each span for a
        // sign change of f(t) = z(t) + sigma_k E H(x(t), y(t)) at half-cell steps, then bisect.
        const float sigma = vol.grid().levels[std::clamp(s.sliceLayer, 0, vol.grid().nk - 1)];
        auto f = [&](float t) {
            const glm::vec3 p = o + t * d;
            const float h = vol.depthAt(p.x, p.y);
            return h > 0.f ? p.z + sigma * E * h : NAN;
        };
        const float cell = 0.5f * std::min(vol.grid().dx, vol.grid().dy);
        const float horiz = std::sqrt(d.x * d.x + d.y * d.y);
        for (int k = 0; k < spanCount && spans[k].t0 < best; ++k) {
            const float t0 = spans[k].t0, t1 = std::min(spans[k].t1, best);
            if (!(t1 > t0)) continue;
            const int n = std::clamp(int(std::ceil((t1 - t0) * horiz / cell)), 1, 4096);
            float ta = t0, fa = f(t0);
            for (int i = 1; i <= n; ++i) {
                const float tb = t0 + (t1 - t0) * float(i) / float(n);
                const float fb = f(tb);
                if (fa == fa && fb == fb && (fa >= 0.f) != (fb >= 0.f)) {
                    float lo = ta, hi = tb, flo = fa;
                    for (int it = 0; it < 24; ++it) {
                        const float mid = 0.5f * (lo + hi);
                        const float fm = f(mid);
                        if (fm != fm) break;
                        if ((fm >= 0.f) == (flo >= 0.f)) {
                            lo = mid;
                            flo = fm;
                        } else {
                            hi = mid;
                        }
                    }
                    consider(0.5f * (lo + hi), glm::vec3(0.f, 0.f, 1.f));
                    break;
                }
                ta = tb;
                fa = fb;
            }
        }
    }
    if (!std::isfinite(best)) return false;
    tHit = best;
    normal = glm::dot(bestN, d) > 0.f ? -bestN : bestN;
    return true;
}

float sectionShade(const Volume &vol, const SectionSurfaces &s, glm::vec3 p, glm::vec3 n,
                   glm::vec3 sun, float footprint) {
    const float sl = glm::length(sun);
    const glm::vec3 l = sl > 0.f ? sun / sl : glm::vec3(0.f, 0.f, 1.f);
    // Soft light: the surface reads as a surface, its colours stay close to the colour bar's
    float shade = 0.84f + 0.16f * std::max(0.f, glm::dot(n, l));
    const float w = 1.25f * footprint;
    if (s.outline) {
        // The border: a point ~1 pixel away on the surface is outside the water or the cut
        const glm::vec3 u = std::abs(n.z) < 0.9f ? glm::normalize(glm::cross(n, glm::vec3(0, 0, 1)))
                                                 : glm::vec3(1.f, 0.f, 0.f);
        const glm::vec3 v = glm::normalize(glm::cross(n, u));
        const glm::vec3 q[4] = {p + w * u, p - w * u, p + w * v, p - w * v};
        bool border = false;
        // (a tolerance keeps a point on a cut plane or at the surface in)
        const float tol = 0.05f * w;
        for (const glm::vec3 &x : q) border = border || !inSectionWater(vol, s.clipPlanes, x, tol);
        // ... or the ends of the curtain
        if (!border && s.curtain.size() >= 2 && std::abs(n.z) < 0.5f) {
            const glm::vec2 e0 = s.curtain.front(), e1 = s.curtain.back();
            border = glm::length(glm::vec2(p) - e0) < w || glm::length(glm::vec2(p) - e1) < w;
        }
        if (border) return 0.3f * shade;
    }
    if (s.layerLines && std::abs(n.z) < 0.7f) {
        const GridGeometry &g = vol.grid();
        const float h = vol.depthAt(p.x, p.y), E = vol.exaggeration();
        if (h > 0.f)
            for (int k = 0; k + 1 < g.nk; ++k) {
                const float zi = -0.5f * (layerDepth(vol, k, h) + layerDepth(vol, k + 1, h)) * E;
                if (zi < -h * E) break;
                if (std::abs(p.z - zi) < 0.5f * footprint) return 0.62f * shade;
            }
    }
    return shade;
}

glm::vec3 sectionColour(const Volume &vol, const TfTable &tf, glm::vec3 p) {
    const float v = vol.sample(p);
    if (v != v || tf.coloursLinear.empty()) return glm::vec3(0.45f);
    return tf.coloursLinear[std::size_t(tf.colourIndex(tf.normalise(v)))];
}

}  // namespace lakecast
