// test_conventions.cpp -- what models bend: sigma counted from the bed (EFDC), 0-360
// longitudes, months/years since in CF calendars, and mesh types named when unsupported.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/error.h"
#include "src/io/cf_time.h"
#include "src/io/dataset.h"
#include "tests/io/nc_fixture.h"
#include "tests/support/cli.h"

using namespace lakecast;
using lakecast::test::NcOut;
using lakecast::test::TempDir;

namespace {

bool hasNote(const std::vector<std::string> &notes, const std::string &part) {
    for (const auto &n : notes)
        if (n.find(part) != std::string::npos) return true;
    return false;
}

/// One column, three sigma layers in [0, 1] (file order as given), values = file index.
std::string writeSigma01(const TempDir &dir, const char *name, const char *positive,
                         std::vector<double> sigma) {
    const std::string p = dir.file(name);
    NcOut f(p);
    const int dk = f.dim("sigma", sigma.size()), dy = f.dim("y", 1), dx = f.dim("x", 1);
    const int vk = f.var("sigma", NC_DOUBLE, {dk});
    f.text(vk, "standard_name", "ocean_sigma_coordinate");
    if (*positive) f.text(vk, "positive", positive);
    const int vh = f.var("h", NC_DOUBLE, {dy, dx});
    const int v = f.var("t", NC_FLOAT, {dk, dy, dx});
    f.endDef();
    f.put(vk, sigma);
    f.put(vh, {10.0});
    std::vector<double> vals(sigma.size());
    for (std::size_t k = 0; k < vals.size(); ++k) vals[k] = double(k);
    f.put(v, vals);
    f.close();
    return p;
}

}  // namespace

TEST_CASE("conventions: sigma counted from the bed (EFDC) vs from the surface", "[io][conv]") {
    TempDir dir("conv_sigma");
    // EFDC: layer 1 at the bed, sigma grows upwards, positive = "up"
    const Dataset bed = Dataset::open(writeSigma01(dir, "bed.nc", "up", {1.0 / 6, 0.5, 5.0 / 6}));
    const GridGeometry &g = bed.grid();
    REQUIRE(g.nk == 3);
    CHECK(g.levels[0] == Approx(1.0 / 6));  // the surface layer is the file's last
    CHECK(g.levels[2] == Approx(5.0 / 6));
    CHECK(bed.layout().flippedK);
    CHECK(hasNote(bed.layout().notes, "counted from the bed"));
    const auto v = bed.readStep(0);
    CHECK(v[g.voxelIndex(0, 0, 0)] == 2.f);  // file index 2 (sigma 5/6) is at the surface
    CHECK(v[g.voxelIndex(0, 0, 2)] == 0.f);
    // The same values without positive = "up": counted from the surface
    const Dataset top = Dataset::open(writeSigma01(dir, "top.nc", "", {1.0 / 6, 0.5, 5.0 / 6}));
    CHECK_FALSE(top.layout().flippedK);
    CHECK(top.readStep(0)[top.grid().voxelIndex(0, 0, 0)] == 0.f);
    CHECK(hasNote(top.layout().notes, "counted from the surface"));
    // Positive down says the same as no attribute
    const Dataset down =
        Dataset::open(writeSigma01(dir, "down.nc", "down", {1.0 / 6, 0.5, 5.0 / 6}));
    CHECK_FALSE(down.layout().flippedK);
}

TEST_CASE("conventions: 0-360 longitudes, regular and across the seam", "[io][conv]") {
    TempDir dir("conv_lon");
    const auto write = [&](const char *name, std::vector<double> lon) {
        const std::string p = dir.file(name);
        NcOut f(p);
        const int dk = f.dim("depth", 2), dy = f.dim("lat", 3), dx = f.dim("lon", lon.size());
        const int vk = f.var("depth", NC_DOUBLE, {dk});
        f.text(vk, "units", "m");
        f.text(vk, "positive", "down");
        const int vy = f.var("lat", NC_DOUBLE, {dy});
        f.text(vy, "units", "degrees_north");
        const int vx = f.var("lon", NC_DOUBLE, {dx});
        f.text(vx, "units", "degrees_east");
        const int v = f.var("t", NC_FLOAT, {dk, dy, dx});
        f.endDef();
        f.put(vk, {1.0, 5.0});
        f.put(vy, {41.9, 42.0, 42.1});
        f.put(vx, lon);
        f.put(v, std::vector<double>(2 * 3 * lon.size(), 7.0));
        f.close();
        return p;
    };
    // Lake Erie as FVCOM writes it: 278.9 .. 279.2 E = -81.1 .. -80.8
    const Dataset east = Dataset::open(write("erie.nc", {278.9, 279.0, 279.1, 279.2}));
    const Dataset west = Dataset::open(write("erie_w.nc", {-81.1, -81.0, -80.9, -80.8}));
    CHECK(east.grid().dx == Approx(west.grid().dx));
    CHECK(hasNote(east.layout().notes, "read as -81.1 .. -80.8"));
    CHECK(east.layout().crsName == west.layout().crsName);  // the same local frame
    // Across the 0/360 seam: 359.8, 359.9, 0.0, 0.1 is one evenly spaced row
    const Dataset seam = Dataset::open(write("seam.nc", {359.8, 359.9, 0.0, 0.1}));
    CHECK(seam.grid().dx == Approx(0.1 * 111195.0 * std::cos(42.0 * M_PI / 180.0)).epsilon(0.01));
    CHECK(hasNote(seam.layout().notes, "0-360 or across the antimeridian"));
}

TEST_CASE("conventions: months and years since, in the standard and 360_day calendars",
          "[io][conv]") {
    const CfTimeAxis m("months since 2000-01-15", "standard", "t");
    CHECK(m.isoLabel(0) == "2000-01-15T00:00:00Z");
    CHECK(m.isoLabel(1) == "2000-02-15T00:00:00Z");
    CHECK(m.isoLabel(13) == "2001-02-15T00:00:00Z");
    CHECK(m.isoLabel(-1) == "1999-12-15T00:00:00Z");
    CHECK(m.isoLabel(0.5) == "2000-01-30T12:00:00Z");  // half of January's 31 days
    const CfTimeAxis end("months since 2000-01-31", "standard", "t");
    CHECK(end.isoLabel(1) == "2000-02-29T00:00:00Z");  // clamped to the month's length
    const CfTimeAxis nl("months since 2001-01-31", "noleap", "t");
    CHECK(nl.isoLabel(1) == "2001-02-28T00:00:00Z");
    const CfTimeAxis y("years since 1990-01-01", "standard", "t");
    CHECK(y.isoLabel(2) == "1992-01-01T00:00:00Z");
    CHECK(y.isoLabel(10) == "2000-01-01T00:00:00Z");
    const CfTimeAxis m360("months since 2000-01-01", "360_day", "t");
    CHECK(m360.isoLabel(13) == "2001-02-01T00:00:00Z");
    CHECK(m360.isoLabel(1.5) == "2000-02-16T00:00:00Z");  // exactly 45 days
    CHECK(m360.unitSeconds() == 30.0 * 86400.0);
    const CfTimeAxis y360("years since 1990-01-01", "360_day", "t");
    CHECK(y360.isoLabel(1.5) == "1991-07-01T00:00:00Z");
    CHECK_THROWS_WITH(CfTimeAxis("fortnights since 2000-01-01", "standard", "t"),
                      Catch::Contains("days, months or years"));
}

TEST_CASE("conventions: mesh types lakecast does not read are named", "[io][conv][cli]") {
    TempDir dir("conv_mesh");
    const std::string p = dir.file("mpas.nc");
    {
        NcOut f(p);
        const int dt = f.dim("Time", 1), dc = f.dim("nCells", 12), dk = f.dim("nVertLevels", 3),
                  de = f.dim("maxEdges", 6);
        const int lat = f.var("latCell", NC_DOUBLE, {dc});
        f.text(lat, "units", "radians");
        const int lon = f.var("lonCell", NC_DOUBLE, {dc});
        f.text(lon, "units", "radians");
        f.var("verticesOnCell", NC_INT, {dc, de});
        const int v = f.var("temperature", NC_FLOAT, {dt, dc, dk});
        f.text(v, "units", "degrees Celsius");
        f.endDef();
        f.close();
    }
    const std::string png = dir.file("mpas.png");
    for (const std::string args :
         {"render " + p + " -o " + png, "render " + p + " --var temperature -o " + png}) {
        const auto r = test::runLakecast(args);
        INFO(r.out);
        CHECK(r.status == 2);
        CHECK_THAT(r.out, Catch::Contains("MPAS unstructured Voronoi (hexagonal) mesh") &&
                              Catch::Contains("'nCells' = 12 cells") &&
                              Catch::Contains("not support"));
        CHECK(std::count(r.out.begin(), r.out.end(), '\n') == 1);
    }
    CHECK(!std::filesystem::exists(png));
}
