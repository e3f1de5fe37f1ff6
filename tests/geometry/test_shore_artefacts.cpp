// test_shore_artefacts.cpp -- the image artefacts of issue 11 item 6 at their cause.
#include <catch2/catch.hpp>
#include <cmath>
#include <glm/vec2.hpp>

#include "geometry/mask_outline.h"
#include "render/render_frame.h"
#include "render/surface_shading.h"
#include "render/volume.h"
#include "tests/support/render_fixtures.h"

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

TEST_CASE("the bed is lit where the shell reaches over a land column (no dark notches)",
          "[render][artefacts]") {
    // Where the shell's bed lies over a land column the volume has no depth; the bed there
    // is lit like the bed beside it, not with the ambient term only (ROMS top view: dark
    // notches at the cell corners, dark boxes around islands). Flat 4 m bed, a one-cell
    // island at (5, 5), sun overhead.
    GridGeometry grid = test::makeGrid(10, 10, 3, 100.f, 100.f, [](int, int) { return 4.f; });
    grid.depth[grid.columnIndex(5, 5)] = NAN;
    const Volume volume(grid, 10.f);
    RenderSettings s;
    s.sunDirection = glm::vec3(0.f, 0.f, 1.f);
    const float z = -4.f * 10.f;
    const glm::vec3 water = shadeBed(volume, s, glm::vec3(350.f, 350.f, z), 1.f);
    // In the island cell, near its corners (outside the diamond through its face midpoints)
    for (const glm::vec2 q : {glm::vec2(510.f, 510.f), glm::vec2(590.f, 510.f),
                              glm::vec2(510.f, 590.f), glm::vec2(590.f, 590.f)}) {
        INFO("at (" << q.x << ", " << q.y << ")");
        REQUIRE(std::isnan(volume.depthAt(q.x, q.y)));  // over the land column
        const glm::vec3 c = shadeBed(volume, s, glm::vec3(q.x, q.y, z), 1.f);
        CHECK(std::isfinite(c.r));
        CHECK(c.r == Approx(water.r).epsilon(0.02));
        CHECK(c.g == Approx(water.g).epsilon(0.02));
    }
}
