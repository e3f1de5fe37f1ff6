// test_unstructured.cpp -- FVCOM / UGRID meshes: boundary rings, resampling onto the grid
// (exact for linear fields, measured error on an analytic one), value round trips through
// a file written here, renders through the real binary, and the two real files.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/error.h"
#include "geometry/math_constants.h"
#include "src/io/dataset.h"
#include "src/io/unstructured_mesh.h"
#include "tests/io/nc_fixture.h"
#include "tests/support/cli.h"
#include "tests/support/realdata.h"

using namespace lakecast;
using lakecast::test::NcOut;
using lakecast::test::TempDir;

namespace {

constexpr double kR = 6371008.8;

/// An n x n lattice of nodes (spacing s metres, origin at 0) split into triangles, minus
/// the cells of `hole` (cell i, j in [h0, h1)): an island. Triangles clockwise, as FVCOM.
struct Lattice {
    int n = 9;
    double s = 500.0;
    int h0 = 3, h1 = 5;  // island cells; h0 == h1: none
    bool inHole(int i, int j) const { return i >= h0 && i < h1 && j >= h0 && j < h1; }
    UnstructuredMesh mesh() const {
        UnstructuredMesh m;
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) m.nodes.push_back({i * s, j * s});
        for (const auto &t : triangles()) {
            m.triangles.push_back(t);
            m.triangleFace.push_back(int(m.triangleFace.size()));
        }
        m.faceCount = m.triangles.size();
        return m;
    }
    std::vector<std::array<int, 3>> triangles() const {
        std::vector<std::array<int, 3>> t;
        const auto id = [&](int i, int j) { return j * n + i; };
        for (int j = 0; j + 1 < n; ++j)
            for (int i = 0; i + 1 < n; ++i) {
                if (inHole(i, j)) continue;
                const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
                t.push_back({a, c, b});  // clockwise
                t.push_back({a, d, c});
            }
        return t;
    }
};

/// The linear test field of the fixture: T = 5 + x/1000 + 2 y/1000 - 3 sigma + step.
double linearT(double x, double y, double fraction, int step) {
    return 5.0 + x / 1000.0 + 2.0 * y / 1000.0 + 3.0 * fraction + step;
}
double depthAt(double x, double y) { return 10.0 + x / 400.0 + y / 800.0; }

struct FixtureOptions {
    bool lonLat = false;        // lon/lat (0-360) nodes instead of x/y metres
    bool perNodeSigma = false;  // sigma stretched per node
    bool zeroLonLat = false;    // x/y metres plus lon = lat = 0 (FVCOM in Cartesian mode)
    int layers = 4;
    int steps = 2;
};

/// Writes an FVCOM-style file: node-centred temp(time, siglay, node), element-centred
/// u(time, siglay, nele) = the element's index + 100 k, h(node), siglay/siglev(., node),
/// nv(three, nele) 1-based and clockwise, zeta(time, node).
std::string writeFvcom(const TempDir &dir, const std::string &name, const FixtureOptions &o,
                       const Lattice &lat = {}) {
    const std::string p = dir.file(name);
    const UnstructuredMesh m = lat.mesh();
    const std::size_t nn = m.nodes.size(), ne = m.triangles.size();
    const int K = o.layers;
    NcOut f(p);
    const int dn = f.dim("node", nn), de = f.dim("nele", ne), d3 = f.dim("three", 3);
    const int dt = f.dim("time", NC_UNLIMITED), dl = f.dim("siglay", K),
              dv = f.dim("siglev", K + 1);
    const int vx = f.var(o.lonLat ? "lon" : "x", NC_FLOAT, {dn});
    const int vy = f.var(o.lonLat ? "lat" : "y", NC_FLOAT, {dn});
    f.text(vx, "units", o.lonLat ? "degrees_east" : "meters");
    f.text(vy, "units", o.lonLat ? "degrees_north" : "meters");
    const int vlon = o.zeroLonLat ? f.var("lon", NC_FLOAT, {dn}) : -1;
    const int vlat = o.zeroLonLat ? f.var("lat", NC_FLOAT, {dn}) : -1;
    if (o.zeroLonLat) {
        f.text(vlon, "units", "degrees_east");
        f.text(vlat, "units", "degrees_north");
    }
    const int vh = f.var("h", NC_FLOAT, {dn});
    f.text(vh, "units", "m");
    f.text(vh, "positive", "down");
    const int vnv = f.var("nv", NC_INT, {d3, de});
    const int vs = f.var("siglay", NC_FLOAT, {dl, dn});
    f.text(vs, "positive", "up");
    f.text(vs, "formula_terms", "sigma: siglay eta: zeta depth: h");
    const int vsl = f.var("siglev", NC_FLOAT, {dv, dn});
    const int vt = f.var("time", NC_FLOAT, {dt});
    f.text(vt, "units", "days since 2015-01-01 00:00:00");
    const int vtemp = f.var("temp", NC_FLOAT, {dt, dl, dn});
    f.text(vtemp, "units", "degrees_C");
    f.text(vtemp, "location", "node");
    const int vu = f.var("u", NC_FLOAT, {dt, dl, de});
    f.text(vu, "units", "meters s-1");
    f.text(vu, "location", "face");
    const int vz = f.var("zeta", NC_FLOAT, {dt, dn});
    f.text(vz, "units", "meters");
    f.endDef();
    std::vector<double> xs(nn), ys(nn), h(nn);
    for (std::size_t n = 0; n < nn; ++n) {
        const double x = m.nodes[n].x, y = m.nodes[n].y;
        h[n] = depthAt(x, y);
        if (o.lonLat) {
            xs[n] = 278.0 + x / (kPi / 180.0 * kR * std::cos(42.0 * kPi / 180.0));
            ys[n] = 42.0 + y / (kPi / 180.0 * kR);
        } else {
            xs[n] = x;
            ys[n] = y;
        }
    }
    f.put(vx, xs);
    f.put(vy, ys);
    if (o.zeroLonLat) {
        f.put(vlon, std::vector<double>(nn, 0.0));
        f.put(vlat, std::vector<double>(nn, 0.0));
    }
    f.put(vh, h);
    std::vector<double> nv(3 * ne);
    for (std::size_t e = 0; e < ne; ++e)
        for (int q = 0; q < 3; ++q) nv[q * ne + e] = m.triangles[e][q] + 1;
    f.put(vnv, nv);
    // Depth fraction of layer k at node n (uniform: (k + 0.5) / K).
    const auto frac = [&](int k, std::size_t n) {
        const double u = (k + 0.5) / K;
        return o.perNodeSigma ? u + 0.02 * std::sin(kPi * u) * (m.nodes[n].x / 4000.0 - 0.5) : u;
    };
    std::vector<double> sig(K * nn), lev((K + 1) * nn);
    for (int k = 0; k < K; ++k)
        for (std::size_t n = 0; n < nn; ++n) sig[k * nn + n] = -frac(k, n);
    for (int k = 0; k <= K; ++k)
        for (std::size_t n = 0; n < nn; ++n) lev[k * nn + n] = -double(k) / K;
    f.put(vs, sig);
    f.put(vsl, lev);
    std::vector<double> t(o.steps), temp(o.steps * K * nn), u(o.steps * K * ne),
        z(o.steps * nn, 0.5);
    for (int s = 0; s < o.steps; ++s) {
        t[s] = 2757.75 + s / 24.0;
        for (int k = 0; k < K; ++k) {
            for (std::size_t n = 0; n < nn; ++n)
                temp[(s * K + k) * nn + n] = linearT(m.nodes[n].x, m.nodes[n].y, frac(k, n), s);
            for (std::size_t e = 0; e < ne; ++e) u[(s * K + k) * ne + e] = e + 100.0 * k;
        }
    }
    const std::size_t st[] = {0}, ct[] = {std::size_t(o.steps)};
    lakecast::test::ncCheck(nc_put_vara_double(f.id, vt, st, ct, t.data()));
    const std::size_t s3[] = {0, 0, 0}, c3[] = {std::size_t(o.steps), std::size_t(K), nn},
                      c3e[] = {std::size_t(o.steps), std::size_t(K), ne};
    lakecast::test::ncCheck(nc_put_vara_double(f.id, vtemp, s3, c3, temp.data()));
    lakecast::test::ncCheck(nc_put_vara_double(f.id, vu, s3, c3e, u.data()));
    const std::size_t s2[] = {0, 0}, c2[] = {std::size_t(o.steps), nn};
    lakecast::test::ncCheck(nc_put_vara_double(f.id, vz, s2, c2, z.data()));
    f.close();
    return p;
}

}  // namespace

TEST_CASE("mesh boundary: outer ring and island from the triangle adjacency", "[io][mesh]") {
    const Lattice lat;
    UnstructuredMesh m = lat.mesh();
    std::size_t degenerate = 1;
    CHECK(orientCounterClockwise(m, &degenerate) == m.triangles.size());  // all clockwise
    CHECK(degenerate == 0);
    CHECK(orientCounterClockwise(m) == 0);  // now all counter-clockwise
    const Shoreline s = meshBoundary(m);
    REQUIRE(s.polygons.size() == 1);
    REQUIRE(s.polygons[0].holes.size() == 1);
    const Ring &outer = s.polygons[0].outer, &hole = s.polygons[0].holes[0];
    CHECK(outer.points.size() == 32);                     // 4 sides x 8 edges
    CHECK(hole.points.size() == 8);                       // 4 sides x 2 edges
    CHECK(signedArea(outer) == Approx(4000.0 * 4000.0));  // counter-clockwise
    CHECK(signedArea(hole) == Approx(-1000.0 * 1000.0));  // clockwise
    CHECK(waterArea(s) == Approx(15e6));
    CHECK(containsPoint(s, {100, 100}));
    CHECK_FALSE(containsPoint(s, {2000, 2000}));  // on the island
    CHECK(medianEdgeLength(m) == Approx(500.0));

    SECTION("rasterised columns cover the water and reach 0.75 cell past the boundary") {
        MeshRaster r = meshGrid(m, 310.0, 1000000);  // cells not aligned with the lattice
        rasterizeMesh(m, r);
        std::size_t inWater = 0, extended = 0;
        for (int j = 0; j < r.ny; ++j)
            for (int i = 0; i < r.nx; ++i) {
                const glm::dvec2 p(r.x0 + i * r.dx, r.y0 + j * r.dy);
                const int t = r.triangle[std::size_t(j) * r.nx + i];
                // Distance outside the water (0 inside): the square and its island.
                const double ox = std::max({0.0, -p.x, p.x - 4000.0}),
                             oy = std::max({0.0, -p.y, p.y - 4000.0});
                const double beyond = std::hypot(ox, oy);
                const double island = std::min({p.x - 1500.0, 2500.0 - p.x, p.y - 1500.0,
                                                2500.0 - p.y});  // > 0 inside the island
                const double out = std::max(beyond, island);
                if (out <= 0) {
                    CHECK(t >= 0);  // no gaps in the water
                    ++inWater;
                } else if (out > 0.75 * 310.0 + 1e-6) {
                    CHECK(t < 0);
                } else if (t >= 0) {
                    ++extended;
                    const auto &w = r.weights[std::size_t(j) * r.nx + i];
                    CHECK(w[0] + w[1] + w[2] == Approx(1.f));
                    CHECK(std::min({w[0], w[1], w[2]}) >= 0.f);
                }
            }
        CHECK(inWater > 100);
        CHECK(extended > 20);
    }
    SECTION("two islands pinched at one node") {
        // Cells (3,3) and (4,4) removed: two islands touching at the node (4,4); the
        // rings must stay simple and valid.
        Lattice pin;
        pin.h0 = pin.h1 = 0;
        UnstructuredMesh p = pin.mesh();
        std::vector<std::array<int, 3>> keep;
        std::vector<int> faces;
        for (std::size_t t = 0; t < p.triangles.size(); ++t) {
            const int cell = int(t / 2), ci = cell % 8, cj = cell / 8;
            if ((ci == 3 && cj == 3) || (ci == 4 && cj == 4)) continue;
            keep.push_back(p.triangles[t]);
            faces.push_back(int(faces.size()));
        }
        p.triangles = keep;
        p.triangleFace = faces;
        p.faceCount = keep.size();
        orientCounterClockwise(p);
        std::string note;
        const Shoreline q = meshBoundary(p, &note);
        // Traced with the water on its left, the two islands form one ring through the
        // shared node; its two visits are moved apart into their own water wedges.
        REQUIRE(q.polygons.size() == 1);
        CHECK(q.polygons[0].holes.size() == 1);
        CHECK(q.polygons[0].holes[0].points.size() == 8);
        CHECK(note.find("2 boundary node(s)") == 0);
        CHECK(waterArea(q) == Approx(16e6 - 2 * 250000.0).epsilon(1e-4));
    }
    SECTION("an edge of three triangles is refused") {
        UnstructuredMesh bad = m;
        bad.nodes.push_back({250, -300});
        bad.triangles.push_back({0, 1, int(bad.nodes.size()) - 1});
        bad.triangles.push_back({1, 0, int(bad.nodes.size()) - 1});
        bad.triangleFace.push_back(0);
        bad.triangleFace.push_back(0);
        CHECK_THROWS_WITH(meshBoundary(bad), Catch::Contains("more than two triangles"));
    }
}

TEST_CASE("resampling: exact for linear fields, second order on an analytic one", "[io][mesh]") {
    const auto errorOn = [](int n, double s, double &maxErr, double &rms, double &bound) {
        Lattice lat;
        lat.n = n;
        lat.s = s;
        lat.h0 = lat.h1 = 0;
        UnstructuredMesh m = lat.mesh();
        orientCounterClockwise(m);
        MeshRaster r = meshGrid(m, 0.0, 1000000);
        rasterizeMesh(m, r);
        const double L = (n - 1) * s, w = 2 * kPi / L;
        const auto f = [&](double x, double y) { return std::sin(w * x) * std::cos(w * y); };
        std::vector<double> nodal;
        for (const auto &p : m.nodes) nodal.push_back(f(p.x, p.y));
        maxErr = 0;
        double sum = 0;
        std::size_t count = 0;
        for (int j = 0; j < r.ny; ++j)
            for (int i = 0; i < r.nx; ++i) {
                const std::size_t c = std::size_t(j) * r.nx + i;
                if (r.triangle[c] < 0) continue;
                const auto &t = m.triangles[r.triangle[c]];
                double v = 0;
                for (int q = 0; q < 3; ++q) v += r.weights[c][q] * nodal[t[q]];
                const double e = std::abs(v - f(r.x0 + i * r.dx, r.y0 + j * r.dy));
                maxErr = std::max(maxErr, e);
                sum += e * e;
                ++count;
            }
        rms = std::sqrt(sum / double(count));
        // Linear interpolation on a triangle: |f - If| <= M h^2 / 2, M = max |second
        // directional derivative| (here 2 w^2 bounds it), h the longest edge (diagonal).
        bound = 0.5 * 2 * w * w * (2 * s * s);
        CHECK(count > std::size_t(0.9 * r.nx * r.ny * 0.7));
    };
    double max1, rms1, b1, max2, rms2, b2;
    errorOn(21, 200.0, max1, rms1, b1);
    errorOn(41, 100.0, max2, rms2, b2);
    std::printf(
        "resampling error on sin(2 pi x / L) cos(2 pi y / L), L = 4 km, amplitude 1: "
        "h = 200 m: max %.5f rms %.5f (bound %.4f); h = 100 m: max %.5f rms %.5f "
        "(bound %.4f)\n",
        max1, rms1, b1, max2, rms2, b2);
    CHECK(max1 <= b1);
    CHECK(max2 <= b2);
    CHECK(max1 > 0);
    CHECK(max1 / max2 > 3.0);  // second order: halving the edge quarters the error
    CHECK(rms1 / rms2 > 3.0);

    SECTION("remapColumn: linear in the fraction, clamped outside") {
        const float from[] = {0.1f, 0.5f, 0.9f}, v[] = {1.f, 5.f, 9.f};
        const float to[] = {0.0f, 0.3f, 0.7f, 1.0f};
        float out[4];
        remapColumn(from, v, 3, to, out, 4);
        CHECK(out[0] == Approx(1.f));
        CHECK(out[1] == Approx(3.f));
        CHECK(out[2] == Approx(7.f));
        CHECK(out[3] == Approx(9.f));
    }
}

TEST_CASE("FVCOM file: node and element fields round-trip through the resampled grid",
          "[io][mesh]") {
    TempDir dir("fvcom_fixture");
    const std::string p = writeFvcom(dir, "fvcom_xy.nc", {});
    const Dataset ds = Dataset::open(p, DatasetOptions{"temp", {}, {}, 0.0});
    const GridGeometry &g = ds.grid();
    const FieldLayout &l = ds.layout();
    CHECK(l.horizontalDescription.find("unstructured FVCOM mesh") == 0);
    CHECK(l.depthVariable == "h");
    CHECK(ds.timeCount() == 2);
    CHECK(ds.timeLabel(0) == "2022-07-20T18:00:00Z");
    REQUIRE(ds.meshShoreline() != nullptr);
    CHECK(ds.meshShoreline()->polygons.size() == 1);
    CHECK(ds.meshShoreline()->polygons[0].holes.size() == 1);
    CHECK(g.dx == Approx(250.f));  // median edge 500 m / 2
    REQUIRE(g.nk == 4);            // full column: no blank top layer
    for (int k = 0; k < 4; ++k) CHECK(g.levels[k] == Approx((k + 0.5) / 4.0));
    CHECK(g.originX == 2000.0);
    CHECK(g.originY == 2000.0);
    for (int step = 0; step < 2; ++step) {
        const std::vector<float> v = ds.readStep(step);
        std::size_t checked = 0, blank = 0;
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                const double x = g.x0 + i * g.dx + g.originX, y = g.y0 + j * g.dy + g.originY;
                const bool island = x > 1500 + 1 && x < 2500 - 1 && y > 1500 + 1 && y < 2500 - 1;
                const bool outside = x < -1 || x > 4001 || y < -1 || y > 4001;
                const float h = g.depth[g.columnIndex(i, j)];
                if (island || outside) {
                    CHECK(std::isnan(h));
                    CHECK(std::isnan(v[g.voxelIndex(i, j, 0)]));
                    ++blank;
                    continue;
                }
                REQUIRE(std::isfinite(h));
                CHECK(h == Approx(depthAt(x, y)).margin(1e-3));
                for (int k = 0; k < 4; ++k) {
                    CHECK(v[g.voxelIndex(i, j, k)] ==
                          Approx(linearT(x, y, g.levels[k], step)).margin(1e-4));
                    ++checked;
                }
            }
        CHECK(blank >= 9);
        CHECK(checked > 4 * 250);
    }
    SECTION("Cartesian FVCOM (lon = lat = 0 everywhere): the x/y metres are used") {
        FixtureOptions o;
        o.zeroLonLat = true;
        const Dataset c = Dataset::open(writeFvcom(dir, "fvcom_cart.nc", o));
        CHECK(c.layout().horizontalDescription.find("projected x/y nodes") != std::string::npos);
        CHECK_FALSE(c.layout().geographic);
        CHECK(c.grid().nx == g.nx);
        CHECK(c.grid().ny == g.ny);
        CHECK(c.grid().originX == 2000.0);
    }
    SECTION("element-centred: each column takes its element's value") {
        const Dataset u = Dataset::open(p, DatasetOptions{"u", {}, {}, 0.0});
        CHECK(u.layout().xDim == "nele");
        const std::vector<float> v = u.readStep(1);
        const Lattice lat;
        int checked = 0;
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                const double x = g.x0 + i * g.dx + 2000.0, y = g.y0 + j * g.dy + 2000.0;
                // Centres of the 250 m grid on a cell's centre lie on its diagonal, shared
                // by the cell's two triangles (elements 2 c and 2 c + 1 in the file).
                const double ci = x / 500.0, cj = y / 500.0;
                const int a = int(std::floor(ci)), b = int(std::floor(cj));
                if (std::abs(ci - a - 0.5) > 1e-6 || std::abs(cj - b - 0.5) > 1e-6 || a < 0 ||
                    b < 0 || a > 7 || b > 7 || lat.inHole(a, b))
                    continue;
                int cell = 0;  // the file's index of that cell among the kept cells
                for (int jj = 0; jj < 8; ++jj)
                    for (int ii = 0; ii < 8; ++ii)
                        if (!lat.inHole(ii, jj) && (jj < b || (jj == b && ii < a))) ++cell;
                for (int k = 0; k < 4; ++k) {
                    const double got = v[g.voxelIndex(i, j, k)] - 100.0 * k;
                    CHECK((got == Approx(2 * cell) || got == Approx(2 * cell + 1)));
                }
                ++checked;
            }
        CHECK(checked == 60);
    }
    SECTION("sigma per node: remapped onto the layers' mean fractions") {
        FixtureOptions o;
        o.perNodeSigma = true;
        const Dataset s =
            Dataset::open(writeFvcom(dir, "fvcom_sig.nc", o), DatasetOptions{"temp", {}, {}, 0.0});
        const GridGeometry &sg = s.grid();
        bool noted = false;
        for (const auto &n : s.layout().notes) noted |= n.find("sigma varies") == 0;
        CHECK(noted);
        const std::vector<float> v = s.readStep(0);
        int checked = 0;
        for (int j = 0; j < sg.ny; ++j)
            for (int i = 0; i < sg.nx; ++i) {
                if (!std::isfinite(sg.depth[sg.columnIndex(i, j)])) continue;
                const double x = sg.x0 + i * sg.dx + 2000.0, y = sg.y0 + j * sg.dy + 2000.0;
                for (int k = 1; k < 3; ++k) {  // interior layers: no clamping
                    CHECK(v[sg.voxelIndex(i, j, k)] ==
                          Approx(linearT(x, y, sg.levels[k], 0)).margin(1e-4));
                    ++checked;
                }
            }
        CHECK(checked > 500);
    }
}

TEST_CASE("FVCOM file in 0-360 lon/lat: geographic frame, the boundary as the shoreline",
          "[io][mesh][cli]") {
    TempDir dir("fvcom_lonlat");
    FixtureOptions o;
    o.lonLat = true;
    const std::string p = writeFvcom(dir, "fvcom_ll.nc", o);
    const Dataset ds = Dataset::open(p);
    CHECK(ds.variable().name == "temp");  // node-centred preferred
    CHECK(ds.layout().geographic);
    CHECK(ds.layout().crsName.find("local equirectangular about lon -81") == 0);
    bool shifted = false, clockwise = false;
    for (const auto &n : ds.layout().notes) {
        shifted |= n.find("0-360 longitudes") == 0;
        clockwise |= n.find("120 of 120 triangles are clockwise") == 0;
    }
    CHECK(shifted);
    CHECK(clockwise);
    REQUIRE(ds.meshShoreline());
    CHECK(waterArea(*ds.meshShoreline()) == Approx(15e6).epsilon(2e-3));

    const std::string png = dir.file("fvcom.png"), ply = dir.file("shell.ply");
    const auto r = lakecast::test::runLakecast("render --data \"" + p + "\" --time 1 -o \"" + png +
                                               "\" --size 320x200");
    INFO(r.out);
    CHECK(r.status == 0);
    CHECK(r.out.find("certified closed") != std::string::npos);
    CHECK(std::filesystem::file_size(png) > 1000);
    const auto sj =
        lakecast::test::runLakecast("shell --data \"" + p + "\" -o \"" + ply + "\" --json");
    INFO(sj.out);
    CHECK(sj.status == 0);
    CHECK(sj.out.find("\"shoreline\": \"boundary of the unstructured mesh\"") != std::string::npos);
    CHECK(sj.out.find("\"polygons\": 1, \"rings\": 2") != std::string::npos);
    CHECK(sj.out.find("\"certified\": true") != std::string::npos);
    const auto i = lakecast::test::runLakecast("info \"" + p + "\" --no-ranges");
    CHECK(i.status == 0);
    CHECK(i.out.find("1 outer ring(s) and 1 island(s), 40 boundary nodes") != std::string::npos);
}

TEST_CASE("unstructured files that cannot be read say what is missing", "[io][mesh][cli]") {
    TempDir dir("fvcom_bad");
    const std::string p = writeFvcom(dir, "ok.nc", {});
    SECTION("a variable that is not a 3-D mesh field") {
        const auto r = lakecast::test::runLakecast("info \"" + p + "\" --var zeta");
        INFO(r.out);
        CHECK(r.status == 2);
        CHECK(r.out.find("ok.nc") != std::string::npos);
        CHECK(r.out.find("variable 'zeta' (time, node) is not a 3-D field on the mesh") !=
              std::string::npos);
        CHECK(r.out.find("3-D fields: temp(time, siglay, node), u(time, siglay, nele)") !=
              std::string::npos);
    }
    SECTION("a triangle naming a node the mesh does not have") {
        const std::string q = dir.file("badnv.nc");
        {
            NcOut f(q);
            const int dn = f.dim("node", 3), de = f.dim("nele", 1), d3 = f.dim("three", 3),
                      dl = f.dim("siglay", 1), dt = f.dim("time", 1);
            const int vx = f.var("x", NC_FLOAT, {dn}), vy = f.var("y", NC_FLOAT, {dn});
            f.text(vx, "units", "meters");
            f.text(vy, "units", "meters");
            const int vnv = f.var("nv", NC_INT, {d3, de});
            const int vs = f.var("siglay", NC_FLOAT, {dl, dn});
            const int vh = f.var("h", NC_FLOAT, {dn});
            const int vt = f.var("temp", NC_FLOAT, {dt, dl, dn});
            f.text(vt, "units", "degrees_C");
            f.endDef();
            f.put(vx, {0, 100, 0});
            f.put(vy, {0, 0, 100});
            f.put(vnv, {1, 2, 99});
            f.put(vs, {-0.5, -0.5, -0.5});
            f.put(vh, {5, 5, 5});
            f.put(vt, {1, 2, 3});
            f.close();
        }
        const auto r = lakecast::test::runLakecast("render --data \"" + q + "\" -o \"" +
                                                   dir.file("bad.png") + "\"");
        INFO(r.out);
        CHECK(r.status == 2);
        CHECK(r.out.find("badnv.nc") != std::string::npos);
        CHECK(r.out.find("variable 'nv': face 0 names node 99 (1-based), but the mesh has 3 "
                         "nodes") != std::string::npos);
        CHECK_FALSE(std::filesystem::exists(dir.file("bad.png")));
    }
    SECTION("a SCHISM field file without its out2d sibling") {
        const std::string q = dir.file("salinity_7.nc");
        {
            NcOut f(q);
            const int dt = f.dim("time", 1), dn = f.dim("nSCHISM_hgrid_node", 4),
                      dl = f.dim("nSCHISM_vgrid_layers", 3);
            f.var("salinity", NC_FLOAT, {dt, dn, dl});
            f.endDef();
            f.close();
        }
        const auto r = lakecast::test::runLakecast("render --data \"" + q + "\" -o \"" +
                                                   dir.file("x.png") + "\"");
        INFO(r.out);
        CHECK(r.status == 2);
        CHECK(r.out.find("out2d_7.nc") != std::string::npos);
        CHECK(r.out.find("does not exist") != std::string::npos);
        CHECK_FALSE(std::filesystem::exists(dir.file("x.png")));
    }
}

TEST_CASE("realdata: NOAA LEOFS FVCOM (Lake Erie) renders with its mesh boundary",
          "[io][mesh][realdata][cli]") {
    const std::string nc = test::realDataPath("fvcom-leofs-lake-erie/test_leofs_fvcom.nc");
    if (!test::haveRealData(nc)) return;
    const Dataset ds = Dataset::open(nc, DatasetOptions{"temp", {}, {}, 0.0});
    REQUIRE(ds.meshShoreline());
    const Shoreline &s = *ds.meshShoreline();
    REQUIRE(s.polygons.size() == 1);
    CHECK(s.polygons[0].holes.size() == 5);                    // the Bass Islands and Pelee
    CHECK(waterArea(s) / 1e6 == Approx(25700).epsilon(0.05));  // Lake Erie: ~25 700 km^2
    const GridGeometry &g = ds.grid();
    // Two bottom layers (sigma -0.925, -0.975) below a blank layer: a slab above the bed.
    REQUIRE(g.nk == 3);
    CHECK(g.levels[1] == Approx(0.925f));
    CHECK(g.levels[2] == Approx(0.975f));
    CHECK(g.maxDepth() == Approx(62.68f).margin(0.2));
    const std::vector<float> v = ds.readStep(0);
    float lo = 1e9f, hi = -1e9f;
    std::size_t top = 0;
    for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
            top += std::isfinite(v[g.voxelIndex(i, j, 0)]);
            for (int k = 1; k < 3; ++k) {
                const float x = v[g.voxelIndex(i, j, k)];
                if (!std::isfinite(x)) continue;
                lo = std::min(lo, x);
                hi = std::max(hi, x);
            }
        }
    CHECK(top == 0);
    CHECK(lo >= 5.49f);  // inside the nodes' range 5.50 .. 28.08 (barycentric)
    CHECK(hi <= 28.09f);
    CHECK(hi - lo > 15.f);
    TempDir dir("leofs");
    const std::string png = dir.file("erie.png");
    const auto r =
        test::runLakecast("render --data " + nc + " --var temp --size 320x180 -o " + png);
    INFO(r.out);
    CHECK(r.status == 0);
    CHECK(r.out.find("certified closed") != std::string::npos);
    CHECK(std::filesystem::file_size(png) > 1000);
}

TEST_CASE("realdata: SCHISM Carquinez (UGRID quads, per-node z levels) renders",
          "[io][mesh][realdata][cli]") {
    const std::string nc = test::realDataPath("schism-baydelta-carquinez/salinity_1.nc");
    if (!test::haveRealData(nc)) return;
    const Dataset ds = Dataset::open(nc);
    CHECK(ds.variable().name == "salinity");
    CHECK(ds.timeCount() == 48);
    REQUIRE(ds.meshShoreline());
    // The wet part of the mesh (67 nodes above the datum left out): the strait and a pond.
    CHECK(ds.meshShoreline()->polygons.size() == 2);
    const GridGeometry &g = ds.grid();
    CHECK(g.nk == 19);  // the most wet levels of any node
    bool quads = false;
    for (const auto &n : ds.layout().notes) quads |= n.find("704 quads") != std::string::npos;
    CHECK(quads);
    const std::vector<float> v = ds.readStep(47);
    float lo = 1e9f, hi = -1e9f;
    double surface = 0, bed = 0;
    std::size_t n = 0;
    for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
            const float s0 = v[g.voxelIndex(i, j, 0)], s1 = v[g.voxelIndex(i, j, g.nk - 1)];
            for (int k = 0; k < g.nk; ++k) {
                const float x = v[g.voxelIndex(i, j, k)];
                if (!std::isfinite(x)) continue;
                lo = std::min(lo, x);
                hi = std::max(hi, x);
            }
            if (std::isfinite(s0) && std::isfinite(s1)) {
                surface += s0;
                bed += s1;
                ++n;
            }
        }
    CHECK(lo >= 3.47f);
    CHECK(hi <= 21.58f);
    REQUIRE(n > 100);
    CHECK(bed / n > surface / n);  // saltier at the bed
    TempDir dir("schism");
    const std::string png = dir.file("carquinez.png");
    const auto r = test::runLakecast("render --data " + nc + " --time 47 --size 320x180 -o " + png);
    INFO(r.out);
    CHECK(r.status == 0);
    CHECK(r.out.find("certified closed") != std::string::npos);
    CHECK(std::filesystem::file_size(png) > 1000);
}
