// bathymetry.cpp -- bilinear depth sampling with a NaN-aware renormalisation.
#include "geometry/bathymetry.h"

#include <algorithm>
#include <cmath>

namespace lakecast {

float Bathymetry::sample(double x, double y) const {
    if (empty()) return std::nanf("");
    double fx = (x - x0) / dx, fy = (y - y0) / dy;
    fx = std::clamp(fx, 0.0, double(nx - 1));
    fy = std::clamp(fy, 0.0, double(ny - 1));
    const int i0 = std::min(int(fx), std::max(nx - 2, 0));
    const int j0 = std::min(int(fy), std::max(ny - 2, 0));
    const int i1 = std::min(i0 + 1, nx - 1), j1 = std::min(j0 + 1, ny - 1);
    const double tx = fx - i0, ty = fy - j0;
    const float v[4] = {at(i0, j0), at(i1, j0), at(i0, j1), at(i1, j1)};
    const double w[4] = {(1 - tx) * (1 - ty), tx * (1 - ty), (1 - tx) * ty, tx * ty};
    double sum = 0.0, wsum = 0.0;
    for (int c = 0; c < 4; ++c)
        if (std::isfinite(v[c])) {
            sum += w[c] * v[c];
            wsum += w[c];
        }
    if (wsum <= 0.0) {
        // The corner weights of the valid samples are all zero (a sample exactly on a
        // grid line next to invalid corners): fall back to the mean of the valid corners.
        int n = 0;
        for (int c = 0; c < 4; ++c)
            if (std::isfinite(v[c])) {
                sum += v[c];
                ++n;
            }
        return n ? float(sum / n) : std::nanf("");
    }
    return float(sum / wsum);
}

float Bathymetry::maxDepth() const {
    float m = 0.f;
    for (float h : depth)
        if (std::isfinite(h) && h > m) m = h;
    return m;
}

Bathymetry fillNoData(const Bathymetry &b, int maxRings) {
    Bathymetry out = b;
    if (b.empty()) return out;
    std::vector<float> next = out.depth;
    for (int ring = 0; ring < maxRings; ++ring) {
        bool changed = false, anyNan = false;
        for (int j = 0; j < b.ny; ++j)
            for (int i = 0; i < b.nx; ++i) {
                const std::size_t idx = std::size_t(j) * b.nx + i;
                if (std::isfinite(out.depth[idx])) continue;
                double s = 0.0;
                int n = 0;
                for (int dj = -1; dj <= 1; ++dj)
                    for (int di = -1; di <= 1; ++di) {
                        const int ii = i + di, jj = j + dj;
                        if ((di || dj) && ii >= 0 && jj >= 0 && ii < b.nx && jj < b.ny) {
                            const float v = out.at(ii, jj);
                            if (std::isfinite(v)) {
                                s += v;
                                ++n;
                            }
                        }
                    }
                if (n) {
                    next[idx] = float(s / n);
                    changed = true;
                } else {
                    anyNan = true;
                }
            }
        out.depth = next;
        if (!changed || !anyNan) break;
    }
    return out;
}

std::ostream &operator<<(std::ostream &os, const Bathymetry &b) {
    return os << "Bathymetry{" << b.nx << "x" << b.ny << " at (" << b.x0 << ", " << b.y0
              << ") spacing " << b.dx << " x " << b.dy << " m, max depth " << b.maxDepth() << " m}";
}

}  // namespace lakecast
