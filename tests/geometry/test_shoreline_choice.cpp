// test_shoreline_choice.cpp -- the shoreline a file gives, through the real binary: without
// --feature the polygon feature that overlaps the grid most is taken; a shoreline less than
// a cell beyond the grid's edge is clipped to it (with a warning), one farther is refused.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "src/io/dataset.h"
#include "tests/io/nc_fixture.h"
#include "tests/support/cli.h"

namespace {

using lakecast::test::runLakecast;
using lakecast::test::TempDir;

const std::string kDemo = LAKECAST_SOURCE_DIR "/data/demo/chaohu_chla.nc";

/// A GeoJSON square feature in UTM 50N (the demo grid's CRS).
std::string square(const std::string &name, double x0, double x1, double y0, double y1) {
    auto pt = [](double x, double y) {
        return "[" + std::to_string(x) + "," + std::to_string(y) + "]";
    };
    return "{\"type\":\"Feature\",\"properties\":{\"name\":\"" + name +
           "\"},\"geometry\":{\"type\":\"Polygon\",\"coordinates\":[[" + pt(x0, y0) + "," +
           pt(x1, y0) + "," + pt(x1, y1) + "," + pt(x0, y1) + "," + pt(x0, y0) + "]]}}";
}

std::string writeShore(const TempDir &dir, const std::string &file, const std::string &features) {
    const std::string p = dir.file(file);
    std::ofstream(p) << "{\"type\":\"FeatureCollection\",\"crs\":{\"type\":\"name\","
                        "\"properties\":{\"name\":\"urn:ogc:def:crs:EPSG::32650\"}},"
                        "\"features\":["
                     << features << "]}";
    return p;
}

/// The "water surface area: ... (A m2)" of `lakecast shell`.
double waterArea(const std::string &out) {
    const auto at = out.find("water surface area:");
    REQUIRE(at != std::string::npos);
    const auto open = out.find('(', at);
    return std::stod(out.substr(open + 1));
}

}  // namespace

TEST_CASE("shoreline without --feature: the feature overlapping the grid, not the largest",
          "[shoreline][cli]") {
    REQUIRE(std::filesystem::exists(kDemo));
    TempDir dir("shore_choice");
    // A huge square 150 km east of the lake, and a 6 x 4 km one in the lake
    const std::string two = writeShore(dir, "two.geojson",
                                       square("far", 700000, 800000, 3400000, 3500000) + "," +
                                           square("lake", 549000, 555000, 3485000, 3489000));
    const auto r =
        runLakecast("shell " + kDemo + " --shoreline " + two + " -o " + dir.file("s.ply"));
    INFO(r.out);
    REQUIRE(r.status == 0);
    CHECK(waterArea(r.out) == Approx(6000.0 * 4000.0).epsilon(1e-4));
    // Asked for by name, the far one is still refused (outside the grid)
    const auto far = runLakecast("shell " + kDemo + " --shoreline " + two +
                                 " --feature name=far -o " + dir.file("f.ply"));
    CHECK(far.status == 2);
    CHECK(far.out.find("lies outside the grid") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir.file("f.ply")));
}

TEST_CASE("a shoreline less than a cell beyond the grid's edge is clipped to it, with a warning",
          "[shoreline][cli]") {
    TempDir dir("shore_clip");
    const lakecast::Dataset data = lakecast::Dataset::open(kDemo);
    const lakecast::GridGeometry &g = data.grid();
    const double west = g.originX + g.x0 - 0.5 * g.dx;  // the grid box's west edge (UTM)
    REQUIRE(g.dx > 100.f);
    const std::string edge =
        writeShore(dir, "edge.geojson", square("edge", west - 80.0, 530000, 3496000, 3500000));
    const auto r =
        runLakecast("shell " + kDemo + " --shoreline " + edge + " -o " + dir.file("e.ply"));
    INFO(r.out);
    REQUIRE(r.status == 0);
    CHECK(r.out.find("lakecast: warning: " + edge +
                     ": 2 shoreline vertices lie up to 80.0 m beyond the grid's edge (less than "
                     "a cell): the shoreline is clipped to the grid") != std::string::npos);
    // The area inside the grid box only
    CHECK(waterArea(r.out) == Approx((530000.0 - west) * 4000.0).epsilon(1e-4));
    // Three cells beyond: the wrong lake or CRS, refused
    const std::string out =
        writeShore(dir, "out.geojson", square("out", west - 3.0 * g.dx, 530000, 3496000, 3500000));
    const auto o =
        runLakecast("shell " + kDemo + " --shoreline " + out + " -o " + dir.file("o.ply"));
    CHECK(o.status == 2);
    CHECK(o.out.find("lies outside the grid") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir.file("o.ply")));
}
