// test_reproducible.cpp -- an image says how it was made: `render --dump-scene` prints the
// resolved scene, images embed it (with the data file's SHA-256), and `render --from-image`
// renders it again to the same pixels -- or refuses, naming why.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "render/image_io.h"
#include "tests/io/nc_fixture.h"
#include "tests/support/cli.h"

using namespace lakecast;
using lakecast::test::runLakecast;
using lakecast::test::TempDir;
namespace fs = std::filesystem;

namespace {

const std::string kDemo = std::string(LAKECAST_SOURCE_DIR) + "/data/demo/chaohu_chla.nc";

std::string metadataValue(const std::string &image, const std::string &key) {
    for (const auto &kv : readImageMetadata(image))
        if (kv.first == key) return kv.second;
    return "";
}

}  // namespace

TEST_CASE("render --dump-scene prints the resolved scene", "[pipeline][cli][reproducible]") {
    const auto d = runLakecast("render " + kDemo + " --time 2020-07-04 --dump-scene");
    INFO(d.out);
    REQUIRE(d.status == 0);
    // Absolute data path, the variable, the time as an index, the automatic choices as numbers
    CHECK(d.out.find("file = \"" + fs::absolute(kDemo).lexically_normal().string() + "\"") !=
          std::string::npos);
    CHECK(d.out.find("variable = \"chla\"") != std::string::npos);
    CHECK(d.out.find("\ntime = 3\n") != std::string::npos);
    CHECK(std::regex_search(d.out, std::regex("\nexaggeration = [0-9]+\\.[0-9]+\n")));
    CHECK(std::regex_search(d.out, std::regex("\nkd = 0\\.[0-9]+\n")));
    CHECK(std::regex_search(d.out, std::regex("sha256 [0-9a-f]{64}")));
    CHECK(std::regex_search(d.out, std::regex("# camera: perspective, position \\[")));
    CHECK(d.out.find("2020-07-04T00:00:00Z") != std::string::npos);
    // ...and never the output name (re-rendering it must not overwrite the original)
    CHECK(d.out.find("[output]") == std::string::npos);
}

TEST_CASE("render --from-image renders the embedded scene again, pixel for pixel",
          "[pipeline][cli][reproducible]") {
    TempDir dir("reproducible");
    const std::string a = dir.file("a.png"), b = dir.file("b.png");
    const std::string look = " --time 2020-07-04 --size 320x180 --view top --tf linear -q ";
    REQUIRE(runLakecast("render " + kDemo + look + "-o " + a).status == 0);
    const auto again = runLakecast("render --from-image " + a + " -q -o " + b);
    INFO(again.out);
    REQUIRE(again.status == 0);
    const Image8 ia = readImage8(a), ib = readImage8(b);
    REQUIRE(ia.width == 320);
    CHECK(ia.width == ib.width);
    CHECK(ia.height == ib.height);
    CHECK(ia.pixels == ib.pixels);
    CHECK(metadataValue(b, "lakecast:scene") == metadataValue(a, "lakecast:scene"));
    CHECK(metadataValue(a, "lakecast:data_sha256").size() == 64u);

    SECTION("EXR too, and flags override the embedded scene") {
        const std::string e1 = dir.file("a.exr"), e2 = dir.file("b.exr"), wide = dir.file("w.png");
        REQUIRE(runLakecast("render " + kDemo + look + "-o " + e1).status == 0);
        REQUIRE(runLakecast("render --from-image " + e1 + " -q -o " + e2).status == 0);
        const Framebuffer f1 = readImage(e1), f2 = readImage(e2);
        CHECK(f1.rgba == f2.rgba);
        // TIFF: readable, and it carries the scene too (inside its ImageDescription)
        const std::string t1 = dir.file("a.tif"), t2 = dir.file("b.tif");
        REQUIRE(runLakecast("render " + kDemo + look + "-o " + t1).status == 0);
        REQUIRE(runLakecast("render --from-image " + t1 + " -q -o " + t2).status == 0);
        CHECK(readImage8(t1).pixels == readImage8(t2).pixels);
        CHECK(metadataValue(t1, "lakecast:scene") == metadataValue(a, "lakecast:scene"));
        CHECK(metadataValue(t1, "ImageDescription").find("@@") == std::string::npos);
        REQUIRE(runLakecast("render --from-image " + a + " --size 400x180 -q -o " + wide).status ==
                0);
        CHECK(readImage8(wide).width == 400);
    }
    SECTION("refused: the image itself as output, an image without a scene, changed data") {
        const auto self = runLakecast("render --from-image " + a + " -q -o " + a);
        CHECK(self.status == 2);
        CHECK(self.out.find("would overwrite the image it reads") != std::string::npos);

        const std::string plain = dir.file("plain.png");
        writeImage(plain, Framebuffer(4, 4));
        const auto none = runLakecast("render --from-image " + plain + " -q -o " + b);
        CHECK(none.status == 2);
        CHECK(none.out.find("found no lakecast:scene") != std::string::npos);

        // Made from a copy of the data that then changes (one byte of its values)
        const std::string copy = dir.file("copy.nc"), c = dir.file("c.png");
        fs::copy_file(kDemo, copy);
        REQUIRE(runLakecast("render " + copy + look + "-o " + c).status == 0);
        {
            std::fstream f(copy, std::ios::in | std::ios::out | std::ios::binary);
            f.seekp(-7, std::ios::end);
            f.put('\x42');
        }
        const auto changed = runLakecast("render --from-image " + c + " -q -o " + b);
        INFO(changed.out);
        CHECK(changed.status == 2);
        CHECK(changed.out.find("is not the file the image was made from (SHA-256 expected " +
                               metadataValue(c, "lakecast:data_sha256")) != std::string::npos);
    }
}

TEST_CASE("the dataset names its shoreline: the demo file renders the same however it is given",
          "[pipeline][cli][reproducible]") {
    TempDir dir("named_shoreline");
    const std::string bare = dir.file("bare.png"), named = dir.file("named.png");
    REQUIRE(runLakecast("render --size 320x180 -q -o " + bare).status == 0);
    const auto r = runLakecast("render " + kDemo + " --size 320x180 -o " + named);
    INFO(r.out);
    REQUIRE(r.status == 0);
    CHECK(r.out.find("named by the file's lakecast_shoreline attribute") != std::string::npos);
    CHECK(readImage8(bare).pixels == readImage8(named).pixels);

    // A copy without its shoreline beside it: warned about, the grid's water mask is used
    const std::string lone = dir.file("lone.nc");
    fs::copy_file(kDemo, lone);
    const auto w = runLakecast("render " + lone + " --size 320x180 -o " + dir.file("lone.png"));
    INFO(w.out);
    CHECK(w.status == 0);
    CHECK(w.out.find("its lakecast_shoreline attribute names") != std::string::npos);
    CHECK(w.out.find("the grid's water mask outlines the lake") != std::string::npos);
}

TEST_CASE("issue 12's check, literally: render --time 2020-07-04, then --from-image, same image",
          "[pipeline][cli][reproducible]") {
    // The two commands exactly as the issue gives them (default size, view, TF), in a
    // folder of their own so the relative names work.
    TempDir dir("issue12_literal");
    const std::string cd = "cd '" + dir.path.string() + "' && ";
    const std::string bin = std::string("'") + LAKECAST_BINARY_PATH + "'";
    const std::string demo = "'" + fs::absolute(kDemo).string() + "'";
    REQUIRE(std::system(
                (cd + bin + " render " + demo + " --time 2020-07-04 -o a.png -q").c_str()) == 0);
    REQUIRE(std::system((cd + bin + " render --from-image a.png -o b.png -q").c_str()) == 0);
    const Image8 a = readImage8(dir.file("a.png")), b = readImage8(dir.file("b.png"));
    CHECK(a.width == b.width);
    CHECK(a.height == b.height);
    CHECK(a.pixels == b.pixels);
    CHECK(metadataValue(dir.file("b.png"), "lakecast:time") == "2020-07-04T00:00:00Z");
}

TEST_CASE("lakecast shell takes the shoreline the dataset names, as render does",
          "[pipeline][cli][reproducible]") {
    // Bare (the demo) and with the demo file given: the same shell from the same GeoJSON,
    // not the grid-mask outline (issue 12: 78,196 against 93,052 triangles)
    TempDir dir("shell_named_shoreline");
    const auto bare = runLakecast("shell -o " + dir.file("a.ply"));
    const auto given = runLakecast("shell " + kDemo + " -o " + dir.file("b.ply"));
    INFO(bare.out << "\n---\n" << given.out);
    REQUIRE(bare.status == 0);
    REQUIRE(given.status == 0);
    CHECK(given.out.find("chaohu_shoreline.geojson") != std::string::npos);
    CHECK(given.out.find("water mask of the grid") == std::string::npos);
    const auto triangles = [](const std::string &s) {
        const auto p = s.find("triangles:");
        return p == std::string::npos ? std::string() : s.substr(p, s.find('\n', p) - p);
    };
    CHECK(!triangles(bare.out).empty());
    CHECK(triangles(bare.out) == triangles(given.out));
}
