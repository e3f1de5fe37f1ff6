// volume_view.h -- the flat, pointer-only view of a Volume that the marchers sample, and the
// scalar reference sampler (docs/method.md §2). The Highway sampler implements exactly these steps.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace lakecast::detail {

/// Everything a sampler needs, as plain pointers (no ownership). Render space: x east,
/// y north (lake-local metres), z up, exaggerated (true depth d = -z * invExaggeration).
struct VolumeView {
    const float *values = nullptr;  // nx*ny*nk, x fastest, then y, then k; NaN = blank
    const float *depth = nullptr;   // nx*ny column depths H (true metres); NaN = land
    int nx = 0, ny = 0, nk = 0;
    float x0 = 0.f, y0 = 0.f;        // centre of cell (0, 0)
    float invDx = 1.f, invDy = 1.f;  // 1 / spacing
    float invExaggeration = 1.f;
    bool sigma = true;
    // Layer centres: sigma fractions (sigma grids) or true depths in metres (z-level),
    // increasing with k. `levelLut` maps a uniform bin of [levels[0], levels[nk-1]] to the
    // lowest segment that can hold it; `levelLutExtra` bounds the forward steps needed.
    const float *levels = nullptr;
    const int *levelLut = nullptr;
    int levelLutSize = 0;
    int levelLutExtra = 0;
    float levelLutScale = 0.f;  // bins per level unit
    // Sampling box (render space), slightly widened so rounding at a face does not lose
    // a sample; points outside are transparent.
    float boxLo[3] = {0.f, 0.f, 0.f}, boxHi[3] = {0.f, 0.f, 0.f};
    // The render grid the marchers sample (docs/method.md §2, "Render grid"): the nx x ny
    // columns (stored as rnx x rny >= 2 x 2, a single column or row repeated), nz >= 2 nodes
    // regular in render z at z = -kz / invDz (kz = 0 at the surface), x fastest, then y, then
    // kz. Blank (NaN) only where no water value could be filled in.
    const float *render = nullptr;
    int rnx = 0, rny = 0, nz = 0;
    float invDz = 1.f;
};

inline float nanValue() { return std::numeric_limits<float>::quiet_NaN(); }

/// Continuous layer coordinate of a level value s (sigma or depth): the inverse of the
/// piecewise-linear table levels[k], clamped to the first / last centre.
inline float invertLevels(const VolumeView &v, float s) {
    if (v.nk <= 1) return 0.f;
    const float first = v.levels[0], last = v.levels[v.nk - 1];
    s = std::min(std::max(s, first), last);
    int b = int((s - first) * v.levelLutScale);
    b = std::min(std::max(b, 0), v.levelLutSize - 1);
    int m = v.levelLut[b];
    for (int step = 0; step < v.levelLutExtra; ++step)
        if (s >= v.levels[m + 1] && m < v.nk - 2) ++m;
    return float(m) + (s - v.levels[m]) / (v.levels[m + 1] - v.levels[m]);
}

/// Bilinear column depth H at continuous column coordinates (fi, fj), already clamped to
/// [0, n-1], renormalised over the non-land corners; NaN if all four are land.
inline float bilinearDepth(const VolumeView &v, float fi, float fj) {
    const int i0 = std::min(int(fi), std::max(v.nx - 2, 0)), i1 = std::min(i0 + 1, v.nx - 1);
    const int j0 = std::min(int(fj), std::max(v.ny - 2, 0)), j1 = std::min(j0 + 1, v.ny - 1);
    const float ti = fi - float(i0), tj = fj - float(j0);
    const float h[4] = {v.depth[j0 * v.nx + i0], v.depth[j0 * v.nx + i1], v.depth[j1 * v.nx + i0],
                        v.depth[j1 * v.nx + i1]};
    const float w[4] = {(1 - ti) * (1 - tj), ti * (1 - tj), (1 - ti) * tj, ti * tj};
    float sum = 0.f, wsum = 0.f;
    for (int c = 0; c < 4; ++c)
        if (!std::isnan(h[c])) {
            sum += w[c] * h[c];
            wsum += w[c];
        }
    return wsum > 0.f ? sum / wsum : nanValue();
}

/// Column coordinates of a render-space point; false (transparent) outside the box or over
/// a land column (the column whose cell holds the point has no depth).
inline bool columnCoords(const VolumeView &v, float x, float y, float &fi, float &fj) {
    if (!(x >= v.boxLo[0] && x <= v.boxHi[0] && y >= v.boxLo[1] && y <= v.boxHi[1])) return false;
    fi = std::min(std::max((x - v.x0) * v.invDx, 0.f), float(v.nx - 1));
    fj = std::min(std::max((y - v.y0) * v.invDy, 0.f), float(v.ny - 1));
    const int ci = int(fi + 0.5f), cj = int(fj + 0.5f);
    return !std::isnan(v.depth[cj * v.nx + ci]);
}

/// The scalar reference sampler: NaN when transparent (outside, land, all corners blank).
inline float sampleVolume(const VolumeView &v, float x, float y, float z) {
    float fi, fj;
    if (!columnCoords(v, x, y, fi, fj)) return nanValue();
    if (!(z >= v.boxLo[2] && z <= v.boxHi[2])) return nanValue();
    const float d = std::max(-z * v.invExaggeration, 0.f);  // true depth, metres
    float fk;
    if (v.sigma) {
        const float h = bilinearDepth(v, fi, fj);
        fk = invertLevels(v, h > 0.f ? d / h : 0.f);
    } else {
        fk = invertLevels(v, d);
    }
    const int i0 = std::min(int(fi), std::max(v.nx - 2, 0)), i1 = std::min(i0 + 1, v.nx - 1);
    const int j0 = std::min(int(fj), std::max(v.ny - 2, 0)), j1 = std::min(j0 + 1, v.ny - 1);
    const int k0 = std::min(int(fk), std::max(v.nk - 2, 0)), k1 = std::min(k0 + 1, v.nk - 1);
    const float ti = fi - float(i0), tj = fj - float(j0), tk = fk - float(k0);
    const long plane = long(v.nx) * v.ny;
    const long base0 = k0 * plane, base1 = k1 * plane;
    const long r00 = long(j0) * v.nx, r01 = long(j1) * v.nx;
    const float c[8] = {v.values[base0 + r00 + i0], v.values[base0 + r00 + i1],
                        v.values[base0 + r01 + i0], v.values[base0 + r01 + i1],
                        v.values[base1 + r00 + i0], v.values[base1 + r00 + i1],
                        v.values[base1 + r01 + i0], v.values[base1 + r01 + i1]};
    const float wi[2] = {1 - ti, ti}, wj[2] = {1 - tj, tj}, wk[2] = {1 - tk, tk};
    float sum = 0.f, wsum = 0.f;
    for (int n = 0; n < 8; ++n) {
        if (std::isnan(c[n])) continue;
        const float w = wi[n & 1] * wj[(n >> 1) & 1] * wk[n >> 2];
        sum += w * c[n];
        wsum += w;
    }
    return wsum > 0.f ? sum / wsum : nanValue();
}

/// The marchers' sampler on the render grid: plain trilinear (no renormalisation; blanks were
/// filled when the grid was built), coordinates clamped to the first / last node; NaN outside
/// the box or where a corner is still blank. The Highway sampler evaluates the same
/// expressions in the same order.
inline float sampleRender(const VolumeView &v, float x, float y, float z) {
    if (!(x >= v.boxLo[0] && x <= v.boxHi[0] && y >= v.boxLo[1] && y <= v.boxHi[1] &&
          z >= v.boxLo[2] && z <= v.boxHi[2]))
        return nanValue();
    const float fi = std::min(std::max((x - v.x0) * v.invDx, 0.f), float(v.nx - 1));
    const float fj = std::min(std::max((y - v.y0) * v.invDy, 0.f), float(v.ny - 1));
    const float fk = std::min(std::max(-z * v.invDz, 0.f), float(v.nz - 1));
    const int i0 = std::min(int(fi), v.rnx - 2);
    const int j0 = std::min(int(fj), v.rny - 2);
    const int k0 = std::min(int(fk), v.nz - 2);
    const long sj = v.rnx, sk = long(v.rnx) * v.rny;
    const float ti = fi - float(i0), tj = fj - float(j0), tk = fk - float(k0);
    const float *c = v.render + long(k0) * sk + long(j0) * sj + i0;
    const float c00 = c[0] + ti * (c[1] - c[0]);
    const float c01 = c[sj] + ti * (c[sj + 1] - c[sj]);
    const float c10 = c[sk] + ti * (c[sk + 1] - c[sk]);
    const float c11 = c[sk + sj] + ti * (c[sk + sj + 1] - c[sk + sj]);
    const float c0 = c00 + tj * (c01 - c00);
    const float c1 = c10 + tj * (c11 - c10);
    return c0 + tk * (c1 - c0);
}

}  // namespace lakecast::detail
