// test_cli_io.cpp -- bad inputs through the real binary: one clear message, exit status 2.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <string>

#include "tests/io/nc_fixture.h"
#include "tests/support/cli.h"

using lakecast::test::TempDir;

namespace {

using Run = lakecast::test::CliRun;
Run run(const std::string &args) { return lakecast::test::runLakecast(args); }

int lines(const std::string &s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

void checkOneError(const Run &r, const std::string &needle) {
    INFO(r.out);
    CHECK(r.status == 2);
    CHECK(lines(r.out) == 1);
    CHECK(r.out.rfind("lakecast: error: ", 0) == 0);
    CHECK(r.out.find(needle) != std::string::npos);
}

const std::string kDemo = LAKECAST_SOURCE_DIR "/data/demo/chaohu_chla.nc";

}  // namespace

TEST_CASE("info: bad inputs give one message and exit status 2", "[io][cli]") {
    TempDir dir("cli");
    SECTION("missing file") {
        checkOneError(run("info " + dir.file("absent.nc")), "file not found");
    }
    SECTION("not a NetCDF file") {
        std::ofstream(dir.file("notes.nc")) << "just text\n";
        checkOneError(run("info " + dir.file("notes.nc")), "not a NetCDF file");
    }
    SECTION("truncated NetCDF-4 file") {
        std::ifstream in(kDemo, std::ios::binary);
        std::string head(200, '\0');
        in.read(head.data(), 200);
        std::ofstream(dir.file("cut.nc"), std::ios::binary) << head;
        checkOneError(run("info " + dir.file("cut.nc")), "cut.nc");
    }
    SECTION("missing variable lists the available ones") {
        const Run r = run("info " + kDemo + " --var chl");
        checkOneError(r, "'chl'");
        CHECK(r.out.find("chla(time, sigma, y, x)") != std::string::npos);
        CHECK(r.out.find("h(y, x)") != std::string::npos);
    }
    SECTION("wrong rank") {
        checkOneError(run("info " + kDemo + " --var x"), "found 1 dimension (x)");
        checkOneError(run("info " + kDemo + " --var x"), "or a 2-D map (time?, y, x)");
        // 2-D fields (bathymetry, surface elevation) are maps of one layer
        for (const char *v : {"h", "zeta"}) {
            const auto r = run("info " + kDemo + " --var " + v);
            INFO(r.out);
            CHECK(r.status == 0);
            CHECK(r.out.find("a 2-D field") != std::string::npos);
        }
    }
}

TEST_CASE("info describes a file without a 3D field instead of failing", "[io][cli]") {
    TempDir dir("cli2d");
    const std::string p = dir.file("bathy.nc");
    {
        lakecast::test::NcOut f(p);
        const int dy = f.dim("y", 2), dx = f.dim("x", 3);
        const int v = f.var("h", NC_FLOAT, {dy, dx});
        f.text(v, "units", "m");
        f.endDef();
        f.put(v, {1, 2, 3, 4, 5, 6});
        f.close();
    }
    const Run r = run("info " + p);
    INFO(r.out);
    CHECK(r.status == 0);
    CHECK(r.out.find("none: lakecast renders 3D/4D fields") != std::string::npos);
    CHECK(r.out.find("h(y, x)  float  [m]  1 .. 6") != std::string::npos);
    // Asked for by name, that 2D variable is a field: a map of one layer
    const Run m = run("info " + p + " --var h");
    INFO(m.out);
    CHECK(m.status == 0);
    CHECK(m.out.find("a 2-D field") != std::string::npos);
}

TEST_CASE("info describes the demo dataset (text and JSON)", "[io][cli]") {
    const Run t = run("info " + kDemo);
    INFO(t.out);
    REQUIRE(t.status == 0);
    CHECK(t.out.find("chla(time, sigma, y, x)") != std::string::npos);
    CHECK(t.out.find("330 x 66") != std::string::npos);
    CHECK(t.out.find("UTM zone 50N") != std::string::npos);
    CHECK(t.out.find("8 steps: 2020-07-01T00:00:00Z .. 2020-07-08T00:00:00Z, every 1 d") !=
          std::string::npos);
    CHECK(t.out.find("ocean_sigma_coordinate") != std::string::npos);
    const Run j = run("info " + kDemo + " --json");
    REQUIRE(j.status == 0);
    CHECK(j.out.find("\"nx\": 330") != std::string::npos);
    CHECK(j.out.find("\"steps\": 8") != std::string::npos);
    CHECK(j.out.find("\"blank_fraction\"") != std::string::npos);
    CHECK(j.out.front() == '{');
}
