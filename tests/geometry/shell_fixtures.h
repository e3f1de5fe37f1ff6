// shell_fixtures.h -- small shorelines and meshes for the geometry tests, made in code.
#pragma once

#include <cmath>

#include "geometry/shell_builder.h"
#include "geometry/shell_mesh.h"
#include "geometry/shoreline.h"

namespace lakecast::test {

inline Ring circleRing(double cx, double cy, double r, int n, bool ccw = true) {
    Ring ring;
    for (int i = 0; i < n; ++i) {
        const double a = 2.0 * M_PI * (ccw ? i : -i) / n;
        ring.points.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
    }
    return ring;
}

inline Ring rectRing(double x0, double y0, double x1, double y1) {
    Ring r;
    r.points = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    return r;
}

/// A 4 km x 2 km rectangular lake with a 1 km x 0.6 km island in the middle.
inline Shoreline islandLake() {
    Shoreline s;
    LakePolygon p;
    p.outer = rectRing(0, 0, 4000, 2000);
    p.holes.push_back(rectRing(1500, 700, 2500, 1300));
    s.polygons.push_back(p);
    return s;
}

/// Circular bowl: radius R, depth H0 * (1 - r^2/R^2); volume pi R^2 H0 / 2.
struct Bowl {
    double R = 1000.0, H0 = 10.0;
    Shoreline shoreline(int n = 512) const {
        Shoreline s;
        s.polygons.push_back(LakePolygon{circleRing(0, 0, R, n), {}});
        return s;
    }
    float depth(double x, double y) const {
        return float(H0 * std::max(0.0, 1.0 - (x * x + y * y) / (R * R)));
    }
    double volume() const { return M_PI * R * R * H0 / 2.0; }
};

/// The unit cube [0,1]^3, 12 triangles, counter-clockwise seen from outside.
inline ShellMesh unitCube() {
    ShellMesh m;
    for (int i = 0; i < 8; ++i)
        m.vertices.push_back({float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1)});
    // Each face as a quad (a, b, c, d) CCW from outside.
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto &q : quads) {
        for (int k : {q[0], q[1], q[2], q[0], q[2], q[3]}) m.indices.push_back(std::uint32_t(k));
        m.surface.push_back(Surface::Wall);
        m.surface.push_back(Surface::Wall);
    }
    return m;
}

}  // namespace lakecast::test
