#include "geometry/ray_intervals.h"

namespace lakecast {

std::ostream &operator<<(std::ostream &os, const Interval &iv) {
    return os << "[" << iv.t0 << ", " << iv.t1 << ")";
}

std::ostream &operator<<(std::ostream &os, const RayIntervals &ri) {
    os << "{";
    for (int i = 0; i < ri.count; ++i) os << (i ? " " : "") << ri.iv[i];
    return os << (ri.overflow ? " overflow}" : "}");
}

}  // namespace lakecast
