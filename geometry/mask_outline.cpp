// mask_outline.cpp -- marching squares on a cell mask, ring linking, Chaikin smoothing.
#include "geometry/mask_outline.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "geometry/error.h"

namespace lakecast {

namespace {

/// Contour points live on lattice edges between padded samples; the key is the doubled
/// lattice coordinate (odd x: horizontal edge, odd y: vertical edge).
using Key = std::uint64_t;
Key key(int kx, int ky) { return (Key(std::uint32_t(kx)) << 32) | std::uint32_t(ky); }

std::vector<Ring> traceRings(const CellMask &m) {
    const int px = m.nx + 2, py = m.ny + 2;  // padded with land all round
    auto w = [&](int i, int j) -> bool {
        const int ci = i - 1, cj = j - 1;
        if (ci < 0 || cj < 0 || ci >= m.nx || cj >= m.ny) return false;
        return m.water[std::size_t(cj) * m.nx + ci] != 0;
    };
    // Directed segments with water on the left, start key -> end key.
    std::unordered_map<Key, Key> next;
    auto seg = [&](int ax, int ay, int bx, int by) { next[key(ax, ay)] = key(bx, by); };
    for (int j = 0; j + 1 < py; ++j)
        for (int i = 0; i + 1 < px; ++i) {
            // Corners: a (i,j) b (i+1,j) c (i+1,j+1) d (i,j+1); edge midpoints in doubled coords.
            const bool a = w(i, j), b = w(i + 1, j), c = w(i + 1, j + 1), d = w(i, j + 1);
            const int code = a | (b << 1) | (c << 2) | (d << 3);
            const int S[2] = {2 * i + 1, 2 * j}, E[2] = {2 * i + 2, 2 * j + 1},
                      N[2] = {2 * i + 1, 2 * j + 2}, W[2] = {2 * i, 2 * j + 1};
            // The table lists each segment water-on-the-right; store it reversed (water left).
            auto s = [&](const int *p, const int *q) { seg(q[0], q[1], p[0], p[1]); };
            switch (code) {
                case 0:
                case 15:
                    break;
                case 1:
                    s(W, S);
                    break;  // a
                case 2:
                    s(S, E);
                    break;  // b
                case 3:
                    s(W, E);
                    break;  // a b
                case 4:
                    s(E, N);
                    break;  // c
                case 5:
                    s(W, S);
                    s(E, N);
                    break;  // a c (kept apart)
                case 6:
                    s(S, N);
                    break;  // b c
                case 7:
                    s(W, N);
                    break;  // a b c
                case 8:
                    s(N, W);
                    break;  // d
                case 9:
                    s(N, S);
                    break;  // a d
                case 10:
                    s(S, E);
                    s(N, W);
                    break;  // b d (kept apart)
                case 11:
                    s(N, E);
                    break;  // a b d
                case 12:
                    s(E, W);
                    break;  // c d
                case 13:
                    s(E, S);
                    break;  // a c d
                case 14:
                    s(S, W);
                    break;  // b c d
            }
        }
    std::vector<Ring> rings;
    while (!next.empty()) {
        Ring r;
        const Key start = next.begin()->first;
        Key k = start;
        do {
            const int kx = int(std::uint32_t(k >> 32)), ky = int(std::uint32_t(k));
            // doubled padded lattice coordinate -> lake-local metres (padding offset 1)
            r.points.push_back({m.x0 + (kx * 0.5 - 1.0) * m.dx, m.y0 + (ky * 0.5 - 1.0) * m.dy});
            auto it = next.find(k);
            if (it == next.end()) break;  // cannot happen for a closed contour
            k = it->second;
            next.erase(it);
        } while (k != start);
        // Drop collinear points (long straight runs along the grid).
        std::vector<glm::dvec2> p;
        const std::size_t n = r.points.size();
        for (std::size_t q = 0; q < n; ++q) {
            const glm::dvec2 a = r.points[(q + n - 1) % n], b = r.points[q],
                             c = r.points[(q + 1) % n];
            const double cr = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
            if (std::abs(cr) > 1e-9 * m.dx * m.dy) p.push_back(b);
        }
        r.points = std::move(p);
        if (r.points.size() >= 3) rings.push_back(std::move(r));
    }
    return rings;
}

Ring chaikin(const Ring &r, int rounds) {
    Ring out = r;
    for (int k = 0; k < rounds; ++k) {
        Ring s;
        const std::size_t n = out.points.size();
        s.points.reserve(2 * n);
        for (std::size_t i = 0; i < n; ++i) {
            const glm::dvec2 a = out.points[i], b = out.points[(i + 1) % n];
            s.points.push_back(0.75 * a + 0.25 * b);
            s.points.push_back(0.25 * a + 0.75 * b);
        }
        out = std::move(s);
    }
    return out;
}

bool inRing(const Ring &r, glm::dvec2 p) {
    bool in = false;
    const std::size_t n = r.points.size();
    for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
        const glm::dvec2 a = r.points[i], b = r.points[j];
        if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y))
            in = !in;
    }
    return in;
}

}  // namespace

Shoreline outlineMask(const CellMask &m, int smoothing, double minCells) {
    if (m.nx <= 0 || m.ny <= 0 || m.water.size() != std::size_t(m.nx) * m.ny)
        throw Error("water mask: empty or inconsistent grid");
    const std::vector<Ring> rings = traceRings(m);
    const double cell = m.dx * m.dy;
    std::vector<Ring> outers, holes;
    for (const Ring &r : rings) {
        const double a = signedArea(r);
        if (a > 0.0) {
            if (a >= minCells * cell) outers.push_back(r);
        } else if (a < 0.0) {
            holes.push_back(r);
        }
    }
    if (outers.empty())
        throw Error(
            "water mask: no water columns to outline (every column is land / has no "
            "finite depth)");
    for (int rounds = std::max(smoothing, 0); rounds >= 0; --rounds) {
        Shoreline s;
        for (const Ring &o : outers) s.polygons.push_back(LakePolygon{chaikin(o, rounds), {}});
        for (const Ring &h : holes) {
            // The hole belongs to the smallest outer ring containing it.
            int best = -1;
            double bestArea = 0.0;
            for (std::size_t p = 0; p < outers.size(); ++p)
                if (inRing(outers[p], h.points[0])) {
                    const double a = signedArea(outers[p]);
                    if (best < 0 || a < bestArea) best = int(p), bestArea = a;
                }
            if (best >= 0) s.polygons[best].holes.push_back(chaikin(h, rounds));
        }
        try {
            validateShoreline(s, "water-mask outline");
            return s;
        } catch (const Error &) {
            if (rounds == 0) throw;
        }
    }
    throw Error("water mask: outline failed");
}

}  // namespace lakecast
