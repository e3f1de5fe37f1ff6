// test_shore_artefacts.cpp -- the image artefacts of issue 11 item 6 at their cause.
#include <catch2/catch.hpp>
#include <cmath>

#include "geometry/mask_outline.h"

using namespace lakecast;

TEST_CASE("a grid-mask outline reaches into land cells at their corners", "[geometry][artefacts]") {
    // Why the bed must be lit over land columns: marching squares through the face midpoints
    // cut across the corner of a land cell with water on three sides and make a one-cell
    // island a diamond; corner cutting then reaches into land cells at the water's reflex
    // corners. So the shell's water (and bed) lies over land columns there.
    CellMask m;
    m.nx = 12, m.ny = 10, m.dx = m.dy = 100.0;
    m.water.assign(std::size_t(m.nx) * m.ny, 0);
    for (int j = 1; j < 9; ++j)
        for (int i = 1; i < 11; ++i) m.water[std::size_t(j) * m.nx + i] = 1;
    m.water[std::size_t(5) * m.nx + 5] = 0;  // a one-cell island
    const Shoreline s = outlineMask(m, 3);
    REQUIRE(s.polygons.size() == 1);
    REQUIRE(s.polygons[0].holes.size() == 1);
    // The island cell's corners are water, its centre land
    CHECK(!containsPoint(s, {500.0, 500.0}));
    for (const glm::dvec2 q : {glm::dvec2(455.0, 455.0), glm::dvec2(545.0, 455.0),
                               glm::dvec2(455.0, 545.0), glm::dvec2(545.0, 545.0)})
        CHECK(containsPoint(s, q));
}
