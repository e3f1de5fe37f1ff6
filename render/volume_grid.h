// volume_grid.h -- the model grid (geometry of the columns and layers) and one time step.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

namespace lakecast {

enum class VerticalKind { Sigma, ZLevel };

/// Static geometry of a structured lake grid, in the lake-local frame.
///
/// - Columns: nx x ny cell centres. Cell (i, j) has its centre at lake-local metres
///   x = x0 + i*dx (east), y = y0 + j*dy (north); dx, dy > 0, so j grows northward
///   (a reader flips files whose rows run north to south).
/// - Lake-local origin: the projected CRS point (originX, originY) is local (0, 0);
///   doubles here, floats everywhere after loading (STYLE 2.2).
/// - Layers: k = 0 at the surface, k = nk-1 at the bed.
///   Sigma: layer k's centre is at depth levels[k] * H(x, y), levels increasing in (0, 1).
///   ZLevel: layer k's centre is at the fixed depth levels[k] metres (positive down).
/// - depth: H per column (nx*ny, x fastest), metres positive down; NaN on land.
struct GridGeometry {
    int nx = 0, ny = 0, nk = 0;
    float dx = 1.f, dy = 1.f;
    float x0 = 0.f, y0 = 0.f;
    double originX = 0.0, originY = 0.0;
    std::string crsWkt;  // WKT (or "EPSG:n") of the projected CRS; empty when unknown
    VerticalKind vertical = VerticalKind::Sigma;
    std::vector<float> levels;
    std::vector<float> depth;

    std::size_t columnCount() const { return std::size_t(nx) * std::size_t(ny); }
    std::size_t voxelCount() const { return columnCount() * std::size_t(nk); }
    std::size_t columnIndex(int i, int j) const { return std::size_t(j) * nx + i; }
    /// Voxel index: x fastest, then y, then k (k = 0 at the surface).
    std::size_t voxelIndex(int i, int j, int k) const {
        return (std::size_t(k) * ny + std::size_t(j)) * nx + i;
    }
    /// Deepest valid column depth (metres), 0 if none.
    float maxDepth() const {
        float m = 0.f;
        for (float h : depth)
            if (std::isfinite(h) && h > m) m = h;
        return m;
    }
};

/// One time step on a GridGeometry. values has voxelCount() entries in voxelIndex()
/// order; NaN means blank (fill, missing, masked, land or below the bed).
struct VolumeGrid {
    GridGeometry geometry;
    std::vector<float> values;
    double timeSeconds = 0.0;  // seconds since 1970-01-01T00:00:00Z (proleptic Gregorian)
    std::string timeLabel;     // ISO 8601 as decoded from the file
};

/// docs/method.md §2: the automatic vertical exaggeration draws the deepest point at 4 % of the
/// lake's longest horizontal extent. Returns 1 for a grid without depth.
inline float automaticExaggeration(const GridGeometry &g) {
    const float extent = std::max(float(g.nx) * g.dx, float(g.ny) * g.dy);
    const float h = g.maxDepth();
    return h > 0.f ? 0.04f * extent / h : 1.f;
}

std::ostream &operator<<(std::ostream &os, const GridGeometry &g);

}  // namespace lakecast
