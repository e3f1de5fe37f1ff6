// unstructured_mesh.cpp -- mesh boundary rings, grid choice, rasterisation, column remap.
#include "src/io/unstructured_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/common.hpp>
#include <limits>
#include <map>
#include <unordered_map>

#include "geometry/error.h"
#include "geometry/math_constants.h"

namespace lakecast {
namespace {

double triArea2(const glm::dvec2 &a, const glm::dvec2 &b, const glm::dvec2 &c) {
    return (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
}

std::uint64_t edgeKey(int a, int b) {
    if (a > b) std::swap(a, b);
    return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

bool pointInRing(const Ring &r, glm::dvec2 p) {
    bool in = false;
    const auto &q = r.points;
    for (std::size_t i = 0, j = q.size() - 1; i < q.size(); j = i++)
        if ((q[i].y > p.y) != (q[j].y > p.y) &&
            p.x < (q[j].x - q[i].x) * (p.y - q[i].y) / (q[j].y - q[i].y) + q[i].x)
            in = !in;
    return in;
}

}  // namespace

std::size_t orientCounterClockwise(UnstructuredMesh &m, std::size_t *degenerate) {
    std::size_t flipped = 0, zero = 0;
    for (auto &t : m.triangles) {
        const double a = triArea2(m.nodes[t[0]], m.nodes[t[1]], m.nodes[t[2]]);
        if (a < 0) {
            std::swap(t[1], t[2]);
            ++flipped;
        } else if (!(a > 0)) {
            ++zero;
        }
    }
    if (degenerate) *degenerate = zero;
    return flipped;
}

Shoreline meshBoundary(const UnstructuredMesh &m, std::string *note) {
    // Edge use counts; a boundary edge keeps the direction it has in its (CCW) triangle.
    struct EdgeUse {
        int count = 0, from = 0, to = 0, tri = 0;
    };
    std::unordered_map<std::uint64_t, EdgeUse> edges;
    edges.reserve(m.triangles.size() * 2);
    for (std::size_t t = 0; t < m.triangles.size(); ++t)
        for (int e = 0; e < 3; ++e) {
            const int a = m.triangles[t][e], b = m.triangles[t][(e + 1) % 3];
            EdgeUse &u = edges[edgeKey(a, b)];
            if (++u.count > 2)
                throw Error("unstructured mesh: the edge between nodes " + std::to_string(a + 1) +
                            " and " + std::to_string(b + 1) +
                            " (1-based) is shared by more than two triangles (expected a "
                            "manifold mesh; face " +
                            std::to_string(m.triangleFace[t] + 1) + ")");
            u.from = a;
            u.to = b;
            u.tri = int(t);
        }
    struct Directed {
        int from, to;
        bool used = false;
    };
    std::vector<Directed> bnd;
    for (const auto &kv : edges)
        if (kv.second.count == 1) bnd.push_back({kv.second.from, kv.second.to});
    // Deterministic order (the hash map's is not).
    std::sort(bnd.begin(), bnd.end(), [](const Directed &a, const Directed &b) {
        return a.from != b.from ? a.from < b.from : a.to < b.to;
    });
    std::unordered_multimap<int, std::size_t> out;
    for (std::size_t e = 0; e < bnd.size(); ++e) out.emplace(bnd[e].from, e);

    std::vector<Ring> rings;
    std::vector<std::vector<int>> ringNodes;
    for (std::size_t s = 0; s < bnd.size(); ++s) {
        if (bnd[s].used) continue;
        std::vector<int> nodes;
        std::size_t e = s;
        for (;;) {
            bnd[e].used = true;
            nodes.push_back(bnd[e].from);
            const int at = bnd[e].to;
            if (at == bnd[s].from) break;
            // Next: the unused boundary edge leaving `at` first clockwise from the way back,
            // so a ring stays in its own water wedge where two rings meet at one node.
            const glm::dvec2 p = m.nodes[at];
            const glm::dvec2 back = m.nodes[bnd[e].from] - p;
            const double aBack = std::atan2(back.y, back.x);
            std::size_t best = std::size_t(-1);
            double bestTurn = std::numeric_limits<double>::infinity();
            const auto range = out.equal_range(at);
            for (auto it = range.first; it != range.second; ++it) {
                if (bnd[it->second].used && it->second != s) continue;
                const glm::dvec2 d = m.nodes[bnd[it->second].to] - p;
                double turn = aBack - std::atan2(d.y, d.x);
                while (turn <= 0) turn += 2 * kPi;
                while (turn > 2 * kPi) turn -= 2 * kPi;
                if (turn < bestTurn) {
                    bestTurn = turn;
                    best = it->second;
                }
            }
            if (best == std::size_t(-1) || (best == s && bnd[s].from != at))
                throw Error(
                    "unstructured mesh: the boundary edges do not close into rings at node " +
                    std::to_string(at + 1) + " (1-based)");
            if (best == s) break;
            e = best;
        }
        Ring r;
        for (int n : nodes) r.points.push_back(m.nodes[n]);
        rings.push_back(std::move(r));
        ringNodes.push_back(std::move(nodes));
    }

    // Nodes where rings touch (a pinch: two water wedges meet at one node): move the
    // node a thousandth of its shorter edge into its own wedge, so the rings stay simple.
    std::unordered_map<int, int> uses;
    for (const auto &rn : ringNodes)
        for (int n : rn) ++uses[n];
    std::size_t pinched = 0;
    for (std::size_t r = 0; r < rings.size(); ++r) {
        auto &pts = rings[r].points;
        const std::size_t n = pts.size();
        for (std::size_t i = 0; i < n; ++i) {
            if (uses[ringNodes[r][i]] < 2) continue;
            const glm::dvec2 p = m.nodes[ringNodes[r][i]];
            const glm::dvec2 a = m.nodes[ringNodes[r][(i + n - 1) % n]] - p;
            const glm::dvec2 b = m.nodes[ringNodes[r][(i + 1) % n]] - p;
            const double la = std::hypot(a.x, a.y), lb = std::hypot(b.x, b.y);
            glm::dvec2 d = a / la + b / lb;
            double ld = std::hypot(d.x, d.y);
            // The wedge (from b counter-clockwise to a) is reflex when a is clockwise of b.
            const bool reflex = (b.x * a.y - b.y * a.x) < 0;
            if (ld < 1e-12) {
                d = glm::dvec2(-b.y, b.x) / lb;
                ld = 1.0;
            }
            d /= ld;
            if (reflex) d = -d;
            pts[i] = p + d * (1e-3 * std::min(la, lb));
            ++pinched;
        }
    }

    // Outer rings (counter-clockwise) and islands (clockwise) assigned by containment.
    Shoreline s;
    std::vector<std::size_t> outerOf;
    std::vector<double> area(rings.size());
    for (std::size_t r = 0; r < rings.size(); ++r) area[r] = signedArea(rings[r]);
    std::map<std::size_t, std::size_t> polygonOf;
    for (std::size_t r = 0; r < rings.size(); ++r)
        if (area[r] > 0) {
            polygonOf[r] = s.polygons.size();
            s.polygons.push_back(LakePolygon{rings[r], {}});
        }
    for (std::size_t r = 0; r < rings.size(); ++r) {
        if (area[r] > 0) continue;
        std::size_t best = std::size_t(-1);
        for (const auto &kv : polygonOf)
            if (pointInRing(rings[kv.first], rings[r].points[0]) &&
                (best == std::size_t(-1) || area[kv.first] < area[best]))
                best = kv.first;
        if (best == std::size_t(-1))
            throw Error("unstructured mesh: a clockwise boundary ring (an island) of " +
                        std::to_string(rings[r].points.size()) +
                        " nodes lies inside no outer ring (expected the mesh's outer boundary "
                        "to enclose every island)");
        s.polygons[polygonOf[best]].holes.push_back(rings[r]);
    }
    if (note && pinched)
        *note = std::to_string(pinched) +
                " boundary node(s) where two rings touch were moved by 0.1 % of an edge into "
                "their own water";
    validateShoreline(s, "unstructured mesh boundary");
    return s;
}

double medianEdgeLength(const UnstructuredMesh &m) {
    std::unordered_map<std::uint64_t, double> len;
    len.reserve(m.triangles.size() * 2);
    for (const auto &t : m.triangles)
        for (int e = 0; e < 3; ++e) {
            const glm::dvec2 d = m.nodes[t[(e + 1) % 3]] - m.nodes[t[e]];
            len.emplace(edgeKey(t[e], t[(e + 1) % 3]), std::hypot(d.x, d.y));
        }
    if (len.empty()) return 0.0;
    std::vector<double> v;
    v.reserve(len.size());
    for (const auto &kv : len) v.push_back(kv.second);
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
}

std::size_t MeshRaster::inside() const {
    return std::size_t(
        std::count_if(triangle.begin(), triangle.end(), [](int t) { return t >= 0; }));
}

MeshRaster meshGrid(const UnstructuredMesh &m, double cell, std::size_t maxColumns,
                    std::string *why) {
    if (m.nodes.empty() || m.triangles.empty())
        throw Error("unstructured mesh: expected at least one triangle, found none");
    glm::dvec2 lo(std::numeric_limits<double>::infinity()), hi(-lo.x);
    for (const auto &t : m.triangles)
        for (int n : t) {
            lo = glm::min(lo, m.nodes[n]);
            hi = glm::max(hi, m.nodes[n]);
        }
    const double median = medianEdgeLength(m);
    std::string how;
    if (!(cell > 0)) {
        cell = 0.5 * median;
        how = "cell = median edge length / 2 (" + std::to_string(int(std::lround(median))) +
              " m / 2)";
    } else {
        how = "cell " + std::to_string(cell) + " m as asked";
    }
    if (!(cell > 0)) cell = std::max(hi.x - lo.x, hi.y - lo.y) / 64.0;
    const auto columns = [&](double c) {
        return (std::floor((hi.x - lo.x) / c) + 3) * (std::floor((hi.y - lo.y) / c) + 3);
    };
    if (columns(cell) > double(maxColumns)) {
        while (columns(cell) > double(maxColumns)) cell *= 1.05;
        how += ", enlarged to stay within " + std::to_string(maxColumns) + " columns";
    }
    MeshRaster r;
    r.dx = r.dy = cell;
    r.nx = int(std::floor((hi.x - lo.x) / cell)) + 3;
    r.ny = int(std::floor((hi.y - lo.y) / cell)) + 3;
    r.x0 = 0.5 * (lo.x + hi.x) - 0.5 * (r.nx - 1) * cell;
    r.y0 = 0.5 * (lo.y + hi.y) - 0.5 * (r.ny - 1) * cell;
    if (why) *why = how;
    return r;
}

void rasterizeMesh(const UnstructuredMesh &m, MeshRaster &r) {
    const std::size_t n = std::size_t(r.nx) * std::size_t(r.ny);
    r.triangle.assign(n, -1);
    r.weights.assign(n, {0.f, 0.f, 0.f});
    constexpr double kEps = 1e-9;
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
        const glm::dvec2 a = m.nodes[m.triangles[t][0]], b = m.nodes[m.triangles[t][1]],
                         c = m.nodes[m.triangles[t][2]];
        const double area = triArea2(a, b, c);
        if (!(std::abs(area) > 0)) continue;
        const glm::dvec2 lo = glm::min(a, glm::min(b, c)), hi = glm::max(a, glm::max(b, c));
        const int i0 = std::max(0, int(std::ceil((lo.x - r.x0) / r.dx - 1e-9)));
        const int i1 = std::min(r.nx - 1, int(std::floor((hi.x - r.x0) / r.dx + 1e-9)));
        const int j0 = std::max(0, int(std::ceil((lo.y - r.y0) / r.dy - 1e-9)));
        const int j1 = std::min(r.ny - 1, int(std::floor((hi.y - r.y0) / r.dy + 1e-9)));
        for (int j = j0; j <= j1; ++j)
            for (int i = i0; i <= i1; ++i) {
                const std::size_t col = std::size_t(j) * r.nx + i;
                if (r.triangle[col] >= 0) continue;
                const glm::dvec2 p(r.x0 + i * r.dx, r.y0 + j * r.dy);
                const double wa = triArea2(p, b, c) / area, wb = triArea2(a, p, c) / area;
                const double wc = 1.0 - wa - wb;
                if (wa < -kEps || wb < -kEps || wc < -kEps) continue;
                r.triangle[col] = int(t);
                r.weights[col] = {float(wa), float(wb), float(wc)};
            }
    }
}

void remapColumn(const float *from, const float *values, int nFrom, const float *to, float *out,
                 int nTo) {
    for (int k = 0; k < nTo; ++k) {
        const float s = to[k];
        // The nearest valid values above and below s.
        int above = -1, below = -1;
        for (int q = 0; q < nFrom; ++q) {
            if (!std::isfinite(values[q]) || !std::isfinite(from[q])) continue;
            if (from[q] <= s) above = q;
            if (from[q] >= s && below < 0) below = q;
        }
        if (above < 0 && below < 0) {
            out[k] = std::numeric_limits<float>::quiet_NaN();
        } else if (above < 0) {
            out[k] = values[below];
        } else if (below < 0 || below == above || !(from[below] > from[above])) {
            out[k] = values[above];
        } else {
            const float w = (s - from[above]) / (from[below] - from[above]);
            out[k] = values[above] + w * (values[below] - values[above]);
        }
    }
}

}  // namespace lakecast
