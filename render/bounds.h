// bounds.h -- an axis-aligned box in render space and the robust slab test against it.
#pragma once

#include <algorithm>
#include <glm/vec3.hpp>
#include <ostream>

namespace lakecast {

/// Axis-aligned box [lo, hi] in render space (lake-local metres, z exaggerated).
struct Bounds3 {
    glm::vec3 lo{0.f}, hi{0.f};

    glm::vec3 centre() const { return 0.5f * (lo + hi); }
    glm::vec3 extent() const { return hi - lo; }
    bool contains(glm::vec3 p) const {
        return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z &&
               p.z <= hi.z;
    }
    /// Slab test of the ray o + t*d against the box, clipped to [tMin, tMax]. On a hit sets
    /// [t0, t1] and returns true. The far distance is widened by 1 + 2*gamma(3) (pbrt's robust
    /// test) so rays grazing a face or an edge are not lost to rounding.
    bool intersect(glm::vec3 o, glm::vec3 d, float tMin, float tMax, float &t0, float &t1) const {
        constexpr float kEps = 0.5f * 1.1920929e-7f;            // machine epsilon / 2
        constexpr float kGamma3 = (3 * kEps) / (1 - 3 * kEps);  // pbrt gamma(3)
        float a = tMin, b = tMax;
        for (int axis = 0; axis < 3; ++axis) {
            const float invD = 1.f / d[axis];  // +-inf for axis-parallel rays: handled below
            float tNear = (lo[axis] - o[axis]) * invD;
            float tFar = (hi[axis] - o[axis]) * invD;
            if (tNear > tFar) std::swap(tNear, tFar);
            tFar *= 1 + 2 * kGamma3;
            // NaN (0 * inf for an origin on a face) compares false and leaves [a, b] alone.
            a = tNear > a ? tNear : a;
            b = tFar < b ? tFar : b;
            if (a > b) return false;
        }
        t0 = a;
        t1 = b;
        return true;
    }
};

inline std::ostream &operator<<(std::ostream &os, const Bounds3 &b) {
    return os << "Bounds3{(" << b.lo.x << ", " << b.lo.y << ", " << b.lo.z << ") - (" << b.hi.x
              << ", " << b.hi.y << ", " << b.hi.z << ")}";
}

}  // namespace lakecast
