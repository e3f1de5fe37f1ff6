// test_section_surfaces.cpp -- curtains, slices, cut planes and solid cut faces drawn in the
// 3-D view (render/section_surfaces.h): the colours are the TF's at the surface's true
// position, the value is looked up per frame, planes cut like the clip box, and the
// render.clip / render.slice grammar.
#include <catch2/catch.hpp>
#include <cmath>
#include <glm/geometric.hpp>

#include "geometry/error.h"
#include "render/camera.h"
#include "render/exploded.h"
#include "render/render_frame.h"
#include "render/section_surfaces.h"
#include "render/volume.h"
#include "src/scene.h"
#include "tests/support/render_fixtures.h"

using namespace lakecast;

namespace {

// A flat 4 m box lake, 40 x 20 cells of 10 m, 4 sigma layers (centres 0.5, 1.5, 2.5, 3.5 m);
// layer k holds the value k. The TF ramps 0..3 and is fully transparent, so a pixel that
// meets a section surface shows exactly that surface's colour.
struct SectionScene {
    GridGeometry grid = test::boxLake(40, 20, 4, 10.f, 4.f);
    Volume volume{grid, 10.f};
    TfTable tf = test::rampTf(0.f, 3.f, 1.f, 0.f, 10, 64, 0.f, 0.f);
    SectionScene() {
        volume.setValues(test::fillValues(grid, [](int, int, int k) { return float(k); }));
        tf.refLength = volume.smallestSpacing();
    }
    glm::vec3 tfColour(float value) const {
        return tf.coloursLinear[std::size_t(tf.colourIndex(tf.normalise(value)))];
    }
};

float softLight(glm::vec3 n, glm::vec3 sun) {
    return 0.84f + 0.16f * std::max(0.f, glm::dot(n, glm::normalize(sun)));
}

RenderSettings smallFrame() {
    RenderSettings s;
    s.width = 80;
    s.height = 40;
    s.jitter = false;
    return s;
}

}  // namespace

TEST_CASE("a 3-D depth slice shows the TF colour of the value at that depth", "[render][section]") {
    SectionScene sc;
    RenderSettings s = smallFrame();
    const Bounds3 b = sc.volume.renderBounds();
    const Camera cam = namedView("top", b, 2.f);
    const Framebuffer plain = renderFrame(sc.volume, sc.tf, nullptr, cam, s);
    s.sections.slice = SectionSurfaces::Slice::Depth;
    s.sections.sliceDepth = 1.8f;  // sigma 0.45: layer coordinate 1.3, the value 1.3
    FrameCache cache;
    const Framebuffer fb = renderFrame(sc.volume, sc.tf, nullptr, cam, s, nullptr, &cache);
    const glm::vec3 want = softLight({0, 0, 1}, s.sunDirection) * sc.tfColour(1.3f);
    const CameraRays rays(cam, s.width, s.height);
    int interior = 0, outlined = 0;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            glm::vec3 o, d;
            rays.ray(x + 0.5f, y + 0.5f, o, d);
            if (o.x < b.lo.x + 15.f || o.x > b.hi.x - 15.f || o.y < b.lo.y + 15.f ||
                o.y > b.hi.y - 15.f)
                continue;  // the outline runs along the shore
            ++interior;
            const glm::vec4 p = fb.at(x, y);
            CHECK(p.a == Approx(1.f));
            for (int c = 0; c < 3; ++c) CHECK(p[c] == Approx(want[c]).margin(1e-4));
            // not the bed: the plain frame shows the bed there
            CHECK(glm::length(glm::vec3(plain.at(x, y)) - want) > 0.05f);
        }
    for (int x = 0; x < s.width; ++x)
        if (glm::length(glm::vec3(fb.at(x, s.height / 2))) < 0.5f * glm::length(want)) ++outlined;
    CHECK(interior > 500);
    CHECK(outlined >= 2);  // the west and east shore of the slice are outlined
    // New values through the same cache: the colour follows the values (looked up per frame)
    SectionScene other;
    other.volume.setValues(test::fillValues(other.grid, [](int, int, int) { return 3.f; }));
    const Framebuffer fb2 = renderFrame(other.volume, sc.tf, nullptr, cam, s, nullptr, &cache);
    const glm::vec3 want2 = softLight({0, 0, 1}, s.sunDirection) * sc.tfColour(3.f);
    for (int c = 0; c < 3; ++c) CHECK(fb2.at(40, 20)[c] == Approx(want2[c]).margin(1e-4));
    // A layer slice sits at the layer's centre: exactly layer 2's value
    s.sections.slice = SectionSurfaces::Slice::Layer;
    s.sections.sliceLayer = 2;
    const Framebuffer fl = renderFrame(sc.volume, sc.tf, nullptr, cam, s);
    const glm::vec3 want3 = softLight({0, 0, 1}, s.sunDirection) * sc.tfColour(2.f);
    for (int c = 0; c < 3; ++c) CHECK(fl.at(40, 20)[c] == Approx(want3[c]).margin(1e-3));
}

TEST_CASE("a 3-D curtain is an opaque wall coloured by the value at each depth",
          "[render][section]") {
    SectionScene sc;
    RenderSettings s = smallFrame();
    s.width = 120;
    s.height = 60;
    const Bounds3 b = sc.volume.renderBounds();
    // Looking north, orthographic, at a curtain along y = 100 from x = 170 to 230
    Camera cam;
    cam.orthographic = true;
    cam.position = glm::vec3(200.f, -500.f, -20.f);
    cam.target = glm::vec3(200.f, 100.f, -20.f);
    cam.orthoHeight = 60.f;  // 40 render units of water (4 m x 10) fill 2/3 of the height
    s.sections.curtain = {{170.f, 100.f}, {230.f, 100.f}};
    s.sections.layerLines = true;
    const Framebuffer fb = renderFrame(sc.volume, sc.tf, nullptr, cam, s);
    const CameraRays rays(cam, s.width, s.height);
    const float light = softLight({0, -1, 0}, s.sunDirection);
    int checked = 0;
    float prevRed = -1.f;
    for (int y = 0; y < s.height; ++y) {
        glm::vec3 o, d;
        rays.ray(60.5f, y + 0.5f, o, d);  // x = 200, the middle of the curtain
        if (o.z > -2.f || o.z < b.lo.z + 2.f) continue;
        const glm::vec3 p = fb.at(60, y);
        // the value at this depth, as the volume samples it
        const float v = sc.volume.sample(glm::vec3(200.f, 100.f, o.z));
        const glm::vec3 want = light * sc.tfColour(v);
        const bool line = glm::length(p) < 0.8f * glm::length(want);  // a layer interface
        if (!line) {
            for (int c = 0; c < 3; ++c) CHECK(p[c] == Approx(want[c]).margin(1e-4));
            ++checked;
            CHECK(p.r >= prevRed - 1e-6f);  // deeper = larger value = redder
            prevRed = p.r;
        }
    }
    CHECK(checked > 20);
    // Beside the curtain (x < 170) the rays see the far shore wall, not the curtain
    glm::vec3 o, d;
    rays.ray(10.5f, 30.5f, o, d);
    REQUIRE(o.x < 165.f);
    const glm::vec3 beside = fb.at(10, 30);
    CHECK(glm::length(beside - light * sc.tfColour(sc.volume.sample({o.x, 100.f, o.z}))) > 0.05f);
    // The curtain's end is outlined (dark)
    int dark = 0;
    for (int x = 0; x < s.width; ++x) {
        rays.ray(x + 0.5f, 30.5f, o, d);
        if (std::abs(o.x - 170.f) < 3.f && glm::length(glm::vec3(fb.at(x, 30))) < 0.4f) ++dark;
    }
    CHECK(dark >= 1);
}

TEST_CASE("cut planes cut like the clip box; a solid cut face shows the values on it",
          "[render][section]") {
    SectionScene sc;
    sc.tf = test::rampTf(0.f, 3.f, sc.volume.smallestSpacing());  // a visible volume
    RenderSettings s = smallFrame();
    const Bounds3 b = sc.volume.renderBounds();
    const Camera cam = namedView("oblique", b, 2.f);
    const float cut = b.centre().x;
    // The box: keep x <= cut
    RenderSettings boxed = s;
    boxed.clip = true;
    boxed.clipBox = b;
    boxed.clipBox.lo -= glm::vec3(1e6f);
    boxed.clipBox.hi = glm::vec3(cut, 1e6f, 1e6f);
    const Framebuffer fbBox = renderFrame(sc.volume, sc.tf, nullptr, cam, boxed);
    // The same half-space as a plane
    RenderSettings planed = s;
    planed.sections.clipPlanes = {ClipPlane{{1.f, 0.f, 0.f}, cut}};
    const Framebuffer fbPlane = renderFrame(sc.volume, sc.tf, nullptr, cam, planed);
    int differ = 0;
    for (std::size_t i = 0; i < fbBox.rgba.size(); ++i)
        if (glm::length(fbBox.rgba[i] - fbPlane.rgba[i]) > 2e-3f) ++differ;
    CHECK(differ <= int(fbBox.rgba.size() / 500));  // rounding at grazing rays only
    const Framebuffer full = renderFrame(sc.volume, sc.tf, nullptr, cam, s);
    CHECK(full.rgba != fbPlane.rgba);

    // Solid cut face, seen from the east: the face x = cut shows the TF colour of the value
    Camera east;
    east.orthographic = true;
    east.position = glm::vec3(1000.f, 100.f, -20.f);
    east.target = glm::vec3(0.f, 100.f, -20.f);
    east.orthoHeight = 60.f;
    planed.sections.solidCut = true;
    planed.width = 60;
    planed.height = 60;
    const Framebuffer face = renderFrame(sc.volume, sc.tf, nullptr, east, planed);
    const CameraRays rays(east, planed.width, planed.height);
    const float light = softLight({1, 0, 0}, s.sunDirection);
    int checked = 0;
    for (int y = 0; y < planed.height; ++y) {
        glm::vec3 o, d;
        rays.ray(30.5f, y + 0.5f, o, d);
        if (o.z > -3.f || o.z < b.lo.z + 3.f) continue;
        const float v = sc.volume.sample(glm::vec3(cut, o.y, o.z));
        const glm::vec3 want = light * sc.tfColour(v);
        for (int c = 0; c < 3; ++c) CHECK(face.at(30, y)[c] == Approx(want[c]).margin(1e-4));
        ++checked;
    }
    CHECK(checked > 20);
}

TEST_CASE("clipToPlanes narrows a ray to the kept half-spaces", "[render][section]") {
    const std::vector<ClipPlane> planes = {ClipPlane{{0.f, 0.f, 1.f}, -2.f},   // z <= -2
                                           ClipPlane{{0.f, 0.f, -1.f}, 8.f}};  // z >= -8
    float c0 = 0.f, c1 = 100.f;
    int entry = -2;
    REQUIRE(clipToPlanes(planes, {0, 0, 0}, {0, 0, -1}, c0, c1, &entry));
    CHECK(c0 == Approx(2.f));
    CHECK(c1 == Approx(8.f));
    CHECK(entry == 0);
    c0 = 0.f, c1 = 100.f;
    CHECK_FALSE(clipToPlanes(planes, {0, 0, 0}, {1, 0, 0}, c0, c1));  // parallel, outside
    c0 = 0.f, c1 = 1.f;
    CHECK_FALSE(clipToPlanes(planes, {0, 0, 0}, {0, 0, -1}, c0, c1));  // ends before the cut
}

TEST_CASE("render.clip: cuts as linear inequalities; render.slice", "[scene][section]") {
    const auto one = parseClipList("x<0.5");
    REQUIRE(one);
    REQUIRE(one->size() == 1);
    CHECK((*one)[0].coef[0] == 1.0);
    CHECK((*one)[0].bound == 0.5);
    const auto two = parseClipList("x + y > 1; 0.5z - 2*x < 0.25");
    REQUIRE(two);
    REQUIRE(two->size() == 2);
    CHECK((*two)[0].coef[0] == -1.0);
    CHECK((*two)[0].coef[1] == -1.0);
    CHECK((*two)[0].bound == -1.0);
    CHECK((*two)[1].coef[0] == -2.0);
    CHECK((*two)[1].coef[2] == 0.5);
    CHECK((*two)[1].bound == 0.25);
    for (const char *bad : {"", "x<", "<0.5", "q<1", "x y<1", "x<0.5<0.6", "0x<1", "x<0.5;",
                            "x<abc", "2<1", "y>2", "x+y<-0.5"})
        CHECK_FALSE(parseClipList(bad));
    // the old form still reads as one x / y cut
    REQUIRE(parseClip("y>0.5"));
    CHECK_FALSE(parseClip("x+y>1"));

    const auto d = parseSliceSpec("depth:2.5");
    REQUIRE(d);
    CHECK_FALSE(d->byLayer);
    CHECK(d->depth == 2.5);
    const auto l = parseSliceSpec("layer:3");
    REQUIRE(l);
    CHECK(l->byLayer);
    CHECK(l->layer == 3);
    for (const char *bad : {"", "depth:", "depth:-1", "layer:1.5", "layer:x", "level:2", "2"})
        CHECK_FALSE(parseSliceSpec(bad));
}

TEST_CASE("the exploded view stacks the layers as slabs, each coloured by its own values",
          "[render][section]") {
    // z levels at 0.5, 1.5, 2.5, 3.5 m; the western half 1 m deep holds layer 0 only
    const GridGeometry grid =
        test::makeGrid(40, 20, 4, 10.f, 10.f, [](int i, int) { return i < 20 ? 1.f : 4.f; },
                       VerticalKind::ZLevel, {0.5f, 1.5f, 2.5f, 3.5f});
    Volume volume(grid, 10.f);
    volume.setValues(test::fillValues(grid, [](int, int, int k) { return float(k); }));
    const TfTable tf = test::rampTf(0.f, 3.f, volume.smallestSpacing());
    auto colour = [&](float v) {
        return tf.coloursLinear[std::size_t(tf.colourIndex(tf.normalise(v)))];
    };
    RenderSettings s = smallFrame();
    const ExplodedView view{30.f, {}};
    CHECK(meanLayerDepth(volume, 0) == Approx(0.5f));
    CHECK(meanLayerDepth(volume, 3) == Approx(3.5f));
    // From above: the top slab (layer 0) everywhere
    Camera top;
    top.orthographic = true;
    top.position = glm::vec3(200.f, 100.f, 1000.f);
    top.target = glm::vec3(200.f, 100.f, 0.f);
    top.up = glm::vec3(0.f, 1.f, 0.f);
    top.orthoHeight = 200.f;
    const Framebuffer fa = renderExploded(volume, tf, top, s, view);
    const float lightUp = softLight({0, 0, 1}, s.sunDirection);
    for (int x : {20, 60})
        for (int c = 0; c < 3; ++c)
            CHECK(fa.at(x, 20)[c] == Approx(lightUp * colour(0.f)[c]).margin(1e-4));
    // From below: the deepest slab each column holds -- layer 0 in the west, layer 3 in the east
    Camera below = top;
    below.position.z = -1000.f;
    const Framebuffer fb = renderExploded(volume, tf, below, s, view);
    const float lightDown = softLight({0, 0, -1}, s.sunDirection);
    const CameraRays rays(below, s.width, s.height);
    glm::vec3 o, d;
    rays.ray(20.5f, 20.5f, o, d);
    const int west = o.x < 200.f ? 20 : 60, east = 80 - west;
    for (int c = 0; c < 3; ++c) {
        CHECK(fb.at(west, 20)[c] == Approx(lightDown * colour(0.f)[c]).margin(1e-4));
        CHECK(fb.at(east, 20)[c] == Approx(lightDown * colour(3.f)[c]).margin(1e-4));
    }
    CHECK_THROWS_AS(renderExploded(volume, tf, top, s, ExplodedView{0.f, {}}), Error);
}
