// test_colour_bar.cpp -- colour bars people can read: round-number ticks spread over the
// whole bar (also where the frequency TF squeezes values), bin boundary marks, beyond-range
// triangles, horizontal bars, and CF units printed the usual way.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "render/colour_bar.h"
#include "render/image_io.h"
#include "render/text.h"
#include "src/app_paths.h"
#include "tests/support/render_fixtures.h"

using namespace lakecast;

namespace {

Histogram demoLike() { return test::demoLikeHistogram(); }

std::string outPath(const std::string &name) {
    const char *env = std::getenv("LAKECAST_TEST_OUT");
    const std::filesystem::path dir = env && *env ? env : std::filesystem::temp_directory_path();
    return (dir / name).string();
}

/// True if x is a multiple of 1, 2 or 5 x 10^k for some k with at most `digits` decimals.
bool isRound(double x, int digits) {
    for (int d = 0; d <= digits; ++d) {
        const double scaled = x * std::pow(10.0, d);
        if (std::abs(scaled - std::round(scaled)) < 1e-6) return true;
    }
    return false;
}

}  // namespace

TEST_CASE("colour bar ticks: round values, at least 5, spread over the whole bar", "[colour-bar]") {
    const Font font(fontPath());
    for (TfKind kind : {TfKind::Frequency, TfKind::Linear, TfKind::Segment}) {
        CAPTURE(toString(kind));
        const TransferFunction tf(kind, demoLike(), paperPalette(), 256);
        ColourBarOptions o;
        o.length = 396;  // the demo's 720-pixel images
        const auto ticks = colourBarTicks(tf, font, o);
        CHECK(ticks.size() >= 5);
        bool lowHalf = false, highHalf = false;
        const int labelH = measureText(font, "0", o.fontPx).height();
        for (std::size_t k = 0; k < ticks.size(); ++k) {
            const auto &t = ticks[k];
            CAPTURE(t.value, t.pos, t.label);
            CHECK(isRound(t.value, 2));
            CHECK(t.value >= tf.lo());
            CHECK(t.value <= tf.hi());
            // Where its value falls: u(v(x)) for the frequency TF, v(x) otherwise
            CHECK(t.pos == Approx(colourBarPosition(tf, t.value)));
            CHECK(std::strtod(t.label.c_str(), nullptr) == Approx(t.value));
            if (k > 0) {
                CHECK(t.value > ticks[k - 1].value);
                CHECK((t.pos - ticks[k - 1].pos) * o.length >= labelH);  // no overlap
            }
            lowHalf = lowHalf || t.pos < 0.4;
            highHalf = highHalf || t.pos > 0.6;
        }
        CHECK(lowHalf);
        CHECK(highHalf);
        // The largest gap between labels (ends included) is a fraction of the bar
        double gap = ticks.front().pos;
        for (std::size_t k = 1; k < ticks.size(); ++k)
            gap = std::max(gap, ticks[k].pos - ticks[k - 1].pos);
        gap = std::max(gap, 1.0 - ticks.back().pos);
        CHECK(gap < 0.3);
    }
    // Position and value are inverses of each other along the bar
    const TransferFunction tf(TfKind::Frequency, demoLike(), paperPalette(), 256);
    for (double s : {0.0, 0.1, 0.37, 0.5, 0.83, 0.99})
        CHECK(colourBarPosition(tf, colourBarValueAt(tf, s)) == Approx(s).margin(1e-9));
}

TEST_CASE("colour bar: triangles only where the range clips data, bin marks, horizontal",
          "[colour-bar]") {
    const Font font(fontPath());
    const glm::vec4 bg(0.1f, 0.1f, 0.1f, 1.f);
    Histogram h = demoLike();
    const TransferFunction plain(TfKind::Frequency, h, paperPalette(), 256);
    h.below = 100;
    h.above = 3;
    const TransferFunction clipped(TfKind::Frequency, h, paperPalette(), 256);
    ColourBarOptions o;
    o.x = 10;
    o.y = 10;
    o.length = 300;
    o.panelColour.a = 0.f;
    o.title = "chla (" + prettyUnits("mg m-3") + ")";
    const PixelRect a = colourBarExtent(plain, font, o), b = colourBarExtent(clipped, font, o);
    CHECK(b.h > a.h);  // the two triangles need room
    Framebuffer fa(300, 460, bg), fb(300, 460, bg);
    drawColourBar(fa, plain, font, o);
    const PixelRect rb = drawColourBar(fb, clipped, font, o);
    for (int y = 0; y < fb.height; ++y)
        for (int x = 0; x < fb.width; ++x)
            if (x < rb.x || x >= rb.x + rb.w || y < rb.y || y >= rb.y + rb.h)
                REQUIRE(fb.at(x, y) == bg);
    // The bar's centre column: just below the bar's bottom end the clipped bar shows the
    // lowest colour (the low triangle); the plain one shows the background there
    const int titleH = measureText(font, o.title, o.fontPx * 1.1f).height() + 6;
    const int tri = int(std::lround(o.thickness * 0.9));
    const int halfLabel = measureText(font, "0", o.fontPx).height() / 2;
    const int cx = o.x + o.padding + 4 + o.thickness / 2;
    const int byClipped = o.y + o.padding + titleH + std::max(halfLabel, tri);
    const glm::vec4 low = fb.at(cx, byClipped + o.length + 3);
    const glm::dvec3 want = clipped.band()[0];
    CHECK(linearToSrgb(low.r) == Approx(want.r).margin(0.02));
    CHECK(linearToSrgb(low.b) == Approx(want.b).margin(0.02));
    const glm::vec4 high = fb.at(cx, byClipped - 4);
    CHECK(linearToSrgb(high.r) == Approx(clipped.band()[255].r).margin(0.02));
    const int byPlain = o.y + o.padding + titleH + halfLabel;
    CHECK(fa.at(cx, byPlain + o.length + 3) == bg);
    // Bin boundary marks left of the bar: the mark of boundary 1 (at S_1 / P)
    const int along = int(std::lround(plain.boundaryPosition(1) * o.length));
    CHECK(fa.at(o.x + o.padding + 1, byPlain + o.length - along) != bg);
    writeImage(outPath("lakecast_test_colour_bar_clipped.png"), fb);

    ColourBarOptions hz = o;
    hz.vertical = false;
    hz.length = 400;
    Framebuffer fh(520, 120, bg);
    const PixelRect rh = drawColourBar(fh, clipped, font, hz);
    CHECK(rh.w >= 400 + 2 * tri);
    CHECK(rh.x + rh.w <= fh.width);
    const auto ticks = colourBarTicks(clipped, font, hz);
    CHECK(ticks.size() >= 5);
    writeImage(outPath("lakecast_test_colour_bar_horizontal.png"), fh);
}

TEST_CASE("CF / UDUNITS units are printed the usual way", "[colour-bar][units]") {
    CHECK(prettyUnits("degC") == "\u00B0C");
    CHECK(prettyUnits("Celsius") == "\u00B0C");
    CHECK(prettyUnits("degree_Celsius") == "\u00B0C");
    CHECK(prettyUnits("degrees_C") == "\u00B0C");
    CHECK(prettyUnits("1e-3") == "\u2030");
    CHECK(prettyUnits("0.001") == "\u2030");
    CHECK(prettyUnits("ug/L") == "\u00B5g/L");
    CHECK(prettyUnits("ug L-1") == "\u00B5g/L");
    CHECK(prettyUnits("ug l-1") == "\u00B5g/L");
    CHECK(prettyUnits("mg m-3") == "\u00B5g/L");
    CHECK(prettyUnits("mg/m3") == "\u00B5g/L");
    CHECK(prettyUnits("mg m^-3") == "\u00B5g/L");
    CHECK(prettyUnits("m s-1") == "m/s");
    CHECK(prettyUnits("W m-2") == "W/m\u00B2");
    CHECK(prettyUnits("mmol m-3") == "mmol/m\u00B3");
    CHECK(prettyUnits("kg m-2 s-1") == "kg\u00B7m\u207B\u00B2\u00B7s\u207B\u00B9");
    CHECK(prettyUnits("m") == "m");
    CHECK(prettyUnits("m2") == "m\u00B2");
    CHECK(prettyUnits("1") == "");
    CHECK(prettyUnits("") == "");
    CHECK(prettyUnits("  K ") == "K");
    CHECK(prettyUnits("\u00B5g/L") == "\u00B5g/L");
    CHECK(prettyUnits("PSU") == "PSU");
    CHECK(prettyUnits("days since 2000-01-01") == "days since 2000-01-01");  // left alone
    CHECK(prettyUnits("1e-6 m") == "1e-6 m");
}
