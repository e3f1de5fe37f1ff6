// test_framing.cpp -- named views on the demo lake: the colour bar never covers data (no
// rendered pixel under the bar's rectangle), and what is drawn fills the image width left
// free by the overlays or its height to >= 85 %, also after a clip removed part of the lake.
#include <catch2/catch.hpp>

#include "render/overlay_layout.h"
#include "render/text.h"
#include "src/app_paths.h"
#include "src/pipeline.h"

using namespace lakecast;

namespace {

struct Coverage {
    int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;  // bounding box of drawn pixels
    int underBar = 0;                                  // drawn pixels inside the bar's rect
};

Coverage coverage(const Framebuffer &fb, const PixelRect &bar) {
    Coverage c;
    for (int y = 0; y < fb.height; ++y)
        for (int x = 0; x < fb.width; ++x) {
            if (!(fb.at(x, y).a > 0.f)) continue;
            c.x0 = std::min(c.x0, x), c.x1 = std::max(c.x1, x);
            c.y0 = std::min(c.y0, y), c.y1 = std::max(c.y1, y);
            if (x >= bar.x && x < bar.x + bar.w && y >= bar.y && y < bar.y + bar.h) ++c.underBar;
        }
    return c;
}

}  // namespace

TEST_CASE("named views: the colour bar covers no data; the lake fills the free frame",
          "[pipeline][framing]") {
    SceneConfig base;
    base.width = 480;
    base.height = 270;
    base.spp = 1;
    base.background = "transparent";
    base.timestamp = false;
    base.scaleBar = false;
    const ScenePipeline pipeline(base);
    const Font font(fontPath());
    const OverlayLayout layout(base.width, base.height, true);
    const TransferFunction tf = pipeline.transferFunction(base);
    const ColourBarOptions o =
        layout.colourBar(tf, font, pipeline.overlayContent(base).colourBarTitle);
    const PixelRect bar = colourBarExtent(tf, font, o);
    // The width the bar leaves free: everything left of its rectangle and the margin
    const double freeWidth = bar.x - layout.margin();
    for (const std::string clip : {"", "y>0.5", "x<0.5", "x>0.3"})
        for (const std::string view : {"oblique", "top", "north", "south", "east", "west"}) {
            SceneConfig s = base;
            s.view = view;
            s.clip = clip;
            const Coverage c = coverage(pipeline.renderVolume(s, tf), bar);
            const double w = c.x1 - c.x0 + 1, h = c.y1 - c.y0 + 1;
            CAPTURE(view, clip, w / freeWidth, h / base.height, c.x0, c.x1, c.y0, c.y1, bar.x,
                    bar.w);
            CHECK(c.underBar == 0);
            CHECK((w >= 0.85 * freeWidth || h >= 0.85 * base.height));
        }
}
