// test_shell_builder.cpp -- CGAL lake shell: certification, volume, tags, export.
#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "geometry/error.h"
#include "geometry/shell_builder.h"
#include "tests/geometry/shell_fixtures.h"

using namespace lakecast;

TEST_CASE("bowl lake: enclosed volume equals the integral of depth", "[geometry]") {
    const test::Bowl bowl;
    for (float E : {1.f, 100.f}) {
        CAPTURE(E);
        ShellOptions opt;
        opt.exaggeration = E;
        opt.maxEdge = 40.0;
        opt.minDepth = 1e-4f;
        ShellReport rep;
        const ShellMesh mesh = buildLakeShell(
            bowl.shoreline(), [&](double x, double y) { return bowl.depth(x, y); }, opt, &rep);
        CHECK(rep.certified);
        CHECK(rep.closed);
        CHECK(rep.outward);
        CHECK(rep.boundsVolume);
        CHECK_FALSE(rep.selfIntersects);
        CHECK(rep.volume == Approx(bowl.volume()).epsilon(0.01));
        CHECK(rep.surfaceArea == Approx(M_PI * bowl.R * bowl.R).epsilon(0.001));
        CHECK(rep.maxDepth == Approx(bowl.H0).epsilon(0.01));
        CHECK(rep.triangles == mesh.triangleCount());
        CHECK(rep.bedTriangles == rep.surfaceTriangles);
        CHECK(rep.wallTriangles > 0);
        // Render space: surface exactly at z = 0, bed at -H*E, nothing above 0.
        for (std::size_t t = 0; t < mesh.triangleCount(); ++t)
            for (int c = 0; c < 3; ++c) {
                const glm::vec3 v = mesh.vertices[mesh.indices[3 * t + c]];
                if (mesh.surface[t] == Surface::WaterSurface) REQUIRE(v.z == 0.f);
                if (mesh.surface[t] == Surface::Bed) {
                    REQUIRE(v.z < 0.f);
                    REQUIRE(-v.z / E == Approx(std::max(bowl.depth(v.x, v.y), 1e-4f)).margin(1e-3));
                }
            }
    }
}

TEST_CASE("island lake and multipolygon shells certify", "[geometry]") {
    SECTION("island (hole)") {
        ShellOptions opt;
        opt.maxEdge = 150;
        opt.exaggeration = 50;
        ShellReport rep;
        const ShellMesh m = buildLakeShell(
            test::islandLake(), [](double, double) { return 3.f; }, opt, &rep);
        CHECK(rep.certified);
        // Box volume minus the island: (8e6 - 0.6e6) m2 * 3 m.
        CHECK(rep.volume == Approx(7.4e6 * 3).epsilon(1e-3));
        CHECK(rep.surfaceArea == Approx(7.4e6).epsilon(1e-6));
        // No surface triangle lies on the island.
        for (std::size_t t = 0; t < m.triangleCount(); ++t) {
            if (m.surface[t] != Surface::WaterSurface) continue;
            const glm::vec3 c = (m.vertices[m.indices[3 * t]] + m.vertices[m.indices[3 * t + 1]] +
                                 m.vertices[m.indices[3 * t + 2]]) /
                                3.f;
            REQUIRE_FALSE((c.x > 1500 && c.x < 2500 && c.y > 700 && c.y < 1300));
        }
    }
    SECTION("two lakes, one inside the other's island") {
        Shoreline s = test::islandLake();
        s.polygons.push_back(LakePolygon{test::rectRing(1800, 900, 2200, 1100), {}});
        ShellOptions opt;
        opt.maxEdge = 200;
        ShellReport rep;
        buildLakeShell(
            s, [](double, double) { return 2.f; }, opt, &rep);
        CHECK(rep.certified);
        CHECK(rep.surfaceArea == Approx(7.4e6 + 0.08e6).epsilon(1e-6));
    }
    SECTION("zero depth at the shore still gives a closed shell") {
        const test::Bowl bowl;
        ShellOptions opt;
        opt.maxEdge = 100;
        ShellReport rep;
        buildLakeShell(
            bowl.shoreline(64), [](double, double) { return 0.f; }, opt, &rep);
        CHECK(rep.certified);
        CHECK(rep.volume == Approx(rep.surfaceArea * opt.minDepth).epsilon(1e-3));
    }
    SECTION("NaN depth becomes the minimum depth") {
        ShellOptions opt;
        opt.maxEdge = 500;
        ShellReport rep;
        const ShellMesh m = buildLakeShell(
            test::islandLake(), [](double, double) { return NAN; }, opt, &rep);
        CHECK(rep.certified);
        for (const auto &v : m.vertices) REQUIRE(std::isfinite(v.z));
    }
}

TEST_CASE("buildLakeShell rejects bad input with lakecast::Error", "[geometry]") {
    ShellOptions opt;
    opt.maxEdge = 100;
    auto depth = [](double, double) { return 1.f; };
    Shoreline bow;
    bow.polygons.push_back({});
    bow.polygons[0].outer.points = {{0, 0}, {10, 0}, {0, 10}, {14, 12}};
    CHECK_THROWS_AS(buildLakeShell(bow, depth, opt), Error);
    CHECK_THROWS_AS(buildLakeShell(Shoreline{}, depth, opt), Error);
    opt.maxEdge = 0.01;  // would be billions of triangles
    CHECK_THROWS_WITH(buildLakeShell(test::islandLake(), depth, opt), Catch::Contains("triangles"));
    opt.maxEdge = 100;
    opt.exaggeration = 0;
    CHECK_THROWS_AS(buildLakeShell(test::islandLake(), depth, opt), Error);
}

TEST_CASE("certifyShell flags an open or inverted mesh", "[geometry]") {
    ShellMesh cube = test::unitCube();
    ShellReport r = certifyShell(cube);
    CHECK(r.certified);
    CHECK(r.volume == Approx(1.0));
    ShellMesh open = cube;
    open.indices.resize(open.indices.size() - 3);
    open.surface.pop_back();
    r = certifyShell(open);
    CHECK_FALSE(r.closed);
    CHECK_FALSE(r.certified);
    ShellMesh inverted = cube;
    for (std::size_t t = 0; t < inverted.triangleCount(); ++t)
        std::swap(inverted.indices[3 * t + 1], inverted.indices[3 * t + 2]);
    r = certifyShell(inverted);
    CHECK(r.closed);
    CHECK_FALSE(r.outward);
    CHECK_FALSE(r.certified);
}

TEST_CASE("PLY and OBJ export round trip the counts and tags", "[geometry]") {
    ShellOptions opt;
    opt.maxEdge = 800;
    const ShellMesh m = buildLakeShell(
        test::islandLake(), [](double, double) { return 2.f; }, opt);
    const std::string ply = "lakecast_test_shell.ply", obj = "lakecast_test_shell.obj";
    writePly(ply, m, /*ascii=*/true);
    std::ifstream in(ply);
    std::string line;
    std::size_t nv = 0, nf = 0;
    while (std::getline(in, line) && line != "end_header") {
        std::istringstream ls(line);
        std::string a, b;
        ls >> a >> b;
        if (a == "element" && b == "vertex") ls >> nv;
        if (a == "element" && b == "face") ls >> nf;
    }
    CHECK(nv == m.vertices.size());
    CHECK(nf == m.triangleCount());
    for (std::size_t v = 0; v < nv; ++v) std::getline(in, line);
    std::size_t tagged[4] = {0, 0, 0, 0};
    for (std::size_t f = 0; f < nf; ++f) {
        int n, a, b, c, s;
        in >> n >> a >> b >> c >> s;
        std::getline(in, line);
        REQUIRE(n == 3);
        REQUIRE(a == int(m.indices[3 * f]));
        REQUIRE(s == int(m.surface[f]));
        ++tagged[s];
    }
    CHECK(tagged[3] > 0);
    CHECK(tagged[2] > 0);
    writeShellMesh(obj, m);
    std::ifstream io(obj);
    std::size_t ov = 0, of = 0;
    while (std::getline(io, line)) {
        if (line.rfind("v ", 0) == 0) ++ov;
        if (line.rfind("f ", 0) == 0) ++of;
    }
    CHECK(ov == m.vertices.size());
    CHECK(of == m.triangleCount());
    CHECK_THROWS_AS(writeShellMesh("x.stl", m), Error);
    CHECK_THROWS_AS(writePly("/nonexistent-dir/x.ply", m), Error);
    std::remove(ply.c_str());
    std::remove(obj.c_str());
}
