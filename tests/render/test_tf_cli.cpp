// test_tf_cli.cpp -- 'lakecast histogram' and 'lakecast tf' through the real binary:
// outputs on good input, one clear message and exit status 2 on bad input.
#include <netcdf.h>
#include <sys/wait.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/io/nc_fixture.h"
#include "tests/support/cli.h"

namespace {

using lakecast::test::ncCheck;
using lakecast::test::TempDir;
using Run = lakecast::test::CliRun;
Run run(const std::string &args) { return lakecast::test::runLakecast(args); }

void checkError(const Run &r, const std::string &needle) {
    INFO(r.out);
    CHECK(r.status == 2);
    CHECK(r.out.rfind("lakecast: error: ", 0) == 0);
    CHECK(r.out.find(needle) != std::string::npos);
}

/// (time=2, layer=2, y=3, x=4) float field 'chl' (units mg/m3), values from `value`.
template <class F>
std::string writeField(const TempDir &dir, const std::string &name, F value) {
    const std::string p = dir.file(name + ".nc");
    int id = -1, dims[4], v = -1;
    ncCheck(nc_create(p.c_str(), NC_NETCDF4 | NC_CLOBBER, &id));
    ncCheck(nc_def_dim(id, "time", 2, &dims[0]));
    ncCheck(nc_def_dim(id, "layer", 2, &dims[1]));
    ncCheck(nc_def_dim(id, "y", 3, &dims[2]));
    ncCheck(nc_def_dim(id, "x", 4, &dims[3]));
    ncCheck(nc_def_var(id, "chl", NC_FLOAT, 4, dims, &v));
    const float fill = -999.f;
    ncCheck(nc_put_att_float(id, v, "_FillValue", NC_FLOAT, 1, &fill));
    ncCheck(nc_put_att_text(id, v, "units", 5, "mg/m3"));
    ncCheck(nc_enddef(id));
    std::vector<float> raw(48);
    for (int n = 0; n < 48; ++n) raw[n] = float(value(n));
    ncCheck(nc_put_var_float(id, v, raw.data()));
    ncCheck(nc_close(id));
    return p;
}

std::string slurp(const std::string &path) {
    std::ifstream f(path);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

}  // namespace

TEST_CASE("tf and histogram commands on a small field", "[tf][cli]") {
    TempDir dir("tf_cli");
    const std::string good =
        writeField(dir, "ramp", [](int n) { return n % 7 == 0 ? -999.0 : 1.0 + n; });
    SECTION("outputs are written") {
        const Run h = run("histogram " + good + " --bins 5 -o " + dir.file("h.png") + " --csv " +
                          dir.file("h.csv"));
        INFO(h.out);
        REQUIRE(h.status == 0);
        CHECK(std::filesystem::file_size(dir.file("h.png")) > 1000);
        const std::string csv = slurp(dir.file("h.csv"));
        CHECK(csv.rfind("bin,lo,hi,count,fraction\n", 0) == 0);
        CHECK(std::count(csv.begin(), csv.end(), '\n') == 6);
        const Run t = run("tf " + good + " --tf linear --levels 64 -o " + dir.file("b.png") +
                          " --json " + dir.file("t.json"));
        INFO(t.out);
        REQUIRE(t.status == 0);
        const std::string j = slurp(dir.file("t.json"));
        CHECK(j.find("\"tf\": \"linear\"") != std::string::npos);
        CHECK(j.find("\"units\": \"mg/m3\"") != std::string::npos);
        CHECK(j.find("\"metrics\"") != std::string::npos);
        // 48 voxels with 7 blank: 41 valid, counted once each over the series
        CHECK(t.out.find("range [2, 48]") != std::string::npos);
    }
    SECTION("one frame") {
        const Run h = run("histogram " + good + " --frame 1 -o " + dir.file("f.png") + " --csv " +
                          dir.file("f.csv"));
        INFO(h.out);
        REQUIRE(h.status == 0);
        CHECK(h.out.find("range [25, 48]") != std::string::npos);
        checkError(run("histogram " + good + " --frame 2 -o " + dir.file("x.png")), "out of range");
    }
    SECTION("percentile range") {
        const Run t = run("tf " + good + " --range p0:p100 --no-metrics -o " + dir.file("p.png"));
        INFO(t.out);
        CHECK(t.status == 0);
        CHECK(t.out.find("range [2, 48]") != std::string::npos);
    }
    SECTION("bad options name themselves") {
        checkError(run("tf " + good + " --tf freq -o " + dir.file("x.png")),
                   "tf.kind (--tf): expected one of segment, linear, frequency, found 'freq'");
        checkError(run("tf " + good + " --range 5 -o " + dir.file("x.png")),
                   "tf.range (--range): expected minmax, LO:HI");
        checkError(run("tf " + good + " --palette nosuch -o " + dir.file("x.png")),
                   "tf.palette (--palette): expected one of paper, ");
        checkError(run("tf " + good + " --bins 0 -o " + dir.file("x.png")), "--bins");
        std::ofstream(dir.file("bad.pal")) << "0 0 0\n1 1 1\n0.5 0.5\n";
        checkError(
            run("tf " + good + " --palette " + dir.file("bad.pal") + " -o " + dir.file("x.png")),
            "bad.pal:3");
        checkError(run("tf " + good + " -o " + dir.file("x.bmpx")), "x.bmpx");
        CHECK_FALSE(std::filesystem::exists(dir.file("x.png")));
    }
}

TEST_CASE("an all-blank field is a clear error; a constant field warns", "[tf][cli]") {
    TempDir dir("tf_cli_blank");
    const std::string blank = writeField(dir, "blank", [](int) { return -999.0; });
    const Run r = run("tf " + blank + " -o " + dir.file("b.png") + " --json " + dir.file("b.json"));
    checkError(r, "no valid voxel");
    CHECK(r.out.find("'chl'") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir.file("b.png")));
    CHECK_FALSE(std::filesystem::exists(dir.file("b.json")));
    checkError(run("histogram " + blank + " -o " + dir.file("h.png")), "no valid voxel");

    const std::string flat = writeField(dir, "flat", [](int) { return 4.0; });
    const Run c = run("tf " + flat + " -o " + dir.file("c.png") + " --json " + dir.file("c.json"));
    INFO(c.out);
    CHECK(c.status == 0);
    CHECK(c.out.find("lakecast: warning:") != std::string::npos);
    CHECK(c.out.find("constant") != std::string::npos);
    // v = 0.5 for every voxel: bin 5 holds all 48, so the frequency TF gives it all pixels
    const std::string j = slurp(dir.file("c.json"));
    CHECK(j.find("\"count\": 48, \"pixels\": 256") != std::string::npos);
}
