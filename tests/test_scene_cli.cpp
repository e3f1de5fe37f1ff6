// test_scene_cli.cpp -- the scene flags and keys through the real binary: bad values end in
// one message naming the option / key (exit 2, no output file), the generated help, the
// shared grammar of the data commands, and time by index, from the end or by date.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "render/image_io.h"
#include "tests/io/nc_fixture.h"
#include "tests/support/cli.h"

using lakecast::test::CliRun;
using lakecast::test::runLakecast;
using lakecast::test::TempDir;

namespace {

const std::string kDemo = LAKECAST_SOURCE_DIR "/data/demo/chaohu_chla.nc";

/// Exit 2, one "lakecast: error:" message containing every needle, no output file.
void checkRefused(const CliRun &r, const std::vector<std::string> &needles,
                  const std::string &output) {
    INFO(r.out);
    CHECK(r.status == 2);
    const auto error = r.out.find("lakecast: error: ");
    REQUIRE(error != std::string::npos);
    CHECK(r.out.find("lakecast: error: ", error + 1) == std::string::npos);
    for (const auto &n : needles) CHECK(r.out.find(n) != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(output));
}

std::string writeText(const TempDir &dir, const std::string &name, const std::string &text) {
    std::ofstream(dir.file(name)) << text;
    return dir.file(name);
}

}  // namespace

TEST_CASE("render refuses bad camera, exaggeration, step and size values", "[cli]") {
    TempDir dir("scene_cli_bad");
    const std::string out = dir.file("x.png");
    const std::string o = " -o " + out;
    const std::string help = "Run 'lakecast render --help'";
    checkRefused(runLakecast("render --position 0,0,100 --target 0,0,100" + o),
                 {"camera.target (--target)", "same point", help}, out);
    checkRefused(runLakecast("render --position 1000,2000,5000 --target 1000,2000,0" + o),
                 {"camera.up (--up)", "along the view"}, out);
    checkRefused(runLakecast("render --position nan,0,1 --target 0,0,0" + o),
                 {"camera.position (--position)", "found nan,0,1"}, out);
    checkRefused(runLakecast("render --exaggeration 1e12" + o),
                 {"render.exaggeration (--exaggeration)", "found 1e12"}, out);
    checkRefused(runLakecast("render --exaggeration 1e-12" + o),
                 {"render.exaggeration (--exaggeration)", "found 1e-12"}, out);
    checkRefused(runLakecast("render --step 1e-9" + o), {"render.step (--step)", "found 1e-9"},
                 out);
    // Valid on its own, too fine for the demo grid: refused after the header is read
    checkRefused(runLakecast("render --step 0.002" + o),
                 {"render.step (--step): expected at least", "samples per ray"}, out);
    checkRefused(runLakecast("render --width 99999999999999999999" + o),
                 {"render.width (--width)", "found 99999999999999999999"}, out);
    checkRefused(runLakecast("render --size 64xhigh" + o), {"render.height (--height)"}, out);
    checkRefused(runLakecast("render --spp 0" + o), {"render.spp (--spp)", "1..1024"}, out);
    checkRefused(runLakecast("render --view nope" + o),
                 {"camera.view (--view)", "oblique, top", "found 'nope'"}, out);
    checkRefused(runLakecast("render -o " + dir.file("x.bmp")), {"output.file", "'.bmp'"},
                 dir.file("x.bmp"));

    SECTION("the same checks for scene-file keys, naming the file") {
        for (const char *bad : {"[nan, 0, 1]", "[inf, 0, 1]", "[1e30, 0, 1]"}) {
            const std::string scene =
                writeText(dir, "cam.toml",
                          std::string("[camera]\nposition = ") + bad + "\ntarget = [0, 0, 0]\n");
            checkRefused(runLakecast("render " + scene + o),
                         {scene + ": camera.position (--position)", bad}, out);
        }
        const std::string same =
            writeText(dir, "same.toml", "[camera]\nposition = [0, 0, 100]\ntarget = [0, 0, 100]\n");
        checkRefused(runLakecast("render " + same + o), {same + ": camera.target"}, out);
        const std::string wide =
            writeText(dir, "wide.toml", "[render]\nwidth = 99999999999999999999\n");
        checkRefused(runLakecast("render " + wide + o),
                     {wide + ": render.width (--width)", "found 99999999999999999999"}, out);
        const std::string fine = writeText(dir, "fine.toml", "[render]\nstep = 1e-9\n");
        checkRefused(runLakecast("render " + fine + o), {fine + ": render.step (--step)"}, out);
        const std::string exag = writeText(dir, "exag.toml", "[render]\nexaggeration = 1e12\n");
        checkRefused(runLakecast("render " + exag + o),
                     {exag + ": render.exaggeration (--exaggeration)"}, out);
    }
}

TEST_CASE("render --help-scene prints the key table", "[cli]") {
    const CliRun r = runLakecast("render --help-scene");
    INFO(r.out);
    CHECK(r.status == 0);
    for (const char *k : {"data.time", "--time-nearest", "render.width", "1..16384", "matter",
                          "dense", "camera.view"})
        CHECK(r.out.find(k) != std::string::npos);
    const CliRun md = runLakecast("scene-keys --markdown", true);
    CHECK(md.status == 0);
    const CliRun h = runLakecast("render --help");
    CHECK(h.status == 0);
    CHECK(h.out.find("--help-scene") != std::string::npos);
    CHECK(h.out.find("--no-bed") != std::string::npos);
}

TEST_CASE("data commands take the data positionally and as --data", "[cli]") {
    REQUIRE(std::filesystem::exists(kDemo));
    TempDir dir("scene_cli_data");
    // render: a NetCDF positional argument is the data (told from a scene file by content)
    const CliRun a = runLakecast("render " + kDemo + " --dump-scene");
    INFO(a.out);
    CHECK(a.status == 0);
    CHECK(a.out.find("file = \"" + kDemo + "\"") != std::string::npos);
    const CliRun b = runLakecast("render --data " + kDemo + " --dump-scene");
    CHECK(b.out == a.out);
    const std::string other = writeText(dir, "other.nc", "CDF\x01 not really");
    checkRefused(runLakecast("render " + kDemo + " --data " + other + " -o " + dir.file("x.png")),
                 {"give the data once"}, dir.file("x.png"));
    checkRefused(runLakecast("render " + dir.file("absent.toml") + " -o " + dir.file("x.png")),
                 {"absent.toml: file not found"}, dir.file("x.png"));
    // a scene file is still a scene file
    const std::string scene = writeText(dir, "s.toml", "[render]\nwidth = 320\n");
    const CliRun s = runLakecast("render " + scene + " --dump-scene");
    CHECK(s.out.find("width = 320") != std::string::npos);
    // info, histogram, tf: positional or --data, same output
    const CliRun i1 = runLakecast("info " + kDemo + " --no-ranges");
    const CliRun i2 = runLakecast("info --data " + kDemo + " --no-ranges");
    CHECK(i1.status == 0);
    CHECK(i1.out == i2.out);
    const CliRun h = runLakecast("histogram --data " + kDemo + " --bins 5 -o " + dir.file("h.png"));
    INFO(h.out);
    CHECK(h.status == 0);
    CHECK(std::filesystem::exists(dir.file("h.png")));
    // tf and shell too: the same output positionally and with --data
    const CliRun t1 = runLakecast("tf " + kDemo + " --no-metrics -o " + dir.file("t1.png"));
    const CliRun t2 = runLakecast("tf --data " + kDemo + " --no-metrics -o " + dir.file("t2.png"));
    CHECK(t1.status == 0);
    CHECK(t2.status == 0);
    CHECK(lakecast::readImage8(dir.file("t1.png")).pixels ==
          lakecast::readImage8(dir.file("t2.png")).pixels);
    const CliRun s1 = runLakecast("shell " + kDemo + " -o " + dir.file("s1.ply"));
    const CliRun s2 = runLakecast("shell --data " + kDemo + " -o " + dir.file("s2.ply"));
    CHECK(s1.status == 0);
    CHECK(s2.status == 0);
    CHECK(std::filesystem::file_size(dir.file("s1.ply")) ==
          std::filesystem::file_size(dir.file("s2.ply")));
    // a bad flag names the subcommand's help
    const CliRun u = runLakecast("histogram --bogus -o " + dir.file("y.png"));
    CHECK(u.status == 2);
    CHECK(u.out.find("Run 'lakecast histogram --help'") != std::string::npos);
}

TEST_CASE("time by index, from the end or by date, reported on stderr", "[cli]") {
    REQUIRE(std::filesystem::exists(kDemo));
    TempDir dir("scene_cli_time");
    const std::string csv = dir.file("h.csv");
    // histogram --time (and the old --frame) select one step
    const CliRun last = runLakecast("histogram --time -1 -o " + dir.file("a.png"), true);
    INFO(last.out);
    CHECK(last.status == 0);
    CHECK(last.out.find("time step 7 = 2020-07-08T00:00:00Z") != std::string::npos);
    const CliRun date =
        runLakecast("histogram --time 2020-07-04 --csv " + csv + " -o " + dir.file("b.png"));
    CHECK(date.status == 0);
    CHECK(date.out.find("time step 3 = 2020-07-04T00:00:00Z") != std::string::npos);
    const CliRun byIndex = runLakecast("histogram --frame 3 -o " + dir.file("c.png"));
    CHECK(byIndex.status == 0);
    CHECK(byIndex.out.find("time step 3 = 2020-07-04T00:00:00Z") != std::string::npos);
    const CliRun tf = runLakecast("tf --time last --no-metrics -o " + dir.file("t.png"), true);
    CHECK(tf.status == 0);
    CHECK(tf.out.find("time step 7 = ") != std::string::npos);
    // not a step: the nearest is named; --time-nearest takes it
    checkRefused(runLakecast("histogram --time 2020-07-04T06:00 -o " + dir.file("d.png")),
                 {"no time step", "nearest is step 3", "--time-nearest"}, dir.file("d.png"));
    const CliRun nearest = runLakecast(
        "histogram --time 2020-07-04T18:00 --time-nearest -o " + dir.file("e.png"), true);
    CHECK(nearest.status == 0);
    CHECK(nearest.out.find("time step 4 = 2020-07-05") != std::string::npos);
    checkRefused(runLakecast("histogram --time 8 -o " + dir.file("f.png")),
                 {"data.time (--time)", "out of range", "8 time steps"}, dir.file("f.png"));
    checkRefused(runLakecast("histogram --time 3 --scope series -o " + dir.file("g.png")),
                 {"choose one scope"}, dir.file("g.png"));
    // render: a scene file's date; the step is reported, refused before anything is built
    const std::string scene = writeText(dir, "t.toml", "[data]\ntime = \"2021-01-01\"\n");
    checkRefused(runLakecast("render " + scene + " -o " + dir.file("r.png")),
                 {"no time step", "2021-01-01"}, dir.file("r.png"));
    const CliRun r =
        runLakecast("render --time 2020-07-04 --size 64x48 -o " + dir.file("r.png"), true);
    INFO(r.out);
    CHECK(r.status == 0);
    CHECK(r.out.find("time step 3 = 2020-07-04T00:00:00Z") != std::string::npos);
    CHECK(std::filesystem::exists(dir.file("r.png")));
}
