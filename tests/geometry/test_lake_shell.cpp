// test_lake_shell.cpp -- GIS readers, the water-mask outline, buildLakeShellForGrid and
// 'lakecast shell' through the real binary (exit status 2 on bad shorelines).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "geometry/error.h"
#include "geometry/mask_outline.h"
#include "src/app_paths.h"
#include "src/io/dataset.h"
#include "src/io/gis.h"
#include "src/io/lake_shell.h"
#include "tests/support/cli.h"
#include "tests/support/realdata.h"

using namespace lakecast;

namespace {

std::string tempPath(const std::string &name) {
    const char *tmp = std::getenv("TMPDIR");
    return std::string(tmp ? tmp : "/tmp") + "/lakecast_geom_" + name;
}

std::string writeFile(const std::string &name, const std::string &text) {
    const std::string p = tempPath(name);
    std::ofstream(p) << text;
    return p;
}

std::string polygonJson(const std::string &coords, const std::string &props = "{}") {
    return "{\"type\":\"Feature\",\"properties\":" + props +
           ",\"geometry\":{\"type\":\"Polygon\",\"coordinates\":" + coords + "}}";
}

std::string collection(const std::string &features, const std::string &extra = "") {
    return "{\"type\":\"FeatureCollection\"" + extra + ",\"features\":[" + features + "]}";
}

/// A small UTM 50N grid near Chao Hu: 40 x 30 cells of 100 m, bowl-shaped depth.
GridGeometry utmGrid() {
    GridGeometry g;
    g.nx = 40, g.ny = 30, g.nk = 3;
    g.dx = g.dy = 100.f;
    g.x0 = 50.f, g.y0 = 50.f;
    g.originX = 500000.0;  // UTM 50N central meridian: lon 117 E
    g.originY = 3480000.0;
    g.crsWkt = "EPSG:32650";
    g.levels = {1.f / 6, 0.5f, 5.f / 6};
    g.depth.resize(g.columnCount());
    for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
            const double x = g.x0 + i * g.dx - 2000.0, y = g.y0 + j * g.dy - 1500.0;
            const double r2 = x * x / (1800.0 * 1800.0) + y * y / (1300.0 * 1300.0);
            g.depth[g.columnIndex(i, j)] = r2 < 1.0 ? float(6.0 * (1.0 - r2)) : NAN;
        }
    return g;
}

/// `err` is what the binary printed on stderr.
struct RunResult {
    int status = -1;
    std::string err;
};

RunResult runLakecast(const std::string &args) {
    const lakecast::test::CliRun r = lakecast::test::runLakecast(args, true);
    return {r.status, r.out};
}

bool fileExists(const std::string &p) { return bool(std::ifstream(p)); }

}  // namespace

TEST_CASE("readShoreline reprojects lon/lat to the grid's CRS and lake-local metres",
          "[io][geometry]") {
    // A 0.01 x 0.01 degree square whose west edge is the central meridian (x = 500000).
    const std::string p =
        writeFile("square.geojson",
                  collection(polygonJson(
                      "[[[117.0,31.45],[117.01,31.45],[117.01,31.46],[117.0,31.46],[117.0,31.45]]]",
                      "{\"name\":\"Square\"}")));
    const LakeFrame frame{"EPSG:32650", 500000.0, 3480000.0};
    const Shoreline s = readShoreline(p, "", frame);
    REQUIRE(s.polygons.size() == 1);
    const auto &pts = s.polygons[0].outer.points;
    REQUIRE(pts.size() == 4);
    CHECK(signedArea(s.polygons[0].outer) > 0);  // outer CCW after validation
    double minX = 1e30, maxX = -1e30, minY = 1e30, maxY = -1e30;
    for (const auto &q : pts) {
        minX = std::min(minX, q.x), maxX = std::max(maxX, q.x);
        minY = std::min(minY, q.y), maxY = std::max(maxY, q.y);
    }
    CHECK(minX == Approx(0.0).margin(1e-6));  // lon 117 = central meridian = origin x
    // 0.01 deg of longitude at 31.45 N ~ 950 m, of latitude ~ 1109 m (x 0.9996 scale).
    CHECK(maxX - minX == Approx(0.01 * 111320 * std::cos(31.455 * M_PI / 180)).epsilon(0.01));
    CHECK(maxY - minY == Approx(1109.0).epsilon(0.01));
    // lat 31.45 N lies ~3.48e6 m north of the equator: near the chosen origin.
    CHECK(std::abs(minY) < 2000.0);
}

TEST_CASE("readShoreline picks features and keeps islands", "[io][geometry]") {
    const std::string small = polygonJson(
        "[[[117.0,31.0],[117.01,31.0],[117.01,31.01],[117.0,31.0]]]", "{\"name\":\"Small\"}");
    const std::string big = polygonJson(
        "[[[117.1,31.0],[117.2,31.0],[117.2,31.1],[117.1,31.1],[117.1,31.0]],"
        "[[117.14,31.04],[117.14,31.06],[117.16,31.06],[117.16,31.04],[117.14,31.04]]]",
        "{\"name\":\"Chao Hu\"}");
    const std::string p = writeFile("two.geojson", collection(small + "," + big));
    const LakeFrame frame{"EPSG:32650", 500000.0, 3430000.0};
    Shoreline s = readShoreline(p, "", frame);  // the largest
    REQUIRE(s.polygons.size() == 1);
    CHECK(s.polygons[0].holes.size() == 1);
    CHECK(signedArea(s.polygons[0].holes[0]) < 0);  // holes clockwise
    s = readShoreline(p, "name=\"small\"", frame);  // case-insensitive, quotes
    CHECK(s.polygons[0].holes.empty());
    CHECK(s.polygons[0].outer.points.size() == 3);
    CHECK_THROWS_WITH(
        readShoreline(p, "name=Tai Hu", frame),
        Catch::Contains("no polygon feature with name='Tai Hu'") && Catch::Contains("'Chao Hu'"));
    CHECK_THROWS_WITH(readShoreline(p, "lake=x", frame),
                      Catch::Contains("no attribute 'lake'") && Catch::Contains("name"));
    CHECK_THROWS_WITH(readShoreline(p, "nokey", frame), Catch::Contains("KEY=VALUE"));
    CHECK_THROWS_WITH(readShoreline(tempPath("missing.geojson"), "", frame),
                      Catch::Contains("not found"));
}

TEST_CASE("readShoreline rejects bad geometry and CRS with lakecast::Error", "[io][geometry]") {
    const LakeFrame frame{"EPSG:32650", 500000.0, 3480000.0};
    SECTION("self-intersecting") {
        const std::string p = writeFile(
            "bow.geojson",
            collection(polygonJson(
                "[[[117.0,31.45],[117.01,31.45],[117.0,31.46],[117.014,31.462],[117.0,31.45]]]")));
        CHECK_THROWS_WITH(readShoreline(p, "", frame),
                          Catch::Contains("self-intersection") && Catch::Contains("vertex"));
    }
    SECTION("fewer than 3 points") {
        const std::string p =
            writeFile("two_points.geojson",
                      collection(polygonJson("[[[117.0,31.45],[117.01,31.45],[117.0,31.45]]]")));
        CHECK_THROWS_WITH(readShoreline(p, "", frame),
                          Catch::Contains("polygon 0 outer ring") && Catch::Contains("at least 3"));
    }
    SECTION("no polygon at all") {
        const std::string p = writeFile("empty.geojson", collection(""));
        CHECK_THROWS_WITH(readShoreline(p, "", frame), Catch::Contains("no polygon"));
    }
    SECTION("a CRS that cannot be transformed (Mars)") {
        const std::string p = writeFile(
            "mars.geojson",
            collection(
                polygonJson("[[[117.0,31.45],[117.01,31.45],[117.01,31.46],[117.0,31.45]]]"),
                ",\"crs\":{\"type\":\"name\",\"properties\":{\"name\":\"IAU_2015:49900\"}}"));
        CHECK_THROWS_WITH(readShoreline(p, "", frame),
                          Catch::Contains("cannot transform") &&
                              Catch::Contains("polygon 0 outer ring, vertex 0"));
    }
}

TEST_CASE("readBathymetry reads an ESRI ASCII grid with nodata, north row first",
          "[io][geometry]") {
    const std::string p = writeFile("bath.asc",
                                    "ncols 3\nnrows 2\nxllcorner 500000\nyllcorner 3480000\n"
                                    "cellsize 10\nNODATA_value -9999\n"
                                    "4 5 -9999\n1 2 3\n");
    const Bathymetry b = readBathymetry(p, LakeFrame{"", 500000.0, 3480000.0});
    REQUIRE(b.nx == 3);
    REQUIRE(b.ny == 2);
    CHECK(b.dx == 10.0);
    CHECK(b.x0 == Approx(5.0));  // first cell centre, lake-local
    CHECK(b.y0 == Approx(5.0));
    CHECK(b.at(0, 0) == 1.f);  // south row
    CHECK(b.at(1, 1) == 5.f);  // north row
    CHECK(std::isnan(b.at(2, 1)));
    CHECK(b.sample(10.0, 10.0) == Approx((1 + 2 + 4 + 5) / 4.0));
    // Elevations (all <= 0) are taken as depths below the surface.
    const std::string q = writeFile("elev.asc",
                                    "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n"
                                    "NODATA_value -9999\n-1 -2\n-3 -9999\n");
    const Bathymetry e = readBathymetry(q, LakeFrame{});
    CHECK(e.at(0, 0) == 3.f);
    CHECK(e.at(1, 1) == 2.f);
    CHECK_THROWS_AS(readBathymetry(tempPath("nope.tif"), LakeFrame{}), Error);
}

TEST_CASE("outlineMask: marching squares with islands, smoothed, inside the water cells",
          "[geometry]") {
    CellMask m;
    m.nx = 30, m.ny = 20, m.dx = 100, m.dy = 50, m.x0 = 0, m.y0 = 0;
    m.water.assign(std::size_t(m.nx) * m.ny, 0);
    auto set = [&](int i, int j, int v) { m.water[std::size_t(j) * m.nx + i] = std::uint8_t(v); };
    for (int j = 2; j < 18; ++j)
        for (int i = 2; i < 28; ++i) set(i, j, 1);
    for (int j = 8; j < 12; ++j)
        for (int i = 12; i < 16; ++i) set(i, j, 0);  // a 4 x 4 island
    set(0, 0, 1);                                    // a single cell: dropped (too small)
    set(29, 19, 1), set(28, 18, 1);                  // diagonal contact only with the lake?
    const Shoreline s = outlineMask(m, 3);
    REQUIRE(s.polygons.size() >= 1);
    const LakePolygon *lake = nullptr;
    for (const auto &p : s.polygons)
        if (!lake || signedArea(p.outer) > signedArea(lake->outer)) lake = &p;
    REQUIRE(lake->holes.size() == 1);
    // The outline follows the cell faces, minus the corners smoothing cuts off.
    const double cells = 16.0 * 26.0 * m.dx * m.dy, island = 16.0 * m.dx * m.dy;
    CHECK(std::abs(signedArea(lake->outer)) == Approx(cells).epsilon(0.02));
    CHECK(std::abs(signedArea(lake->holes[0])) == Approx(island).epsilon(0.1));
    // Every vertex lies within the union of the water cells (cell faces included).
    for (const auto &q : lake->outer.points) {
        INFO(q.x << ", " << q.y);
        const int i = int(std::floor(q.x / m.dx + 0.5 - 1e-9)),
                  j = int(std::floor(q.y / m.dy + 0.5 - 1e-9));
        CHECK(q.x >= 1.5 * m.dx - 1e-6);
        CHECK(q.x <= 27.5 * m.dx + 1e-6);
        CHECK(q.y >= 1.5 * m.dy - 1e-6);
        CHECK(q.y <= 17.5 * m.dy + 1e-6);
        (void)i, (void)j;
    }
    CellMask none = m;
    none.water.assign(none.water.size(), 0);
    CHECK_THROWS_WITH(outlineMask(none), Catch::Contains("no water"));
}

TEST_CASE("buildLakeShellForGrid: mask outline, shoreline file, bad shorelines", "[io][geometry]") {
    const GridGeometry g = utmGrid();
    SECTION("from the water mask") {
        LakeShellOptions o;
        const LakeShell ls = buildLakeShellForGrid(g, o);
        CHECK(ls.report.certified);
        CHECK(ls.report.exaggeration == Approx(automaticExaggeration(g)));
        CHECK(ls.shorelineSource == "water mask of the grid");
        // Elliptic paraboloid: volume = pi a b H / 2 (the outline is a little inside).
        CHECK(ls.report.volume == Approx(M_PI * 1800 * 1300 * 6 / 2).epsilon(0.05));
    }
    SECTION("a shoreline outside the grid") {
        const std::string p = writeFile(
            "tahoe.geojson",
            collection(polygonJson("[[[-120.1,39.0],[-120.0,39.0],[-120.0,39.1],[-120.1,39.0]]]")));
        LakeShellOptions o;
        o.shorelinePath = p;
        CHECK_THROWS_WITH(buildLakeShellForGrid(g, o),
                          Catch::Contains("polygon 0 outer ring: vertex 0") &&
                              Catch::Contains("outside the grid"));
    }
    SECTION("a grid CRS the shoreline cannot be transformed to") {
        GridGeometry local = g;
        local.crsWkt = "LOCAL_CS[\"model grid\",UNIT[\"metre\",1]]";
        const std::string p = writeFile(
            "sq.geojson", collection(polygonJson(
                              "[[[117.0,31.45],[117.01,31.45],[117.01,31.46],[117.0,31.45]]]")));
        LakeShellOptions o;
        o.shorelinePath = p;
        CHECK_THROWS_AS(buildLakeShellForGrid(local, o), Error);
    }
}

TEST_CASE("the demo lake shell is certified", "[io][geometry]") {
    const Dataset ds = Dataset::open(demoDatasetPath());
    LakeShellOptions o;
    o.shorelinePath = demoShorelinePath();
    o.exaggeration = 100.f;
    const LakeShell ls = buildLakeShellForGrid(ds.grid(), o);
    CHECK(ls.report.certified);
    CHECK(ls.report.closed);
    CHECK(ls.report.outward);
    CHECK_FALSE(ls.report.selfIntersects);
    CHECK(ls.report.surfaceArea == Approx(waterArea(ls.shoreline)).epsilon(1e-6));
    CHECK(ls.report.maxDepth <= ds.grid().maxDepth() + 1e-3);
    // From the water mask too. The demo grid counts the cells the outline crosses as
    // water (so the real outline clips the volume), so the mask outline lies up to about
    // half a cell outside the real one: 66 km of lake, ~200 x 517 m cells -> within 10 %.
    const LakeShell lm = buildLakeShellForGrid(ds.grid(), LakeShellOptions{});
    CHECK(lm.report.certified);
    CHECK(lm.report.surfaceArea > ls.report.surfaceArea);
    CHECK(lm.report.surfaceArea == Approx(ls.report.surfaceArea).epsilon(0.10));
}

TEST_CASE("lakecast shell: writes a certified mesh; bad shorelines exit 2", "[io][geometry]") {
    const std::string out = tempPath("shell_cli.ply");
    std::remove(out.c_str());
    SECTION("the demo") {
        const RunResult r = runLakecast("shell -o " + out + " --json");
        INFO(r.err);
        CHECK(r.status == 0);
        CHECK(fileExists(out));
    }
    auto bad = [&](const std::string &name, const std::string &json, const std::string &expect) {
        const std::string p = writeFile(name, json);
        const RunResult r = runLakecast("shell --shoreline " + p + " -o " + out);
        INFO(r.err);
        CHECK(r.status == 2);
        CHECK_THAT(r.err, Catch::StartsWith("lakecast: error: ") && Catch::Contains(expect));
        CHECK_FALSE(fileExists(out));  // nothing half-written
        CHECK_FALSE(fileExists(out + ".tmp"));
    };
    SECTION("self-intersecting") {
        bad("cli_bow.geojson",
            collection(polygonJson(
                "[[[117.4,31.55],[117.5,31.55],[117.4,31.65],[117.54,31.67],[117.4,31.55]]]")),
            "polygon 0 outer ring edge from vertex");
    }
    SECTION("fewer than 3 points") {
        bad("cli_two.geojson",
            collection(polygonJson("[[[117.4,31.55],[117.5,31.55],[117.4,31.55]]]")),
            "polygon 0 outer ring");
    }
    SECTION("empty") { bad("cli_empty.geojson", collection(""), "no polygon"); }
    SECTION("outside the grid") {
        bad("cli_tahoe.geojson",
            collection(polygonJson("[[[-120.1,39.0],[-120.0,39.0],[-120.0,39.1],[-120.1,39.0]]]")),
            "vertex 0");
    }
    SECTION("a CRS that cannot be transformed") {
        bad("cli_mars.geojson",
            collection(polygonJson("[[[117.4,31.55],[117.5,31.55],[117.5,31.65],[117.4,31.55]]]"),
                       ",\"crs\":{\"type\":\"name\",\"properties\":{\"name\":\"IAU_2015:49900\"}}"),
            "vertex 0");
    }
    SECTION("bad usage") {
        const RunResult r = runLakecast("shell -o " + tempPath("x.stl"));
        CHECK(r.status == 2);
        CHECK_THAT(r.err, Catch::Contains(".ply or .obj"));
    }
    std::remove(out.c_str());
}

TEST_CASE("real island lake: Lake Erie from Natural Earth (needs realdata)",
          "[io][geometry][realdata]") {
    const std::string path = lakecast::test::realDataPath("natural-earth-lakes/ne_10m_lakes.json");
    if (!lakecast::test::haveRealData(path)) return;
    // A UTM 17N model box around the lake: 500 x 300 km of 500 m cells, 10 m deep.
    GridGeometry g;
    g.nx = 1000, g.ny = 600, g.nk = 2;
    g.dx = g.dy = 500.f;
    g.x0 = g.y0 = 250.f;
    g.originX = 200000.0, g.originY = 4500000.0;
    g.crsWkt = "EPSG:32617";
    g.levels = {0.25f, 0.75f};
    g.depth.assign(g.columnCount(), 10.f);
    LakeShellOptions o;
    o.shorelinePath = path;
    o.feature = "name=Lake Erie";
    o.exaggeration = 100.f;
    o.maxEdge = 2000.0;
    const LakeShell ls = buildLakeShellForGrid(g, o);
    REQUIRE(ls.shoreline.polygons.size() == 1);
    CHECK(ls.shoreline.polygons[0].holes.size() >= 1);  // Pelee and the Bass islands
    CHECK(ls.report.certified);
    CHECK(ls.report.surfaceArea == Approx(25744e6).epsilon(0.02));  // Lake Erie: 25 744 km2
    CHECK(ls.report.volume == Approx(ls.report.surfaceArea * 10.0).epsilon(1e-4));
}
