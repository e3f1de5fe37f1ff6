// triangle_grid.cpp -- the 2-D grid of triangles and its DDA closest-hit query.
#include "geometry/triangle_grid.h"

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <limits>

namespace lakecast {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
/// Mean triangle references per cell the grid is sized for.
constexpr double kTrianglesPerCell = 1.0;

/// The ray in its sheared frame: kz the dominant axis of d, (kx, ky) the other two
/// (swapped when d[kz] < 0 to keep the winding), and the shear that maps d to (0, 0, 1).
struct Shear {
    int kx, ky, kz;
    float sx, sy, sz;
    Shear(const glm::vec3 &d, const glm::vec3 &inv) {
        const glm::vec3 a = glm::abs(d);
        kz = a.x > a.y ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
        kx = (kz + 1) % 3;
        ky = (kx + 1) % 3;
        if (d[kz] < 0.f) std::swap(kx, ky);
        sz = inv[kz];
        sx = d[kx] * sz;
        sy = d[ky] * sz;
    }
};

/// Edge functions of a shared edge are equal and opposite only when evaluated the same way:
/// a reference whose float edge functions include an exact 0 is decided again in double.
inline float intersectDouble(const Shear &s, const glm::vec3 &o, const glm::vec3 *v) noexcept {
    double x[3], y[3], z[3];
    for (int k = 0; k < 3; ++k) {
        const glm::vec3 a = v[k] - o;
        x[k] = double(a[s.kx] - s.sx * a[s.kz]);
        y[k] = double(a[s.ky] - s.sy * a[s.kz]);
        z[k] = double(s.sz * a[s.kz]);
    }
    const double u = x[2] * y[1] - y[2] * x[1], v_ = x[0] * y[2] - y[0] * x[2],
                 w = x[1] * y[0] - y[1] * x[0];
    if ((u < 0 || v_ < 0 || w < 0) && (u > 0 || v_ > 0 || w > 0)) return kNaN;
    const double det = u + v_ + w;
    if (det == 0) return kNaN;
    return float((u * z[0] + v_ * z[1] + w * z[2]) / det);
}

}  // namespace

TriangleGrid::TriangleGrid(const std::vector<glm::vec3> &vertices,
                           const std::vector<std::uint32_t> &indices) {
    const std::size_t n = indices.size() / 3;
    if (n == 0) return;
    m_lo = glm::vec3(kInf);
    m_hi = glm::vec3(-kInf);
    for (std::uint32_t i : indices) {
        m_lo = glm::min(m_lo, vertices[i]);
        m_hi = glm::max(m_hi, vertices[i]);
    }
    const float wx = std::max(m_hi.x - m_lo.x, 1e-6f), wy = std::max(m_hi.y - m_lo.y, 1e-6f);
    const double cells = std::max(1.0, double(n) / kTrianglesPerCell);
    m_nx = std::clamp(int(std::ceil(std::sqrt(cells * wx / wy))), 1, 4096);
    m_ny = std::clamp(int(std::ceil(cells / m_nx)), 1, 4096);
    m_cellX = wx / float(m_nx);
    m_cellY = wy / float(m_ny);
    const float extent =
        std::max({std::fabs(m_lo.x), std::fabs(m_hi.x), std::fabs(m_lo.y), std::fabs(m_hi.y),
                  std::fabs(m_lo.z), std::fabs(m_hi.z), wx, wy});
    // Bins are widened so that a triangle near a cell boundary is in both cells: the DDA's
    // cell boundaries and the ray points are rounded (a few ulp of the coordinates).
    const float margin = 1e-3f * std::min(m_cellX, m_cellY) + 4e-6f * extent;
    m_zMargin = 1e-5f * std::max(m_hi.z - m_lo.z, 1e-6f) + 4e-6f * extent;

    auto cellRange = [&](std::size_t t, int &x0, int &x1, int &y0, int &y1) {  // bbox cells
        glm::vec3 lo = vertices[indices[3 * t]], hi = lo;
        for (int c = 1; c < 3; ++c) {
            lo = glm::min(lo, vertices[indices[3 * t + c]]);
            hi = glm::max(hi, vertices[indices[3 * t + c]]);
        }
        x0 = std::clamp(int(std::floor((lo.x - margin - m_lo.x) / m_cellX)), 0, m_nx - 1);
        x1 = std::clamp(int(std::floor((hi.x + margin - m_lo.x) / m_cellX)), 0, m_nx - 1);
        y0 = std::clamp(int(std::floor((lo.y - margin - m_lo.y) / m_cellY)), 0, m_ny - 1);
        y1 = std::clamp(int(std::floor((hi.y + margin - m_lo.y) / m_cellY)), 0, m_ny - 1);
    };
    // The part of triangle t over cell (x, y) widened by the margin: false if none, else
    // its z range (the triangle clipped to the cell's column).
    auto overlap = [&](std::size_t t, int x, int y, float &zLo, float &zHi) {
        glm::vec3 poly[2][9];
        int count = 3;
        for (int c = 0; c < 3; ++c) poly[0][c] = vertices[indices[3 * t + c]];
        const float bound[4] = {
            m_lo.x + float(x) * m_cellX - margin, m_lo.x + float(x + 1) * m_cellX + margin,
            m_lo.y + float(y) * m_cellY - margin, m_lo.y + float(y + 1) * m_cellY + margin};
        int cur = 0;
        for (int side = 0; side < 4 && count > 0; ++side) {
            const int axis = side / 2;
            const float sign = side % 2 ? -1.f : 1.f;  // keep sign * (p[axis] - bound) >= 0
            const glm::vec3 *in = poly[cur];
            glm::vec3 *out = poly[1 - cur];
            int m = 0;
            for (int i = 0; i < count; ++i) {
                const glm::vec3 &a = in[i], &b = in[(i + 1) % count];
                const float da = sign * (a[axis] - bound[side]),
                            db = sign * (b[axis] - bound[side]);
                if (da >= 0.f) out[m++] = a;
                if ((da >= 0.f) != (db >= 0.f)) out[m++] = a + (da / (da - db)) * (b - a);
            }
            count = m;
            cur = 1 - cur;
        }
        if (count == 0) return false;
        zLo = kInf;
        zHi = -kInf;
        for (int i = 0; i < count; ++i) {
            zLo = std::min(zLo, poly[cur][i].z);
            zHi = std::max(zHi, poly[cur][i].z);
        }
        return true;
    };
    const std::size_t nc = std::size_t(m_nx) * std::size_t(m_ny);
    m_cellStart.assign(nc + 1, 0);
    m_zLo.assign(nc, kInf);
    m_zHi.assign(nc, -kInf);
    // Calls fn(t, cell, zLo, zHi) for every triangle t and every cell its clipped part meets
    const auto forEachOverlap = [&](auto &&fn) {
        for (std::size_t t = 0; t < n; ++t) {
            int x0, x1, y0, y1;
            cellRange(t, x0, x1, y0, y1);
            for (int y = y0; y <= y1; ++y)
                for (int x = x0; x <= x1; ++x) {
                    float zLo, zHi;
                    if (overlap(t, x, y, zLo, zHi)) fn(t, std::size_t(y) * m_nx + x, zLo, zHi);
                }
        }
    };
    forEachOverlap([&](std::size_t, std::size_t c, float zLo, float zHi) {
        ++m_cellStart[c + 1];
        m_zLo[c] = std::min(m_zLo[c], zLo);
        m_zHi[c] = std::max(m_zHi[c], zHi);
    });
    for (std::size_t c = 0; c < nc; ++c) m_cellStart[c + 1] += m_cellStart[c];
    std::vector<std::uint32_t> fill(m_cellStart.begin(), m_cellStart.end() - 1);
    std::vector<std::uint32_t> refs(m_cellStart[nc]);  // triangle number per reference
    forEachOverlap([&](std::size_t t, std::size_t c, float, float) {
        refs[fill[c]++] = std::uint32_t(t);
    });
    // Each cell's references padded to whole blocks of kLanes; NaN vertices never hit.
    std::vector<std::uint32_t> start(nc + 1, 0);
    for (std::size_t c = 0; c < nc; ++c) {
        const std::uint32_t k = m_cellStart[c + 1] - m_cellStart[c];
        start[c + 1] = start[c] + (k + kLanes - 1) / kLanes * kLanes;
    }
    m_prim.assign(start[nc], ~0u);
    m_blocks.assign(std::size_t(start[nc]) * 9, kNaN);
    for (std::size_t c = 0; c < nc; ++c)
        for (std::uint32_t i = 0; i < m_cellStart[c + 1] - m_cellStart[c]; ++i) {
            const std::uint32_t r = start[c] + i, tri = refs[m_cellStart[c] + i];
            m_prim[r] = tri;
            float *blk = &m_blocks[std::size_t(r / kLanes) * 9 * kLanes];
            for (int k = 0; k < 3; ++k) {
                const glm::vec3 &v = vertices[indices[3 * tri + k]];
                for (int a = 0; a < 3; ++a) blk[(3 * k + a) * kLanes + r % kLanes] = v[a];
            }
        }
    m_cellStart = std::move(start);
}

bool TriangleGrid::closestHit(const glm::vec3 &o, const glm::vec3 &d, float tnear, float tfar,
                              GridHit &hit) const noexcept {
    if (m_prim.empty() || !(tnear <= tfar)) return false;
    const glm::vec3 inv = 1.f / d;  // +-inf on an axis d does not move along
    // Clip to the grid's box (widened like the bins).
    float t0 = tnear, t1 = tfar;
    const glm::vec3 pad(m_cellX * 1e-3f + m_zMargin, m_cellY * 1e-3f + m_zMargin, m_zMargin);
    for (int a = 0; a < 3; ++a) {
        const float lo = m_lo[a] - pad[a], hi = m_hi[a] + pad[a];
        if (d[a] == 0.f) {
            if (o[a] < lo || o[a] > hi) return false;
            continue;
        }
        float ta = (lo - o[a]) * inv[a], tb = (hi - o[a]) * inv[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    }
    if (!(t0 <= t1)) return false;

    const glm::vec3 p = o + t0 * d;
    int ix = std::clamp(int((p.x - m_lo.x) / m_cellX), 0, m_nx - 1);
    int iy = std::clamp(int((p.y - m_lo.y) / m_cellY), 0, m_ny - 1);
    const int stepX = d.x > 0.f ? 1 : (d.x < 0.f ? -1 : 0);
    const int stepY = d.y > 0.f ? 1 : (d.y < 0.f ? -1 : 0);
    float tMaxX = kInf, tMaxY = kInf, tDeltaX = kInf, tDeltaY = kInf;
    if (stepX != 0) {
        tMaxX = (m_lo.x + float(ix + (stepX > 0)) * m_cellX - o.x) * inv.x;
        tDeltaX = m_cellX * std::fabs(inv.x);
    }
    if (stepY != 0) {
        tMaxY = (m_lo.y + float(iy + (stepY > 0)) * m_cellY - o.y) * inv.y;
        tDeltaY = m_cellY * std::fabs(inv.y);
    }

    const Shear s(d, inv);
    int off[9];  // block offsets of the sheared coordinates (x, y, z of v0, v1, v2)
    for (int k = 0; k < 3; ++k) {
        off[3 * k] = (3 * k + s.kx) * kLanes;
        off[3 * k + 1] = (3 * k + s.ky) * kLanes;
        off[3 * k + 2] = (3 * k + s.kz) * kLanes;
    }
    const float ox = o[s.kx], oy = o[s.ky], oz = o[s.kz];
    const float sx = s.sx, sy = s.sy, sz = s.sz;
    float best = tfar;
    std::uint32_t bestRef = ~0u;
    float ta = t0;
    alignas(64) float tHit[kLanes];
    alignas(64) int edge[kLanes];
    for (;;) {
        const float tb = std::min({tMaxX, tMaxY, t1});
        const std::size_t cell = std::size_t(iy) * m_nx + ix;
        const float za = o.z + ta * d.z, zb = o.z + tb * d.z;
        if (std::min(za, zb) <= m_zHi[cell] + m_zMargin &&
            std::max(za, zb) >= m_zLo[cell] - m_zMargin) {
            for (std::uint32_t b0 = m_cellStart[cell], e = m_cellStart[cell + 1]; b0 < e;
                 b0 += kLanes) {
                const float *blk = &m_blocks[std::size_t(b0 / kLanes) * 9 * kLanes];
                const float *x0 = blk + off[0], *y0 = blk + off[1], *z0 = blk + off[2];
                const float *x1 = blk + off[3], *y1 = blk + off[4], *z1 = blk + off[5];
                const float *x2 = blk + off[6], *y2 = blk + off[7], *z2 = blk + off[8];
                int candidates = 0;
                for (int r = 0; r < kLanes; ++r) {  // vectorised: no branches
                    const float az = z0[r] - oz, bz = z1[r] - oz, cz = z2[r] - oz;
                    const float ax = (x0[r] - ox) - sx * az, ay = (y0[r] - oy) - sy * az;
                    const float bx = (x1[r] - ox) - sx * bz, by = (y1[r] - oy) - sy * bz;
                    const float cx = (x2[r] - ox) - sx * cz, cy = (y2[r] - oy) - sy * cz;
                    const float u = cx * by - cy * bx, v = ax * cy - ay * cx, w = bx * ay - by * ax;
                    const bool neg = (u < 0.f) | (v < 0.f) | (w < 0.f);
                    const bool pos = (u > 0.f) | (v > 0.f) | (w > 0.f);
                    const float det = u + v + w;
                    const int onEdge = (u == 0.f) | (v == 0.f) | (w == 0.f);
                    const int inside = !(neg & pos) & (det != 0.f);
                    edge[r] = onEdge;
                    tHit[r] = inside ? sz * (u * az + v * bz + w * cz) / det : kNaN;
                    candidates += inside | onEdge;
                }
                if (candidates == 0) continue;  // the usual case: every lane missed
                for (int r = 0; r < kLanes; ++r) {
                    float t = tHit[r];
                    const std::uint32_t ref = b0 + std::uint32_t(r);
                    if (edge[r]) {
                        glm::vec3 w[3];  // back from the sheared axes to x, y, z
                        for (int k = 0; k < 3; ++k) {
                            w[k][s.kx] = blk[off[3 * k] + r];
                            w[k][s.ky] = blk[off[3 * k + 1] + r];
                            w[k][s.kz] = blk[off[3 * k + 2] + r];
                        }
                        t = intersectDouble(s, o, w);
                    }
                    // The nearest; ties go to the lower triangle number (deterministic).
                    if (t >= tnear &&
                        (t < best ||
                         (t == best && (bestRef == ~0u || m_prim[ref] < m_prim[bestRef])))) {
                        best = t;
                        bestRef = ref;
                    }
                }
            }
        }
        if (bestRef != ~0u && best <= tb) break;
        if (tb >= t1) break;
        if (tMaxX < tMaxY) {
            ix += stepX;
            if (ix < 0 || ix >= m_nx) break;
            ta = tMaxX;
            tMaxX += tDeltaX;
        } else {
            iy += stepY;
            if (iy < 0 || iy >= m_ny) break;
            ta = tMaxY;
            tMaxY += tDeltaY;
        }
    }
    if (bestRef == ~0u) return false;
    glm::vec3 v[3];
    const float *blk = &m_blocks[std::size_t(bestRef / kLanes) * 9 * kLanes];
    for (int k = 0; k < 3; ++k)
        for (int a = 0; a < 3; ++a) v[k][a] = blk[(3 * k + a) * kLanes + bestRef % kLanes];
    hit.t = best;
    hit.dn = glm::dot(d, glm::cross(v[1] - v[0], v[2] - v[0]));
    hit.prim = m_prim[bestRef];
    return true;
}

}  // namespace lakecast
