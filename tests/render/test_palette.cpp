#include <algorithm>
#include <catch2/catch.hpp>
#include <string>

#include "geometry/error.h"
#include "render/palette.h"

using namespace lakecast;

namespace {
std::string errorOf(const std::string &text) {
    try {
        parsePalette(text, "my.pal");
    } catch (const Error &e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST_CASE("the paper's palette and the Ramp", "[tf]") {
    const Palette p = paperPalette();
    REQUIRE(p.stops.size() == 11);
    CHECK(p.stops[0].r == Approx(0x8B / 255.f));
    CHECK(p.stops[0].b == 1.f);
    CHECK(p.stops[3].g == Approx(0x88 / 255.f));
    CHECK(p.stops[10].r == Approx(0x88 / 255.f));
    // Ramp hits the stops at u = k/N and interpolates linearly on sRGB values between
    for (int k = 0; k <= 10; ++k) {
        const glm::vec3 c = p.ramp(k / 10.0);
        for (int ch = 0; ch < 3; ++ch) CHECK(c[ch] == Approx(p.stops[k][ch]).margin(1e-6));
    }
    const glm::vec3 mid = p.ramp(0.05);  // half way between #8B00FF and #0000FF
    CHECK(mid.r == Approx(0x8B / 255.f / 2.f).margin(1e-6));
    CHECK(mid.b == Approx(1.f));
    const glm::vec3 q = p.ramp(0.625);  // k = 6, f = 0.25: #FF7F00 -> #FF5500
    CHECK(q.g == Approx((0.75 * 0x7F + 0.25 * 0x55) / 255.0).margin(1e-6));
    CHECK(p.ramp(-1.0) == p.stops.front());
    CHECK(p.ramp(2.0) == p.stops.back());
}

TEST_CASE("embedded tables", "[tf]") {
    const auto names = builtinPaletteNames();
    for (const char *n : {"paper", "algae", "deep", "thermal", "haline", "turbid", "oxy", "viridis",
                          "cividis", "magma"})
        CHECK(std::find(names.begin(), names.end(), n) != names.end());
    const Palette v = builtinPalette("viridis");
    REQUIRE(v.stops.size() == 256);
    // Published endpoints of viridis: #440154 and #fde725
    CHECK(v.stops.front().r * 255.f == Approx(0x44).margin(0.6));
    CHECK(v.stops.front().b * 255.f == Approx(0x54).margin(0.6));
    CHECK(v.stops.back().r * 255.f == Approx(0xfd).margin(0.6));
    CHECK(v.stops.back().g * 255.f == Approx(0xe7).margin(0.6));
    // With 256 stops the Ramp is the table itself
    CHECK(v.ramp(1.0 / 255.0).g == Approx(v.stops[1].g).margin(1e-6));
    try {
        builtinPalette("viridis2");
        FAIL("expected an error");
    } catch (const Error &e) {
        const std::string m = e.what();
        CHECK(m.find("viridis2") != std::string::npos);
        CHECK(m.find("algae") != std::string::npos);
    }
}

TEST_CASE("palette files", "[tf]") {
    SECTION("floats, hex and comments") {
        const Palette p =
            parsePalette("# my palette\n0 0 0\n\n#FF8000  # orange\n1, 1, 0.5\n#\n", "a.pal");
        REQUIRE(p.stops.size() == 3);
        CHECK(p.stops[1].r == 1.f);
        CHECK(p.stops[1].g == Approx(128 / 255.f));
        CHECK(p.stops[2].b == 0.5f);
    }
    SECTION("malformed lines name the file and the line") {
        CHECK(errorOf("0 0 0\n1 1\n").find("my.pal:2") != std::string::npos);
        CHECK(errorOf("0 0 0\n1 1 1\n0.5 x 1\n").find("my.pal:3") != std::string::npos);
        CHECK(errorOf("0 0 0\n255 0 0\n").find("my.pal:2") != std::string::npos);
        CHECK(errorOf("0 0 0\n255 0 0\n").find("outside [0, 1]") != std::string::npos);
        CHECK(errorOf("#abc\n0 0 0\n1 1 1\n").find("my.pal:1") != std::string::npos);
        CHECK(errorOf("0 0 0\n#comment without space\n1 1 1\n").find("my.pal:2") !=
              std::string::npos);
        CHECK(errorOf("0 0 0\n#FF0000 0.5\n").find("my.pal:2") != std::string::npos);
        CHECK(errorOf("0 0 0 #FF0000\n").find("my.pal:1") != std::string::npos);
        CHECK(errorOf("0 0 nan\n1 1 1\n").find("my.pal:1") != std::string::npos);
        CHECK(errorOf("0 0 0\n").find("at least 2") != std::string::npos);
        CHECK(errorOf("").find("at least 2") != std::string::npos);
    }
    SECTION("a missing file") {
        CHECK_THROWS_AS(loadPaletteFile("/nonexistent/x.pal"), Error);
        CHECK_THROWS_AS(resolvePalette("/nonexistent/x.pal"), Error);
    }
}
