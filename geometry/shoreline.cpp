// shoreline.cpp -- shoreline validation: closed, simple, oriented (no CGAL here).
#include "geometry/shoreline.h"

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <limits>
#include <sstream>

#include "geometry/error.h"

namespace lakecast {

namespace {

struct Segment {
    glm::dvec2 a, b;
    double xmin, xmax;
    std::size_t polygon;
    int hole;    // -1 = outer ring
    int ia, ib;  // vertex indices (original numbering) of a and b
    int ka, kb;  // vertex indices in the normalised ring
    int ringSize;
};

double orient(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

int sign(double v) { return (v > 0.0) - (v < 0.0); }

bool onSegment(glm::dvec2 a, glm::dvec2 b, glm::dvec2 p) {
    return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
           p.y <= std::max(a.y, b.y);
}

/// Closed-segment intersection (touching counts).
bool segmentsIntersect(glm::dvec2 p1, glm::dvec2 p2, glm::dvec2 q1, glm::dvec2 q2) {
    const int d1 = sign(orient(q1, q2, p1)), d2 = sign(orient(q1, q2, p2));
    const int d3 = sign(orient(p1, p2, q1)), d4 = sign(orient(p1, p2, q2));
    if (d1 * d2 < 0 && d3 * d4 < 0) return true;
    if (d1 == 0 && onSegment(q1, q2, p1)) return true;
    if (d2 == 0 && onSegment(q1, q2, p2)) return true;
    if (d3 == 0 && onSegment(p1, p2, q1)) return true;
    if (d4 == 0 && onSegment(p1, p2, q2)) return true;
    return false;
}

bool pointInRing(const Ring &r, glm::dvec2 p) {
    bool in = false;
    const std::size_t n = r.points.size();
    for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
        const glm::dvec2 a = r.points[i], b = r.points[j];
        if ((a.y > p.y) != (b.y > p.y)) {
            const double x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if (p.x < x) in = !in;
        }
    }
    return in;
}

std::string fmtPoint(glm::dvec2 p) {
    std::ostringstream s;
    s.precision(10);
    s << "(" << p.x << ", " << p.y << ")";
    return s.str();
}

}  // namespace

std::string ringName(std::size_t polygon, int hole) {
    std::ostringstream s;
    s << "polygon " << polygon << (hole < 0 ? " outer ring" : " hole ");
    if (hole >= 0) s << hole;
    return s.str();
}

std::size_t Shoreline::ringCount() const {
    std::size_t n = 0;
    for (const auto &p : polygons) n += 1 + p.holes.size();
    return n;
}

std::size_t Shoreline::vertexCount() const {
    std::size_t n = 0;
    for (const auto &p : polygons) {
        n += p.outer.points.size();
        for (const auto &h : p.holes) n += h.points.size();
    }
    return n;
}

void Shoreline::bounds(glm::dvec2 &lo, glm::dvec2 &hi) const {
    const double inf = std::numeric_limits<double>::infinity();
    lo = glm::dvec2(inf);
    hi = glm::dvec2(-inf);
    for (const auto &p : polygons)
        for (const auto &q : p.outer.points) {
            lo = glm::min(lo, q);
            hi = glm::max(hi, q);
        }
}

double signedArea(const Ring &ring) {
    const auto &p = ring.points;
    if (p.size() < 3) return 0.0;
    // Shoelace about the first point to limit cancellation.
    double a = 0.0;
    for (std::size_t i = 1; i + 1 < p.size(); ++i) a += orient(p[0], p[i], p[i + 1]);
    return 0.5 * a;
}

double waterArea(const Shoreline &s) {
    double a = 0.0;
    for (const auto &p : s.polygons) {
        a += std::abs(signedArea(p.outer));
        for (const auto &h : p.holes) a -= std::abs(signedArea(h));
    }
    return a;
}

bool containsPoint(const Shoreline &s, glm::dvec2 p) {
    bool in = false;
    for (const auto &poly : s.polygons) {
        if (pointInRing(poly.outer, p)) in = !in;
        for (const auto &h : poly.holes)
            if (pointInRing(h, p)) in = !in;
    }
    return in;
}

void validateShoreline(Shoreline &s, const char *what) {
    if (s.polygons.empty())
        throw Error(std::string(what) +
                    ": no water polygon found (expected at least one "
                    "polygon with an outer ring of >= 3 points)");

    // Normalise each ring: drop the closing repeat and consecutive duplicates, keeping the
    // original vertex numbers for messages.
    std::vector<std::vector<std::vector<int>>> original(s.polygons.size());
    auto normalise = [&](Ring &r, std::size_t pi, int hole, std::vector<int> &orig) {
        const std::string name = std::string(what) + ": " + ringName(pi, hole);
        std::vector<glm::dvec2> out;
        for (std::size_t i = 0; i < r.points.size(); ++i) {
            const glm::dvec2 p = r.points[i];
            if (!std::isfinite(p.x) || !std::isfinite(p.y))
                throw Error(name + ": vertex " + std::to_string(i) +
                            " has a non-finite coordinate");
            if (!out.empty() && out.back() == p) continue;
            out.push_back(p);
            orig.push_back(int(i));
        }
        while (out.size() > 1 && out.back() == out.front()) {
            out.pop_back();
            orig.pop_back();
        }
        if (out.size() < 3)
            throw Error(name + ": has " + std::to_string(out.size()) +
                        " distinct points (vertices 0.." +
                        std::to_string(r.points.empty() ? 0 : r.points.size() - 1) +
                        "); a ring needs at least 3");
        r.points = std::move(out);
    };
    for (std::size_t pi = 0; pi < s.polygons.size(); ++pi) {
        auto &poly = s.polygons[pi];
        original[pi].resize(1 + poly.holes.size());
        normalise(poly.outer, pi, -1, original[pi][0]);
        for (std::size_t h = 0; h < poly.holes.size(); ++h)
            normalise(poly.holes[h], pi, int(h), original[pi][1 + h]);
    }

    // Simplicity: no two edges of any rings intersect, except consecutive edges of one
    // ring at their shared vertex (and those must not fold back onto each other).
    std::vector<Segment> segs;
    for (std::size_t pi = 0; pi < s.polygons.size(); ++pi) {
        const auto &poly = s.polygons[pi];
        for (int h = -1; h < int(poly.holes.size()); ++h) {
            const Ring &r = h < 0 ? poly.outer : poly.holes[h];
            const auto &orig = original[pi][h + 1];
            const int n = int(r.points.size());
            for (int i = 0; i < n; ++i) {
                const int j = (i + 1) % n;
                Segment sg{r.points[i], r.points[j], 0, 0, pi, h, orig[i], orig[j], i, j, n};
                sg.xmin = std::min(sg.a.x, sg.b.x);
                sg.xmax = std::max(sg.a.x, sg.b.x);
                segs.push_back(sg);
            }
        }
    }
    std::sort(segs.begin(), segs.end(),
              [](const Segment &a, const Segment &b) { return a.xmin < b.xmin; });
    auto describe = [&](const Segment &sg) {
        return ringName(sg.polygon, sg.hole) + " edge from vertex " + std::to_string(sg.ia) +
               " to vertex " + std::to_string(sg.ib);
    };
    for (std::size_t u = 0; u < segs.size(); ++u) {
        const Segment &p = segs[u];
        for (std::size_t v = u + 1; v < segs.size() && segs[v].xmin <= p.xmax; ++v) {
            const Segment &q = segs[v];
            const bool sameRing = p.polygon == q.polygon && p.hole == q.hole;
            if (sameRing && p.ringSize == 3) continue;  // non-degenerate triangles are simple
            if (sameRing && (p.kb == q.ka || q.kb == p.ka)) {
                // Consecutive edges: only a fold-back (spike) is an intersection.
                const bool pFirst = p.kb == q.ka;
                const glm::dvec2 a = pFirst ? p.a : q.a, b = pFirst ? p.b : q.b,
                                 c = pFirst ? q.b : p.b;
                if (orient(a, b, c) == 0.0 && glm::dot(b - a, c - b) < 0.0) {
                    const Segment &first = pFirst ? p : q;
                    throw Error(std::string(what) + ": " + ringName(p.polygon, p.hole) +
                                ": self-intersection at vertex " + std::to_string(first.ib) + " " +
                                fmtPoint(b) + " (the ring folds back on itself)");
                }
                continue;
            }
            if (std::max(std::min(p.a.y, p.b.y), std::min(q.a.y, q.b.y)) >
                std::min(std::max(p.a.y, p.b.y), std::max(q.a.y, q.b.y)))
                continue;
            if (segmentsIntersect(p.a, p.b, q.a, q.b)) {
                const Segment &first =
                    (p.polygon < q.polygon || (p.polygon == q.polygon && p.hole < q.hole) ||
                     (sameRing && p.ia < q.ia))
                        ? p
                        : q;
                const Segment &second = &first == &p ? q : p;
                throw Error(std::string(what) + ": " +
                            (sameRing ? "self-intersection: " : "rings intersect: ") +
                            describe(first) + " " + fmtPoint(first.a) + " crosses " +
                            describe(second) + " " + fmtPoint(second.a));
            }
        }
    }

    // A simple ring of zero area has all its vertices on one line.
    for (std::size_t pi = 0; pi < s.polygons.size(); ++pi)
        for (int h = -1; h < int(s.polygons[pi].holes.size()); ++h)
            if (signedArea(h < 0 ? s.polygons[pi].outer : s.polygons[pi].holes[h]) == 0.0)
                throw Error(std::string(what) + ": " + ringName(pi, h) +
                            ": is degenerate (zero area: its vertices are collinear)");

    // Nesting: holes inside their outer ring; polygons do not overlap.
    for (std::size_t pi = 0; pi < s.polygons.size(); ++pi) {
        const auto &poly = s.polygons[pi];
        for (std::size_t h = 0; h < poly.holes.size(); ++h)
            if (!pointInRing(poly.outer, poly.holes[h].points[0]))
                throw Error(std::string(what) + ": " + ringName(pi, int(h)) + ": vertex " +
                            std::to_string(original[pi][h + 1][0]) + " " +
                            fmtPoint(poly.holes[h].points[0]) +
                            " lies outside its outer ring (an island must be inside the lake)");
        for (std::size_t pj = 0; pj < s.polygons.size(); ++pj) {
            if (pj == pi) continue;
            const glm::dvec2 q = s.polygons[pj].outer.points[0];
            if (!pointInRing(poly.outer, q)) continue;
            bool inHole = false;
            for (const auto &hr : poly.holes) inHole = inHole || pointInRing(hr, q);
            if (!inHole)
                throw Error(std::string(what) + ": " + ringName(pj, -1) + ": vertex " +
                            std::to_string(original[pj][0][0]) + " " + fmtPoint(q) +
                            " lies inside polygon " + std::to_string(pi) +
                            " (overlapping water polygons)");
        }
    }

    // Orientation: outer CCW, holes CW.
    for (auto &poly : s.polygons) {
        if (signedArea(poly.outer) < 0.0)
            std::reverse(poly.outer.points.begin(), poly.outer.points.end());
        for (auto &h : poly.holes)
            if (signedArea(h) > 0.0) std::reverse(h.points.begin(), h.points.end());
    }
}

std::ostream &operator<<(std::ostream &os, const Shoreline &s) {
    os << "Shoreline{" << s.polygons.size() << " polygons, " << s.ringCount() << " rings, "
       << s.vertexCount() << " vertices, area " << waterArea(s) << " m2}";
    return os;
}

}  // namespace lakecast
