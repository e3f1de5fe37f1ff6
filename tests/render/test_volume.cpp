#include <catch2/catch.hpp>
#include <random>

#include "geometry/error.h"
#include "render/volume.h"
#include "tests/support/render_fixtures.h"

using namespace lakecast;
using lakecast::test::nan;

TEST_CASE("trilinear sampling is exact on a linear field (sigma grid)", "[render]") {
    // Depth linear in (i, j) so its bilinear interpolation is exact too.
    const int nx = 9, ny = 7, nk = 5;
    const float dx = 20.f, dy = 30.f, e = 10.f;
    const GridGeometry g =
        test::makeGrid(nx, ny, nk, dx, dy, [](int i, int j) { return 2.f + 0.5f * i + 0.25f * j; });
    Volume vol(g, e);
    auto field = [](float i, float j, float k) { return 3.f + 0.7f * i - 0.4f * j + 1.3f * k; };
    vol.setValues(test::fillValues(g, [&](int i, int j, int k) { return field(i, j, k); }));
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> ui(0.f, float(nx - 1)), uj(0.f, float(ny - 1)),
        us(0.f, 1.f);
    for (int n = 0; n < 500; ++n) {
        const float fi = ui(rng), fj = uj(rng);
        const float h = 2.f + 0.5f * fi + 0.25f * fj;
        const float sigma = us(rng);
        const float d = sigma * h;
        const glm::vec3 p(g.x0 + fi * dx, g.y0 + fj * dy, -d * e);
        const float k = std::clamp(sigma * nk - 0.5f, 0.f, float(nk - 1));
        CAPTURE(fi, fj, sigma);
        CHECK(vol.sample(p) == Approx(field(fi, fj, k)).margin(2e-4));
    }
}

TEST_CASE("trilinear sampling is exact on a linear field (z-level grid)", "[render]") {
    const std::vector<float> levels = {0.5f, 1.5f, 3.f, 5.f, 8.f};
    const int nx = 6, ny = 5, nk = 5;
    const float dx = 10.f, e = 4.f;
    const GridGeometry g = test::makeGrid(
        nx, ny, nk, dx, dx, [](int, int) { return 9.f; }, VerticalKind::ZLevel, levels);
    Volume vol(g, e);
    // Linear in i, j and in depth: between layer centres it is linear in k too.
    vol.setValues(test::fillValues(
        g, [&](int i, int j, int k) { return 1.f + 0.2f * i + 0.1f * j - 0.5f * levels[k]; }));
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> ui(0.f, nx - 1.f), uj(0.f, ny - 1.f), ud(0.f, 9.f);
    for (int n = 0; n < 500; ++n) {
        const float fi = ui(rng), fj = uj(rng), d = ud(rng);
        const glm::vec3 p(g.x0 + fi * dx, g.y0 + fj * dx, -d * e);
        const float dc = std::clamp(d, levels.front(), levels.back());
        CAPTURE(fi, fj, d);
        CHECK(vol.sample(p) == Approx(1.f + 0.2f * fi + 0.1f * fj - 0.5f * dc).margin(2e-4));
    }
}

TEST_CASE("corner values worked by hand, with blank corners renormalised", "[render]") {
    const GridGeometry g = test::boxLake(2, 2, 2, 10.f, 4.f);  // sigma 0.25, 0.75 -> d 1, 3
    Volume vol(g, 1.f);
    std::vector<float> v = {1, 2, 3, 4, 5, 6, 7, 8};  // (i, j, k) order: x fastest
    vol.setValues(v);
    const glm::vec3 centre(10.f, 10.f, -2.f);  // midway between all eight centres
    CHECK(vol.sample(centre) == Approx(4.5f));
    CHECK(vol.sample({5.f, 5.f, -1.f}) == Approx(1.f));    // voxel (0,0,0) centre
    CHECK(vol.sample({15.f, 15.f, -3.f}) == Approx(8.f));  // voxel (1,1,1) centre
    v[7] = nan();                                          // blank corner: mean of the other seven
    vol.setValues(v);
    CHECK(vol.sample(centre) == Approx((1 + 2 + 3 + 4 + 5 + 6 + 7) / 7.f));
    CHECK(std::isnan(vol.sample({15.f, 15.f, -3.f})));  // at a blank centre
    std::fill(v.begin(), v.end(), nan());
    vol.setValues(v);
    CHECK(std::isnan(vol.sample(centre)));  // all eight blank: transparent
}

TEST_CASE("outside the box, above the surface and over land is transparent", "[render]") {
    GridGeometry g = test::boxLake(4, 4, 3, 10.f, 5.f);
    g.depth[g.columnIndex(3, 3)] = nan();  // a land column
    Volume vol(g, 2.f);
    vol.setValues(test::fillValues(
        g, [](int, int, int) { return 1.f; }, false));
    CHECK(vol.sample({20.f, 20.f, -3.f}) == Approx(1.f));
    CHECK(std::isnan(vol.sample({-1.f, 20.f, -3.f})));
    CHECK(std::isnan(vol.sample({20.f, 41.f, -3.f})));
    CHECK(std::isnan(vol.sample({20.f, 20.f, 0.5f})));
    CHECK(std::isnan(vol.sample({20.f, 20.f, -10.5f})));
    CHECK(std::isnan(vol.sample({35.f, 35.f, -1.f})));  // over the land column
    CHECK(std::isnan(vol.depthAt(35.f, 35.f)));
    CHECK(vol.depthAt(25.f, 25.f) == Approx(5.f));  // renormalised over the water corners
}

TEST_CASE("bounds, exaggeration and the reference spacing", "[render]") {
    const GridGeometry g =
        test::makeGrid(10, 4, 5, 100.f, 80.f, [](int i, int) { return 1.f + i; });
    Volume vol(g, 20.f);
    const Bounds3 b = vol.renderBounds();
    CHECK(b.lo.x == Approx(0.f));
    CHECK(b.hi.x == Approx(1000.f));
    CHECK(b.hi.y == Approx(320.f));
    CHECK(b.lo.z == Approx(-10.f * 20.f));
    CHECK(b.hi.z == 0.f);
    CHECK(vol.maxDepth() == Approx(10.f));
    // vertical spacing at the deepest column: 0.2 * 10 m * 20 = 40 < 80
    CHECK(vol.smallestSpacing() == Approx(40.f));
    CHECK(vol.depthAt(g.x0 + 2.5f * 100.f, 100.f) == Approx(3.5f));
}

TEST_CASE("a grid that cannot be sampled is refused", "[render]") {
    GridGeometry g = test::boxLake(3, 3, 3, 10.f, 5.f);
    g.levels = {0.2f, 0.2f, 0.8f};
    CHECK_THROWS_AS(Volume(g, 1.f), Error);
    g = test::boxLake(3, 3, 3, 10.f, 5.f);
    CHECK_THROWS_AS(Volume(g, 0.f), Error);
    g.depth.pop_back();
    CHECK_THROWS_AS(Volume(g, 1.f), Error);
    Volume ok(test::boxLake(3, 3, 3, 10.f, 5.f), 1.f);
    CHECK_THROWS_AS(ok.setValues(std::vector<float>(5, 1.f)), Error);
}
