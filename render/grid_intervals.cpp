#include "render/grid_intervals.h"

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>

namespace lakecast {

namespace {

/// Sentinel reason: the point is in the water.
constexpr Surface kInWater = static_cast<Surface>(255);

/// Why a point of the ray's stretch inside the grid box is not in the water (kInWater when
/// it is). The point is clamped into the box first: the slab test already put it there, and
/// rounding at a face must not turn water into "outside".
Surface outsideReason(const Volume &vol, glm::vec3 p) {
    const Bounds3 b = vol.renderBounds();
    p = glm::clamp(p, b.lo, b.hi);
    const float h = vol.depthAt(p.x, p.y);
    if (h != h) return Surface::Wall;
    if (p.z < -h * vol.exaggeration()) return Surface::Bed;
    return kInWater;
}

}  // namespace

void gridIntervals(const Volume &vol, const Ray &ray, RayIntervals &out) {
    out.count = 0;
    out.overflow = false;
    const Bounds3 box = vol.renderBounds();
    float tb0, tb1;
    if (!box.intersect(ray.o, ray.d, ray.tMin, ray.tMax, tb0, tb1)) return;
    const float dxy = std::sqrt(ray.d.x * ray.d.x + ray.d.y * ray.d.y);
    const GridGeometry &g = vol.grid();
    float h = dxy > 1e-12f ? 0.5f * std::min(g.dx, g.dy) / dxy : (tb1 - tb0);
    h = std::max(h, (tb1 - tb0) / 8192.f);
    if (!(h > 0.f)) h = 1.f;

    auto at = [&](float t) { return ray.o + t * ray.d; };
    auto inWater = [&](Surface s) { return s == kInWater; };

    Surface prev = outsideReason(vol, at(tb0));
    // A ray starting in the water enters through the box face it starts on.
    auto faceAt = [&](float t) {
        const glm::vec3 p = at(t);
        const float tol = 1e-4f * std::max(1.f, box.extent().z);
        if (std::abs(p.z - box.hi.z) <= tol) return Surface::WaterSurface;
        if (std::abs(p.z - box.lo.z) <= tol) return Surface::Bed;  // the deepest bed
        return Surface::None;                                      // a side of the box
    };
    float t0 = tb0;
    Surface enter = faceAt(tb0);
    float tPrev = tb0;
    bool done = false;
    while (!done) {
        float t = tPrev + h;
        if (t >= tb1) {
            t = tb1;
            done = true;
        }
        const Surface cur = outsideReason(vol, at(t));
        if (inWater(cur) != inWater(prev)) {
            // Bisect the crossing between tPrev and t
            float lo = tPrev, hi = t;
            Surface sLo = prev, sHi = cur;
            for (int it = 0; it < 24; ++it) {
                const float mid = 0.5f * (lo + hi);
                const Surface sm = outsideReason(vol, at(mid));
                if (inWater(sm) == inWater(sLo)) {
                    lo = mid;
                    sLo = sm;
                } else {
                    hi = mid;
                    sHi = sm;
                }
            }
            const float tc = 0.5f * (lo + hi);
            if (inWater(cur)) {
                t0 = tc;
                enter = sLo;
            } else if (out.count < RayIntervals::kMaxIntervals) {
                out.iv[out.count++] = Interval{t0, tc, enter, sHi};
            } else {
                out.overflow = true;
                out.iv[out.count - 1].t1 = tc;
                out.iv[out.count - 1].exit = sHi;
            }
        }
        prev = cur;
        tPrev = t;
    }
    if (inWater(prev)) {
        // Still in the water at the far end of the box: leave through a box face
        const Surface exit = faceAt(tb1);
        if (out.count < RayIntervals::kMaxIntervals) {
            out.iv[out.count++] = Interval{t0, tb1, enter, exit};
        } else {
            out.overflow = true;
            out.iv[out.count - 1].t1 = tb1;
            out.iv[out.count - 1].exit = exit;
        }
    }
}

}  // namespace lakecast
