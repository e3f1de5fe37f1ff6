#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "geometry/error.h"
#include "src/io/dataset.h"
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

TEST_CASE("scene files must be UTF-8: bad bytes are refused before the TOML parser sees them",
          "[io]") {
    auto message = [](const std::string &text) {
        try {
            parseSceneFile(writeTemp("utf8.toml", text));
        } catch (const UsageError &e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    // Found by fuzz_scene: an invalid byte in a literal-string key made the TOML library
    // (toml11 3.7) read past the end of its buffer (ASan heap-buffer-overflow).
    const std::string fuzzed = "rendEr.'t1A\x87h ='t1Adh =[\x8c\x8c\x8c-nar";
    CHECK_THAT(message(fuzzed), Catch::Contains("line 1, column 12: byte 0x87 is not UTF-8"));
    CHECK_THAT(message("[overlays]\ntitle = \"x\xC0\xAF\"\n"),  // overlong '/'
               Catch::Contains("line 2, column 11: byte 0xC0 is not UTF-8"));
    CHECK_THAT(message("[overlays]\ntitle = \"\xED\xA0\x80\"\n"),  // a UTF-16 surrogate
               Catch::Contains("line 2, column 10: byte 0xED"));
    CHECK_THAT(message("[overlays]\ntitle = \"\xE5\xB7\xA2\"\n\xF0\x9F"),  // cut at the end
               Catch::Contains("line 3, column 1: byte 0xF0"));
    // Valid UTF-8 (CJK, an emoji) is read as before.
    const SceneConfig ok = parseSceneFile(
        writeTemp("utf8.toml", "[overlays]\ntitle = \"巢湖 叶绿素a \xF0\x9F\x8C\x8A\"\n"));
    CHECK(ok.title == "巢湖 叶绿素a \xF0\x9F\x8C\x8A");
    // The same check on embedded scene text (render --from-image).
    CHECK_THROWS_WITH(parseSceneText(fuzzed, "img.png (lakecast:scene)"),
                      Catch::Contains("img.png (lakecast:scene): line 1, column 12"));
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

namespace {
std::string errorOf(const std::function<void()> &f) {
    try {
        f();
    } catch (const Error &e) {
        return e.what();
    }
    return "no error";
}
const std::string kDemoData = LAKECAST_SOURCE_DIR "/data/demo/chaohu_chla.nc";
}  // namespace

TEST_CASE("the README's scene-key table is the generated one", "[io]") {
    std::ifstream f(LAKECAST_SOURCE_DIR "/README.md");
    REQUIRE(f);
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string readme = ss.str();
    const auto begin = readme.find("<!-- scene-keys:begin");
    const auto end = readme.find("<!-- scene-keys:end -->");
    REQUIRE(begin != std::string::npos);
    REQUIRE(end != std::string::npos);
    const auto first = readme.find('\n', begin) + 1;
    // To update: replace the lines between the markers with `lakecast scene-keys --markdown`.
    CHECK(readme.substr(first, end - first) == sceneKeysMarkdown());
}

TEST_CASE("every scene key has a flag, a type and a default that validates", "[io]") {
    const SceneConfig defaults;
    CHECK_NOTHROW(validateScene(defaults));
    std::set<std::string> flags;
    for (const auto &k : sceneKeys()) {
        INFO(k.name());
        CHECK_FALSE(k.flag.empty());
        CHECK(flags.insert(k.flag).second);  // one flag per key
        CHECK_FALSE(k.type.empty());
        CHECK_FALSE(k.help.empty());
        // The key is in the TOML of the default scene unless it is an unset optional
        const bool optional = k.defaultText == "from the view" || k.name() == "camera.up";
        CHECK((sceneToToml(defaults).find("\n" + k.key + " = ") != std::string::npos) != optional);
    }
    // The generated text names every key
    for (const auto &k : sceneKeys()) CHECK(sceneFileHelp().find(k.name()) != std::string::npos);
}

TEST_CASE("a bad value gets the same message from a flag and from a scene file", "[io]") {
    struct Case {
        const char *key, *flagText, *tomlText;
    };
    const Case cases[] = {
        {"render.width", "0", "0"},
        {"render.width", "99999999999999999999", "99999999999999999999"},
        {"render.spp", "5000", "5000"},
        {"render.step", "1e-9", "1e-9"},
        {"render.exaggeration", "1e12", "1e12"},
        {"render.exaggeration", "1e-12", "1e-12"},
        {"camera.view", "sideways", "\"sideways\""},
        {"camera.fov", "180", "180"},
        {"tf.palette", "nosuch", "\"nosuch\""},
        {"data.time", "yesterday", "\"yesterday\""},
        {"camera.position", "nan,0,1", "[nan, 0, 1]"},
        {"camera.position", "inf,0,1", "[inf, 0, 1]"},
        {"camera.position", "1e30,0,1", "[1e30, 0, 1]"},
    };
    for (const Case &c : cases) {
        INFO(c.key << " = " << c.flagText);
        const std::string name = c.key;
        const std::string section = name.substr(0, name.find('.'));
        const std::string key = name.substr(name.find('.') + 1);
        SceneConfig s;
        const std::string fromFlag = errorOf([&] { setSceneKeyFromText(s, c.key, c.flagText); });
        const std::string path =
            writeTemp("same.toml", "[" + section + "]\n" + key + " = " + c.tomlText + "\n");
        const std::string fromFile = errorOf([&] { loadSceneFile(path); });
        CHECK_THAT(fromFlag, Catch::StartsWith(name + " (--"));
        CHECK(fromFlag.find(c.flagText) != std::string::npos);  // says what was found
        // The file's message is the flag's, with the file in front (and the file's spelling)
        const std::string expected = fromFlag.substr(0, fromFlag.find(", found"));
        CHECK_THAT(fromFile, Catch::StartsWith(path + ": " + expected));
    }
}

TEST_CASE("the camera must be able to look", "[io]") {
    SceneConfig s;
    s.position = std::vector<double>{0, 0, 100};
    s.target = std::vector<double>{0, 0, 100};
    CHECK_THAT(errorOf([&] { validateScene(s); }),
               Catch::Contains("camera.target (--target)") && Catch::Contains("same point"));
    s.target = std::vector<double>{0, 0, 0};  // straight down, default up (0, 0, 1)
    CHECK_THAT(errorOf([&] { validateScene(s); }),
               Catch::Contains("camera.up (--up)") && Catch::Contains("along the view"));
    s.up = std::vector<double>{0, 1, 0};
    CHECK_NOTHROW(validateScene(s));
    s.up = std::vector<double>{0, 0, 0};
    CHECK_THAT(errorOf([&] { validateScene(s); }), Catch::Contains("non-zero"));
    s.up.reset();
    s.target.reset();
    CHECK_THAT(errorOf([&] { validateScene(s); }), Catch::Contains("go together"));
    s.position = std::vector<double>{std::nan(""), 0, 1};
    s.target = std::vector<double>{0, 0, 0};
    CHECK_THAT(errorOf([&] { validateScene(s); }), Catch::Contains("camera.position"));
}

TEST_CASE("exaggeration and step are bounded", "[io]") {
    SceneConfig s;
    for (double e : {0.0, 1.0, 400.0, 1e5}) {
        s.exaggeration = e;
        CHECK_NOTHROW(validateScene(s));
    }
    for (double e : {1e12, 1e-12, -1.0, std::nan("")}) {
        s.exaggeration = e;
        CHECK_THAT(errorOf([&] { validateScene(s); }), Catch::Contains("render.exaggeration"));
    }
    s = SceneConfig{};
    for (double st : {1e-9, 0.0, 11.0}) {
        s.step = st;
        CHECK_THAT(errorOf([&] { validateScene(s); }), Catch::Contains("render.step (--step)"));
    }
}

TEST_CASE("the step is bounded relative to the grid", "[io]") {
    REQUIRE(std::filesystem::exists(kDemoData));  // committed with the sources
    const Dataset data = Dataset::open(kDemoData);
    SceneConfig s;
    CHECK_NOTHROW(validateSceneForGrid(s, data.grid(), data.path()));
    s.step = 0.001;  // valid on its own, but ~370 000 samples per ray on the demo grid
    CHECK_NOTHROW(validateScene(s));
    CHECK_THAT(errorOf([&] { validateSceneForGrid(s, data.grid(), data.path()); }),
               Catch::Contains("render.step (--step): expected at least") &&
                   Catch::Contains("chaohu_chla.nc") && Catch::Contains("found 0.001"));
}

TEST_CASE("time specs: index, from the end, first/last, ISO dates", "[io]") {
    for (const char *ok : {"0", "7", "-1", "first", "last", "2020-07-04", "2020-07-04T06",
                           "2020-07-04T06:00", "2020-07-04T06:00:00Z", "2020-07-04 06:00"})
        CHECK(checkTimeSpec(ok).empty());
    for (const char *bad :
         {"", "yesterday", "2020-13-01", "2020-07-04T25:00", "2020-07-04x", "99999999999999999999"})
        CHECK_FALSE(checkTimeSpec(bad).empty());
    REQUIRE(std::filesystem::exists(kDemoData));    // committed with the sources
    const Dataset data = Dataset::open(kDemoData);  // 8 daily steps from 2020-07-01
    REQUIRE(data.timeCount() == 8);
    CHECK(resolveTimeSpec("3", false, data) == 3);
    CHECK(resolveTimeSpec("-1", false, data) == 7);
    CHECK(resolveTimeSpec("-8", false, data) == 0);
    CHECK(resolveTimeSpec("last", false, data) == 7);
    CHECK(resolveTimeSpec("first", false, data) == 0);
    CHECK(resolveTimeSpec("2020-07-04", false, data) == 3);
    CHECK(resolveTimeSpec("2020-07-04T00:00:00Z", false, data) == 3);
    CHECK(resolveTimeSpec("2020-07-04T06:00", true, data) == 3);
    CHECK(resolveTimeSpec("2020-07-04T18:00", true, data) == 4);
    CHECK(resolveTimeSpec("2021-01-01", true, data) == 7);
    CHECK_THAT(errorOf([&] { resolveTimeSpec("8", false, data); }),
               Catch::Contains("out of range") && Catch::Contains("8 time steps"));
    CHECK_THAT(errorOf([&] { resolveTimeSpec("-9", false, data); }),
               Catch::Contains("out of range"));
    CHECK_THAT(errorOf([&] { resolveTimeSpec("2020-07-04T06:00", false, data); }),
               Catch::Contains("no time step") && Catch::Contains("nearest is step 3") &&
                   Catch::Contains("--time-nearest"));
    // A scene file's time may be a string or a TOML date; the resolved scene has the index
    SceneConfig s = loadSceneFile(writeTemp("t.toml", "[data]\ntime = 2020-07-06\n"));
    CHECK(s.timeSpec == "2020-07-06");
    s = loadSceneFile(writeTemp("t2.toml", "[data]\ntime = \"last\"\n"));
    std::ostringstream log;
    const SceneConfig r = resolveSceneForDataset(s, data, &log);
    CHECK(r.timeStep == 7);
    CHECK(r.timeSpec.empty());
    CHECK(log.str() == "time step 7 = " + data.timeLabel(7) + "\n");
    CHECK(sceneToToml(r).find("time = 7\n") != std::string::npos);
}
