// test_map2d.cpp -- 2-D fields (bathymetry h(y, x), surface elevation zeta(time, y, x))
// render as north-up maps with the TF's colours and colour bar, through the real binary.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>

#include "render/image_io.h"
#include "src/io/dataset.h"
#include "tests/io/nc_fixture.h"
#include "tests/support/cli.h"

namespace {

using lakecast::test::runLakecast;
using lakecast::test::TempDir;

const std::string kDemo = LAKECAST_SOURCE_DIR "/data/demo/chaohu_chla.nc";

std::string meta(const std::string &image, const std::string &key) {
    for (const auto &kv : lakecast::readImageMetadata(image))
        if (kv.first == key) return kv.second;
    return "";
}

}  // namespace

TEST_CASE("render --var h: a 2-D field is drawn as a map over its own range", "[map2d][cli]") {
    REQUIRE(std::filesystem::exists(kDemo));
    TempDir dir("map2d");
    const std::string out = dir.file("h.png");
    const auto r = runLakecast("render " + kDemo + " --var h --palette deep -o " + out);
    INFO(r.out);
    REQUIRE(r.status == 0);
    CHECK(r.out.find("h is a 2-D field (no layer dimension): drawn as a map") != std::string::npos);
    REQUIRE(std::filesystem::exists(out));
    CHECK(meta(out, "lakecast:variable") == "h");
    CHECK(meta(out, "lakecast:slice") == "layer 0");

    // The TF's range is the field's range over the water columns (--range minmax)
    const lakecast::Dataset data = lakecast::Dataset::open(kDemo, {"h", {}, {}, 0.0});
    REQUIRE(data.grid().nk == 1);
    double lo = 1e300, hi = -1e300;
    for (float v : data.readStep(0))
        if (std::isfinite(v)) lo = std::min(lo, double(v)), hi = std::max(hi, double(v));
    const std::string range = meta(out, "lakecast:range");
    const auto colon = range.find(':');
    REQUIRE(colon != std::string::npos);
    CHECK(std::stod(range.substr(0, colon)) == Approx(lo).epsilon(1e-5));
    CHECK(std::stod(range.substr(colon + 1)) == Approx(hi).epsilon(1e-5));

    // A map, not a blank image: many colours of the palette in the plot
    const lakecast::Image8 img = lakecast::readImage8(out);
    std::set<int> colours;
    for (std::size_t p = 0; p + 2 < img.pixels.size(); p += img.channels)
        colours.insert(img.pixels[p] << 16 | img.pixels[p + 1] << 8 | img.pixels[p + 2]);
    CHECK(colours.size() > 200);
}

TEST_CASE("render --var zeta: a 2-D field with time picks its step", "[map2d][cli]") {
    TempDir dir("map2d_t");
    const std::string out = dir.file("zeta.png");
    const auto r = runLakecast("render " + kDemo + " --var zeta --time last -o " + out);
    INFO(r.out);
    REQUIRE(r.status == 0);
    CHECK(r.out.find("drawn as a map") != std::string::npos);
    CHECK(meta(out, "lakecast:time") == "2020-07-08T00:00:00Z");
    // a pixel trace needs a volume
    const auto t = runLakecast("render " + kDemo + " --var h --trace-pixel 10,10");
    CHECK(t.status == 2);
    CHECK(t.out.find("not available for a 2-D field") != std::string::npos);
}

TEST_CASE("info --var h names the missing layer dimension", "[map2d][cli]") {
    const auto r = runLakecast("info " + kDemo + " --var h --no-ranges");
    INFO(r.out);
    REQUIRE(r.status == 0);
    CHECK(r.out.find("layer = ,") == std::string::npos);
    CHECK(r.out.find("layer = (none: a 2-D field, drawn as a map)") != std::string::npos);
}

TEST_CASE("render --var h --drape: the field coloured on the bed in 3-D", "[map2d][drape][cli]") {
    TempDir dir("drape");
    const std::string out = dir.file("h_drape.png"), map = dir.file("h_map.png");
    const auto r =
        runLakecast("render " + kDemo + " --var h --drape --size 480x270 --palette deep -o " + out);
    INFO(r.out);
    REQUIRE(r.status == 0);
    CHECK(r.out.find("drawn as a map") == std::string::npos);  // the 3-D view, not the map
    CHECK(meta(out, "lakecast:variable") == "h");
    CHECK(meta(out, "lakecast:scene").find("drape = true") != std::string::npos);
    // Not the plain sand bed: the palette's colours (deep: blue-green) on the bed, and more
    // than a few of them
    const lakecast::Image8 img = lakecast::readImage8(out);
    std::set<int> colours;
    int bluish = 0;
    for (std::size_t p = 0; p + 2 < img.pixels.size(); p += img.channels) {
        const int R = img.pixels[p], G = img.pixels[p + 1], B = img.pixels[p + 2];
        colours.insert(R << 16 | G << 8 | B);
        if (B > R + 20 && G > R) ++bluish;
    }
    CHECK(colours.size() > 500);
    CHECK(bluish > 480 * 270 / 20);
    // Rendered again from the image: the same pixels
    const std::string again = dir.file("again.png");
    const auto b = runLakecast("render --from-image " + out + " -q -o " + again);
    INFO(b.out);
    REQUIRE(b.status == 0);
    CHECK(lakecast::readImage8(again).pixels == img.pixels);
    // A 3-D variable cannot be draped
    const auto bad = runLakecast("render " + kDemo + " --drape -o " + dir.file("bad.png"));
    CHECK(bad.status == 2);
    CHECK(bad.out.find("--drape: expected a 2-D variable") != std::string::npos);
    CHECK(!std::filesystem::exists(dir.file("bad.png")));
}
