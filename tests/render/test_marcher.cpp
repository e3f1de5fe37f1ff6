#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "render/framebuffer.h"
#include "render/marcher.h"
#include "render/render_frame.h"
#include "render/volume.h"
#include "tests/support/render_fixtures.h"

using namespace lakecast;

namespace {

/// A vertical ray down through the middle of a box lake, with its span in the water.
detail::MarchRay verticalRay(const Volume &vol, float jitter) {
    const Bounds3 b = vol.renderBounds();
    detail::MarchRay r;
    r.o = glm::vec3(b.centre().x, b.centre().y, 10.f);
    r.d = glm::vec3(0.f, 0.f, -1.f);
    r.tGrid = 10.f;
    r.jitter = jitter;
    r.spanCount = 1;
    r.spans[0] = {10.f, 10.f - b.lo.z};
    return r;
}

RenderSettings bareSettings(int w, int h) {
    RenderSettings s;
    s.width = w;
    s.height = h;
    s.transparentBackground = true;
    s.drawBed = false;
    s.drawWalls = false;
    s.earlyExit = 1.f;
    s.marcher = RenderSettings::Marcher::Scalar;
    return s;
}

}  // namespace

TEST_CASE("a constant medium's transmittance is exp(-sigma L) whatever the step", "[render]") {
    const GridGeometry g = test::boxLake(6, 5, 4, 50.f, 6.f);
    Volume vol(g, 10.f);  // depth 6 m -> 60 render units; dref = min(50, 1.5 * 10) = 15
    vol.setValues(test::fillValues(g, [](int, int, int) { return 0.5f; }));
    const float alpha = 0.3f;
    const glm::vec3 colour(0.2f, 0.6f, 0.9f);
    const TfTable tf = test::constantTf(alpha, colour, vol.smallestSpacing());
    const detail::PreparedTf prepared(tf);
    const float sigma = -std::log(1.f - alpha) / vol.smallestSpacing();

    SECTION("marchScalar, one span, many steps and jitters") {
        const float length = -vol.renderBounds().lo.z;
        const float expectedA = 1.f - std::exp(-sigma * length);
        for (float factor : {0.05f, 0.25f, 0.5f, 0.9f, 1.7f, 3.3f, 10.f}) {
            for (float jitter : {0.f, 0.37f, 0.99f}) {
                detail::MarchParams p;
                p.dt = factor * vol.smallestSpacing();
                p.earlyExit = 1.f;
                const detail::MarchRay ray = verticalRay(vol, jitter);
                detail::MarchResult res;
                detail::marchScalar(vol.view(), prepared.view(), p, &ray, 1, &res);
                CAPTURE(factor, jitter);
                CHECK(res.a == Approx(expectedA).margin(2e-6));
                CHECK(res.c.g == Approx(expectedA * colour.g).margin(2e-6));
                CHECK(res.samples >= 1u);
            }
        }
    }
    SECTION("renderFrame, oblique rays through the box") {
        Camera cam;
        const Bounds3 b = vol.renderBounds();
        cam.position = b.centre() + glm::vec3(-120.f, -200.f, 90.f);
        cam.target = b.centre();
        cam.fovDegrees = 50.f;
        for (float factor : {0.2f, 0.5f, 1.3f}) {
            RenderSettings s = bareSettings(40, 30);
            s.stepFactor = factor;
            const Framebuffer fb = renderFrame(vol, tf, nullptr, cam, s);
            const CameraRays rays(cam, s.width, s.height);
            int hits = 0;
            for (int y = 0; y < s.height; ++y)
                for (int x = 0; x < s.width; ++x) {
                    glm::vec3 o, d;
                    rays.ray(x + 0.5f, y + 0.5f, o, d);
                    float t0, t1;
                    const float expected = b.intersect(o, d, 0.f, 1e30f, t0, t1)
                                               ? 1.f - std::exp(-sigma * (t1 - t0))
                                               : 0.f;
                    hits += expected > 0.f;
                    CAPTURE(factor, x, y);
                    CHECK(fb.at(x, y).a == Approx(expected).margin(2e-4));
                }
            CHECK(hits > 200);
        }
    }
}

TEST_CASE("opacity does not depend on the step size", "[render]") {
    const GridGeometry g = test::islandLake(24, 16, 5, 40.f, 5.f);
    Volume vol(g, 30.f);
    vol.setValues(test::fillValues(
        g, [](int i, int j, int k) { return std::sin(0.4f * i) * std::cos(0.3f * j) + 0.3f * k; }));
    const TfTable tf = test::rampTf(-1.f, 2.2f, vol.smallestSpacing(), std::log(4.f) / 5.f);
    const Camera cam = namedView("oblique", vol.renderBounds(), 4.f / 3.f);
    RenderSettings s = bareSettings(64, 48);
    s.spp = 4;
    s.stepFactor = 0.5f;
    const Framebuffer a = renderFrame(vol, tf, nullptr, cam, s);
    s.stepFactor = 0.125f;
    const Framebuffer b = renderFrame(vol, tf, nullptr, cam, s);
    double sumDiff = 0.0, sumA = 0.0;
    float maxDiff = 0.f;
    for (std::size_t i = 0; i < a.rgba.size(); ++i) {
        const float d = std::abs(a.rgba[i].a - b.rgba[i].a);
        sumDiff += d;
        sumA += b.rgba[i].a;
        maxDiff = std::max(maxDiff, d);
    }
    CHECK(sumA > 100.0);  // the lake is in the picture
    CHECK(sumDiff / double(a.rgba.size()) < 0.01);
    CHECK(maxDiff < 0.08f);
}

TEST_CASE("nothing outside the grid box contributes, no NaN reaches the image", "[render]") {
    const GridGeometry g = test::boxLake(8, 8, 3, 25.f, 4.f);
    Volume vol(g, 20.f);
    vol.setValues(test::fillValues(g, [](int i, int, int) { return float(i); }));
    const TfTable tf = test::rampTf(0.f, 7.f, vol.smallestSpacing());
    Camera cam;
    cam.position = {100.f, -400.f, 300.f};
    cam.target = {100.f, 100.f, -40.f};
    cam.fovDegrees = 60.f;  // wide: much of the image misses the box
    RenderSettings s = bareSettings(48, 36);
    const Framebuffer fb = renderFrame(vol, tf, nullptr, cam, s);
    const CameraRays rays(cam, s.width, s.height);
    int misses = 0;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            const glm::vec4 c = fb.at(x, y);
            REQUIRE(std::isfinite(c.r + c.g + c.b + c.a));
            glm::vec3 o, d;
            rays.ray(x + 0.5f, y + 0.5f, o, d);
            float t0, t1;
            if (!vol.renderBounds().intersect(o, d, 0.f, 1e30f, t0, t1)) {
                ++misses;
                CHECK(c == glm::vec4(0.f));
            }
        }
    CHECK(misses > 100);
}

TEST_CASE("blank voxels never leak colour", "[render]") {
    const GridGeometry g = test::boxLake(20, 10, 4, 10.f, 3.f);
    Volume vol(g, 10.f);
    // The western half is blank (no data) although it is water.
    vol.setValues(test::fillValues(g, [](int i, int, int) { return i < 10 ? test::nan() : 1.f; }));
    const TfTable tf = test::constantTf(0.5f, glm::vec3(1.f, 0.f, 0.f), vol.smallestSpacing());
    const Camera top = namedView("top", vol.renderBounds(), 2.f);
    RenderSettings s = bareSettings(80, 40);
    const Framebuffer fb = renderFrame(vol, tf, nullptr, top, s);
    const CameraRays rays(top, s.width, s.height);
    int blankPixels = 0, dataPixels = 0;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            glm::vec3 o, d;
            rays.ray(x + 0.5f, y + 0.5f, o, d);
            const float fi = (o.x - g.x0) / g.dx;
            const glm::vec4 c = fb.at(x, y);
            REQUIRE(std::isfinite(c.r + c.g + c.b + c.a));
            if (o.y < 1.f || o.y > 99.f) continue;
            if (fi < 8.9f && fi > -0.4f) {  // every trilinear corner is blank
                ++blankPixels;
                CHECK(c == glm::vec4(0.f));
            } else if (fi > 9.5f && fi < 19.4f) {
                ++dataPixels;
                CHECK(c.a > 0.5f);
                CHECK(c.g == 0.f);
            }
        }
    CHECK(blankPixels > 200);
    CHECK(dataPixels > 200);
}

TEST_CASE("a ray over an island contributes nothing there", "[render]") {
    const GridGeometry g = test::islandLake(30, 20, 4, 20.f, 4.f);
    Volume vol(g, 20.f);
    vol.setValues(test::fillValues(g, [](int, int, int) { return 1.f; }));
    const TfTable tf = test::constantTf(0.2f, glm::vec3(0.f, 1.f, 0.f), vol.smallestSpacing());
    const Camera top = namedView("top", vol.renderBounds(), 1.5f);
    RenderSettings s = bareSettings(90, 60);
    s.drawBed = true;  // the bed is opaque where there is water, absent on land
    const Framebuffer fb = renderFrame(vol, tf, nullptr, top, s);
    const CameraRays rays(top, s.width, s.height);
    int land = 0, water = 0;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            glm::vec3 o, d;
            rays.ray(x + 0.5f, y + 0.5f, o, d);
            const float h = vol.depthAt(o.x, o.y);
            const glm::vec4 c = fb.at(x, y);
            const Bounds3 b = vol.renderBounds();
            if (o.x <= b.lo.x || o.x >= b.hi.x || o.y <= b.lo.y || o.y >= b.hi.y) continue;
            if (std::isnan(h)) {
                ++land;
                CHECK(c == glm::vec4(0.f));
            } else {
                ++water;
                CAPTURE(x, y, o.x, o.y, h);
                CHECK(c.a == Approx(1.f));
                CHECK(c.g > 0.f);
            }
        }
    CHECK(land > 100);
    CHECK(water > 1000);
    // Pixels well inside the island (not just the corners outside the ellipse) see nothing.
    int island = 0;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            glm::vec3 o, d;
            rays.ray(x + 0.5f, y + 0.5f, o, d);
            const float u = o.x / (30.f * 20.f) * 2.f - 1.f, v = o.y / (20.f * 20.f) * 2.f - 1.f;
            if ((u - 0.35f) * (u - 0.35f) + (v - 0.1f) * (v - 0.1f) < 0.1f * 0.1f) {
                ++island;
                CHECK(fb.at(x, y) == glm::vec4(0.f));
            }
        }
    CHECK(island > 10);
}

TEST_CASE("early exit stops once the ray is opaque", "[render]") {
    const GridGeometry g = test::boxLake(4, 4, 8, 10.f, 40.f);
    Volume vol(g, 10.f);
    vol.setValues(test::fillValues(g, [](int, int, int) { return 0.5f; }));
    const TfTable tf = test::constantTf(0.6f, glm::vec3(1.f), vol.smallestSpacing());
    const detail::PreparedTf prepared(tf);
    detail::MarchParams p;
    p.dt = 0.5f * vol.smallestSpacing();
    p.earlyExit = 0.995f;
    const detail::MarchRay ray = verticalRay(vol, 0.5f);
    detail::MarchResult res;
    detail::marchScalar(vol.view(), prepared.view(), p, &ray, 1, &res);
    const float as = 1.f - std::pow(1.f - 0.6f, 0.5f);
    CHECK(res.a >= 0.995f);
    CHECK(res.a < 0.995f + as);
    CHECK(res.samples < 20u);  // the span holds 80 samples
}

TEST_CASE("the sample cursor covers each span exactly once", "[render]") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    for (int trial = 0; trial < 200; ++trial) {
        detail::MarchRay r;
        r.tGrid = 5.f * u(rng);
        r.jitter = u(rng);
        float t = r.tGrid + 3.f * u(rng);
        r.spanCount = 1 + trial % 4;
        for (int k = 0; k < r.spanCount; ++k) {
            const float len = trial % 3 == 0 ? 0.3f * u(rng) : 20.f * u(rng);
            r.spans[k] = {t, t + len};
            t += len + 4.f * u(rng);
        }
        const float dt = 0.25f + 2.f * u(rng);
        detail::SampleCursor cur;
        float ts, ds;
        double total = 0.0, expected = 0.0;
        float last = -1e30f;
        int k = 0;
        while (cur.next(r, dt, ts, ds)) {
            CHECK(ts > last);  // strictly increasing
            last = ts;
            CHECK(ds > 0.f);
            CHECK(ds < 2.f * dt + 1e-4f);
            total += ds;
            ++k;
        }
        for (int q = 0; q < r.spanCount; ++q) expected += r.spans[q].t1 - r.spans[q].t0;
        CAPTURE(trial);
        CHECK(total == Approx(expected).margin(1e-3));
        CHECK(k >= r.spanCount);
    }
}

TEST_CASE("quality: the default step is within 40 dB PSNR of a 10x finer step", "[render]") {
    // A bowl lake with an island and a plume, the bed drawn, both marchers' default settings
    const GridGeometry g = test::islandLake(40, 28, 5, 40.f, 5.f);
    Volume vol(g, 40.f);
    vol.setValues(test::fillValues(g, [](int i, int j, int k) {
        const float u = float(i) / 40.f, v = float(j) / 28.f;
        return std::exp(-8.f * ((u - 0.3f) * (u - 0.3f) + (v - 0.5f) * (v - 0.5f))) *
                   (1.f - 0.15f * k) +
               0.1f * std::sin(9.f * u);
    }));
    const TfTable tf = test::rampTf(-0.1f, 1.1f, vol.smallestSpacing(), std::log(4.f) / 5.f);
    for (const char *view : {"oblique", "top"}) {
        const Camera cam = namedView(view, vol.renderBounds(), 4.f / 3.f);
        RenderSettings s;
        s.width = 96;
        s.height = 72;
        const float defaultStep = s.stepFactor;
        const Framebuffer coarse = renderFrame(vol, tf, nullptr, cam, s);
        s.stepFactor = defaultStep / 10.f;
        const Framebuffer fine = renderFrame(vol, tf, nullptr, cam, s);
        double se = 0.0;
        for (std::size_t i = 0; i < coarse.rgba.size(); ++i)
            for (int c = 0; c < 3; ++c) {
                const double d = linearToSrgb(std::clamp(coarse.rgba[i][c], 0.f, 1.f)) -
                                 linearToSrgb(std::clamp(fine.rgba[i][c], 0.f, 1.f));
                se += d * d;
            }
        const double mse = se / double(3 * coarse.rgba.size());
        const double psnr = mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : 99.0;
        CAPTURE(view, psnr);
        CHECK(psnr >= 40.0);
        CHECK(psnr < 99.0);  // the steps do differ
    }
}

namespace {

double psnrSrgb(const Framebuffer &a, const Framebuffer &b) {
    double se = 0.0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const double d = linearToSrgb(std::clamp(a.rgba[i][c], 0.f, 1.f)) -
                             linearToSrgb(std::clamp(b.rgba[i][c], 0.f, 1.f));
            se += d * d;
        }
    const double mse = se / double(3 * a.rgba.size());
    return mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : 99.0;
}

}  // namespace

TEST_CASE(
    "quality: the render grid and the TF lookup table are within 40 dB PSNR of the model "
    "sampler",
    "[render]") {
    // The quality scene above (sigma bowl, island, plume, depth falloff) and a z-level lake
    // with a sloping bed, each against the reference path: the model grid sampled directly
    // (sigma inversion, blanks renormalised) and the closed-form TF
    struct Case {
        const char *name;
        GridGeometry g;
        float e;
    };
    std::vector<Case> cases;
    cases.push_back({"sigma", test::islandLake(40, 28, 5, 40.f, 5.f), 40.f});
    {
        std::vector<float> z;
        for (int k = 0; k < 10; ++k) z.push_back(0.25f + 0.5f * float(k));
        GridGeometry g = test::makeGrid(
            36, 24, 10, 40.f, 40.f,
            [](int i, int j) { return 1.f + 4.f * float(i) / 35.f + 0.02f * j; },
            VerticalKind::ZLevel, z);
        cases.push_back({"zlevel", g, 40.f});
    }
    for (const Case &c : cases) {
        Volume vol(c.g, c.e);
        const GridGeometry &g = c.g;
        vol.setValues(test::fillValues(g, [&g](int i, int j, int k) {
            const float u = float(i) / float(g.nx), v = float(j) / float(g.ny);
            if (g.vertical == VerticalKind::ZLevel && g.levels[k] > g.depth[g.columnIndex(i, j)])
                return test::nan();  // below a z-level bed
            return std::exp(-8.f * ((u - 0.3f) * (u - 0.3f) + (v - 0.5f) * (v - 0.5f))) *
                       (1.f - 0.15f * float(k) / float(g.nk) * 5.f) +
                   0.1f * std::sin(9.f * u);
        }));
        const TfTable tf =
            test::rampTf(-0.1f, 1.1f, vol.smallestSpacing(), std::log(4.f) / vol.maxDepth());
        for (const char *view : {"oblique", "top"}) {
            const Camera cam = namedView(view, vol.renderBounds(), 4.f / 3.f);
            RenderSettings s;
            s.width = 96;
            s.height = 72;
            const Framebuffer fast = renderFrame(vol, tf, nullptr, cam, s);
            s.marcher = RenderSettings::Marcher::Scalar;
            s.referenceSampler = true;
            const Framebuffer reference = renderFrame(vol, tf, nullptr, cam, s);
            const double psnr = psnrSrgb(fast, reference);
            CAPTURE(c.name, view, psnr);
            WARN(c.name << " " << view << ": " << psnr << " dB");
            CHECK(psnr >= 40.0);
            CHECK(psnr < 99.0);  // the paths do differ
        }
    }
}

TEST_CASE("the lookup table's packed colours are the TF's within half a 21-bit step",
          "[render][tf]") {
    const float bound = 0.5f * detail::kLutColourScale + 1e-7f;  // fixed point plus float rounding
    const auto roundTrip = [](float r, float g, float b) {
        const std::uint64_t w = detail::packLutColour(r, g, b);
        CHECK(w >> 63 == 0u);
        glm::vec3 c;
        detail::unpackLutColour(std::uint32_t(w), std::uint32_t(w >> 32), c.r, c.g, c.b);
        return c;
    };
    SECTION("the ends are exact, each channel lands in its own field, out of range clamps") {
        CHECK(roundTrip(0.f, 0.f, 0.f) == glm::vec3(0.f));
        CHECK(roundTrip(1.f, 1.f, 1.f) == glm::vec3(1.f));
        CHECK(roundTrip(1.f, 0.f, 0.f) == glm::vec3(1.f, 0.f, 0.f));
        CHECK(roundTrip(0.f, 1.f, 0.f) == glm::vec3(0.f, 1.f, 0.f));
        CHECK(roundTrip(0.f, 0.f, 1.f) == glm::vec3(0.f, 0.f, 1.f));
        CHECK(roundTrip(-0.5f, 1.5f, 2.f) == glm::vec3(0.f, 1.f, 1.f));
    }
    SECTION("random colours, the darkest sRGB step included") {
        std::mt19937 rng(11);
        std::uniform_real_distribution<float> U(0.f, 1.f);
        for (int k = 0; k < 20000; ++k) {
            const glm::vec3 want = k == 0 ? glm::vec3(1.f / 255.f / 12.92f, 0.5f, 0.999999f)
                                          : glm::vec3(U(rng), U(rng), U(rng));
            const glm::vec3 got = roundTrip(want.r, want.g, want.b);
            CHECK(std::abs(got.r - want.r) <= bound);
            CHECK(std::abs(got.g - want.g) <= bound);
            CHECK(std::abs(got.b - want.b) <= bound);
        }
    }
    SECTION("classifyLut returns the TF's colour") {
        const glm::vec3 colour(0.0003f, 0.61f, 0.93f);
        const detail::PreparedTf prepared(test::constantTf(0.3f, colour, 15.f));
        for (float x : {-1.f, 0.f, 0.5f, 2.f}) {
            float r, g, b, lambda;
            detail::classifyLut(prepared.view(), x, 1.f, r, g, b, lambda);
            CHECK(std::abs(r - colour.r) <= bound);
            CHECK(std::abs(g - colour.g) <= bound);
            CHECK(std::abs(b - colour.b) <= bound);
            CHECK(lambda == Approx(std::log(1.f - 0.3f) / 15.f).epsilon(1e-5));
        }
    }
}
