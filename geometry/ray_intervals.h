// ray_intervals.h -- water intervals along a ray, and the pure hits -> intervals logic.
#pragma once

#include <cstdint>
#include <ostream>

namespace lakecast {

/// Which part of the lake shell a triangle belongs to.
enum class Surface : std::uint8_t { None = 0, Bed = 1, Wall = 2, WaterSurface = 3 };

/// Half-open water interval [t0, t1) along a ray, t in render units (the ray's own
/// parameter). `enter` / `exit` say through which surface the ray enters and leaves.
struct Interval {
    float t0 = 0.f, t1 = 0.f;
    Surface enter = Surface::None;
    Surface exit = Surface::None;
};

/// Sorted, disjoint water intervals of one ray. Capacity is fixed (kMaxIntervals);
/// on overflow the last interval is extended to cover the rest (`overflow` set).
struct RayIntervals {
    static constexpr int kMaxIntervals = 8;
    int count = 0;
    bool overflow = false;
    Interval iv[kMaxIntervals];
};

/// One crossing of the shell boundary. `entering` is true when the ray goes from
/// outside to inside (dot(d, outward normal) < 0).
struct BoundaryHit {
    float t = 0.f;
    bool entering = false;
    std::uint32_t primId = 0;
    Surface surface = Surface::None;
};

/// Turns boundary crossings sorted by t into disjoint water intervals clipped to
/// [tMin, tMax]. `depthAtOrigin` counts shells that contain the ray origin.
RayIntervals buildIntervals(const BoundaryHit *hits, int hitCount, int depthAtOrigin, float tMin,
                            float tMax);
/// Same, written into `out` (only count, overflow and the used entries are touched).
void buildIntervals(const BoundaryHit *hits, int hitCount, int depthAtOrigin, float tMin,
                    float tMax, RayIntervals &out);

std::ostream &operator<<(std::ostream &os, const Interval &iv);
std::ostream &operator<<(std::ostream &os, const RayIntervals &ri);

}  // namespace lakecast
