// test_overlay_layout.cpp -- overlay layout and camera framing agree: the colour bar stays
// inside the strip the framing leaves free, and reserveRightEdge moves the picture there.
#include <catch2/catch.hpp>
#include <cmath>
#include <glm/geometric.hpp>
#include <stdexcept>

#include "render/camera.h"
#include "render/overlay_layout.h"
#include "render/palette.h"
#include "src/app_paths.h"

using namespace lakecast;

namespace {

TransferFunction skewedTf(TfKind kind) {
    Histogram h;
    h.lo = 10.0;
    h.hi = 55.0;
    h.counts = {167591, 78146, 29261, 14582, 7538, 4016, 2270, 627, 487, 82};
    return TransferFunction(kind, h, builtinPalette("paper"), 256);
}

/// Leftmost column whose pixel differs from `bg` (width if none).
int leftmostInk(const Framebuffer &fb, const glm::vec4 &bg) {
    int x0 = fb.width;
    for (int y = 0; y < fb.height; ++y)
        for (int x = 0; x < x0; ++x) {
            const glm::vec4 d = fb.at(x, y) - bg;
            if (std::abs(d.r) + std::abs(d.g) + std::abs(d.b) + std::abs(d.a) > 1e-5f) x0 = x;
        }
    return x0;
}

Bounds3 lakeBox() {
    Bounds3 b;
    b.lo = {-30000.f, -15000.f, -2600.f};
    b.hi = {30000.f, 15000.f, 0.f};
    return b;
}

}  // namespace

TEST_CASE("overlay layout: the colour bar stays inside the strip framing reserves",
          "[render][overlay]") {
    const Font font(fontPath());
    const glm::vec4 bg(0.2f, 0.3f, 0.4f, 1.f);
    OverlayContent content;
    content.colourBar = true;
    content.colourBarTitle = "chla (µg/L)";
    content.scaleBar = false;
    for (TfKind kind : {TfKind::Segment, TfKind::Linear, TfKind::Frequency})
        for (auto [w, h] : {std::pair{1280, 720}, {1920, 1080}, {960, 540}, {640, 360}}) {
            CAPTURE(w, h, int(kind));
            const OverlayLayout layout(w, h, true);
            Framebuffer fb(w, h, bg);
            drawOverlays(fb, layout, content, skewedTf(kind), Camera{}, font);
            const int ink = leftmostInk(fb, bg);
            CHECK(ink < w);  // something was drawn
            CHECK(ink >= int(std::ceil((1.f - layout.colourBarReserve()) * w)));
        }
    CHECK(OverlayLayout(1280, 720, false).colourBarReserve() == 0.f);
    CHECK(OverlayLayout(1280, 720, true).colourBarReserve() == OverlayLayout::kColourBarReserve);
}

TEST_CASE("overlay layout: no overlays draw nothing; a size mismatch is refused",
          "[render][overlay]") {
    const Font font(fontPath());
    const glm::vec4 bg(0.5f, 0.5f, 0.5f, 1.f);
    OverlayContent none;
    none.colourBar = false;
    none.scaleBar = false;
    CHECK_FALSE(none.any());
    Framebuffer fb(200, 100, bg);
    drawOverlays(fb, OverlayLayout(200, 100, false), none, skewedTf(TfKind::Linear), Camera{},
                 font);
    CHECK(leftmostInk(fb, bg) == 200);
    CHECK_THROWS_AS(drawOverlays(fb, OverlayLayout(300, 100, false), none, skewedTf(TfKind::Linear),
                                 Camera{}, font),
                    std::invalid_argument);
}

TEST_CASE("overlay layout: the scale bar of an orthographic view is exact", "[render][overlay]") {
    // 2000 m of view height over 500 rows: 4 m per pixel; the bar is the largest 1/2/5 x 10^n
    // below 18 % of the width (1000 px * 4 m * 0.18 = 720 m -> 500 m = 125 px).
    CHECK(niceLength(720.0) == 500.0);
    CHECK(niceLength(1999.0) == 1000.0);
    CHECK(niceLength(2000.0) == 2000.0);
    CHECK(formatDistance(500.0) == "500 m");
    CHECK(formatDistance(2500.0) == "2.5 km");
    const Font font(fontPath());
    const glm::vec4 bg(0.f, 0.f, 0.f, 1.f);
    Camera cam;
    cam.orthographic = true;
    cam.orthoHeight = 2000.f;
    OverlayContent content;
    content.colourBar = false;
    content.scaleBar = true;
    const OverlayLayout layout(1000, 500, false);
    Framebuffer fb(1000, 500, bg);
    drawOverlays(fb, layout, content, skewedTf(TfKind::Linear), cam, font);
    // The white bar: the longest run of white pixels in a row near the bottom left
    int longest = 0;
    for (int y = 0; y < fb.height; ++y) {
        int run = 0;
        for (int x = 0; x < fb.width; ++x) {
            run = fb.at(x, y).r > 0.99f ? run + 1 : 0;
            longest = std::max(longest, run);
        }
    }
    CHECK(longest == 125);
}

TEST_CASE("framing: reserveRightEdge moves the framed picture into the left part",
          "[render][camera][overlay]") {
    const float aspect = 16.f / 9.f, f = 0.12f;
    const int w = 1280, h = 720;
    for (const char *view : {"oblique", "top", "south", "reference"}) {
        CAPTURE(view);
        const Camera before = namedView(view, lakeBox(), aspect);
        ViewRequest r;
        r.view = view;
        // No reserve: frameCamera is the named view
        const Camera same = frameCamera(r, lakeBox(), lakeBox(), aspect, 0.f);
        CHECK(same.position == before.position);
        CHECK(same.target == before.target);
        // With the reserve the old view centre lands at the centre of the left (1 - f)
        const Camera after = frameCamera(r, lakeBox(), lakeBox(), aspect, f);
        float px = 0, py = 0;
        REQUIRE(CameraRays(after, w, h).project(before.target, px, py));
        CHECK(px == Approx(0.5f * (1.f - f) * w).margin(0.5));
        CHECK(py == Approx(0.5f * h).margin(0.5));
        // ... and the picture shrinks by (1 - f): a point at the old right edge
        float ex = 0, ey = 0;
        const CameraRays raysBefore(before, w, h);
        glm::vec3 o, d;
        raysBefore.ray(float(w), 0.5f * h, o, d);
        const float dist = glm::length(before.target - before.position);
        const glm::vec3 edge =
            o + d * (before.orthographic ? 0.f : dist / glm::dot(d, raysBefore.forward()));
        REQUIRE(CameraRays(after, w, h).project(edge, ex, ey));
        CHECK(ex == Approx((1.f - f) * w).margin(1.0));
    }
}

TEST_CASE("framing: lakeFramingBox clips the shell's extent to the grid box", "[render][camera]") {
    Bounds3 grid;
    grid.lo = {-100.f, -50.f, -10.f};
    grid.hi = {100.f, 50.f, 0.f};
    const Bounds3 empty = lakeFramingBox(grid, {});
    CHECK(empty.lo == grid.lo);
    CHECK(empty.hi == grid.hi);
    const Bounds3 b = lakeFramingBox(grid, {{-40.f, -60.f, -3.f}, {30.f, 20.f, 0.f}});
    CHECK(b.lo == glm::vec3(-40.f, -50.f, -10.f));
    CHECK(b.hi == glm::vec3(30.f, 20.f, 0.f));
}

TEST_CASE("north arrow: the direction north takes on the image, drawn at the top right",
          "[render][overlay]") {
    Bounds3 b;
    b.lo = glm::vec3(0.f, 0.f, -10.f);
    b.hi = glm::vec3(400.f, 200.f, 0.f);
    const Camera top = namedView("top", b, 2.f);
    const glm::vec2 up = northOnImage(top, 400, 200);
    CHECK(up.x == Approx(0.f).margin(1e-4));
    CHECK(up.y == Approx(-1.f).margin(1e-4));  // north up (image y grows downwards)
    Camera turned = top;
    turned.up = glm::vec3(1.f, 0.f, 0.f);  // east up on the image: north points left
    const glm::vec2 left = northOnImage(turned, 400, 200);
    CHECK(left.x == Approx(-1.f).margin(1e-4));
    CHECK(left.y == Approx(0.f).margin(1e-4));
    // A view from due south looking north, horizontal: north runs along the view
    Camera level;
    level.position = glm::vec3(200.f, -500.f, 0.f);
    level.target = glm::vec3(200.f, 100.f, 0.f);
    CHECK(glm::length(northOnImage(level, 400, 200)) == 0.f);

    // Drawn: only inside its box; for the top view the head (upper half) holds more white
    Framebuffer fb(400, 200);
    const OverlayLayout layout(400, 200, false);
    OverlayContent content;
    content.colourBar = false;
    content.scaleBar = false;
    content.northArrow = true;
    const Font font(fontPath());
    const TransferFunction tf(
        TfKind::Linear,
        [] {
            Histogram h;
            h.lo = 0.0;
            h.hi = 1.0;
            h.counts.assign(10, 1);
            return h;
        }(),
        paperPalette(), 256);
    drawOverlays(fb, layout, content, tf, top, font);
    const PixelRect box = northArrowBox(layout);
    double upper = 0.0, lower = 0.0;
    for (int y = 0; y < fb.height; ++y)
        for (int x = 0; x < fb.width; ++x) {
            const bool inside = x >= box.x && x < box.x + box.w && y >= box.y && y < box.y + box.h;
            if (!inside) CHECK(fb.at(x, y).a == 0.f);
            if (inside && fb.at(x, y).r > 0.5f)
                (y < box.y + box.h / 2 ? upper : lower) += fb.at(x, y).r;
        }
    CHECK(upper > lower);  // the head and the N
}
