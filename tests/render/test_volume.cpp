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

TEST_CASE("the render grid: nodes regular in z, each column's own profile, blanks filled",
          "[render]") {
    // Depth varies by column; the field is linear in true depth inside the layer range
    const int nx = 6, ny = 5, nk = 8;
    GridGeometry g = test::makeGrid(nx, ny, nk, 20.f, 20.f,
                                    [](int i, int j) { return 4.f + 1.f * i + 0.5f * j; });
    g.depth[g.columnIndex(5, 4)] = nan();  // a land corner column
    const float e = 10.f;
    Volume vol(g, e);
    const auto field = [&g](int i, int j, int k) {
        const float h = g.depth[g.columnIndex(i, j)];
        return 2.f + 0.3f * g.levels[k] * h + 0.1f * i;
    };
    vol.setValues(test::fillValues(g, field, false));
    const float dz = vol.renderSpacingZ();
    CHECK(vol.renderNodesZ() >= 2 * nk);  // finer than the thinnest layer at the deepest column
    CHECK(float(vol.renderNodesZ() - 1) * dz == Approx(-vol.renderBounds().lo.z));
    int checked = 0;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const float h = g.depth[g.columnIndex(i, j)];
            if (std::isnan(h)) continue;
            for (int kz = 0; kz < vol.renderNodesZ(); ++kz) {
                const float z = -float(kz) * dz;
                const float d = -z / e;
                const glm::vec3 p(g.x0 + float(i) * g.dx, g.y0 + float(j) * g.dy, z);
                // On a node the render grid is the model sampler at the column centre: linear
                // in depth between the first and last layer centres, clamped beyond
                const float dc = std::clamp(d, g.levels.front() * h, g.levels.back() * h);
                CAPTURE(i, j, kz, d, h);
                CHECK(vol.sampleRender(p) == Approx(2.f + 0.3f * dc + 0.1f * i).margin(1e-4));
                if (d <= h) CHECK(vol.sampleRender(p) == Approx(vol.sample(p)).margin(1e-4));
                ++checked;
            }
        }
    CHECK(checked > 100);
    // The land column takes the mean of its three water neighbours; outside the box is blank
    const float z = -2.f * dz;
    const auto at = [&](int i, int j) {
        return vol.sampleRender({g.x0 + float(i) * g.dx, g.y0 + float(j) * g.dy, z});
    };
    CHECK(std::isnan(vol.sample({g.x0 + 5 * g.dx, g.y0 + 4 * g.dy, z})));
    CHECK(at(5, 4) == Approx((at(4, 4) + at(5, 3) + at(4, 3)) / 3.f).margin(1e-5));
    CHECK(std::isnan(vol.sampleRender({g.x0 - g.dx, g.y0, z})));
    CHECK(std::isnan(vol.sampleRender({g.x0, g.y0, 1.f})));
    // Between nodes: trilinear
    const glm::vec3 q(g.x0 + 1.25f * g.dx, g.y0 + 2.5f * g.dy, -3.5f * dz);
    float expected = 0.f;
    for (int c = 0; c < 8; ++c) {
        const float wi = (c & 1) ? 0.25f : 0.75f, wj = 0.5f, wk = 0.5f;
        const glm::vec3 node(g.x0 + float(1 + (c & 1)) * g.dx,
                             g.y0 + float(2 + ((c >> 1) & 1)) * g.dy, -float(3 + (c >> 2)) * dz);
        expected += wi * wj * wk * vol.sampleRender(node);
    }
    CHECK(vol.sampleRender(q) == Approx(expected).margin(1e-4));
}

TEST_CASE("the render grid of a z-level lake fills below the bed from the last layer", "[render]") {
    GridGeometry g = test::boxLake(3, 3, 4, 10.f, 8.f);
    g.vertical = VerticalKind::ZLevel;
    g.levels = {1.f, 3.f, 5.f, 7.f};
    g.depth[g.columnIndex(0, 0)] = 4.f;  // layers 2 and 3 below its bed
    Volume vol(g, 1.f);
    vol.setValues(test::fillValues(g, [&g](int i, int j, int k) {
        return (i == 0 && j == 0 && k >= 2) ? nan() : float(10 * k + i);
    }));
    const glm::vec3 deep(g.x0, g.y0, -6.5f);
    CHECK(std::isnan(vol.sample(deep)));
    CHECK(vol.sampleRender(deep) == Approx(10.f));  // the value of layer 1 (d = 3), clamped
    CHECK(vol.sampleRender({g.x0 + g.dx, g.y0, -4.f}) ==
          Approx(vol.sample({g.x0 + g.dx, g.y0, -4.f})));
}
