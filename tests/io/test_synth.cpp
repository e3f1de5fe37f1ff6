// test_synth.cpp -- the demo-lake generator: determinism and the properties docs/method.md §6 asks for.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <sstream>

#include "geometry/error.h"
#include "src/io/dataset.h"
#include "src/io/synth.h"
#include "tests/io/nc_fixture.h"

using namespace lakecast;
using lakecast::test::TempDir;

namespace {

SynthReport generate(const TempDir &dir, const std::string &sub, std::uint64_t seed) {
    SynthOptions o;
    o.outDir = dir.file(sub);
    o.seed = seed;
    return writeDemoData(o);
}

}  // namespace

TEST_CASE("synth: the demo lake is deterministic for a seed", "[io][synth]") {
    TempDir dir("synth_det");
    const auto a = generate(dir, "a", 7), b = generate(dir, "b", 7), c = generate(dir, "c", 8);
    const Dataset da = Dataset::open(a.datasetPath), db = Dataset::open(b.datasetPath),
                  dc = Dataset::open(c.datasetPath);
    REQUIRE(da.timeCount() == 8);
    bool differs = false;
    for (int t = 0; t < da.timeCount(); ++t) {
        const auto va = da.readStep(t), vb = db.readStep(t), vc = dc.readStep(t);
        REQUIRE(va.size() == vb.size());
        for (std::size_t n = 0; n < va.size(); ++n) {
            if (std::isnan(va[n])) {
                REQUIRE(std::isnan(vb[n]));
                continue;
            }
            REQUIRE(va[n] == vb[n]);
            differs |= va[n] != vc[n];
        }
    }
    CHECK(differs);  // another seed gives other noise
    const auto &ha = da.grid().depth, &hb = db.grid().depth;
    REQUIRE(ha.size() == hb.size());
    std::size_t same = 0;
    for (std::size_t n = 0; n < ha.size(); ++n)
        same += (ha[n] == hb[n]) || (std::isnan(ha[n]) && std::isnan(hb[n]));
    CHECK(same == ha.size());
}

TEST_CASE("synth: grid, bathymetry, distribution, plume and shoreline", "[io][synth]") {
    TempDir dir("synth_props");
    const SynthReport r = generate(dir, "demo", 1);
    const Dataset ds = Dataset::open(r.datasetPath);
    const GridGeometry &g = ds.grid();
    REQUIRE(g.nx == 330);
    REQUIRE(g.ny == 66);
    REQUIRE(g.nk == 5);
    REQUIRE(ds.timeCount() == 8);
    CHECK(ds.variable().name == "chla");
    CHECK(ds.variable().standardName == "mass_concentration_of_chlorophyll_a_in_sea_water");
    CHECK(ds.layout().crsName.find("UTM zone 50N") != std::string::npos);
    CHECK(ds.layout().verticalDescription.find("ocean_sigma_coordinate") != std::string::npos);
    CHECK(g.levels == std::vector<float>{0.1f, 0.3f, 0.5f, 0.7f, 0.9f});
    CHECK(ds.timeLabel(0) == "2020-07-01T00:00:00Z");
    CHECK(ds.timeLabel(7) == "2020-07-08T00:00:00Z");
    // The grid covers Chao Hu (~65 x 33 km) in UTM 50N: easting ~ 5.6e5, northing ~ 3.49e6.
    CHECK(g.originX == Approx(559000).margin(5000));
    CHECK(g.originY == Approx(3494000).margin(5000));
    CHECK(g.nx * g.dx == Approx(66000).margin(3000));
    CHECK(g.ny * g.dy == Approx(34000).margin(3000));

    // Bathymetry: shallow at the shore, 4-5 m in the middle.
    std::size_t wet = 0;
    float hmin = 1e9f;
    for (float h : g.depth)
        if (std::isfinite(h)) {
            ++wet;
            hmin = std::min(hmin, h);
        }
    CHECK(wet == r.waterColumns);
    CHECK(wet > 5000);
    CHECK(hmin < 0.5f);
    CHECK(g.maxDepth() >= 4.f);
    CHECK(g.maxDepth() <= 5.f);

    // Distribution over all steps: most voxels in one or two of 10 equal bins.
    double lo = 1e30, hi = -1e30;
    std::vector<std::vector<float>> steps;
    for (int t = 0; t < 8; ++t) {
        steps.push_back(ds.readStep(t));
        for (float x : steps.back())
            if (!std::isnan(x)) {
                lo = std::min(lo, double(x));
                hi = std::max(hi, double(x));
            }
    }
    REQUIRE(hi > lo);
    std::vector<double> bins(10, 0.0);
    double n = 0;
    for (const auto &s : steps)
        for (float x : s)
            if (!std::isnan(x)) {
                bins[std::min(9, int((x - lo) / (hi - lo) * 10))] += 1;
                n += 1;
            }
    std::sort(bins.begin(), bins.end(), std::greater<double>());
    INFO("largest bin fractions " << bins[0] / n << ", " << bins[1] / n);
    CHECK((bins[0] + bins[1]) / n > 0.7);
    CHECK(bins[0] / n > 0.4);
    CHECK(bins[5] > 0);  // a long thin tail, not two spikes

    // The plume moves east: the centroid of high values increases with t.
    const double high = lo + 0.3 * (hi - lo);
    double lastCentroid = -1e30;
    for (int t = 0; t < 8; ++t) {
        double sx = 0, cnt = 0, surf = 0, bed = 0, ns = 0, nb = 0;
        for (int k = 0; k < g.nk; ++k)
            for (int j = 0; j < g.ny; ++j)
                for (int i = 0; i < g.nx; ++i) {
                    const float x = steps[t][g.voxelIndex(i, j, k)];
                    if (std::isnan(x)) continue;
                    if (x > high) {
                        sx += g.x0 + i * g.dx;
                        cnt += 1;
                    }
                    if (k == 0) {
                        surf += x;
                        ns += 1;
                    }
                    if (k == g.nk - 1) {
                        bed += x;
                        nb += 1;
                    }
                }
        REQUIRE(cnt > 0);
        const double centroid = sx / cnt;
        INFO("t = " << t << " centroid " << centroid);
        CHECK(centroid > lastCentroid);
        lastCentroid = centroid;
        CHECK(surf / ns > bed / nb);  // richer at the surface
    }

    // The shoreline: the real Chao Hu polygon, WGS84 lon/lat, with its source.
    std::ifstream f(r.shorelinePath);
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string json = ss.str();
    CHECK(json.find("\"name\": \"Chao Hu\"") != std::string::npos);
    CHECK(json.find("Natural Earth") != std::string::npos);
    CHECK(json.find("CC0") != std::string::npos);
    CHECK(json.find("\"Polygon\"") != std::string::npos);
    CHECK(json.find("117.") != std::string::npos);
    CHECK(json.find("31.") != std::string::npos);
}

TEST_CASE("synth: a missing outline source is an Error", "[io][synth]") {
    TempDir dir("synth_bad");
    SynthOptions o;
    o.outDir = dir.file("out");
    o.outlineSource = dir.file("nothing.geojson");
    CHECK_THROWS_AS(writeDemoData(o), Error);
    o.outlineSource = LAKECAST_SOURCE_DIR "/data/demo/chaohu_shoreline.geojson";
    o.featureName = "Tai Hu";
    try {
        writeDemoData(o);
        FAIL("no error");
    } catch (const Error &e) {
        CHECK(std::string(e.what()).find("no feature named 'Tai Hu'") != std::string::npos);
    }
}
