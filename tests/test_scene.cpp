#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "geometry/error.h"
#include "src/scene.h"

using namespace lakecast;

namespace {
std::string writeTemp(const std::string &name, const std::string &text) {
    const auto dir = std::filesystem::temp_directory_path() / "lakecast_test_scene";
    std::filesystem::create_directories(dir);
    const auto p = dir / name;
    std::ofstream(p) << text;
    return p.string();
}
}  // namespace

TEST_CASE("scene file sets values and keeps defaults for absent keys", "[io]") {
    const std::string p = writeTemp("a.toml", R"(
[tf]
kind = "linear"
bins = 12
alpha_max = 1
[camera]
position = [1, 2.5, 3]
target = [0, 0, 0]
[render]
width = 320
shading = true
)");
    const SceneConfig s = loadSceneFile(p);
    CHECK(s.tf == "linear");
    CHECK(s.bins == 12);
    CHECK(s.alphaMax == 1.0);
    REQUIRE(s.position);
    CHECK((*s.position)[1] == 2.5);
    CHECK(s.width == 320);
    CHECK(s.height == SceneConfig{}.height);
    CHECK(s.shading);
}

TEST_CASE("scene TOML round trip", "[io]") {
    SceneConfig a;
    a.tf = "segment";
    a.title = "Chl-a \"July\"";
    a.position = std::vector<double>{1, 2, 3};
    a.target = std::vector<double>{4, 5, 6};
    a.depthK = 0.25;
    a.background = "#102030";
    const SceneConfig b = loadSceneFile(writeTemp("rt.toml", sceneToToml(a)));
    CHECK(sceneToToml(b) == sceneToToml(a));
    CHECK(b.title == a.title);
}

TEST_CASE("bad scene files name the key and what was expected", "[io]") {
    auto message = [](const std::string &text) {
        try {
            loadSceneFile(writeTemp("bad.toml", text));
        } catch (const Error &e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    CHECK_THAT(message("[tf]\nkind = \"fancy\"\n"),
               Catch::Contains("tf.kind") && Catch::Contains("fancy"));
    CHECK_THAT(message("[tf]\nbinz = 3\n"),
               Catch::Contains("unknown key 'tf.binz'") && Catch::Contains("bins"));
    CHECK_THAT(message("[colour]\nx = 1\n"), Catch::Contains("unknown section [colour]"));
    CHECK_THAT(message("[render]\nwidth = \"wide\"\n"),
               Catch::Contains("render.width") && Catch::Contains("integer"));
    CHECK_THAT(message("[render\nwidth = 3\n"), Catch::Contains("not a valid TOML"));
    CHECK_THAT(message("[camera]\nposition = [1, 2]\n"), Catch::Contains("3 numbers"));
    CHECK_THAT(message("[surfaces]\nbackground = \"#12\"\n"),
               Catch::Contains("surfaces.background"));
    CHECK_THROWS_AS(loadSceneFile("/nonexistent/scene.toml"), Error);
}

TEST_CASE("section specs parse and bad ones are rejected", "[io]") {
    const auto a = parseClip("y>0.5");
    REQUIRE(a);
    CHECK(a->axis == 1);
    CHECK_FALSE(a->keepBelow);
    CHECK(a->fraction == 0.5);
    const auto b = parseClip("x<0.25");
    REQUIRE(b);
    CHECK(b->axis == 0);
    CHECK(b->keepBelow);
    for (const char *bad : {"z<0.5", "y=0.5", "y>1.5", "y>", "y>0.5m", ""}) {
        INFO(bad);
        CHECK_FALSE(parseClip(bad));
    }
    SceneConfig s;
    s.clip = "y>2";
    CHECK_THROWS_WITH(validateScene(s), Catch::Contains("render.clip"));
}
