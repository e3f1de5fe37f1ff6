// test_section.cpp -- curtains and slices (render/section.h) and their plots
// (src/section_plot.h): analytic truths of the sampler, the plot's axes and colours, and
// the layer-contrast metric (docs/method.md §8).
#include <catch2/catch.hpp>
#include <cmath>

#include "render/color_metrics.h"
#include "render/palette.h"
#include "render/section.h"
#include "render/transfer_function.h"
#include "render/volume.h"
#include "src/app_paths.h"
#include "src/section_plot.h"
#include "tests/support/render_fixtures.h"

using namespace lakecast;
using lakecast::test::nan;

namespace {

Histogram histogramOver(double lo, double hi, int bins = 10) {
    Histogram h;
    h.lo = lo;
    h.hi = hi;
    h.counts.assign(bins, 1);
    return h;
}

}  // namespace

TEST_CASE("polyline length, vertex distances and points along it", "[render][section]") {
    const std::vector<glm::dvec2> p{{0, 0}, {3, 0}, {3, 4}};
    CHECK(polylineLength(p) == Approx(7.0));
    const auto d = vertexDistances(p);
    REQUIRE(d.size() == 3);
    CHECK(d[1] == Approx(3.0));
    CHECK(d[2] == Approx(7.0));
    CHECK(pointAlong(p, 5.0).x == Approx(3.0));
    CHECK(pointAlong(p, 5.0).y == Approx(2.0));
    CHECK(pointAlong(p, -1.0) == p.front());
    CHECK(pointAlong(p, 99.0) == p.back());
    // A real-size polyline: 3 km east then 4 km north, in metres
    const std::vector<glm::dvec2> q{{1000, 2000}, {4000, 2000}, {4000, 6000}};
    CHECK(polylineLength(q) == Approx(7000.0));
}

TEST_CASE("a field linear in depth gives a section linear in depth", "[render][section]") {
    // Sigma box lake, H = 6 m, 6 layers: centres at 0.5, 1.5, ..., 5.5 m; the value of
    // layer k is its centre depth, so between the first and last centre value == depth.
    const float h = 6.f;
    const GridGeometry g = test::boxLake(12, 8, 6, 50.f, h);
    Volume vol(g, 20.f);
    vol.setValues(test::fillValues(g, [&](int, int, int k) { return g.levels[k] * h; }));
    const std::vector<glm::dvec2> line{{60.0, 100.0}, {540.0, 330.0}};
    SectionSampling s;
    s.columns = 40;
    s.rows = 120;
    const Section sec = sampleSection(vol, line, s);
    REQUIRE(sec.depthMax == Approx(h));
    CHECK(sec.waterColumns() == 40);
    for (int c = 0; c < sec.columns; c += 7)
        for (int r = 0; r < sec.rows; ++r) {
            const double d = (r + 0.5) / sec.rows * sec.depthMax;
            const double expected = std::clamp(d, 0.5, 5.5);
            CAPTURE(c, r, d);
            CHECK(sec.value(r, c) == Approx(expected).margin(1e-4));
        }
    // Layer interfaces of uniform sigma layers: q / K * H
    REQUIRE(sec.interfaceDepth.size() == 5);
    for (int q = 0; q < 5; ++q) CHECK(sec.interfaceDepth[q][3] == Approx((q + 1) * 1.0));
    REQUIRE(sec.layerDepth.size() == 6);
    CHECK(sec.layerDepth[2][0] == Approx(2.5));

    // Cells: one value per layer between its interfaces
    s.layers = LayerSampling::Cells;
    const Section cells = sampleSection(vol, line, s);
    for (int r = 0; r < cells.rows; ++r) {
        const double d = (r + 0.5) / cells.rows * cells.depthMax;
        const int k = std::min(int(d / 1.0), 5);
        CAPTURE(r, d);
        CHECK(cells.value(r, 10) == Approx(k + 0.5).margin(1e-4));
    }
}

TEST_CASE("a transect along a grid row reproduces the grid's values at cell centres",
          "[render][section]") {
    const int nx = 10, ny = 6, nk = 4;
    const float dx = 100.f, h = 4.f;
    const GridGeometry g = test::boxLake(nx, ny, nk, dx, h);
    Volume vol(g, 50.f);
    auto field = [](int i, int j, int k) { return float(10 + 3 * ((i * 7) % 5) + j + 20 * k); };
    vol.setValues(test::fillValues(g, field));
    const int j = 3;
    const double y = g.y0 + j * double(g.dy);
    // From the west edge of the box to its east edge: column c's centre is cell c's centre
    const std::vector<glm::dvec2> line{{g.x0 - 0.5 * dx, y}, {g.x0 + (nx - 0.5) * dx, y}};
    SectionSampling s;
    s.columns = nx;
    s.rows = nk;  // depthMax = H: row r at depth (r + 0.5) H / nk, layer r's centre
    const Section sec = sampleSection(vol, line, s);
    CHECK(sec.length == Approx(nx * dx));
    for (int c = 0; c < nx; ++c) {
        CHECK(sec.position[c].x == Approx(g.x0 + c * dx));
        CHECK(sec.bed[c] == Approx(h));
        for (int k = 0; k < nk; ++k) {
            CAPTURE(c, k);
            CHECK(sec.value(k, c) == Approx(field(c, j, k)).margin(1e-4));
        }
    }
}

TEST_CASE("land and below the bed are blank; a transect off the grid has no water",
          "[render][section]") {
    // Depth grows east: H = 1 + i; the two westmost columns are land.
    const GridGeometry g = test::makeGrid(
        8, 4, 3, 100.f, 100.f, [](int i, int) { return i < 2 ? nan() : 1.f + float(i); });
    Volume vol(g, 10.f);
    vol.setValues(test::fillValues(g, [](int, int, int) { return 5.f; }));
    const std::vector<glm::dvec2> line{{0.0, 150.0}, {800.0, 150.0}};
    SectionSampling s;
    s.columns = 8;
    s.rows = 80;
    const Section sec = sampleSection(vol, line, s);
    CHECK(std::isnan(sec.bed[0]));
    CHECK(std::isnan(sec.bed[1]));
    CHECK(sec.maxBed() == Approx(8.f));
    for (int c = 0; c < 8; ++c)
        for (int r = 0; r < sec.rows; ++r) {
            const double d = (r + 0.5) / sec.rows * sec.depthMax;
            const bool water = c >= 2 && d <= sec.bed[c];
            CAPTURE(c, r, d);
            CHECK(std::isfinite(sec.value(r, c)) == water);
        }
    const std::vector<glm::dvec2> off{{5000.0, 5000.0}, {6000.0, 5000.0}};
    CHECK(sampleSection(vol, off, s).waterColumns() == 0);
    CHECK_THROWS_AS(sampleSection(vol, {{0.0, 0.0}}, s), std::invalid_argument);
    CHECK_THROWS_AS(sampleSection(vol, {{1.0, 1.0}, {1.0, 1.0}}, s), std::invalid_argument);
}

TEST_CASE("slices at a depth and through a layer", "[render][section]") {
    const float h = 5.f;
    const GridGeometry g = test::boxLake(10, 6, 5, 100.f, h);
    Volume vol(g, 30.f);
    vol.setValues(
        test::fillValues(g, [&](int i, int, int k) { return g.levels[k] * h + 100.f * i; }));
    SliceSampling s;
    s.columns = 10;
    s.rows = 6;  // the grid box: pixel centres on cell centres
    s.depth = 2.2;
    const Slice sl = sampleSlice(vol, s);
    REQUIRE(sl.waterPixels() == 60);
    // row 0 is the north edge: pixel (c, r) is cell (c, 5 - r)
    for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 10; ++c) CHECK(sl.value(r, c) == Approx(2.2 + 100.0 * c).margin(1e-3));
    s.byLayer = true;
    s.layer = 3;
    const Slice layer = sampleSlice(vol, s);
    for (int c = 0; c < 10; ++c) CHECK(layer.value(2, c) == Approx(3.5 + 100.0 * c).margin(1e-3));
    s.byLayer = false;
    s.depth = 6.0;  // deeper than the lake: all blank
    const Slice deep = sampleSlice(vol, s);
    for (float v : deep.values) CHECK(std::isnan(v));
    s.byLayer = true;
    s.layer = 5;
    CHECK_THROWS_AS(sampleSlice(vol, s), std::invalid_argument);
}

TEST_CASE("mean Delta-E between adjacent layers of a section", "[render][section]") {
    const float h = 4.f;
    const GridGeometry g = test::boxLake(6, 4, 2, 100.f, h);
    Volume vol(g, 30.f);
    const TransferFunction tf(TfKind::Linear, histogramOver(0.0, 1.0), builtinPalette("paper"));
    const std::vector<glm::dvec2> line{{50.0, 150.0}, {550.0, 150.0}};
    SectionSampling s;
    s.columns = 25;
    s.rows = 40;
    // Constant field: no contrast
    vol.setValues(test::fillValues(g, [](int, int, int) { return 0.5f; }));
    std::size_t pairs = 0;
    CHECK(meanLayerDeltaE76(vol, sampleSection(vol, line, s), tf, false, &pairs) == 0.0);
    CHECK(pairs == 25);
    // Layer 0 at 0.1, layer 1 at 0.9: every pair is the same two 8-bit colours
    vol.setValues(test::fillValues(g, [](int, int, int k) { return k == 0 ? 0.1f : 0.9f; }));
    auto q = [](glm::dvec3 c) { return glm::dvec3(toByte(c.r), toByte(c.g), toByte(c.b)) / 255.0; };
    const double expected = deltaE76(q(tf.colour(0.1)), q(tf.colour(0.9)));
    REQUIRE(expected > 10.0);
    CHECK(meanLayerDeltaE76(vol, sampleSection(vol, line, s), tf, false) == Approx(expected));
}

TEST_CASE("the section plot: axes extent, colours where the values fall", "[render][section]") {
    const float h = 4.3f;
    const GridGeometry g = test::boxLake(20, 10, 5, 100.f, h);
    Volume vol(g, 30.f);
    vol.setValues(test::fillValues(g, [&](int i, int, int) { return 10.f + float(i); }));
    const TransferFunction tf(TfKind::Linear, histogramOver(10.0, 29.0), builtinPalette("paper"));
    const Font font(fontPath());
    SectionPlotOptions o;
    o.width = 900;
    o.height = 500;
    o.title = "test";
    o.colourBarTitle = "value";
    const std::vector<glm::dvec2> line{{50.0, 500.0}, {1950.0, 500.0}};  // 1.9 km
    const SectionPlot p = plotSection(vol, line, tf, font, o);
    CHECK(p.image.width == 900);
    CHECK(p.image.height == 500);
    const PlotAxes &a = p.axes;
    CHECK(a.xLeft == 0.0);
    CHECK(a.xRight == Approx(1900.0));
    CHECK(a.unit == 1.0);  // < 2 km: metres
    CHECK(a.yTop == 0.0);
    CHECK(a.yBottom == Approx(5.0));  // 4.3 m rounded up to the tick step 1 m
    REQUIRE(!a.yTicks.empty());
    CHECK(a.yTicks.front() == 0.0);
    CHECK(a.yTicks.back() == Approx(5.0));
    CHECK(a.xTicks.front() == 0.0);
    CHECK(a.xTicks.back() <= 1900.0);
    CHECK(a.plot.x > 0);
    CHECK(a.plot.y > 0);
    CHECK(a.plot.x + a.plot.w < o.width);
    CHECK(a.plot.y + a.plot.h < o.height);
    CHECK(p.section.columns == a.plot.w);
    CHECK(p.section.rows == a.plot.h);
    // A pixel in the water shows the TF colour of the value sampled there
    const int c = a.plot.w / 3, r = int(a.plot.h * 0.25);
    const float v = p.section.value(r, c);
    REQUIRE(std::isfinite(v));
    const glm::dvec3 want = sectionColour(tf, v, false);
    const glm::vec4 got = p.image.at(a.plot.x + c, a.plot.y + r);
    // Interface lines are faint: away from them the pixel is exactly the colour
    const double d = (r + 0.5) / p.section.rows * p.section.depthMax;
    bool nearInterface = false;
    for (const auto &q : p.section.interfaceDepth)
        nearInterface = nearInterface || std::abs(q[c] - d) / p.section.depthMax * a.plot.h < 2.0;
    if (!nearInterface) {
        CHECK(linearToSrgb(got.r) == Approx(want.r).margin(2e-3));
        CHECK(linearToSrgb(got.g) == Approx(want.g).margin(2e-3));
        CHECK(linearToSrgb(got.b) == Approx(want.b).margin(2e-3));
    }
    // Below the bed (4.3 m < d <= 5 m): blank grey, not a TF colour
    const int rBelow = a.plot.h - 3;
    CHECK(std::isnan(p.section.value(rBelow, c)));
    const glm::vec4 below = p.image.at(a.plot.x + c, a.plot.y + rBelow);
    CHECK(below.r == Approx(below.g).margin(1e-4));
    CHECK(below.g == Approx(below.b).margin(1e-4));
    // A 2.5 km transect uses km
    const std::vector<glm::dvec2> longer{
        {50.0, 500.0}, {1950.0, 500.0}, {1950.0, 100.0}, {1350.0, 100.0}};
    CHECK(plotSection(vol, longer, tf, font, o).axes.unit == 1000.0);
}

TEST_CASE("z-level sections: layers at fixed depths, blank below the bed", "[render][section]") {
    // Levels at 1, 3, 5, 7 m; the bed deepens eastwards, H = 2 + i (i = 0..5)
    const GridGeometry g =
        test::makeGrid(6, 3, 4, 100.f, 100.f, [](int i, int) { return 2.f + float(i); },
                       VerticalKind::ZLevel, {1.f, 3.f, 5.f, 7.f});
    Volume vol(g, 10.f);
    // value = the level's depth where the level is above the bed (a z-level reader blanks
    // the levels below it)
    vol.setValues(test::fillValues(g, [&](int i, int j, int k) {
        return g.levels[k] <= g.depth[g.columnIndex(i, j)] ? g.levels[k] : nan();
    }));
    const std::vector<glm::dvec2> line{{0.0, 150.0}, {600.0, 150.0}};
    SectionSampling s;
    s.columns = 6;  // column c at x = 100 c + 50: cell c's centre
    s.rows = 70;
    const Section sec = sampleSection(vol, line, s);
    CHECK(sec.depthMax == Approx(7.0));
    // interfaces half-way between the levels, where above the bed
    REQUIRE(sec.interfaceDepth.size() == 3);
    CHECK(std::isnan(sec.interfaceDepth[0][0]));  // H = 2: the interface at 2 m is not above it
    CHECK(sec.interfaceDepth[0][1] == Approx(2.0));
    CHECK(std::isnan(sec.interfaceDepth[1][0]));
    CHECK(sec.interfaceDepth[1][5] == Approx(4.0));
    CHECK(sec.interfaceDepth[2][5] == Approx(6.0));
    CHECK(std::isnan(sec.layerDepth[3][4]));  // 7 m below the bed of 6 m
    CHECK(sec.layerDepth[3][5] == Approx(7.0));
    for (int c = 0; c < 6; ++c)
        for (int r = 0; r < sec.rows; ++r) {
            const double d = (r + 0.5) / sec.rows * sec.depthMax;
            CAPTURE(c, r, d);
            if (d > 2.0 + c) {
                CHECK(std::isnan(sec.value(r, c)));
            } else if (d >= 1.0 && d <= std::min(7.0, 2.0 + c)) {
                // between level centres that both exist the value is the depth itself
                const double deepest = c >= 5 ? 7.0 : (c >= 3 ? 5.0 : (c >= 1 ? 3.0 : 1.0));
                if (d <= deepest) CHECK(sec.value(r, c) == Approx(d).margin(1e-4));
            }
        }
}

TEST_CASE("section colours: the TF's colour of the value; log values are mapped back",
          "[render][section]") {
    Histogram h = histogramOver(1.0, 100.0);
    const TransferFunction lin(TfKind::Linear, h, builtinPalette("paper"));
    CHECK(sectionColour(lin, 50.f, false) == lin.colour(lin.normalise(50.0)));
    h.scale = ValueScale::Log;
    const TransferFunction lg(TfKind::Linear, h, builtinPalette("paper"));
    const glm::dvec3 a = sectionColour(lg, float(std::log(10.0)), true);
    const glm::dvec3 b = lg.colour(lg.normalise(10.0));
    CHECK(a.r == Approx(b.r));
    CHECK(a.g == Approx(b.g));
    CHECK(a.b == Approx(b.b));
    CHECK(lg.normalise(10.0) == Approx(0.5));
}
