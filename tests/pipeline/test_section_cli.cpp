// test_section_cli.cpp -- transects from text and LineString files into the lake frame
// (src/io/transect_input.h), and `lakecast render --transect / --slice-*` through the real
// binary: the plot is written, bad input ends in one message, exit 2 and no file.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "geometry/error.h"
#include "render/image_io.h"
#include "src/io/transect_input.h"
#include "tests/io/nc_fixture.h"
#include "tests/support/cli.h"
#include "tests/support/render_fixtures.h"

using namespace lakecast;
using lakecast::test::TempDir;

namespace {

/// A 20 x 10 box grid of 100 m cells in UTM 50N whose lake-local origin is (500000,
/// 3480000): the grid spans 499000 .. 501000 E, 3479500 .. 3480500 N.
GridGeometry utmGrid() {
    GridGeometry g = test::boxLake(20, 10, 3, 100.f, 4.f);
    g.x0 = -950.f;
    g.y0 = -450.f;
    g.originX = 500000.0;
    g.originY = 3480000.0;
    g.crsWkt = "EPSG:32650";
    return g;
}

void writeText(const std::string &path, const std::string &text) { std::ofstream(path) << text; }

bool noFilesIn(const std::filesystem::path &dir) { return std::filesystem::is_empty(dir); }

}  // namespace

TEST_CASE("transect text: vertices, and what is refused", "[section][io]") {
    const auto p = parseTransectText(" 1.5,2 ; 3,4e3;5 , 6 ");
    REQUIRE(p.size() == 3);
    CHECK(p[1] == glm::dvec2(3.0, 4000.0));
    CHECK(p[2] == glm::dvec2(5.0, 6.0));
    CHECK(parseTransectText("1,2;3,4;").size() == 2);  // a trailing ';'
    for (const char *bad : {"", "1,2", "1,2;", "a,b;3,4", "1;2", "1,2;3", "1,2;3,4,5", "1,2;nan,4",
                            "1,2;inf,4", "1,2;1,2"}) {
        CAPTURE(bad);
        CHECK_THROWS_AS(parseTransectText(bad), Error);
    }
    try {
        parseTransectText("1,2");
    } catch (const Error &e) {
        CHECK_THAT(e.what(), Catch::Contains("--transect") && Catch::Contains("at least 2") &&
                                 Catch::Contains("found 1 vertex"));
    }
    CHECK(parseTransectCrs("LonLat") == TransectCrs::LonLat);
    CHECK_THROWS_AS(parseTransectCrs("utm"), Error);
}

TEST_CASE("transect vertices: grid CRS, lon/lat by the stated rule", "[section][io]") {
    const GridGeometry g = utmGrid();
    // Inside the grid's extent in its CRS: the grid's coordinates
    Transect t = resolveTransect("499100,3480100;500900,3480100", g, false);
    REQUIRE(t.local.size() == 2);
    CHECK(t.local[0].x == Approx(-900.0));
    CHECK(t.local[0].y == Approx(100.0));
    CHECK(t.how.find("grid's CRS") != std::string::npos);
    // Valid lon/lat, none inside the extent: lon/lat, projected (lon 117 is zone 50's
    // central meridian, easting 500000)
    t = resolveTransect("117,31.44;117.01,31.44", g, false);
    CHECK(t.how.find("lon/lat") != std::string::npos);
    CHECK(t.local[0].x == Approx(0.0).margin(1e-3));
    // 0.01 degrees of longitude at 31.44 N: about 111.32 km x cos(31.44) / 100 = 950 m
    CHECK(std::hypot(t.local[1].x - t.local[0].x, t.local[1].y - t.local[0].y) ==
          Approx(950.0).margin(3.0));
    // Forced: the grid's coordinates even though they look like lon/lat
    t = resolveTransect("117,31.44;117.01,31.44", g, false, TransectCrs::Grid);
    CHECK(t.local[0].x == Approx(117.0 - 500000.0));
    // Forced lon/lat with a vertex that is not one
    CHECK_THROWS_AS(resolveTransect("117,31;500000,3480000", g, false, TransectCrs::LonLat), Error);
    // A geographic grid: always lon/lat
    GridGeometry geo = g;
    geo.crsWkt =
        "+proj=eqc +lat_ts=31.44 +lat_0=31.44 +lon_0=117 +x_0=0 +y_0=0 +R=6371000 +units=m "
        "+no_defs";
    geo.originX = geo.originY = 0.0;
    t = resolveTransect("117,31.44;117.01,31.44", geo, true);
    CHECK(t.local[0].x == Approx(0.0).margin(1e-6));
    CHECK(t.local[0].y == Approx(0.0).margin(1e-6));
    CHECK(t.local[1].x == Approx(6371000.0 * 0.01 * 3.14159265358979 / 180.0 *
                                 std::cos(31.44 * 3.14159265358979 / 180.0))
                              .epsilon(1e-6));
    // No CRS: lon/lat cannot be placed
    GridGeometry none = g;
    none.crsWkt.clear();
    t = resolveTransect("117,31.44;117.01,31.44", none, false);  // auto: grid coordinates
    CHECK(t.local[0].x == Approx(117.0 - 500000.0));
    CHECK_THROWS_AS(resolveTransect("117,31.44;117.01,31.44", none, false, TransectCrs::LonLat),
                    Error);
}

TEST_CASE("transect from a GeoJSON LineString file", "[section][io]") {
    const TempDir dir("section_geojson");
    const GridGeometry g = utmGrid();
    const std::string line = dir.file("line.geojson");
    writeText(line,
              R"({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {},
                 "geometry": {"type": "LineString", "coordinates": [[117, 31.44], [117.01, 31.44],
                 [117.01, 31.45]]}}]})");
    const Transect t = resolveTransect(line, g, false);
    REQUIRE(t.local.size() == 3);
    CHECK(t.local[0].x == Approx(0.0).margin(1e-3));
    CHECK(t.given[2] == glm::dvec2(117.01, 31.45));
    const std::string poly = dir.file("poly.geojson");
    writeText(poly,
              R"({"type": "Feature", "properties": {}, "geometry": {"type": "Polygon",
                 "coordinates": [[[117, 31], [118, 31], [118, 32], [117, 31]]]}})");
    CHECK_THROWS_WITH(resolveTransect(poly, g, false), Catch::Contains("no LineString"));
    CHECK_THROWS_WITH(resolveTransect(dir.file("missing.geojson"), g, false),
                      Catch::Contains("not found"));
    const std::string one = dir.file("one.geojson");
    writeText(one, R"({"type": "Feature", "properties": {}, "geometry": {"type": "LineString",
                 "coordinates": [[117, 31.44], [117, 31.44]]}})");
    CHECK_THROWS_WITH(resolveTransect(one, g, false), Catch::Contains("same point"));
}

TEST_CASE("lakecast render --transect writes a section plot of the demo lake", "[section][cli]") {
    const TempDir dir("section_cli");
    // Lon/lat across the lake (the demo grid is UTM 50N), and a GeoJSON of the same line
    const std::string out = dir.file("section.png");
    auto r = test::runLakecast(
        "render -q --transect \"117.35,31.55;117.6,31.62;117.85,31.6\" "
        "--size 900x500 -o " +
        out);
    INFO(r.out);
    REQUIRE(r.status == 0);
    const Framebuffer fb = readImage(out);
    CHECK(fb.width == 900);
    CHECK(fb.height == 500);
    const std::string slice = dir.file("slice.png");
    r = test::runLakecast("render -q --slice-layer 4 --size 640x400 -o " + slice);
    INFO(r.out);
    REQUIRE(r.status == 0);
    CHECK(readImage(slice).width == 640);
}

TEST_CASE("lakecast render --transect / --slice-*: bad input, exit 2, no file", "[section][cli]") {
    const TempDir dir("section_bad");
    const TempDir outDir("section_bad_out");
    const std::string poly = dir.file("poly.geojson");
    writeText(poly, R"({"type": "Feature", "properties": {}, "geometry": {"type": "Polygon",
                 "coordinates": [[[117, 31], [118, 31], [118, 32], [117, 31]]]}})");
    const std::string out = outDir.file("s.png");
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"--transect 1,2", "found 1 vertex"},
        {"--transect \"a,b;3,4\"", "not two finite numbers"},
        {"--transect \"5,5;5,5\"", "same point"},
        {"--transect \"0,0;1,1\"", "does not cross the water"},
        {"--transect \"100,0;100,1\" --transect-crs lonlat", "does not cross the water"},
        {"--transect \"117.35,31.55;117.85,31.6\" --transect-crs mercator", "--transect-crs"},
        {"--transect " + poly, "no LineString"},
        {"--transect " + dir.file("missing.geojson"), "not found"},
        {"--slice-layer 7", "expected a layer 0 .. 4"},
        {"--slice-depth 50", "no water that deep"},
        {"--slice-depth -1", "--slice-depth"},
        {"--slice-depth 1 --transect \"117.35,31.55;117.85,31.6\"", "give one of them"},
    };
    for (const auto &[args, message] : cases) {
        const auto r = test::runLakecast("render -q " + args + " -o " + out);
        CAPTURE(args, r.out);
        CHECK(r.status == 2);
        CHECK(r.out.find(message) != std::string::npos);
        CHECK(r.out.find("lakecast: error:") != std::string::npos);
        CHECK(noFilesIn(outDir.path));
    }
}
