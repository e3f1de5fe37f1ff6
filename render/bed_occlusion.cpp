#include "render/bed_occlusion.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>

#include "render/volume.h"

namespace lakecast {

namespace {
std::atomic<std::uint64_t> nextOcclusionId{1};
constexpr float kTwoPi = 6.28318530717958647692f;

/// Volume::depthAt, without the renormalising division where all four columns are wet
/// (the same bilinear depth to float rounding): the occlusion samples it 512 times a column.
float wetDepth(const detail::VolumeView &v, float x, float y) {
    float fi, fj;
    if (!detail::columnCoords(v, x, y, fi, fj)) return detail::nanValue();
    const int i0 = std::min(int(fi), std::max(v.nx - 2, 0)), i1 = std::min(i0 + 1, v.nx - 1);
    const int j0 = std::min(int(fj), std::max(v.ny - 2, 0)), j1 = std::min(j0 + 1, v.ny - 1);
    const float h00 = v.depth[j0 * v.nx + i0], h10 = v.depth[j0 * v.nx + i1],
                h01 = v.depth[j1 * v.nx + i0], h11 = v.depth[j1 * v.nx + i1];
    if (!(h00 == h00 && h10 == h10 && h01 == h01 && h11 == h11))
        return detail::bilinearDepth(v, fi, fj);
    const float ti = fi - float(i0), tj = fj - float(j0);
    return (1.f - tj) * ((1.f - ti) * h00 + ti * h10) + tj * ((1.f - ti) * h01 + ti * h11);
}
}  // namespace

BedOcclusion::BedOcclusion(const Volume &volume, float strength, float relief, float radius)
    : m_nx(volume.grid().nx),
      m_ny(volume.grid().ny),
      m_x0(volume.grid().x0),
      m_y0(volume.grid().y0),
      m_invDx(1.f / volume.grid().dx),
      m_invDy(1.f / volume.grid().dy),
      m_strength(strength),
      m_id(nextOcclusionId++) {
    if (!(strength >= 0.f)) throw std::invalid_argument("BedOcclusion: negative strength");
    const GridGeometry &g = volume.grid();
    const float cell = std::max(g.dx, g.dy);
    const float extent = std::max(float(g.nx) * g.dx, float(g.ny) * g.dy);
    m_radius = radius > 0.f ? radius : std::max(0.05f * extent, 2.f * cell);
    // Samples about half a cell apart along each direction, at most 32
    const int steps = std::clamp(int(std::ceil(2.f * m_radius / std::min(g.dx, g.dy))), 4, 32);
    const float scale = volume.exaggeration() * std::max(relief, 0.f);
    float cosA[kDirections], sinA[kDirections];
    for (int d = 0; d < kDirections; ++d) {
        const float a = kTwoPi * (float(d) + 0.5f) / float(kDirections);
        cosA[d] = std::cos(a);
        sinA[d] = std::sin(a);
    }
    // Per step: the distance t, 1 / t and the fade 1 - (t / radius)^2
    float dist[33], invDist[33], fade[33];
    for (int s = 1; s <= steps; ++s) {
        dist[s] = m_radius * float(s) / float(steps);
        invDist[s] = 1.f / dist[s];
        const float u = dist[s] / m_radius;
        fade[s] = 1.f - u * u;
    }
    const detail::VolumeView &view = volume.view();
    m_open.assign(g.columnCount(), 1.f);
    m_factor.assign(g.columnCount(), std::nanf(""));
    tbb::parallel_for(0, g.ny, [&](int j) {
        for (int i = 0; i < g.nx; ++i) {
            const float h0 = g.depth[g.columnIndex(i, j)];
            if (!std::isfinite(h0)) continue;  // land
            const float x = g.x0 + float(i) * g.dx, y = g.y0 + float(j) * g.dy;
            const float z0 = -scale * h0;
            // The bed's own slope at the centre (central differences half a cell either
            // side, one-sided next to land): only relief above the tangent plane occludes
            auto height = [&](float px, float py) {
                const float h = wetDepth(view, px, py);
                return std::isfinite(h) ? -scale * h : 0.f;  // land: the rim
            };
            auto slope = [&](float ex, float ey, float step) {
                const float hm = volume.depthAt(x - ex, y - ey),
                            hp = volume.depthAt(x + ex, y + ey);
                const bool m = std::isfinite(hm), pp = std::isfinite(hp);
                if (m && pp) return -scale * (hp - hm) / (2.f * step);
                if (pp) return -scale * (hp - h0) / step;
                if (m) return -scale * (h0 - hm) / step;
                return 0.f;
            };
            const float gx = slope(0.5f * g.dx, 0.f, 0.5f * g.dx);
            const float gy = slope(0.f, 0.5f * g.dy, 0.5f * g.dy);
            float sum = 0.f;
            for (int d = 0; d < kDirections; ++d) {
                const float tanT = gx * cosA[d] + gy * sinA[d];  // the tangent's elevation
                float best = 0.f;  // the horizon's rise above the tangent (tan), weighted
                for (int s = 1; s <= steps; ++s) {
                    const float t = dist[s];
                    const float z = height(x + t * cosA[d], y + t * sinA[d]);
                    best = std::max(best, ((z - z0) * invDist[s] - tanT) * fade[s]);
                }
                const float tanH = tanT + best;
                // sin of the horizon angle minus sin of the tangent's
                sum += tanH / std::sqrt(1.f + tanH * tanH) - tanT / std::sqrt(1.f + tanT * tanT);
            }
            const float open = std::clamp(1.f - sum / float(kDirections), 0.f, 1.f);
            m_open[g.columnIndex(i, j)] = open;
            m_factor[g.columnIndex(i, j)] = strength == 0.f ? 1.f : std::pow(open, strength);
        }
    });
}

float BedOcclusion::factorAt(float x, float y) const {
    if (m_nx < 1 || m_ny < 1) return 1.f;
    const float fi = std::clamp((x - m_x0) * m_invDx, 0.f, float(m_nx - 1));
    const float fj = std::clamp((y - m_y0) * m_invDy, 0.f, float(m_ny - 1));
    const int i0 = std::min(int(fi), std::max(m_nx - 2, 0)), i1 = std::min(i0 + 1, m_nx - 1);
    const int j0 = std::min(int(fj), std::max(m_ny - 2, 0)), j1 = std::min(j0 + 1, m_ny - 1);
    const float ti = fi - float(i0), tj = fj - float(j0);
    const float *r0 = &m_factor[std::size_t(j0) * m_nx], *r1 = &m_factor[std::size_t(j1) * m_nx];
    const float f00 = r0[i0], f10 = r0[i1], f01 = r1[i0], f11 = r1[i1];
    if (f00 == f00 && f10 == f10 && f01 == f01 && f11 == f11)  // all four columns wet
        return std::clamp((1.f - tj) * ((1.f - ti) * f00 + ti * f10) +
                              tj * ((1.f - ti) * f01 + ti * f11),
                          0.f, 1.f);
    const float f[4] = {f00, f10, f01, f11};
    const float w[4] = {(1.f - ti) * (1.f - tj), ti * (1.f - tj), (1.f - ti) * tj, ti * tj};
    float sum = 0.f, weight = 0.f;
    for (int c = 0; c < 4; ++c)
        if (f[c] == f[c] && w[c] > 0.f) {
            sum += w[c] * f[c];
            weight += w[c];
        }
    return weight > 0.f ? std::clamp(sum / weight, 0.f, 1.f) : 1.f;
}

}  // namespace lakecast
