// test_text.cpp -- FreeType text, charts and the colour-bar overlay.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "geometry/error.h"
#include "render/chart.h"
#include "render/colour_bar.h"
#include "render/image_io.h"
#include "render/text.h"
#include "src/app_paths.h"
#include "tests/support/render_fixtures.h"

using namespace lakecast;

namespace {

Histogram skewed() {
    return test::histogramOf(10.0, 55.0,
                             {167591, 78146, 29261, 14582, 7538, 4016, 2270, 627, 487, 82});
}

/// Bounding box of pixels that differ from `bg`.
struct Ink {
    int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
    bool any() const { return x1 >= 0; }
};
Ink inkOf(const Framebuffer &fb, const glm::vec4 &bg) {
    Ink k;
    for (int y = 0; y < fb.height; ++y)
        for (int x = 0; x < fb.width; ++x) {
            const glm::vec4 d = fb.at(x, y) - bg;
            if (std::abs(d.r) + std::abs(d.g) + std::abs(d.b) + std::abs(d.a) > 1e-4f) {
                k.x0 = std::min(k.x0, x);
                k.y0 = std::min(k.y0, y);
                k.x1 = std::max(k.x1, x);
                k.y1 = std::max(k.y1, y);
            }
        }
    return k;
}

/// Where to write the images for a look: $LAKECAST_TEST_OUT or the temp folder.
std::string outPath(const std::string &name) {
    const char *env = std::getenv("LAKECAST_TEST_OUT");
    const std::filesystem::path dir = env && *env ? env : std::filesystem::temp_directory_path();
    return (dir / name).string();
}

}  // namespace

TEST_CASE("FreeType text: measuring and drawing", "[tf][render]") {
    const Font font(fontPath());
    const TextExtent a = measureText(font, "iiii", 20.f), b = measureText(font, "WWWW", 20.f);
    CHECK(a.width > 0);
    CHECK(b.width > a.width);
    CHECK(measureText(font, "WWWWWWWW", 20.f).width == Approx(2 * b.width).margin(2));
    CHECK(measureText(font, "Ab", 40.f).height() ==
          Approx(2 * measureText(font, "Ab", 20.f).height()).margin(2));
    CHECK(measureText(font, "", 20.f).width == 0);
    // Multi-byte UTF-8 (µ, °) is one glyph each, not two replacement boxes
    CHECK(measureText(font, "\xC2\xB5g/L", 20.f).width <
          measureText(font, "\xC2\xB5\xC2\xB5g/L", 20.f).width);

    Framebuffer fb(200, 60, glm::vec4(0.f, 0.f, 0.f, 1.f));
    drawText(fb, font, 100, 30, "Chl-a 12.5", 20.f, glm::vec4(1.f), {0.5f, 0.5f});
    const Ink ink = inkOf(fb, glm::vec4(0.f, 0.f, 0.f, 1.f));
    REQUIRE(ink.any());
    const TextExtent e = measureText(font, "Chl-a 12.5", 20.f);
    // The ink sits inside the measured box centred at (100, 30), with a pixel of slack
    CHECK(ink.x0 >= 100 - e.width / 2 - 2);
    CHECK(ink.x1 <= 100 + e.width / 2 + 2);
    CHECK(ink.y0 >= 30 - e.height() / 2 - 1);
    CHECK(ink.y1 <= 30 + e.height() / 2 + 1);
    CHECK(ink.x1 - ink.x0 > e.width * 3 / 4);
    // Text is white: the brightest pixel is (nearly) pure white, alpha stays 1
    float brightest = 0.f;
    for (const auto &p : fb.rgba) {
        brightest = std::max(brightest, p.g);
        CHECK(p.a == Approx(1.f));
    }
    CHECK(brightest > 0.95f);
    // Clipping: drawing off the edge must not crash or wrap
    drawText(fb, font, -50, -10, "clipped text", 30.f, glm::vec4(1.f));
    drawTextVertical(fb, font, 195, 0, "vertical text", 14.f, glm::vec4(1.f));
    CHECK_THROWS_AS(Font("/nonexistent/font.ttf"), Error);
}

TEST_CASE("histogram chart and band image", "[tf][render]") {
    const Font font(fontPath());
    const Palette pal = paperPalette();
    HistogramChartOptions o;
    o.title = "Frequency distribution of chlorophyll-a (\xC2\xB5g/L)";
    o.subtitle = "304,600 valid voxels, all 8 time steps";
    o.xLabel = "chla (\xC2\xB5g/L)";
    o.barPalette = &pal;
    const Framebuffer chart = drawHistogramChart(skewed(), font, o);
    CHECK(chart.width == 1000);
    // The tallest bar (bin 0) is filled with the segment colour of bin 0 near the axis
    const glm::vec3 c0 = glm::vec3(pal.ramp(0.05));
    const glm::vec4 px = chart.at(95 + 40, 620 - 92 - 5);
    CHECK(linearToSrgb(px.r) == Approx(c0.r).margin(0.01));
    CHECK(linearToSrgb(px.b) == Approx(c0.b).margin(0.01));
    writeImage(outPath("lakecast_test_hist_chart.png"), chart);

    const TransferFunction tf(TfKind::Frequency, skewed(), pal, 256);
    BandImageOptions bo;
    bo.xLabel = "chla (\xC2\xB5g/L)";
    const Framebuffer band = drawTfBandImage(tf, font, bo);
    CHECK(band.width == 256 * 3 + 100);
    // Column q of the band shows band[q] (away from the boundary marks)
    const int y = 36 + 24 + 40;
    for (int q : {5, 60, 200}) {
        const glm::vec4 b = band.at(50 + 3 * q + 1, y);
        CHECK(linearToSrgb(b.g) == Approx(tf.band()[q].g).margin(0.01));
    }
    writeImage(outPath("lakecast_test_band.png"), band);
}

TEST_CASE("colour bar overlay puts frequency ticks at S_i / P", "[tf][render]") {
    const Font font(fontPath());
    const TransferFunction tf(TfKind::Frequency, skewed(), paperPalette(), 256);
    Framebuffer fb(480, 420, glm::vec4(0.15f, 0.2f, 0.3f, 1.f));
    ColourBarOptions o;
    o.x = 20;
    o.y = 20;
    o.length = 300;
    o.title = "chla (\xC2\xB5g/L)";
    const PixelRect r = drawColourBar(fb, tf, font, o);
    const PixelRect r2 = colourBarExtent(tf, font, o);
    CHECK(r.w == r2.w);
    CHECK(r.h == r2.h);
    CHECK(r.w > o.thickness);
    // Nothing drawn outside the reported extent
    const glm::vec4 bg(0.15f, 0.2f, 0.3f, 1.f);
    for (int yy = 0; yy < fb.height; ++yy)
        for (int xx = 0; xx < fb.width; ++xx)
            if (xx < r.x || xx >= r.x + r.w || yy < r.y || yy >= r.y + r.h)
                REQUIRE(fb.at(xx, yy) == bg);
    // Inside the bar, position s from the bottom shows band[floor(s P)]
    const int titleH = measureText(font, o.title, o.fontPx * 1.1f).height() + 6;
    const int halfLabel = measureText(font, "0", o.fontPx).height() / 2;
    const int bx = o.x + o.padding, by = o.y + o.padding + titleH + halfLabel;
    for (int k : {3, 100, 250, 296}) {
        const double s = (k + 0.5) / o.length;
        const glm::vec4 got = fb.at(bx + o.thickness / 2, by + o.length - 1 - k);
        const glm::dvec3 want = tf.band()[std::min(int(s * 256), 255)];
        CAPTURE(k);
        CHECK(linearToSrgb(got.r) == Approx(want.r).margin(0.01));
        CHECK(linearToSrgb(got.g) == Approx(want.g).margin(0.01));
    }
    // Bin 1's lower boundary sits at S_1 / P of the bar, not at 1/N
    CHECK(tf.boundaryPosition(1) == Approx(tf.starts()[1] / 256.0));
    CHECK(tf.boundaryPosition(1) > 0.5);
    writeImage(outPath("lakecast_test_colour_bar.png"), fb);

    ColourBarOptions h = o;
    h.vertical = false;
    h.y = 380;
    h.length = 200;
    h.title.clear();
    Framebuffer fb2(480, 120, glm::vec4(0.f, 0.f, 0.f, 1.f));
    h.y = 10;
    const PixelRect rh = drawColourBar(fb2, tf, font, h);
    CHECK(rh.w >= 200);
    writeImage(outPath("lakecast_test_colour_bar_h.png"), fb2);
}

TEST_CASE("text in any script: CJK glyphs come from a fallback font, or a warning names them",
          "[render][text]") {
    const Font font(fontPath());  // DejaVu Sans: no CJK glyphs of its own
    const std::string title =
        "\xE5\xB7\xA2\xE6\xB9\x96 \xE5\x8F\xB6\xE7\xBB\xBF\xE7\xB4\xA0"
        "a";  // 巢湖 叶绿素a
    const glm::vec4 bg(0.f, 0.f, 0.f, 1.f);
    auto inkCount = [&](const std::string &text, Framebuffer &fb) {
        drawText(fb, font, 10, 10, text, 32.f, glm::vec4(1.f));
        int n = 0;
        for (int y = 0; y < fb.height; ++y)
            for (int x = 0; x < fb.width; ++x) n += fb.at(x, y).r > 0.2f ? 1 : 0;
        return n;
    };
    const auto missing = missingGlyphs(font, title);
    if (missing.empty()) {
        // A font with these characters is installed (Debian: fonts-noto-cjk): each character
        // is drawn from it, with ink that is not the empty box of a character no font has
        REQUIRE(!fallbackFontPaths(font).empty());
        for (const char *ch : {"\xE5\xB7\xA2", "\xE6\xB9\x96", "\xE7\xBB\xBF"}) {
            Framebuffer glyph(80, 70, bg), box(80, 70, bg);
            const int inkGlyph = inkCount(ch, glyph);
            const int inkBox = inkCount("\xF4\x8F\xBF\xBD", box);  // U+10FFFD: nobody has it
            CAPTURE(ch, inkGlyph, inkBox);
            CHECK(inkGlyph > 40);
            int differ = 0;
            for (int y = 0; y < 70; ++y)
                for (int x = 0; x < 80; ++x)
                    differ += std::abs(glyph.at(x, y).r - box.at(x, y).r) > 0.3f ? 1 : 0;
            CHECK(differ > 40);
        }
        // The whole title: wider than the Latin 'a' alone by six CJK advances
        const TextExtent e = measureText(font, title, 32.f);
        CHECK(e.width > 5 * 32);
        Framebuffer fb(420, 80, bg);
        CHECK(inkCount(title, fb) > 300);
        writeImage(outPath("lakecast_test_cjk_title.png"), fb);
    } else {
        // No such font: the characters are reported (the warning names them), never silent
        CHECK(missing.size() == 5);
    }
    // A character no font has is always reported
    CHECK(missingGlyphs(font, "x\xF4\x8F\xBF\xBD") == std::vector<char32_t>{0x10FFFD});
}

TEST_CASE("a title no font can draw warns through the binary", "[render][text][cli]") {
    const std::string out =
        (std::filesystem::temp_directory_path() / "lakecast_test_missing_glyph.png").string();
    const std::string cmd = std::string("\"") + LAKECAST_BINARY_PATH +
                            "\" render --size 320x180 --title 'lake \xF4\x8F\xBF\xBD' -o " + out +
                            " 2>&1";
    FILE *p = popen(cmd.c_str(), "r");
    REQUIRE(p != nullptr);
    std::string text;
    char buf[4096];
    while (std::fgets(buf, sizeof buf, p)) text += buf;
    const int st = pclose(p);
    INFO(text);
    CHECK(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 0);
    CHECK(text.find("warning: no installed font has a glyph for") != std::string::npos);
    CHECK(text.find("U+10FFFD") != std::string::npos);
    std::filesystem::remove(out);
}
