// bathymetry.h -- a depth raster (metres, positive down) in the lake-local frame.
#pragma once

#include <cstddef>
#include <ostream>
#include <vector>

namespace lakecast {

/// Depth raster: nx x ny samples at cell centres x = x0 + i*dx, y = y0 + j*dy (lake-local
/// metres; dx, dy > 0, so j grows northward), row-major with x fastest. Depth in metres,
/// positive down; NaN = no data (land, nodata value).
struct Bathymetry {
    int nx = 0, ny = 0;
    double x0 = 0.0, y0 = 0.0, dx = 1.0, dy = 1.0;
    std::vector<float> depth;

    bool empty() const { return nx <= 0 || ny <= 0 || depth.empty(); }
    float at(int i, int j) const { return depth[std::size_t(j) * nx + i]; }
    /// Bilinear depth at (x, y). Weights are renormalised over the valid (finite) corners;
    /// NaN when all four are invalid. Outside the raster the edge samples are used (clamp).
    float sample(double x, double y) const;
    /// Largest valid depth (0 if none).
    float maxDepth() const;
};

/// A copy whose NaN samples are filled with the mean of their valid neighbours, grown
/// outwards ring by ring (the "nearest valid value" near the shore). Samples farther than
/// `maxRings` cells from any valid sample stay NaN. All-NaN input stays all NaN.
Bathymetry fillNoData(const Bathymetry &b, int maxRings = 1 << 20);

std::ostream &operator<<(std::ostream &os, const Bathymetry &b);

}  // namespace lakecast
