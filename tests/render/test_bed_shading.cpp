// Bed tint, hillshade and edge anti-aliasing (issue 11, items 5 and 6).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "render/color_metrics.h"
#include "render/framebuffer.h"
#include "render/palette.h"
#include "render/render_frame.h"
#include "render/surface_shading.h"
#include "render/volume.h"
#include "src/pipeline.h"
#include "src/scene.h"
#include "tests/support/render_fixtures.h"

using namespace lakecast;

namespace {

glm::dvec3 toSrgb(const glm::vec3 &linear) {
    return {linearToSrgb(linear.r), linearToSrgb(linear.g), linearToSrgb(linear.b)};
}

/// The colours of the colour bar for the demo's palette (the paper's), 256 positions.
std::vector<glm::dvec3> barColours() {
    const Palette p = paperPalette();
    std::vector<glm::dvec3> bar;
    for (int i = 0; i < 256; ++i) bar.push_back(p.ramp(i / 255.0));
    return bar;
}

double chroma(const glm::dvec3 &srgb) {
    const glm::dvec3 lab = srgbToLab(srgb);
    return std::hypot(lab.y, lab.z);
}

double hueDegrees(const glm::dvec3 &srgb) {
    const glm::dvec3 lab = srgbToLab(srgb);
    return std::atan2(lab.z, lab.y) * 180.0 / M_PI;
}

/// Largest CIELAB hue shift (degrees) of a bar colour seen through thin water over the bed
/// colour `bed` (sRGB): the composite a * c + (1 - a) * bed in linear RGB, a = 0.3, 0.5, 0.7,
/// over every bar colour (composites with chroma <= 10 have no hue to read and are skipped).
/// A neutral bed keeps the hue (so the rim reads as the water's own value, paler or darker);
/// a tinted one pulls every composite towards its own hue (the pale yellow-green rim).
double worstHueShift(const std::vector<glm::dvec3> &bar, const glm::dvec3 &bed) {
    double worst = 0.0;
    for (const glm::dvec3 &c : bar)
        for (double a : {0.3, 0.5, 0.7}) {
            glm::dvec3 m;
            for (int ch = 0; ch < 3; ++ch)
                m[ch] = linearToSrgb(float(a * srgbToLinear(float(c[ch])) +
                                           (1.0 - a) * srgbToLinear(float(bed[ch]))));
            if (chroma(m) <= 10.0) continue;
            const double d = std::abs(std::remainder(hueDegrees(m) - hueDegrees(c), 360.0));
            worst = std::max(worst, d);
        }
    return worst;
}

struct BedScene {
    GridGeometry grid = test::islandLake(40, 28, 5, 40.f, 5.f);
    Volume volume{grid, 40.f};
    TfTable clear;  // fully transparent water: every lake pixel is the bed or a wall
    BedScene() {
        volume.setValues(test::fillValues(grid, [](int, int, int) { return 0.5f; }));
        clear = test::constantTf(0.f, glm::vec3(1.f), volume.smallestSpacing());
    }
};

}  // namespace

TEST_CASE("the bed's default tint is never a colour-bar colour (no pale shore rim)", "[render]") {
    // The bed seen without water (the limit of thin water): every pixel of it, lit from every
    // side the island lake's slopes face, must lie >= 20 CIE76 dE from every colour of the
    // demo palette's bar, be neutral (CIELAB chroma <= 10: no hue of the palette), and keep
    // the hue of any data colour seen over it through thin water within 25 degrees.
    BedScene scene;
    const std::vector<glm::dvec3> bar = barColours();
    RenderSettings s;
    s.width = 96;
    s.height = 64;
    s.transparentBackground = true;
    s.bedTintLinear = defaultBedTint();
    s.bedRelief = 4.f;
    double minDelta = 1e9, maxChroma = 0.0, maxHue = 0.0;
    int bedPixels = 0;
    for (const char *view : {"oblique", "top", "south", "north"}) {
        const Camera cam = namedView(view, scene.volume.renderBounds(), 1.5f);
        const Framebuffer fb = renderFrame(scene.volume, scene.clear, nullptr, cam, s);
        for (std::size_t i = 0; i < fb.rgba.size(); ++i) {
            if (fb.rgba[i].a < 0.999f) continue;
            ++bedPixels;
            const glm::dvec3 c = toSrgb(glm::vec3(fb.rgba[i]));
            for (const glm::dvec3 &b : bar) minDelta = std::min(minDelta, deltaE76(c, b));
            maxChroma = std::max(maxChroma, chroma(c));
            if (i % 37 == 0) maxHue = std::max(maxHue, worstHueShift(bar, c));
        }
    }
    INFO("bed pixels " << bedPixels << ", min dE to the bar " << minDelta << ", max chroma "
                       << maxChroma << ", worst hue shift " << maxHue);
    REQUIRE(bedPixels > 1000);
    CHECK(minDelta >= 20.0);
    CHECK(maxChroma <= 10.0);
    CHECK(maxHue <= 25.0);

    // The criterion catches the old tint (cmocean deep, pale yellow at the shore): its shore
    // colour pulls thin-water colours up to ~100 degrees towards yellow-green.
    const Palette deep = builtinPalette("deep");
    CHECK(chroma(deep.ramp(0.0)) > 10.0);
    CHECK(worstHueShift(bar, deep.ramp(0.0)) > 40.0);
}

TEST_CASE("bed hillshade: Lambert under the sun on the relief-exaggerated slope", "[render]") {
    // A plane sloping down to the east, dH/dx = 0.02: normal along (E R dH/dx, 0, 1)
    const GridGeometry grid =
        test::makeGrid(20, 10, 3, 10.f, 10.f, [](int i, int) { return 1.f + 0.2f * float(i); });
    Volume volume(grid, 10.f);
    RenderSettings s;
    s.sunDirection = glm::vec3(1.f, 0.f, 1.f);  // from the east, 45 degrees up
    const glm::vec3 p(100.f, 50.f, -10.f * volume.depthAt(100.f, 50.f));
    const glm::vec3 albedo = bedAlbedo(volume, s, p, volume.depthAt(p.x, p.y));
    for (float relief : {0.f, 1.f, 4.f}) {
        s.bedRelief = relief;
        const glm::vec3 n = glm::normalize(glm::vec3(10.f * relief * 0.02f, 0.f, 1.f));
        const float lambert = std::max(0.f, glm::dot(n, glm::normalize(s.sunDirection)));
        const glm::vec3 expect = albedo * (0.35f + 0.65f * lambert);
        const glm::vec3 got = shadeBed(volume, s, p, 1.f);
        INFO("relief " << relief);
        CHECK(got.r == Approx(expect.r).epsilon(1e-4));
        CHECK(got.g == Approx(expect.g).epsilon(1e-4));
    }
    // The bed deepens to the east, so it faces east, towards this sun: more relief, brighter
    s.bedRelief = 1.f;
    const float gentle = shadeBed(volume, s, p, 1.f).r;
    s.bedRelief = 4.f;
    CHECK(shadeBed(volume, s, p, 1.f).r > gentle);
}

namespace {

/// A box lake seen from straight above with the camera's up turned by 6 degrees, so that its
/// west shore is a straight line oblique to the pixel grid. Returns, for each middle row, the
/// shore's x position estimated from the covered fraction (the alpha) of the row's west half.
std::vector<double> shorePositions(int edgeSamples, std::uint64_t *edgePixels = nullptr) {
    const GridGeometry grid = test::boxLake(16, 16, 3, 50.f, 5.f);
    Volume volume(grid, 10.f);
    volume.setValues(test::fillValues(grid, [](int, int, int) { return 0.5f; }));
    const TfTable tf =
        test::constantTf(0.2f, glm::vec3(0.2f, 0.5f, 0.9f), volume.smallestSpacing());
    RenderSettings s;
    s.width = 120;
    s.height = 100;
    s.transparentBackground = true;
    s.edgeSamples = edgeSamples;
    Camera cam = namedView("top", volume.renderBounds(), 1.2f);
    const float a = 6.f * float(M_PI) / 180.f;
    cam.up = glm::vec3(std::sin(a), std::cos(a), 0.f);
    cam.orthoHeight *= 1.3f;
    RenderStats st;
    const Framebuffer fb = renderFrame(volume, tf, nullptr, cam, s, &st);
    if (edgePixels) *edgePixels = st.edgePixels;
    std::vector<double> xs;
    for (int y = 35; y < 65; ++y) {
        double covered = 0.0;
        for (int x = 0; x < s.width / 2; ++x) covered += fb.at(x, y).a;
        xs.push_back(double(s.width / 2) - covered);
    }
    return xs;
}

/// Largest distance (pixels) of the positions from their least-squares line.
double staircase(const std::vector<double> &xs) {
    const double n = double(xs.size());
    double sy = 0, sxy = 0, sx = 0, sxx = 0;
    for (std::size_t i = 0; i < xs.size(); ++i) {
        sx += double(i);
        sxx += double(i) * double(i);
        sy += xs[i];
        sxy += double(i) * xs[i];
    }
    const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx), a0 = (sy - b * sx) / n;
    double worst = 0.0;
    for (std::size_t i = 0; i < xs.size(); ++i)
        worst = std::max(worst, std::abs(xs[i] - (a0 + b * double(i))));
    return worst;
}

}  // namespace

TEST_CASE("edge anti-aliasing: a straight shore is drawn straight, not as a staircase",
          "[render]") {
    // With one sample per pixel a pixel is in or out, so the shore position per row jumps
    // by whole pixels (up to 0.5 px off the true line); 16 more samples (4 x 4 strata) on the
    // edge pixels estimate each row's covered fraction to a small fraction of a pixel.
    const std::vector<double> hard = shorePositions(0);
    std::uint64_t edges = 0;
    const std::vector<double> smooth = shorePositions(16, &edges);
    INFO("staircase without AA " << staircase(hard) << " px, with " << staircase(smooth) << " px; "
                                 << edges << " edge pixels");
    CHECK(staircase(hard) > 0.35);
    CHECK(staircase(smooth) < 0.2);
    // The row-by-row positions follow the shore's 6-degree slope
    CHECK(std::abs((smooth.back() - smooth.front()) / double(smooth.size() - 1)) ==
          Approx(std::tan(6.0 * M_PI / 180.0)).margin(0.02));
    // Only a thin band is resampled: the outline, ~2 pixels wide
    CHECK(edges > 300u);
    CHECK(edges < 2000u);
}

TEST_CASE("edge anti-aliasing changes only the pixels it resampled", "[render]") {
    BedScene scene;
    const TfTable tf = test::rampTf(0.f, 1.f, scene.volume.smallestSpacing());
    RenderSettings s;
    s.width = 80;
    s.height = 56;
    s.bedTintLinear = defaultBedTint();
    const Camera cam = namedView("oblique", scene.volume.renderBounds(), 80.f / 56.f);
    const Framebuffer plain = renderFrame(scene.volume, tf, nullptr, cam, s);
    s.edgeSamples = 8;
    RenderStats st;
    const Framebuffer aa = renderFrame(scene.volume, tf, nullptr, cam, s, &st);
    std::uint64_t changed = 0;
    for (std::size_t i = 0; i < aa.rgba.size(); ++i) changed += aa.rgba[i] != plain.rgba[i];
    CHECK(changed > 0u);
    CHECK(changed <= st.edgePixels);
    CHECK(st.edgePixels < aa.rgba.size() / 4);
    // Deterministic, and the FrameCache gives the same picture
    FrameCache cache;
    const Framebuffer a1 = renderFrame(scene.volume, tf, nullptr, cam, s, nullptr, &cache);
    const Framebuffer a2 = renderFrame(scene.volume, tf, nullptr, cam, s, nullptr, &cache);
    CHECK(a1.rgba == aa.rgba);
    CHECK(a2.rgba == aa.rgba);
    s.edgeSamples = -1;
    CHECK_THROWS(renderFrame(scene.volume, tf, nullptr, cam, s));
}

TEST_CASE("gradient shading is continuous across voxel faces (no facets)", "[render]") {
    // v = 0.3 k / K + (i / nx)^2: the gradient's vertical part is constant and its x part
    // grows with x, so under the top view's headlight the shaded colour falls smoothly from
    // west to east. A gradient that is constant inside each cell (central differences half
    // a spacing apart) makes it fall in steps at the cell faces, one per 8 pixels here.
    const GridGeometry grid = test::boxLake(12, 6, 6, 40.f, 5.f);
    Volume volume(grid, 40.f);
    volume.setValues(test::fillValues(grid, [](int i, int, int k) {
        return 0.3f * float(k) / 6.f + (float(i) / 12.f) * (float(i) / 12.f);
    }));
    const TfTable tf = test::constantTf(0.05f, glm::vec3(0.8f), volume.smallestSpacing());
    RenderSettings s;
    s.width = 96;
    s.height = 48;
    s.shading = true;
    s.drawBed = s.drawWalls = false;
    s.transparentBackground = true;
    s.jitter = false;
    const Camera cam = namedView("top", volume.renderBounds(), 2.f);
    const Framebuffer fb = renderFrame(volume, tf, nullptr, cam, s);
    // One row through the middle, over the lake's inner part (away from the blank-free
    // edges where the differences are one-sided)
    std::vector<float> row;
    for (int x = 0; x < s.width; ++x)
        if (fb.at(x, 24).a > 0.f) row.push_back(fb.at(x, 24).r);
    REQUIRE(row.size() > 60u);
    // Adjacent-pixel changes d[x]: smooth shading changes them gradually; a gradient that
    // is constant per cell makes them jump between ~0 inside a cell and a step at its face
    std::vector<double> d;
    for (std::size_t x = 12; x + 13 < row.size(); ++x) d.push_back(double(row[x + 1]) - row[x]);
    double largest = 0.0, roughest = 0.0;
    for (std::size_t x = 0; x < d.size(); ++x) {
        largest = std::max(largest, std::abs(d[x]));
        if (x + 1 < d.size()) roughest = std::max(roughest, std::abs(d[x + 1] - d[x]));
    }
    INFO("largest adjacent-pixel change " << largest << ", largest change of it " << roughest);
    CHECK(largest > 1e-3);  // the shading does vary across the lake
    CHECK(roughest < 0.25 * largest);
}

TEST_CASE("surfaces.min_wall: shore walls at least a fraction of the deepest bed tall",
          "[pipeline]") {
    SceneConfig scene;  // the demo lake: shore depth about 0
    scene.width = 160;
    scene.height = 90;
    const ScenePipeline plain(scene);
    const float hMax = plain.volume().maxDepth();
    float shallowest = 1e9f;
    for (float h : plain.volume().grid().depth)
        if (std::isfinite(h)) shallowest = std::min(shallowest, h);
    REQUIRE(shallowest < 0.05f * hMax);  // the walls vanish without the option

    scene.minWall = 0.2;
    const ScenePipeline walled(scene);
    float lowest = 1e9f;
    std::size_t raised = 0;
    const std::vector<float> &before = plain.volume().grid().depth;
    const std::vector<float> &after = walled.volume().grid().depth;
    REQUIRE(before.size() == after.size());
    for (std::size_t c = 0; c < after.size(); ++c) {
        CHECK(std::isfinite(before[c]) == std::isfinite(after[c]));  // land stays land
        if (!std::isfinite(after[c])) continue;
        lowest = std::min(lowest, after[c]);
        CHECK(after[c] == std::max(before[c], 0.2f * hMax));
        raised += after[c] != before[c];
    }
    CHECK(lowest == Approx(0.2f * hMax));
    CHECK(raised > 0u);
    CHECK(walled.volume().maxDepth() == hMax);
    CHECK_THAT(walled.shellSummary(), Catch::Contains("\"certified\": true"));
}

TEST_CASE("bed shading: the cached normal grid lights the bed like the exact normal", "[render]") {
    // shadeBed interpolates bedNormal from a half-cell grid built once per Volume geometry
    // (exact near land and the box edge). Against the exact normal at random points of the
    // island lake's bed: the lit colour agrees to 2 % of the albedo (measured: 0.97 %, where
    // the bilinear depth has a kink at a column line), and differs at all on many points
    // (the grid is in use).
    const GridGeometry grid = test::islandLake(40, 28, 5, 40.f, 5.f);
    const float e = 40.f;
    Volume volume(grid, e);
    RenderSettings s;
    s.sunDirection = glm::vec3(-0.4f, 0.7f, 0.6f);
    s.contourInterval = 0.f;
    const glm::vec3 sun = glm::normalize(s.sunDirection);
    std::uint32_t state = 12345u;
    auto uniform = [&state]() {
        state = state * 1664525u + 1013904223u;
        return float(state >> 8) / float(1u << 24);
    };
    const Bounds3 box = volume.renderBounds();
    int tested = 0, differs = 0;
    float worst = 0.f;
    for (int k = 0; k < 20000; ++k) {
        const float x = box.lo.x + uniform() * (box.hi.x - box.lo.x);
        const float y = box.lo.y + uniform() * (box.hi.y - box.lo.y);
        const float depth = volume.depthAt(x, y);
        if (!(depth == depth)) continue;
        const glm::vec3 p(x, y, -e * depth);
        const glm::vec3 albedo = bedAlbedo(volume, s, p, depth);
        const glm::vec3 n = bedNormal(volume, x, y);
        const glm::vec3 expect = albedo * (0.35f + 0.65f * std::max(0.f, glm::dot(n, sun)));
        const glm::vec3 got = shadeBed(volume, s, p, 1.f);
        const float err = std::abs(got.r - expect.r) / albedo.r;
        worst = std::max(worst, err);
        differs += err > 1e-5f;
        ++tested;
    }
    INFO("points " << tested << ", interpolated (not exact) " << differs << ", worst " << worst);
    REQUIRE(tested > 5000);
    CHECK(worst <= 0.02f);
    CHECK(differs > tested / 10);
}

TEST_CASE("bed shading: the tint follows the bilinear column depth (the node grid's depth)",
          "[render]") {
    // shadeBed reads the depth from its half-cell node grid away from land (one bilinear
    // lookup with the normal). With a tint whose red channel encodes the tint index and green
    // is 1, red / green recovers the index shadeBed used: it must be the one of
    // Volume::depthAt (docs/method.md §4: the tint by depth / Hmax), up to float rounding at
    // an index boundary.
    const GridGeometry grid = test::islandLake(40, 28, 5, 40.f, 5.f);
    const float e = 40.f;
    Volume volume(grid, e);
    RenderSettings s;
    s.contourInterval = 0.f;
    s.bedTintLinear.resize(256);
    for (int i = 0; i < 256; ++i) s.bedTintLinear[i] = glm::vec3(float(i + 1) / 256.f, 1.f, 1.f);
    std::uint32_t state = 777u;
    auto uniform = [&state]() {
        state = state * 1664525u + 1013904223u;
        return float(state >> 8) / float(1u << 24);
    };
    const Bounds3 box = volume.renderBounds();
    int tested = 0, equal = 0, worst = 0;
    std::vector<int> seen(256, 0);
    for (int k = 0; k < 20000; ++k) {
        const float x = box.lo.x + uniform() * (box.hi.x - box.lo.x);
        const float y = box.lo.y + uniform() * (box.hi.y - box.lo.y);
        const float depth = volume.depthAt(x, y);
        if (!(depth == depth)) continue;
        const glm::vec3 got = shadeBed(volume, s, glm::vec3(x, y, -e * depth), 1.f);
        const int index = int(std::lround(got.r / got.g * 256.f)) - 1;
        const int expect = std::clamp(int(depth / volume.maxDepth() * 256.f), 0, 255);
        worst = std::max(worst, std::abs(index - expect));
        equal += index == expect;
        seen[std::size_t(std::clamp(expect, 0, 255))] = 1;
        ++tested;
    }
    INFO("points " << tested << ", equal " << equal << ", worst index difference " << worst);
    REQUIRE(tested > 5000);
    CHECK(worst <= 1);
    CHECK(equal >= tested - tested / 200);
    int distinct = 0;
    for (int v : seen) distinct += v;
    CHECK(distinct > 100);  // the points span most of the ramp
}
