// Ambient occlusion of the bed (issue 11 item 5): render/bed_occlusion.h.
#include <catch2/catch.hpp>
#include <cmath>

#include "render/bed_occlusion.h"
#include "render/render_frame.h"
#include "render/surface_shading.h"
#include "render/volume.h"
#include "tests/support/render_fixtures.h"

using namespace lakecast;

namespace {

constexpr float kDx = 10.f;
constexpr float kRadius = 60.f;  // six cells

/// 60 x 40 columns, 10 m apart: a shelf 2 m deep west of i = 30, 10 m deep east of it, and
/// (trench = true) a trench 10 m deep and 3 columns wide cut into the shelf at i = 10..12.
GridGeometry stepLake(bool trench) {
    return test::makeGrid(60, 40, 4, kDx, kDx, [trench](int i, int) {
        if (trench && i >= 10 && i <= 12) return 10.f;
        return i < 30 ? 2.f : 10.f;
    });
}

}  // namespace

TEST_CASE(
    "bed ambient occlusion: open on a flat bed, darker at the foot of a slope and in a "
    "trench",
    "[render][bed_ao]") {
    const GridGeometry grid = stepLake(true);
    const Volume volume(grid, 2.f);
    const BedOcclusion ao(volume, 1.f, 1.f, kRadius);
    // Far (> radius) from the step, the trench and the grid's edge: a flat bed sees all the sky
    CHECK(ao.openness(20, 20) == 1.f);  // the shelf between the trench and the step
    CHECK(ao.openness(48, 20) == 1.f);  // the deep bed
    // The top of the step sees only lower bed: (nearly) open, lighter than the foot
    CHECK(ao.openness(29, 20) > 0.9f);
    // The foot of the step (8 m high, 2 x exaggerated; the bed ramps between columns 29 and
    // 30, so column 31 is the first on the flat below): the shelf hides part of the sky
    const float foot = ao.openness(31, 20);
    CHECK(foot < 0.95f);
    CHECK(foot > 0.5f);  // a step on one side hides at most half of it
    // Away from the foot the shadow fades
    CHECK(ao.openness(34, 20) > foot);
    CHECK(ao.openness(34, 20) < 1.f);
    // The trench's bottom has walls on both sides: darker than the foot of the one step
    CHECK(ao.openness(11, 20) < foot);
    // The light factor is the openness to the strength, bilinear between columns
    CHECK(ao.factorAt(grid.x0 + 31 * kDx, grid.y0 + 20 * kDx) == Approx(foot));
    const BedOcclusion strong(volume, 3.f, 1.f, kRadius);
    CHECK(strong.factorAt(grid.x0 + 31 * kDx, grid.y0 + 20 * kDx) ==
          Approx(std::pow(foot, 3.f)).epsilon(1e-5));
    // A steeper hillshade relief deepens the occlusion too (the same relief the light sees)
    const BedOcclusion steep(volume, 1.f, 4.f, kRadius);
    CHECK(steep.openness(31, 20) < foot);
}

TEST_CASE("bed ambient occlusion: a plane slope, however steep, is open", "[render][bed_ao]") {
    // depth rising 0.2 m per 10 m cell eastwards, drawn 10 x exaggerated: only relief above
    // the bed's tangent plane occludes
    const GridGeometry grid =
        test::makeGrid(60, 40, 4, kDx, kDx, [](int i, int) { return 1.f + 0.2f * float(i); });
    const Volume volume(grid, 10.f);
    const BedOcclusion ao(volume, 1.f, 4.f, kRadius);
    for (int i = 8; i < 52; i += 4) {
        CAPTURE(i);
        CHECK(ao.openness(i, 20) == Approx(1.f).margin(1e-4));
    }
}

TEST_CASE("bed ambient occlusion lies in [0, 1]; strength 0 changes nothing", "[render][bed_ao]") {
    const GridGeometry grid = test::islandLake(40, 28, 5, 40.f, 5.f);
    Volume volume(grid, 40.f);
    volume.setValues(test::fillValues(grid, [](int, int, int) { return 0.5f; }));
    const BedOcclusion ao(volume, 2.f, 4.f);
    const BedOcclusion off(volume, 0.f, 4.f);
    int shaded = 0;
    for (int j = 0; j < grid.ny; ++j)
        for (int i = 0; i < grid.nx; ++i) {
            const float o = ao.openness(i, j);
            REQUIRE(o >= 0.f);
            REQUIRE(o <= 1.f);
            if (std::isfinite(grid.depth[grid.columnIndex(i, j)]) && o < 0.99f) ++shaded;
        }
    CHECK(shaded > 0);  // the bowl's shore and the island's foot are occluded
    RenderSettings s;
    s.bedTintLinear = defaultBedTint();
    RenderSettings sOff = s, sOn = s;
    sOff.bedOcclusion = std::make_shared<const BedOcclusion>(off);
    sOn.bedOcclusion = std::make_shared<const BedOcclusion>(ao);
    int darker = 0;
    for (float fx = 0.05f; fx < 1.f; fx += 0.05f)
        for (float fy = 0.05f; fy < 1.f; fy += 0.05f) {
            const float x = fx * 40 * 40.f, y = fy * 28 * 40.f;
            const float h = volume.depthAt(x, y);
            if (!std::isfinite(h)) continue;
            const glm::vec3 p(x, y, -h * volume.exaggeration());
            const glm::vec3 plain = shadeBed(volume, s, p, 1.f);
            // strength 0: exactly the bed without occlusion
            REQUIRE(shadeBed(volume, sOff, p, 1.f) == plain);
            const glm::vec3 lit = shadeBed(volume, sOn, p, 1.f);
            const float f = ao.factorAt(x, y);
            REQUIRE(f >= 0.f);
            REQUIRE(f <= 1.f);
            CHECK(lit.r == Approx(plain.r * f));
            if (lit.r < plain.r * 0.98f) ++darker;
        }
    CHECK(darker > 0);
}
