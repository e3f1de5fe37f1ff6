// test_figures.cpp -- what the figures promise: the water surface keeps data colours within
// its Delta-E bound; depth contours are visible and labelled; the volume in front of a
// curtain is thinned only where the curtain is; the exploded view reports its work, caches
// it for movies and follows the shoreline; a montage's comparison bar shows each TF's colours
// on one value axis.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>

#include "render/camera.h"
#include "render/color_metrics.h"
#include "render/colour_bar.h"
#include "render/contours.h"
#include "render/exploded.h"
#include "render/image_io.h"
#include "render/overlay_layout.h"
#include "render/palette.h"
#include "render/render_frame.h"
#include "render/text.h"
#include "render/water_surface.h"
#include "src/app_paths.h"
#include "src/pipeline.h"
#include "tests/io/nc_fixture.h"
#include "tests/support/cli.h"
#include "tests/support/render_fixtures.h"

using namespace lakecast;

namespace {

SceneConfig smallScene() {
    SceneConfig s;
    s.width = 320;
    s.height = 180;
    s.spp = 1;
    s.timestamp = false;
    s.scaleBar = false;
    s.colourBar = false;
    return s;
}

/// smallScene at 640 x 360 from a named view.
SceneConfig largerScene(const char *view) {
    SceneConfig s = smallScene();
    s.width = 640;
    s.height = 360;
    s.view = view;
    return s;
}

glm::vec3 srgbOf(const glm::vec4 &p) {
    glm::vec3 s(0.f);
    if (p.a > 0.f)
        for (int k = 0; k < 3; ++k) s[k] = linearToSrgb(std::clamp(p[k] / p.a, 0.f, 1.f));
    return s;
}

}  // namespace

TEST_CASE("water surface: bounded by its Delta-E, where the plain blend washed colours out",
          "[render][water]") {
    // A dark red behind the surface (opacity 0.08, light blue): the plain blend shifts it by
    // far more than the bound; boundWaterSurface brings it to the bound, and leaves a colour
    // the blend hardly changes as it is
    const glm::vec3 water(0.55f, 0.72f, 0.85f);
    const float a = 0.08f;
    const glm::vec4 behind(0.25f, 0.f, 0.f, 1.f);
    const glm::vec4 blended = glm::vec4(a * water, a) + (1.f - a) * behind;
    CHECK(deltaE76Linear(blended, behind) > 10.0);
    CHECK(waterSurfaceOver(behind, a, water, 0.f) == blended);  // 0: the plain blend
    const glm::vec4 bounded = waterSurfaceOver(behind, a, water, kWaterSurfaceMaxDeltaE);
    CHECK(deltaE76Linear(bounded, behind) <= kWaterSurfaceMaxDeltaE + 1e-6);
    CHECK(deltaE76Linear(bounded, behind) > kWaterSurfaceMaxDeltaE - 0.01);  // all it may
    const glm::vec4 pale(0.5f, 0.68f, 0.8f, 1.f);  // close to the water's own colour
    const glm::vec4 paleBlend = glm::vec4(a * water, a) + (1.f - a) * pale;
    CHECK(waterSurfaceOver(pale, a, water, kWaterSurfaceMaxDeltaE) == paleBlend);
}

TEST_CASE("water surface: the same pixels with and without it differ by <= the bound",
          "[pipeline][water]") {
    SceneConfig s = smallScene();
    // The bound holds per ray; a shore pixel that the edge anti-aliasing averages over rays
    // that meet water and rays that do not is a mixture, not a data colour (its averaged
    // shift in CIELAB reaches ~3.2). One ray per pixel here.
    s.edgeSamples = 0;
    const ScenePipeline pipeline(s);
    const TransferFunction tf = pipeline.transferFunction(s);
    for (const char *view : {"oblique", "south"}) {
        s.view = view;
        s.waterSurface = false;
        const Framebuffer without = pipeline.renderVolume(s, tf);
        s.waterSurface = true;
        const Framebuffer with = pipeline.renderVolume(s, tf);
        double worst = 0.0;
        std::size_t lake = 0, tinted = 0;
        for (std::size_t i = 0; i < without.rgba.size(); ++i) {
            const glm::vec4 p = without.rgba[i], q = with.rgba[i];
            if (p == q) continue;
            ++lake;
            const double de = deltaE76Linear(q, p);
            worst = std::max(worst, de);
            if (de > 1.0) ++tinted;
        }
        CAPTURE(view, worst, lake, tinted);
        CHECK(lake > without.rgba.size() / 10);  // the surface covers the lake
        CHECK(worst <= kWaterSurfaceMaxDeltaE + 0.01);
        CHECK(tinted > lake / 4);  // and is seen (a faint sheen, not nothing)
    }
}

TEST_CASE("depth contours: isolines of a ramp lie where the depth equals the level",
          "[render][contours]") {
    // depth = 0.1 x (centre x): the 2 m contour runs north-south at x = 20 m
    const GridGeometry g =
        test::makeGrid(40, 10, 2, 1.f, 1.f, [](int i, int) { return 0.1f * (float(i) + 0.5f); });
    Volume volume(g, 1.f);
    const std::vector<ContourLine> lines = depthContours(volume, 1.0);
    REQUIRE(lines.size() == 3);  // 1, 2, 3 m (the deepest column is 3.95 m)
    for (const ContourLine &l : lines) {
        CHECK(!l.closed);
        CHECK(l.points.size() == 10);  // one point per cell row edge, joined into one line
        for (const glm::dvec2 &p : l.points) CHECK(p.x == Approx(10.0 * l.level).margin(1e-4));
    }
    CHECK(depthContours(volume, 0.0).empty());
}

TEST_CASE("depth contours: drawn over the volume and labelled with their depth",
          "[pipeline][contours]") {
    SceneConfig s = largerScene("top");
    const ScenePipeline pipeline(s);
    const Framebuffer plain = pipeline.render(s);
    s.contours = 1.0;
    const Framebuffer lined = pipeline.render(s);
    // Contour ink: dark pixels that were not dark before
    std::size_t ink = 0, changed = 0;
    for (std::size_t i = 0; i < plain.rgba.size(); ++i) {
        if (plain.rgba[i] != lined.rgba[i]) ++changed;
        const glm::vec3 c = srgbOf(lined.rgba[i]), b = srgbOf(plain.rgba[i]);
        if (std::max({b.r, b.g, b.b}) - std::max({c.r, c.g, c.b}) > 0.3f) ++ink;
    }
    CAPTURE(ink, changed, plain.rgba.size());
    CHECK(ink > 1500);  // lines, not a few darkened bed pixels
    CHECK(double(changed) / double(plain.rgba.size()) > 0.02);
    // The labels: drawn again on the plain image, each reads "N m" on a light panel with
    // dark text inside
    const Font font(fontPath());
    Framebuffer again = plain;
    const ContourDrawing d =
        drawContours(again, pipeline.camera(s), depthContours(pipeline.volume(), 1.0), font);
    REQUIRE(!d.labels.empty());
    CHECK(again.rgba == lined.rgba);  // what render() drew
    for (const ContourLabel &l : d.labels) {
        CAPTURE(l.text);
        CHECK(l.text.size() > 2);
        CHECK(l.text.substr(l.text.size() - 2) == " m");
        int dark = 0, light = 0;
        for (int y = l.rect.y; y < l.rect.y + l.rect.h; ++y)
            for (int x = l.rect.x; x < l.rect.x + l.rect.w; ++x) {
                const glm::vec3 c = srgbOf(again.at(x, y));
                if (std::max({c.r, c.g, c.b}) < 0.6f) ++dark;
                if (std::min({c.r, c.g, c.b}) > 0.75f) ++light;
            }
        CHECK(dark > 8);
        CHECK(light > dark);
    }
}

TEST_CASE(
    "depth contours: labels keep clear of the title, colour bar, north arrow and scale "
    "bar",
    "[pipeline][contours]") {
    SceneConfig s = largerScene("top");
    s.title = "Chaohu chlorophyll-a";
    s.colourBar = true;
    s.scaleBar = true;
    s.northArrow = true;
    const ScenePipeline pipeline(s);
    const TransferFunction tf = pipeline.transferFunction(s);
    // Closer than the framing, so the lake (and its contours) runs under every overlay
    Camera cam = pipeline.camera(s);
    cam.orthoHeight *= 0.45f;
    cam.position = cam.target + 0.45f * (cam.position - cam.target);
    const Framebuffer plain = pipeline.renderVolume(s, tf, cam);
    const Font font(fontPath());
    const std::vector<ContourLine> lines = depthContours(pipeline.volume(), 0.5);
    const OverlayContent content = pipeline.overlayContent(s);
    const std::vector<PixelRect> rects =
        overlayRects(OverlayLayout(s.width, s.height, true), content, tf, cam, font).all();
    REQUIRE(rects.size() == 4);
    auto overlapsAny = [&](const PixelRect &r) {
        for (const PixelRect &q : rects)
            if (r.x < q.x + q.w && q.x < r.x + r.w && r.y < q.y + q.h && q.y < r.y + r.h)
                return true;
        return false;
    };
    // Without the rectangles some label lands under an overlay (the case is a real one) ...
    Framebuffer a = plain;
    const ContourDrawing free = drawContours(a, cam, lines, font);
    int under = 0;
    for (const ContourLabel &l : free.labels) under += overlapsAny(l.rect);
    CHECK(under > 0);
    // ... with them, none does, and labels are still drawn
    Framebuffer b = plain;
    const ContourDrawing kept = drawContours(b, cam, lines, font, {}, {}, rects);
    CHECK(kept.labels.size() >= 3);
    for (const ContourLabel &l : kept.labels) {
        CAPTURE(l.text, l.rect.x, l.rect.y);
        CHECK(!overlapsAny(l.rect));
    }
    // The pipeline passes its overlays' rectangles: its picture is that one plus the overlays
    s.contours = 0.5;
    Framebuffer viaPipeline = plain;
    pipeline.drawOverlays(viaPipeline, s, tf, cam);
    drawOverlays(b, OverlayLayout(s.width, s.height, true), content, tf, cam, font);
    CHECK(viaPipeline.rgba == b.rgba);
}

TEST_CASE("curtain: at the default opacity its pixels show the TF colour of the section",
          "[pipeline][curtain]") {
    // An east-west curtain across the demo lake seen from the south (looking north, square
    // on): every pixel the curtain changes, away from its outline and layer lines, is
    // compared with the TF colour of the value where its ray meets the curtain's plane
    SceneConfig s = largerScene("south");
    const ScenePipeline pipeline(s);
    const TransferFunction tf = pipeline.transferFunction(s);
    const Framebuffer none = pipeline.renderVolume(s, tf);
    const Volume &volume = pipeline.volume();
    const GridGeometry &g = volume.grid();
    const float yLocal = g.y0 + 0.45f * float(g.ny - 1) * g.dy;
    const float xa = g.x0 + 0.2f * float(g.nx - 1) * g.dx,
                xb = g.x0 + 0.7f * float(g.nx - 1) * g.dx;
    char spec[160];
    std::snprintf(spec, sizeof spec, "%.3f,%.3f;%.3f,%.3f", double(xa) + g.originX,
                  double(yLocal) + g.originY, double(xb) + g.originX, double(yLocal) + g.originY);
    s.curtain = spec;
    const Framebuffer fb = pipeline.renderVolume(s, tf);
    const CameraRays rays(pipeline.camera(s), s.width, s.height);
    std::vector<double> dE;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            if (none.at(x, y) == fb.at(x, y)) continue;
            glm::vec3 o, d;
            rays.ray(x + 0.5f, y + 0.5f, o, d);
            if (std::abs(d.y) < 1e-6f) continue;
            const glm::vec3 p = o + (yLocal - o.y) / d.y * d;
            // inside the curtain, two cells from its ends and a layer from the surface / bed
            const float h = volume.depthAt(p.x, p.y), E = volume.exaggeration();
            if (!(h > 0.f) || p.x < xa + 2 * g.dx || p.x > xb - 2 * g.dx || p.z > -0.2f * h * E ||
                p.z < -0.8f * h * E)
                continue;
            const float v = volume.sample(p);
            if (v != v) continue;
            dE.push_back(deltaE76(glm::dvec3(srgbOf(fb.at(x, y))), tf.colour(tf.normalise(v))));
        }
    REQUIRE(dE.size() > 300);
    std::sort(dE.begin(), dE.end());
    const double median = dE[dE.size() / 2], p90 = dE[dE.size() * 9 / 10];
    CAPTURE(dE.size(), median, p90);
    // The soft light (0.84..1; ~7 on its own) and the thinned volume in front (10 % of its
    // opacity) shift the colour a little (measured: median 8.0, p90 15.7; at the old
    // default 0.3: 10.1 and 34)
    CHECK(median < 9.0);
    CHECK(p90 < 18.0);
    WARN("curtain dE76 vs TF colour: median " << median << ", p90 " << p90 << ", n " << dE.size());
}

TEST_CASE("curtain: the volume in front is thinned only on the curtain's pixels",
          "[pipeline][curtain]") {
    SceneConfig s = smallScene();
    const ScenePipeline pipeline(s);
    const TransferFunction tf = pipeline.transferFunction(s);
    const Framebuffer none = pipeline.renderVolume(s, tf);
    s.curtain = "535000,3492000;585000,3497000";
    s.curtainFront = 1.0;
    const Framebuffer full = pipeline.renderVolume(s, tf);
    s.curtainFront = 0.3;
    const Framebuffer thin = pipeline.renderVolume(s, tf);
    // Pixels off the curtain (no change from the curtain at full opacity in front) are the
    // same; on it, the thinner volume in front lets the curtain change the picture more
    std::size_t curtain = 0;
    double dFull = 0.0, dThin = 0.0;
    for (std::size_t i = 0; i < none.rgba.size(); ++i) {
        if (full.rgba[i] == none.rgba[i]) {
            CHECK(thin.rgba[i] == none.rgba[i]);
            continue;
        }
        ++curtain;
        dFull += deltaE76Linear(full.rgba[i], none.rgba[i]);
        dThin += deltaE76Linear(thin.rgba[i], none.rgba[i]);
    }
    CAPTURE(curtain, dFull / curtain, dThin / curtain);
    REQUIRE(curtain > 200);
    CHECK(dThin > 2.0 * dFull);
    CHECK(SceneConfig{}.curtainFront == 0.1);  // the default (docs/method.md §8)
}

TEST_CASE("exploded view: stats, a cache for movies, slabs cut to the shoreline",
          "[pipeline][exploded]") {
    SceneConfig s = smallScene();
    s.exploded = 0.12;
    ScenePipeline pipeline(s);
    const TransferFunction tf = pipeline.transferFunction(s);
    RenderStats direct;
    const Framebuffer a = pipeline.renderVolume(s, tf, &direct);
    CHECK(direct.rays == std::uint64_t(s.width) * s.height);
    CHECK(direct.samples > 0u);
    CHECK(direct.samples == direct.raysInWater);
    CHECK(direct.samples < direct.rays);
    CHECK(direct.totalMs > 0.0);
    CHECK(!direct.cachedRays);
    FrameCache cache;
    RenderStats first, second;
    CHECK(pipeline.renderVolume(s, tf, &first, &cache).rgba == a.rgba);
    CHECK(!first.cachedRays);
    CHECK(pipeline.renderVolume(s, tf, &second, &cache).rgba == a.rgba);
    CHECK(second.cachedRays);
    CHECK(second.samples == first.samples);
    // New values through the cache: the same as without it
    pipeline.setTimeStep(pipeline.timeCount() - 1);
    RenderStats third;
    const Framebuffer later = pipeline.renderVolume(s, tf, &third, &cache);
    CHECK(third.cachedRays);
    CHECK(later.rgba == pipeline.renderVolume(s, tf).rgba);
    CHECK(later.rgba != a.rgba);
    CHECK(cache.memoryBytes() > 0u);
}

TEST_CASE("exploded view: a slab covers only what lies inside the outline", "[render][exploded]") {
    // Every column is water; the outline is a triangle over part of the box
    const GridGeometry g = test::boxLake(20, 20, 2, 10.f, 4.f);
    Volume volume(g, 10.f);
    volume.setValues(test::fillValues(g, [](int, int, int) { return 0.5f; }));
    const TfTable tf = test::rampTf(0.f, 1.f, volume.smallestSpacing());
    RenderSettings s;
    s.width = 100;
    s.height = 100;
    s.transparentBackground = true;
    Camera top;
    top.orthographic = true;
    top.position = glm::vec3(100.f, 100.f, 1000.f);
    top.target = glm::vec3(100.f, 100.f, 0.f);
    top.up = glm::vec3(0.f, 1.f, 0.f);
    top.orthoHeight = 200.f;
    ExplodedView view{50.f, {}};
    const Framebuffer whole = renderExploded(volume, tf, top, s, view);
    view.outline = {{20.f, 20.f}, {180.f, 20.f}, {20.f, 180.f}};
    const Framebuffer cut = renderExploded(volume, tf, top, s, view);
    const CameraRays rays(top, s.width, s.height);
    int inside = 0, outside = 0;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            glm::vec3 o, d;
            rays.ray(float(x) + 0.5f, float(y) + 0.5f, o, d);
            CHECK(whole.at(x, y).a == 1.f);
            const float m = std::min(
                {o.x - 20.f, o.y - 20.f, 200.f - o.x - o.y});  // the hypotenuse: x + y = 200
            if (std::abs(m) < 4.f) continue;                   // the rim
            if (m > 0.f) {
                ++inside;
                CHECK(cut.at(x, y).a == 1.f);
            } else {
                ++outside;
                CHECK(cut.at(x, y).a == 0.f);
            }
        }
    CHECK(inside > 2000);
    CHECK(outside > 2000);
}

TEST_CASE("comparison colour bar: one value axis, each TF's colours in its strip",
          "[render][colour_bar]") {
    const Histogram h = test::demoLikeHistogram(0.0, 10.0);
    const Palette pal = resolvePalette("paper");
    const TransferFunction seg(TfKind::Segment, h, pal), lin(TfKind::Linear, h, pal),
        freq(TfKind::Frequency, h, pal);
    const Font font(fontPath());
    ColourBarOptions o;
    o.length = 200;
    o.thickness = 16;
    o.panelColour = glm::vec4(0.f);
    o.x = 10;
    o.y = 10;
    const std::vector<const TransferFunction *> tfs{&seg, &lin, &freq};
    Framebuffer fb(200, 300, glm::vec4(0.f));
    const PixelRect r = drawComparisonColourBar(fb, tfs, {"a", "b", "c"}, font, o);
    CHECK(r.w > 3 * o.thickness);
    CHECK(r.h > o.length);
    CHECK(comparisonColourBarExtent(tfs, {"a", "b", "c"}, font, o).w == r.w);
    // Find strip k's colour at v by scanning the row of v for the TF's colour
    // (no title, no triangles: the strips start half a label below the padding)
    const int by = o.y + o.padding + measureText(font, "0", o.fontPx).height() / 2;
    for (double v : {0.15, 0.55, 0.85}) {
        const int j = int(v * o.length);
        const int row = by + o.length - 1 - j;
        for (const TransferFunction *tf : tfs) {
            const glm::dvec3 want = tf->colour((j + 0.5) / o.length);
            bool found = false;
            for (int x = 0; x < fb.width && !found; ++x) {
                const glm::vec3 c = srgbOf(fb.at(x, row));
                found = std::abs(c.r - want.r) < 0.02 && std::abs(c.g - want.g) < 0.02 &&
                        std::abs(c.b - want.b) < 0.02;
            }
            CAPTURE(v, toString(tf->kind()));
            CHECK(found);
        }
    }
    // TFs over different ranges cannot share an axis
    Histogram wider = h;
    wider.hi = 20.0;
    const TransferFunction other(TfKind::Linear, wider, pal);
    CHECK_THROWS_AS(comparisonColourBarExtent({&lin, &other}, {}, font, o), std::invalid_argument);
}

TEST_CASE("lakecast render --transect in grid-CRS metres and in lon/lat: the same plot",
          "[section][cli]") {
    // The README's two forms of the demo lake's transect: UTM 50N metres (inside the grid's
    // extent, so read in its CRS), and the same two points in lon/lat
    const test::TempDir dir("figs_transect");
    const std::string utm = dir.file("utm.png"), ll = dir.file("lonlat.png");
    auto r = test::runLakecast(
        "render -q --transect \"528000,3494000;590000,3494000\" --size 800x450 -o " + utm);
    INFO(r.out);
    REQUIRE(r.status == 0);
    const Framebuffer a = readImage(utm);
    CHECK(a.width == 800);
    // A plot: mostly white paper, with coloured water and dark axes
    std::size_t white = 0, dark = 0, coloured = 0;
    for (const glm::vec4 &p : a.rgba) {
        const glm::vec3 c = srgbOf(p);
        const float hi = std::max({c.r, c.g, c.b}), lo = std::min({c.r, c.g, c.b});
        if (lo > 0.97f)
            ++white;
        else if (hi < 0.3f)
            ++dark;
        else if (hi - lo > 0.3f)
            ++coloured;
    }
    CAPTURE(white, dark, coloured);
    CHECK(white > a.rgba.size() / 4);
    CHECK(dark > 500);
    CHECK(coloured > a.rgba.size() / 10);
    // The same two points in lon/lat (cs2cs EPSG:32650 -> EPSG:4326), stated as such: the same
    // section, so nearly the same image
    r = test::runLakecast(
        "render -q --transect-crs lonlat --transect \"117.295101,31.580711;117.948488,31.577532\" "
        "--size 800x450 -o " +
        ll);
    INFO(r.out);
    REQUIRE(r.status == 0);
    const Framebuffer b = readImage(ll);
    std::size_t same = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i)
        if (glm::length(a.rgba[i] - b.rgba[i]) < 0.05f) ++same;
    CHECK(double(same) / double(a.rgba.size()) > 0.9);
}

TEST_CASE("named views: multi-plane cuts and the exploded view fill the free frame, not the bar",
          "[pipeline][framing]") {
    // test_framing.cpp covers the single half-space clips; these are the cuts by general
    // planes (several at once) and the exploded stack
    SceneConfig base = smallScene();
    base.width = 480;
    base.height = 270;
    base.background = "transparent";
    base.colourBar = true;
    const ScenePipeline pipeline(base);
    const Font font(fontPath());
    const OverlayLayout layout(base.width, base.height, true);
    const TransferFunction tf = pipeline.transferFunction(base);
    const PixelRect bar = colourBarExtent(
        tf, font, layout.colourBar(tf, font, pipeline.overlayContent(base).colourBarTitle));
    const double freeWidth = bar.x - layout.margin();
    struct Case {
        std::string clip;
        double exploded;
    };
    for (const Case &k :
         {Case{"x+y>1", 0.0}, Case{"x>0.2; y<0.8", 0.0}, Case{"z>0.4", 0.0}, Case{"", 0.12}})
        for (const std::string view : {"oblique", "top", "south", "east"}) {
            SceneConfig s = base;
            s.view = view;
            s.clip = k.clip;
            s.exploded = k.exploded;
            const Framebuffer fb = pipeline.renderVolume(s, tf);
            int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1, under = 0;
            for (int y = 0; y < fb.height; ++y)
                for (int x = 0; x < fb.width; ++x) {
                    if (!(fb.at(x, y).a > 0.f)) continue;
                    x0 = std::min(x0, x), x1 = std::max(x1, x);
                    y0 = std::min(y0, y), y1 = std::max(y1, y);
                    if (x >= bar.x && x < bar.x + bar.w && y >= bar.y && y < bar.y + bar.h) ++under;
                }
            const double w = x1 - x0 + 1, h = y1 - y0 + 1;
            CAPTURE(view, k.clip, k.exploded, w / freeWidth, h / base.height);
            CHECK(under == 0);
            CHECK((w >= 0.85 * freeWidth || h >= 0.85 * base.height));
        }
}

TEST_CASE("the pipeline's TF takes the scene's --min-levels (the demo's min-levels figure)",
          "[pipeline][tf]") {
    SceneConfig s = smallScene();
    s.tf = "frequency";
    const ScenePipeline pipeline(s);  // built with the paper's allocation (K = 0)
    const TransferFunction paper = pipeline.transferFunction(s);
    s.minLevels = 8;
    const TransferFunction floored = pipeline.transferFunction(s);
    CHECK(paper.minLevels() == 0);
    REQUIRE(floored.minLevels() == 8);
    const Histogram &h = floored.histogram();
    int starved = 0;  // non-empty bins the paper's rule gives fewer than 8 levels
    for (int i = 0; i < h.bins(); ++i) {
        if (h.counts[i] == 0) continue;
        CHECK(floored.pixels()[i] >= 8);
        if (paper.pixels()[i] < 8) ++starved;
    }
    CHECK(starved > 0);  // the demo data has such bins, so the floor changes the TF
}
