// A 2-D field draped on the bed (render/drape.h): the value sampling, and that a draped bed
// pixel is the TF colour of the field under it times the bed's light.
#include <catch2/catch.hpp>
#include <cmath>
#include <glm/geometric.hpp>
#include <memory>
#include <set>

#include "render/camera.h"
#include "render/drape.h"
#include "render/render_frame.h"
#include "render/volume.h"
#include "tests/support/render_fixtures.h"

using namespace lakecast;

TEST_CASE("BedDrape samples the field bilinearly between column centres", "[render][drape]") {
    const GridGeometry g = test::boxLake(4, 3, 1, 10.f, 2.f);  // centres at 5, 15, 25, 35
    std::vector<float> v(g.columnCount());
    for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) v[g.columnIndex(i, j)] = float(10 * i + j);
    const BedDrape d(g, v, test::rampTf(0.f, 40.f, 10.f));
    CHECK(d.valueAt(5.f, 5.f) == Approx(0.f));
    CHECK(d.valueAt(25.f, 15.f) == Approx(21.f));
    CHECK(d.valueAt(20.f, 10.f) == Approx(15.5f));  // the mean of four centres
    CHECK(d.valueAt(1.f, 1.f) == Approx(0.f));      // clamped to the first centre
    CHECK(std::isnan(d.valueAt(-1.f, 5.f)));        // outside the grid box
    CHECK(std::isnan(d.valueAt(5.f, 31.f)));
    // A blank corner leaves the others' weights renormalised
    v[g.columnIndex(1, 0)] = test::nan();
    const BedDrape blank(g, v, test::rampTf(0.f, 40.f, 10.f));
    CHECK(blank.valueAt(10.f, 5.f) == Approx(0.f));
    CHECK(std::isnan(blank.valueAt(15.f, 5.f)));  // only the blank centre has weight
    const glm::vec3 sand(0.4f, 0.3f, 0.2f);
    CHECK(blank.albedo(15.f, 5.f, sand) == sand);
    const TfTable &tf = blank.tf();
    CHECK(blank.albedo(25.f, 15.f, sand) ==
          tf.coloursLinear[std::size_t(tf.colourIndex(tf.normalise(21.f)))]);
    CHECK_THROWS(BedDrape(g, std::vector<float>(3, 0.f), test::rampTf(0.f, 1.f, 1.f)));
}

TEST_CASE("a draped bed pixel is the TF colour of the field under it times the bed's light",
          "[render][drape]") {
    // A curved bed (H = 1 + 3 (x / 800 m)^2, so the light varies with the slope) and a
    // field linear in x and y: bilinear sampling reproduces the field exactly between the
    // first and last column centres.
    const int nx = 32, ny = 20;
    const float dx = 25.f;
    const auto depth = [&](float x) { return 1.f + 3.f * (x / 800.f) * (x / 800.f); };
    const GridGeometry g = test::makeGrid(
        nx, ny, 1, dx, dx, [&](int i, int) { return depth((float(i) + 0.5f) * dx); });
    const auto field = [&](float x, float y) { return 2.f + x / 100.f + y / 250.f; };
    std::vector<float> values(g.columnCount());
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
            values[g.columnIndex(i, j)] = field((float(i) + 0.5f) * dx, (float(j) + 0.5f) * dx);
    const float E = 20.f;
    Volume volume(g, E);
    volume.setValues(values);
    const TfTable clear = test::constantTf(0.f, glm::vec3(1.f, 0.f, 1.f), volume.smallestSpacing());
    const TfTable tf = test::rampTf(2.f, 12.f, volume.smallestSpacing(), 0.f, 10, 64);

    RenderSettings s;
    s.width = 160;
    s.height = 110;
    s.bedTintLinear.clear();
    s.sunDirection = glm::vec3(-0.5f, 0.3f, 0.8f);
    const Camera cam = namedView("oblique", volume.renderBounds(), float(s.width) / s.height);
    // The light: the same render with a white drape
    RenderSettings white = s;
    white.drape = std::make_shared<const BedDrape>(
        g, values, test::constantTf(0.f, glm::vec3(1.f), volume.smallestSpacing()));
    RenderSettings draped = s;
    draped.drape = std::make_shared<const BedDrape>(g, values, tf);
    const Framebuffer light = renderFrame(volume, clear, nullptr, cam, white);
    const Framebuffer image = renderFrame(volume, clear, nullptr, cam, draped);
    const Framebuffer plain = renderFrame(volume, clear, nullptr, cam, s);

    const CameraRays rays(cam, s.width, s.height);
    const float xLo = g.x0, xHi = g.x0 + (nx - 1) * dx, yLo = g.y0, yHi = g.y0 + (ny - 1) * dx;
    int tested = 0, differFromPlain = 0;
    double worst = 0.0, lightMin = 1e9, lightMax = 0.0;
    std::set<int> levels;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            glm::vec3 o, d;
            rays.ray(float(x) + 0.5f, float(y) + 0.5f, o, d);
            if (!(d.z < 0.f)) continue;
            // Water surface entry, then the first point below the bed (z = -E H, H bilinear
            // as the renderer has it), bisected
            const float tIn = -o.z / d.z;
            const glm::vec3 in = o + tIn * d;
            const auto below = [&](float t) {
                const glm::vec3 q = o + t * d;
                const float h = volume.depthAt(q.x, q.y);
                return !std::isnan(h) && q.z < -E * h;
            };
            float t0 = tIn, t1 = tIn;
            const float step = 0.5f;
            while (!below(t1) && t1 < tIn + 4000.f) t0 = t1, t1 += step;
            if (!below(t1)) continue;
            for (int it = 0; it < 40; ++it) {
                const float tm = 0.5f * (t0 + t1);
                (below(tm) ? t1 : t0) = tm;
            }
            const glm::vec3 p = o + t1 * d;
            const auto inside = [&](glm::vec3 q) {
                return q.x > xLo + dx && q.x < xHi - dx && q.y > yLo + dx && q.y < yHi - dx;
            };
            if (!inside(in) || !inside(p)) continue;
            const glm::vec4 L = light.at(x, y), c = image.at(x, y);
            REQUIRE(L.a == Approx(1.f));
            lightMin = std::min(lightMin, double(L.r));
            lightMax = std::max(lightMax, double(L.r));
            const int q = tf.colourIndex(tf.normalise(field(p.x, p.y)));
            levels.insert(q);
            // The level the hit point's value picks, or a neighbour (rounding at a level edge)
            double best = 1e9;
            for (int k = std::max(q - 1, 0); k <= std::min(q + 1, 63); ++k) {
                const glm::vec3 e = tf.coloursLinear[std::size_t(k)] * glm::vec3(L);
                best = std::min(best, double(std::max({std::abs(c.r - e.r), std::abs(c.g - e.g),
                                                       std::abs(c.b - e.b)})));
            }
            worst = std::max(worst, best);
            ++tested;
            if (glm::length(glm::vec3(c) - glm::vec3(plain.at(x, y))) > 0.05f) ++differFromPlain;
        }
    INFO(tested << " pixels, worst " << worst << ", light " << lightMin << " .. " << lightMax
                << ", " << levels.size() << " colour levels");
    REQUIRE(tested > 2000);
    CHECK(worst < 2e-3);
    CHECK(levels.size() >= 30);           // the field's range spans most of the colours
    CHECK(lightMax - lightMin > 0.01);    // lit as the bed is: the slope and the sun show
    CHECK(differFromPlain > tested / 2);  // not the plain sand bed
}

TEST_CASE("the frame cache is keyed on the drape", "[render][drape]") {
    const GridGeometry g = test::boxLake(16, 12, 1, 25.f, 2.f);
    Volume volume(g, 20.f);
    std::vector<float> a(g.columnCount()), b(g.columnCount());
    for (std::size_t c = 0; c < a.size(); ++c) a[c] = float(c % 16), b[c] = float(15 - c % 16);
    volume.setValues(a);
    const TfTable clear = test::constantTf(0.f, glm::vec3(1.f), volume.smallestSpacing());
    const TfTable tf = test::rampTf(0.f, 15.f, volume.smallestSpacing());
    RenderSettings s;
    s.width = 64;
    s.height = 48;
    const Camera cam = namedView("oblique", volume.renderBounds(), 64.f / 48.f);
    s.drape = std::make_shared<const BedDrape>(g, a, tf);
    FrameCache cache;
    const Framebuffer first = renderFrame(volume, clear, nullptr, cam, s, nullptr, &cache);
    CHECK(renderFrame(volume, clear, nullptr, cam, s, nullptr, &cache).rgba == first.rgba);
    s.drape = std::make_shared<const BedDrape>(g, b, tf);
    const Framebuffer second = renderFrame(volume, clear, nullptr, cam, s, nullptr, &cache);
    CHECK(second.rgba == renderFrame(volume, clear, nullptr, cam, s).rgba);
    CHECK(second.rgba != first.rgba);
}
