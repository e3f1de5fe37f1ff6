// test_shoreline.cpp -- shoreline validation, orientation and bathymetry sampling.
#include <catch2/catch.hpp>
#include <cmath>

#include "geometry/bathymetry.h"
#include "geometry/error.h"
#include "geometry/shoreline.h"
#include "tests/geometry/shell_fixtures.h"

using namespace lakecast;

namespace {
std::string validationMessage(Shoreline s) {
    try {
        validateShoreline(s, "lake.geojson");
    } catch (const Error &e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST_CASE("validateShoreline reorients rings silently", "[geometry]") {
    Shoreline s;
    LakePolygon p;
    p.outer = test::circleRing(0, 0, 100, 16, /*ccw=*/false);
    p.holes.push_back(test::circleRing(0, 0, 20, 8, /*ccw=*/true));
    p.outer.points.push_back(p.outer.points.front());  // closed as in GeoJSON
    s.polygons.push_back(p);
    REQUIRE(signedArea(s.polygons[0].outer) < 0);
    validateShoreline(s);
    CHECK(s.polygons[0].outer.points.size() == 16);  // closing repeat dropped
    CHECK(signedArea(s.polygons[0].outer) > 0);
    CHECK(signedArea(s.polygons[0].holes[0]) < 0);
    const double expected =
        0.5 * 16 * 100 * 100 * std::sin(2 * M_PI / 16) - 0.5 * 8 * 20 * 20 * std::sin(2 * M_PI / 8);
    CHECK(waterArea(s) == Approx(expected).epsilon(1e-12));
    CHECK(containsPoint(s, {50, 0}));
    CHECK_FALSE(containsPoint(s, {0, 0}));    // on the island
    CHECK_FALSE(containsPoint(s, {200, 0}));  // outside
}

TEST_CASE("validateShoreline rejects bad rings naming ring and vertex", "[geometry]") {
    SECTION("empty") {
        CHECK_THAT(validationMessage(Shoreline{}), Catch::Contains("no water polygon"));
    }
    SECTION("fewer than 3 points") {
        Shoreline s;
        s.polygons.push_back({});
        s.polygons[0].outer.points = {{0, 0}, {1, 0}, {0, 0}};
        const std::string m = validationMessage(s);
        CHECK_THAT(m, Catch::Contains("lake.geojson"));
        CHECK_THAT(m, Catch::Contains("polygon 0 outer ring"));
        CHECK_THAT(m, Catch::Contains("at least 3"));
    }
    SECTION("self-intersecting bow tie") {
        Shoreline s;
        s.polygons.push_back({});
        s.polygons[0].outer.points = {{0, 0}, {10, 0}, {0, 10}, {14, 12}};
        const std::string m = validationMessage(s);
        CHECK_THAT(m, Catch::Contains("self-intersection"));
        CHECK_THAT(m, Catch::Contains("polygon 0 outer ring edge from vertex 1 to vertex 2"));
        CHECK_THAT(m, Catch::Contains("vertex 3 to vertex 0"));
    }
    SECTION("a spike that folds back") {
        Shoreline s;
        s.polygons.push_back({});
        s.polygons[0].outer.points = {{0, 0}, {10, 0}, {10, 10}, {5, 10}, {12, 10}, {0, 10}};
        CHECK_THAT(validationMessage(s), Catch::Contains("self-intersection"));
    }
    SECTION("collinear (zero area)") {
        Shoreline s;
        s.polygons.push_back({});
        s.polygons[0].outer.points = {{0, 0}, {1, 1}, {2, 2}};
        CHECK_THAT(validationMessage(s), Catch::Contains("degenerate"));
    }
    SECTION("island crossing the shore") {
        Shoreline s = test::islandLake();
        s.polygons[0].holes[0] = test::rectRing(3500, 700, 4500, 1300);
        const std::string m = validationMessage(s);
        CHECK_THAT(m, Catch::Contains("rings intersect"));
        CHECK_THAT(m, Catch::Contains("polygon 0 hole 0 edge from vertex"));
    }
    SECTION("island outside the lake") {
        Shoreline s = test::islandLake();
        s.polygons[0].holes[0] = test::rectRing(5000, 700, 5500, 1300);
        const std::string m = validationMessage(s);
        CHECK_THAT(m, Catch::Contains("polygon 0 hole 0: vertex 0"));
        CHECK_THAT(m, Catch::Contains("outside its outer ring"));
    }
    SECTION("non-finite coordinate") {
        Shoreline s = test::islandLake();
        s.polygons[0].outer.points[2].y = NAN;
        CHECK_THAT(validationMessage(s), Catch::Contains("polygon 0 outer ring: vertex 2"));
    }
    SECTION("a valid lake passes") { CHECK(validationMessage(test::islandLake()).empty()); }
}

TEST_CASE("Bathymetry samples bilinearly and honours nodata", "[geometry]") {
    Bathymetry b;
    b.nx = 3, b.ny = 2, b.x0 = 10, b.y0 = 20, b.dx = 2, b.dy = 4;
    // depth = 1 + 0.5 x_index + 2 y_index (linear) with one nodata corner
    b.depth = {1.f, 1.5f, 2.f, 3.f, 3.5f, NAN};
    CHECK(b.sample(10, 20) == Approx(1.0));
    CHECK(b.sample(11, 22) == Approx(1.0 + 0.25 + 1.0));  // exact on a linear field
    CHECK(b.sample(0, 0) == Approx(1.0));                 // clamped outside
    // In the cell with the NaN corner the weights renormalise over the three valid ones.
    const float v = b.sample(13, 22);
    const double w[3] = {0.25, 0.25, 0.25};  // (1.5, 2, 3.5) at tx = ty = 0.5
    CHECK(v == Approx((w[0] * 1.5 + w[1] * 2 + w[2] * 3.5) / 0.75));
    Bathymetry all = b;
    all.depth.assign(6, NAN);
    CHECK(std::isnan(all.sample(12, 22)));
    const Bathymetry f = fillNoData(b);
    CHECK(std::isfinite(f.at(2, 1)));
    CHECK(f.at(2, 1) == Approx((1.5 + 2 + 3.5) / 3.0));
    CHECK(f.at(0, 0) == 1.f);  // valid samples untouched
}
