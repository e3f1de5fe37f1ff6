#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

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

namespace {

// Reads the tEXt chunks of a PNG held in memory, in file order.
std::vector<std::pair<std::string, std::string>> pngTextChunks(
    const std::vector<unsigned char> &png) {
    std::vector<std::pair<std::string, std::string>> out;
    std::size_t i = 8;
    while (i + 12 <= png.size()) {
        const std::size_t n = (std::size_t(png[i]) << 24) | (std::size_t(png[i + 1]) << 16) |
                              (std::size_t(png[i + 2]) << 8) | std::size_t(png[i + 3]);
        const std::string type(png.begin() + long(i) + 4, png.begin() + long(i) + 8);
        if (type == "tEXt") {
            const std::string body(png.begin() + long(i) + 8, png.begin() + long(i + 8 + n));
            const auto zero = body.find('\0');
            out.emplace_back(body.substr(0, zero), body.substr(zero + 1));
        }
        i += 12 + n;
    }
    return out;
}

std::vector<std::string> pngChunkTypes(const std::vector<unsigned char> &png) {
    std::vector<std::string> out;
    std::size_t i = 8;
    while (i + 12 <= png.size()) {
        const std::size_t n = (std::size_t(png[i]) << 24) | (std::size_t(png[i + 1]) << 16) |
                              (std::size_t(png[i + 2]) << 8) | std::size_t(png[i + 3]);
        const std::string type(png.begin() + long(i) + 4, png.begin() + long(i) + 8);
        if (out.empty() || out.back() != type) out.push_back(type);
        i += 12 + n;
    }
    return out;
}

}  // namespace

TEST_CASE("PNG through libpng equals the OIIO module's PNG: samples, chunks and text", "[render]") {
    const auto dir = std::filesystem::temp_directory_path() / "lakecast_test_png_libpng";
    std::filesystem::create_directories(dir);
    // Every 8-bit level and the rounding edges: values at k/255 +- half a step, alpha 0..1,
    // out-of-range colour
    Framebuffer fb(64, 33);
    for (int y = 0; y < fb.height; ++y)
        for (int x = 0; x < fb.width; ++x) {
            const int k = (y * fb.width + x) % 256;
            const float a = y == 0 ? 0.f : float((x * 7 + y * 3) % 256) / 255.f;
            const float v = (float(k) + 0.5f * float((x % 3) - 1)) / 255.f;
            fb.at(x, y) = glm::vec4(v * a, (1.f - v) * a, (x == 5 ? 1.3f : v * v) * a, a);
        }
    const ImageMetadata md{{"Software", "lakecast test"},
                           {"lakecast:scene", "[data]\nfile = \"x\"\n"},
                           {"lakecast:stats", std::string(900, 's')}};
    const std::string p = (dir / "a.png").string();
    const std::vector<unsigned char> lib = encodeImage(p, fb, md);
    const std::vector<unsigned char> oiio = encodeImage(p, fb, md, true);
    // The same chunk sequence and text (the compressed pixel bytes may differ)
    CHECK(pngChunkTypes(lib) == pngChunkTypes(oiio));
    CHECK(pngTextChunks(lib) == pngTextChunks(oiio));
    CHECK(pngTextChunks(lib).size() == 4);  // the three keys + oiio:ColorSpace
    // Decoded: identical samples
    const std::string pa = (dir / "lib.png").string(), pb = (dir / "oiio.png").string();
    auto save = [](const std::string &path, const std::vector<unsigned char> &b) {
        std::FILE *f = std::fopen(path.c_str(), "wb");
        REQUIRE(f);
        REQUIRE(std::fwrite(b.data(), 1, b.size(), f) == b.size());
        std::fclose(f);
    };
    save(pa, lib);
    save(pb, oiio);
    const Image8 a = readImage8(pa), b = readImage8(pb);
    REQUIRE(a.width == 64);
    REQUIRE(a.height == 33);
    REQUIRE(a.channels == 4);
    CHECK(a.channels == b.channels);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) differ += a.pixels[i] != b.pixels[i];
    CHECK(differ == 0);
    std::filesystem::remove_all(dir);
}
