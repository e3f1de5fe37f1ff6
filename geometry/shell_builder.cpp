// shell_builder.cpp -- the ONLY CGAL translation unit: CDT + Delaunay refinement of the
// shoreline, extrusion into the closed lake shell, and PMP certification.
#include "geometry/shell_builder.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/version.h>

#include <chrono>
#include <cmath>
#include <deque>
#include <sstream>
#include <vector>

#include "geometry/error.h"
#include "geometry/shell_builder_source.h"

namespace lakecast {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
struct FaceInfo {
    int nesting = -1;  // 0 = outside, 1 = water, 2 = island, 3 = lake on an island, ...
};
using Vb0 = CGAL::Delaunay_mesh_vertex_base_2<K>;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, K, Vb0>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Cfb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K, Cfb>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<CDT>;
using Mesher = CGAL::Delaunay_mesher_2<CDT, Criteria>;
using Point2 = CDT::Point;
using Point3 = K::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point3>;
namespace PMP = CGAL::Polygon_mesh_processing;

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// Nesting-level flood fill (CGAL 5.5 has no mark_domain_in_triangulation): faces reachable
// from the infinite face without crossing a constraint get level 0; crossing a constraint
// adds one. Odd levels are water.
void markNesting(CDT &cdt) {
    for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info().nesting = -1;
    std::deque<CDT::Edge> border;
    auto explore = [&](CDT::Face_handle start, int level) {
        if (start->info().nesting != -1) return;
        std::deque<CDT::Face_handle> queue{start};
        start->info().nesting = level;
        while (!queue.empty()) {
            CDT::Face_handle f = queue.front();
            queue.pop_front();
            for (int i = 0; i < 3; ++i) {
                CDT::Face_handle n = f->neighbor(i);
                if (n->info().nesting != -1) continue;
                if (cdt.is_constrained(CDT::Edge(f, i))) {
                    border.emplace_back(f, i);
                } else {
                    n->info().nesting = level;
                    queue.push_back(n);
                }
            }
        }
    };
    explore(cdt.infinite_face(), 0);
    while (!border.empty()) {
        const CDT::Edge e = border.front();
        border.pop_front();
        CDT::Face_handle n = e.first->neighbor(e.second);
        if (n->info().nesting == -1) explore(n, e.first->info().nesting + 1);
    }
}

bool inDomain(CDT::Face_handle f) { return f->info().nesting % 2 == 1; }

}  // namespace

ShellReport certifyShell(const ShellMesh &mesh) {
    ShellReport r;
    r.exaggeration = mesh.exaggeration;
    r.triangles = mesh.triangleCount();
    r.vertices = mesh.vertices.size();
    const auto t0 = Clock::now();
    SurfaceMesh sm;
    std::vector<SurfaceMesh::Vertex_index> vi;
    vi.reserve(mesh.vertices.size());
    for (const auto &v : mesh.vertices) vi.push_back(sm.add_vertex(Point3(v.x, v.y, v.z)));
    bool manifold = true;
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const auto f = sm.add_face(vi[mesh.indices[3 * t]], vi[mesh.indices[3 * t + 1]],
                                   vi[mesh.indices[3 * t + 2]]);
        if (f == SurfaceMesh::null_face()) manifold = false;
    }
    if (!manifold || sm.is_empty()) {
        r.closed = r.boundsVolume = r.outward = false;
        r.selfIntersects = true;
        r.certifyMs = msSince(t0);
        return r;
    }
    r.closed = CGAL::is_closed(sm);
    // Sequential: the TBB-parallel variant measured slower on this 2-core machine.
    r.selfIntersects = PMP::does_self_intersect(sm);
    if (r.closed && !r.selfIntersects) {
        r.boundsVolume = PMP::does_bound_a_volume(sm);
        r.outward = PMP::is_outward_oriented(sm);
        r.volume = PMP::volume(sm) / double(mesh.exaggeration);
    }
    r.shellArea = PMP::area(sm);
    r.certified = r.closed && r.boundsVolume && r.outward && !r.selfIntersects;
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        switch (mesh.surface[t]) {
            case Surface::Bed:
                ++r.bedTriangles;
                break;
            case Surface::Wall:
                ++r.wallTriangles;
                break;
            case Surface::WaterSurface: {
                ++r.surfaceTriangles;
                const glm::vec3 a = mesh.vertices[mesh.indices[3 * t]],
                                b = mesh.vertices[mesh.indices[3 * t + 1]],
                                c = mesh.vertices[mesh.indices[3 * t + 2]];
                r.surfaceArea += 0.5 * std::abs(double(b.x - a.x) * double(c.y - a.y) -
                                                double(b.y - a.y) * double(c.x - a.x));
                break;
            }
            default:
                break;
        }
    }
    for (const auto &v : mesh.vertices)
        r.maxDepth = std::max(r.maxDepth, -double(v.z) / double(mesh.exaggeration));
    r.certifyMs = msSince(t0);
    return r;
}

ShellMesh buildLakeShell(const Shoreline &shorelineIn, const DepthFunction &depth,
                         const ShellOptions &options, ShellReport *report) {
    const auto tStart = Clock::now();
    if (!(options.exaggeration > 0.f) || !std::isfinite(options.exaggeration))
        throw Error("shell: exaggeration must be a positive finite number, found " +
                    std::to_string(options.exaggeration));
    Shoreline shoreline = shorelineIn;
    validateShoreline(shoreline);

    glm::dvec2 lo, hi;
    shoreline.bounds(lo, hi);
    const double extent = std::max(hi.x - lo.x, hi.y - lo.y);
    const double maxEdge = options.maxEdge > 0.0 ? options.maxEdge : extent / 100.0;
    const double area = waterArea(shoreline);
    const double expected = 2.0 * area / (0.4330127 * maxEdge * maxEdge);
    if (expected > double(options.maxTriangles))
        throw Error("shell: a maximum edge of " + std::to_string(maxEdge) + " m over " +
                    std::to_string(area / 1e6) + " km2 would give about " +
                    std::to_string(std::size_t(expected)) + " triangles (limit " +
                    std::to_string(options.maxTriangles) + "); use a larger edge length");

    // Constrained Delaunay triangulation of every ring, then the nesting flood fill.
    CDT cdt;
    for (const auto &poly : shoreline.polygons) {
        auto insertRing = [&](const Ring &r) {
            std::vector<CDT::Vertex_handle> vh;
            vh.reserve(r.points.size());
            for (const auto &p : r.points) vh.push_back(cdt.insert(Point2(p.x, p.y)));
            for (std::size_t i = 0; i < vh.size(); ++i) {
                const auto a = vh[i], b = vh[(i + 1) % vh.size()];
                if (a != b) cdt.insert_constraint(a, b);
            }
        };
        insertRing(poly.outer);
        for (const auto &h : poly.holes) insertRing(h);
    }
    markNesting(cdt);

    // Delaunay refinement of the water faces to maxEdge.
    for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f)
        f->set_in_domain(!cdt.is_infinite(f) && inDomain(f));
    {
        Mesher mesher(cdt);
        mesher.set_criteria(Criteria(options.shapeBound, maxEdge));
        mesher.init(true);
        mesher.refine_mesh();
    }
    markNesting(cdt);  // re-derive water from the refined constraints

    // Number the water vertices: surface copy i, bed copy i + n.
    for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v)
        v->info() = UINT32_MAX;
    std::uint32_t n = 0;
    std::vector<CDT::Vertex_handle> verts;
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
        if (!inDomain(f)) continue;
        for (int i = 0; i < 3; ++i) {
            auto v = f->vertex(i);
            if (v->info() == UINT32_MAX) {
                v->info() = n++;
                verts.push_back(v);
            }
        }
    }
    if (n == 0) throw Error("shell: the shoreline encloses no water after triangulation");

    ShellMesh mesh;
    mesh.exaggeration = options.exaggeration;
    mesh.vertices.resize(2 * std::size_t(n));
    const float minDepth = std::max(options.minDepth, 1e-6f);
    for (std::uint32_t i = 0; i < n; ++i) {
        const Point2 &p = verts[i]->point();
        float h = depth(p.x(), p.y());
        if (!std::isfinite(h) || h < 0.f) h = 0.f;
        h = std::max(h, minDepth);
        const float x = float(p.x()), y = float(p.y());
        mesh.vertices[i] = glm::vec3(x, y, 0.f);
        mesh.vertices[n + i] = glm::vec3(x, y, -h * options.exaggeration);
    }
    auto tri = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c, Surface s) {
        mesh.indices.push_back(a);
        mesh.indices.push_back(b);
        mesh.indices.push_back(c);
        mesh.surface.push_back(s);
    };
    // Water surface (normal +z: CCW seen from above) and bed (normal -z: flipped).
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
        if (!inDomain(f)) continue;
        const std::uint32_t a = f->vertex(0)->info(), b = f->vertex(1)->info(),
                            c = f->vertex(2)->info();
        tri(a, b, c, Surface::WaterSurface);
        tri(n + a, n + c, n + b, Surface::Bed);
    }
    // Walls along every constrained edge between water and land: the water lies to the
    // left of p -> q (CCW face order), the outward normal points right.
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
        if (!inDomain(f)) continue;
        for (int i = 0; i < 3; ++i) {
            if (inDomain(f->neighbor(i))) continue;
            const std::uint32_t p = f->vertex(CDT::ccw(i))->info(),
                                q = f->vertex(CDT::cw(i))->info();
            tri(p, n + q, q, Surface::Wall);
            tri(p, n + p, n + q, Surface::Wall);
        }
    }
    if (mesh.triangleCount() > 3 * options.maxTriangles)
        throw Error("shell: the refined mesh has " + std::to_string(mesh.triangleCount()) +
                    " triangles, over the limit; use a larger edge length");
    const double buildMs = msSince(tStart);

    ShellReport r;
    if (options.certify) {
        r = certifyShell(mesh);
        if (!r.certified) {
            std::string broke;
            if (!r.closed) broke += " not closed (or not a 2-manifold);";
            if (r.selfIntersects) broke += " self-intersecting;";
            if (r.closed && !r.selfIntersects && !r.boundsVolume)
                broke += " does not bound a volume;";
            if (r.closed && !r.selfIntersects && !r.outward) broke += " not outward oriented;";
            throw Error("shell: the built lake shell failed certification:" + broke + " (" +
                        std::to_string(mesh.triangleCount()) + " triangles)");
        }
    } else {
        r.triangles = mesh.triangleCount();
        r.vertices = mesh.vertices.size();
        r.exaggeration = mesh.exaggeration;
    }
    r.maxEdge = maxEdge;
    r.buildMs = buildMs;
    if (report) *report = r;
    return mesh;
}

ShellMesh buildLakeShell(const Shoreline &shoreline, const Bathymetry &bathymetry,
                         const ShellOptions &options, ShellReport *report) {
    if (bathymetry.empty()) throw Error("shell: the bathymetry raster is empty");
    const Bathymetry filled = fillNoData(bathymetry);
    return buildLakeShell(
        shoreline, [&filled](double x, double y) { return filled.sample(x, y); }, options, report);
}

std::ostream &operator<<(std::ostream &os, const ShellReport &r) {
    os << "lake shell: " << (r.certified ? "certified" : "NOT certified") << "\n"
       << "  closed:             " << (r.closed ? "yes" : "no") << "\n"
       << "  bounds a volume:    " << (r.boundsVolume ? "yes" : "no") << "\n"
       << "  outward oriented:   " << (r.outward ? "yes" : "no") << "\n"
       << "  self-intersections: " << (r.selfIntersects ? "yes" : "none") << "\n"
       << "  triangles:          " << r.triangles << " (bed " << r.bedTriangles << ", walls "
       << r.wallTriangles << ", water surface " << r.surfaceTriangles << ")\n"
       << "  vertices:           " << r.vertices << "\n"
       << "  max edge:           " << r.maxEdge << " m\n"
       << "  water surface area: " << r.surfaceArea / 1e6 << " km2 (" << r.surfaceArea << " m2)\n"
       << "  enclosed volume:    " << r.volume / 1e6 << " million m3 (true metres)\n"
       << "  mean depth:         " << (r.surfaceArea > 0 ? r.volume / r.surfaceArea : 0.0)
       << " m, max depth " << r.maxDepth << " m\n"
       << "  exaggeration:       " << r.exaggeration << "\n"
       << "  build:              " << r.buildMs << " ms, certification " << r.certifyMs << " ms\n";
    return os;
}

std::string shellBuilderIdentity() {
    return "CGAL " CGAL_VERSION_STR " builder " LAKECAST_SHELL_BUILDER_SOURCE_SHA;
}

std::string toJson(const ShellReport &r) {
    std::ostringstream s;
    s.precision(10);
    auto b = [](bool v) { return v ? "true" : "false"; };
    s << "{\"certified\": " << b(r.certified) << ", \"closed\": " << b(r.closed)
      << ", \"bounds_volume\": " << b(r.boundsVolume) << ", \"outward\": " << b(r.outward)
      << ", \"self_intersections\": " << b(r.selfIntersects) << ", \"triangles\": " << r.triangles
      << ", \"bed_triangles\": " << r.bedTriangles << ", \"wall_triangles\": " << r.wallTriangles
      << ", \"surface_triangles\": " << r.surfaceTriangles << ", \"vertices\": " << r.vertices
      << ", \"surface_area_m2\": " << r.surfaceArea << ", \"volume_m3\": " << r.volume
      << ", \"max_depth_m\": " << r.maxDepth << ", \"exaggeration\": " << r.exaggeration
      << ", \"max_edge_m\": " << r.maxEdge << ", \"build_ms\": " << r.buildMs
      << ", \"certify_ms\": " << r.certifyMs << "}";
    return s.str();
}

}  // namespace lakecast
