// test_si3d.cpp -- `lakecast synth --si3d`: a Si3D bathymetry grid (dm, -99 = land, no
// georeference) becomes a lake with its own mask, depth and a synthetic temperature series.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "src/io/dataset.h"
#include "tests/io/nc_fixture.h"
#include "tests/support/cli.h"
#include "tests/support/realdata.h"

using namespace lakecast;
using lakecast::test::TempDir;

namespace {

/// 4 columns x 3 rows, north row (index 4) first, like the Lake Tahoe file.
const char *kSmallSi3d =
    "Test UPR6  (dx= 100m),   imx =  4,jmx =  3,ncols = 4\n"
    "HV   V   V   V   V\n"
    "     2   3   4   5\n"
    "  4 -99 -99  10 -99\n"
    "  3 -99 250 5024 -99\n"
    "  2 -99 -99 -99 -99\n";

std::string writeText(const TempDir &dir, const char *name, const std::string &text) {
    const std::string p = dir.file(name);
    std::ofstream(p) << text;
    return p;
}

}  // namespace

TEST_CASE("synth --si3d: a Si3D grid becomes a lake (depth, mask, z-levels, CRS)",
          "[io][si3d][cli]") {
    TempDir dir("si3d_small");
    const std::string h = writeText(dir, "h", kSmallSi3d);
    const std::string out = dir.file("geo");
    const auto r = test::runLakecast(
        "synth --si3d " + h + " --georef EPSG:32610,745000,4315000,100 --margin 0 -o " + out);
    INFO(r.out);
    REQUIRE(r.status == 0);
    CHECK_THAT(r.out, Catch::Contains("4 x 3 cells of 100.0 m") &&
                          Catch::Contains("UTM zone 10N") && Catch::Contains("3 columns"));
    const Dataset ds = Dataset::open(out + "/si3d_lake.nc");
    const GridGeometry &g = ds.grid();
    REQUIRE(g.nx == 4);
    REQUIRE(g.ny == 3);
    CHECK(g.dx == 100.f);
    CHECK(g.vertical == VerticalKind::ZLevel);
    CHECK(ds.layout().crsName.find("UTM zone 10N") != std::string::npos);
    // Cell centres from the south-west corner: x = 745050 .. 745350, y = 4315050 .. 4315250
    CHECK(g.originX == Approx(745200.0));
    CHECK(g.originY == Approx(4315150.0));
    CHECK(ds.layout().maskVariable == "mask");
    CHECK(ds.layout().depthVariable == "h");
    // Grid order: j = 0 is the south row (the file's last line)
    CHECK(std::isnan(g.depth[g.columnIndex(0, 0)]));
    CHECK(g.depth[g.columnIndex(1, 1)] == Approx(25.0));   // 250 dm
    CHECK(g.depth[g.columnIndex(2, 1)] == Approx(502.4));  // 5024 dm
    CHECK(g.depth[g.columnIndex(2, 2)] == Approx(1.0));    // north row, 10 dm
    CHECK(g.maxDepth() == Approx(502.4f));
    const int nt = ds.timeCount();
    REQUIRE(nt == 4);
    for (int t = 0; t < nt; ++t) {
        const auto v = ds.readStep(t);
        for (int k = 0; k < g.nk; ++k)
            for (int j = 0; j < g.ny; ++j)
                for (int i = 0; i < g.nx; ++i) {
                    const float depth = g.depth[g.columnIndex(i, j)];
                    const float x = v[g.voxelIndex(i, j, k)];
                    // Blank on land and below the bed; a lake temperature elsewhere
                    if (!std::isfinite(depth) || g.levels[k] > depth) {
                        CHECK(std::isnan(x));
                        continue;
                    }
                    CHECK(x > 4.5f);
                    CHECK(x < 20.f);
                }
        // The deep column: warm at the surface, cold at the bottom
        CHECK(v[g.voxelIndex(2, 1, 0)] > v[g.voxelIndex(2, 1, g.nk - 1)] + 5.f);
    }

    SECTION("without --georef: local metres, no CRS; the default margin of 10 land cells") {
        const std::string local = dir.file("local");
        const auto l = test::runLakecast("synth --si3d " + h + " -o " + local);
        INFO(l.out);
        REQUIRE(l.status == 0);
        CHECK_THAT(l.out, Catch::Contains("CRS none"));
        const Dataset d = Dataset::open(local + "/si3d_lake.nc");
        CHECK(d.grid().crsWkt.empty());
        CHECK(d.grid().originX == Approx(200.0));  // the same centre, 10 cells more each side
        CHECK(d.grid().nx == 24);
        CHECK(d.grid().ny == 23);
        CHECK(d.grid().depth[d.grid().columnIndex(12, 11)] == Approx(502.4));
    }
    SECTION("bad input: one message, exit 2, no file") {
        const std::string bad = dir.file("bad");
        const auto geo =
            test::runLakecast("synth --si3d " + h + " --georef EPSG:4326,-120,39,100 -o " + bad);
        CHECK(geo.status == 2);
        CHECK_THAT(geo.out, Catch::Contains("expected a projected CRS"));
        const auto cell = test::runLakecast("synth --si3d " + h +
                                            " --georef EPSG:32610,745000,4315000,50 -o " + bad);
        CHECK(cell.status == 2);
        CHECK_THAT(cell.out, Catch::Contains("cell size 50 differs from the 100 m"));
        const std::string notSi3d = writeText(dir, "plain.txt", "1 2 3\n4 5 6\n");
        const auto plain = test::runLakecast("synth --si3d " + notSi3d + " -o " + bad);
        CHECK(plain.status == 2);
        CHECK_THAT(plain.out, Catch::Contains("expected a Si3D ASCII bathymetry"));
        const auto gone = test::runLakecast("synth --si3d " + dir.file("none") + " -o " + bad);
        CHECK(gone.status == 2);
        CHECK_THAT(gone.out, Catch::Contains("no such file"));
        CHECK(!std::filesystem::exists(bad + "/si3d_lake.nc"));
    }
}

TEST_CASE("Lake Tahoe: synth --si3d, the shell from its mask or Natural Earth (needs realdata)",
          "[io][si3d][realdata][cli]") {
    const std::string h = test::realDataPath("lake-tahoe-bathymetry/h");
    if (!test::haveRealData(h)) return;
    TempDir dir("si3d_tahoe");
    const std::string out = dir.file("tahoe");
    // The georeference the README gives (matched to the Natural Earth outline)
    const auto r = test::runLakecast("synth --si3d " + h +
                                     " --georef EPSG:32610,745750,4314940,100 -o " + out);
    INFO(r.out);
    REQUIRE(r.status == 0);
    const std::string nc = out + "/si3d_lake.nc";
    const Dataset ds = Dataset::open(nc);
    const GridGeometry &g = ds.grid();
    CHECK(g.nx == 203 + 20);  // 10 land cells around
    CHECK(g.ny == 348 + 20);
    std::size_t wet = 0;
    for (float d : g.depth) wet += std::isfinite(d);
    CHECK(wet == 49717);  // the README's count of water cells
    CHECK(g.maxDepth() == Approx(502.4f));
    const std::string png = dir.file("tahoe.png");
    const auto mask = test::runLakecast("render " + nc + " --view top --size 120x200 -o " + png);
    INFO(mask.out);
    CHECK(mask.status == 0);
    CHECK_THAT(mask.out, Catch::Contains("certified closed"));
    const std::string ne = test::realDataPath("natural-earth-lakes/ne_10m_lakes.json");
    if (!test::haveRealData(ne)) return;
    const auto paired = test::runLakecast("render " + nc + " --shoreline " + ne +
                                          " --feature 'name=Lake Tahoe' --view top --size "
                                          "120x200 -o " +
                                          png);
    INFO(paired.out);
    CHECK(paired.status == 0);
    CHECK_THAT(paired.out, Catch::Contains("certified closed"));
}
