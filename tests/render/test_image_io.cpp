#include <catch2/catch.hpp>
#include <filesystem>

#include "geometry/error.h"
#include "render/image_io.h"

using namespace lakecast;

TEST_CASE("sRGB transfer round trip", "[render]") {
    for (int i = 0; i <= 255; ++i) {
        const float c = float(i) / 255.f;
        CHECK(linearToSrgb(srgbToLinear(c)) == Approx(c).margin(1e-5));
    }
    CHECK(srgbToLinear(0.5f) == Approx(0.214041f).epsilon(1e-4));
}

TEST_CASE("image round trip through PNG and EXR", "[render]") {
    const auto dir = std::filesystem::temp_directory_path() / "lakecast_test_image_io";
    std::filesystem::create_directories(dir);
    Framebuffer fb(8, 4);
    for (int y = 0; y < fb.height; ++y)
        for (int x = 0; x < fb.width; ++x) {
            const float a = (x + 1) / 8.f;
            fb.at(x, y) = glm::vec4(0.2f * a, 0.5f * a, (y / 4.f) * a, a);
        }
    SECTION("EXR keeps linear premultiplied values") {
        const std::string p = (dir / "rt.exr").string();
        writeImage(p, fb, {{"lakecast:scene", "test"}});
        const Framebuffer back = readImage(p);
        REQUIRE(back.width == 8);
        for (std::size_t i = 0; i < fb.rgba.size(); ++i)
            for (int c = 0; c < 4; ++c)
                CHECK(back.rgba[i][c] == Approx(fb.rgba[i][c]).margin(2e-3));
    }
    SECTION("PNG keeps colour to 8-bit sRGB precision") {
        const std::string p = (dir / "rt.png").string();
        writeImage(p, fb);
        const Framebuffer back = readImage(p);
        for (std::size_t i = 0; i < fb.rgba.size(); ++i)
            for (int c = 0; c < 4; ++c)
                CHECK(back.rgba[i][c] == Approx(fb.rgba[i][c]).margin(1.5e-2));
    }
    SECTION("unsupported extension and missing folder are input errors, no file left") {
        CHECK_THROWS_AS(writeImage((dir / "x.bmpx").string(), fb), Error);
        CHECK_THROWS_AS(writeImage((dir / "nope" / "x.png").string(), fb), Error);
        CHECK_FALSE(std::filesystem::exists(dir / "nope"));
    }
}
