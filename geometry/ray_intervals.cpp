// ray_intervals.cpp -- the pure boundary-crossings -> water-intervals logic (no Embree).
#include "geometry/ray_intervals.h"

#include <cmath>

namespace lakecast {

namespace {

inline void emit(RayIntervals &out, float t0, float t1, Surface enter, Surface exit) {
    if (!(t1 > t0)) return;  // empty (or NaN) after clipping
    if (out.count > 0 && t0 <= out.iv[out.count - 1].t1) {
        // Touching/overlapping (an exit and re-entry at one point): merge.
        Interval &last = out.iv[out.count - 1];
        if (t1 > last.t1) {
            last.t1 = t1;
            last.exit = exit;
        }
        return;
    }
    if (out.count == RayIntervals::kMaxIntervals) {
        Interval &last = out.iv[out.count - 1];
        last.t1 = t1;
        last.exit = exit;
        out.overflow = true;
        return;
    }
    out.iv[out.count++] = Interval{t0, t1, enter, exit};
}

}  // namespace

// The state machine is driven by the signs of the crossings, not by a running count.
// Hits whose t agree within a few ULP (a shared edge or vertex reported by several
// triangles) form one group whose net sign decides: more entering than exiting = one
// entering, the reverse = one exit, a tie = the ray only touches the boundary (no change).
// An "entering" while already inside (or an "exit" while outside) is ignored, so
// duplicates cannot break the parity.
RayIntervals buildIntervals(const BoundaryHit *hits, int hitCount, int depthAtOrigin, float tMin,
                            float tMax) {
    RayIntervals out;
    buildIntervals(hits, hitCount, depthAtOrigin, tMin, tMax, out);
    return out;
}

void buildIntervals(const BoundaryHit *hits, int hitCount, int depthAtOrigin, float tMin,
                    float tMax, RayIntervals &out) {
    out.count = 0;
    out.overflow = false;
    bool inside = depthAtOrigin > 0;
    float start = tMin;
    Surface enter = Surface::None;
    for (int h = 0; h < hitCount;) {
        // Gather the group of coincident crossings starting at hit h.
        const float tg = hits[h].t;
        const float tol = 4e-6f * std::fabs(tg);
        int net = 0, g = h;
        Surface firstEnter = Surface::None, firstExit = Surface::None;
        for (; g < hitCount && hits[g].t - tg <= tol; ++g) {
            if (hits[g].entering) {
                ++net;
                if (firstEnter == Surface::None) firstEnter = hits[g].surface;
            } else {
                --net;
                if (firstExit == Surface::None) firstExit = hits[g].surface;
            }
        }
        h = g;
        if (net > 0) {
            if (inside) continue;
            inside = true;
            start = tg;
            enter = firstEnter;
        } else if (net < 0) {
            if (!inside) continue;
            inside = false;
            const float t0 = start < tMin ? tMin : start;
            const float t1 = tg > tMax ? tMax : tg;
            emit(out, t0, t1, start < tMin ? Surface::None : enter,
                 tg > tMax ? Surface::None : firstExit);
        }
        if (tg >= tMax && !inside) break;
    }
    if (inside)
        emit(out, start < tMin ? tMin : start, tMax, start < tMin ? Surface::None : enter,
             Surface::None);
}

std::ostream &operator<<(std::ostream &os, const Interval &iv) {
    return os << "[" << iv.t0 << ", " << iv.t1 << ")";
}

std::ostream &operator<<(std::ostream &os, const RayIntervals &ri) {
    os << "{";
    for (int i = 0; i < ri.count; ++i) os << (i ? " " : "") << ri.iv[i];
    return os << (ri.overflow ? " overflow}" : "}");
}

}  // namespace lakecast
