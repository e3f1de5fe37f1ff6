// render_fixtures.h -- small lakes and hand-made TF tables for the renderer tests.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <glm/vec3.hpp>
#include <limits>
#include <utility>
#include <vector>

#include "render/histogram.h"
#include "render/tf_table.h"
#include "render/volume_grid.h"

namespace lakecast::test {

inline float nan() { return std::numeric_limits<float>::quiet_NaN(); }

/// Uniform sigma levels (k + 0.5) / K.
inline std::vector<float> sigmaLevels(int nk) {
    std::vector<float> l(nk);
    for (int k = 0; k < nk; ++k) l[k] = (float(k) + 0.5f) / float(nk);
    return l;
}

/// nx x ny x nk grid, cell centres at x0 + i*dx, depth from depthFn(i, j) (NaN = land).
inline GridGeometry makeGrid(int nx, int ny, int nk, float dx, float dy,
                             const std::function<float(int, int)> &depthFn,
                             VerticalKind kind = VerticalKind::Sigma,
                             std::vector<float> levels = {}) {
    GridGeometry g;
    g.nx = nx;
    g.ny = ny;
    g.nk = nk;
    g.dx = dx;
    g.dy = dy;
    g.x0 = 0.5f * dx;
    g.y0 = 0.5f * dy;
    g.vertical = kind;
    g.levels = levels.empty() ? sigmaLevels(nk) : levels;
    g.depth.resize(g.columnCount());
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) g.depth[g.columnIndex(i, j)] = depthFn(i, j);
    return g;
}

/// A flat-bottomed box lake of depth h.
inline GridGeometry boxLake(int nx, int ny, int nk, float dx, float h) {
    return makeGrid(nx, ny, nk, dx, dx, [h](int, int) { return h; });
}

/// A bowl lake (elliptic, deepest hMax in the middle) with a round island of land columns.
inline GridGeometry islandLake(int nx, int ny, int nk, float dx, float hMax) {
    return makeGrid(nx, ny, nk, dx, dx, [=](int i, int j) {
        const float u = (float(i) + 0.5f) / float(nx) * 2.f - 1.f;
        const float v = (float(j) + 0.5f) / float(ny) * 2.f - 1.f;
        const float r2 = u * u + v * v;
        if (r2 >= 1.f) return nan();
        const float iu = u - 0.35f, iv = v - 0.1f;
        if (iu * iu + iv * iv < 0.04f) return nan();  // the island
        return 0.3f + (hMax - 0.3f) * (1.f - r2);
    });
}

/// values[voxelIndex] = fn(i, j, k) (NaN on land columns when landBlank).
inline std::vector<float> fillValues(const GridGeometry &g,
                                     const std::function<float(int, int, int)> &fn,
                                     bool landBlank = true) {
    std::vector<float> v(g.voxelCount());
    for (int k = 0; k < g.nk; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                const bool land = std::isnan(g.depth[g.columnIndex(i, j)]);
                v[g.voxelIndex(i, j, k)] = land && landBlank ? nan() : fn(i, j, k);
            }
    return v;
}

/// One bin, one colour, constant opacity alpha per refLength (no depth term).
inline TfTable constantTf(float alpha, glm::vec3 colour, float refLength) {
    TfTable tf;
    tf.lo = 0.f;
    tf.hi = 1.f;
    tf.bins = 1;
    tf.colBase = {0.f};
    tf.colSlope = {0.f};
    tf.wBase = {0.f};
    tf.wSlope = {0.f};
    tf.coloursLinear = {colour};
    tf.alphaMin = alpha;
    tf.alphaMax = alpha;
    tf.gamma = 1.f;
    tf.depthK = 0.f;
    tf.refLength = refLength;
    return tf;
}

/// A linear-TF-shaped table: N bins, P colours ramping blue -> green -> red, opacity
/// alphaMin..alphaMax linear in v, with depth attenuation depthK.
inline TfTable rampTf(float lo, float hi, float refLength, float depthK = 0.f, int bins = 10,
                      int colours = 64, float alphaMin = 0.05f, float alphaMax = 0.6f) {
    TfTable tf;
    tf.lo = lo;
    tf.hi = hi;
    tf.bins = bins;
    for (int i = 0; i < bins; ++i) {
        tf.colBase.push_back(float(i) * float(colours) / float(bins));
        tf.colSlope.push_back(float(colours) / float(bins));
        tf.wBase.push_back(float(i) / float(bins));
        tf.wSlope.push_back(1.f / float(bins));
    }
    for (int q = 0; q < colours; ++q) {
        const float u = (float(q) + 0.5f) / float(colours);
        tf.coloursLinear.push_back(u < 0.5f ? glm::vec3(0.f, 2.f * u, 1.f - 2.f * u)
                                            : glm::vec3(2.f * u - 1.f, 2.f - 2.f * u, 0.f));
    }
    tf.alphaMin = alphaMin;
    tf.alphaMax = alphaMax;
    tf.depthK = depthK;
    tf.refLength = refLength;
    return tf;
}

/// A histogram over [lo, hi] with these counts per bin.
inline Histogram histogramOf(double lo, double hi, std::vector<std::uint64_t> counts) {
    Histogram h;
    h.lo = lo;
    h.hi = hi;
    h.counts = std::move(counts);
    return h;
}

/// Like the demo lake: most voxels in a narrow low range, a long thin upper tail.
inline Histogram demoLikeHistogram(double lo = 10.53, double hi = 56.3) {
    return histogramOf(lo, hi, {230000, 120000, 30000, 9000, 3000, 900, 300, 90, 20, 5});
}

}  // namespace lakecast::test
