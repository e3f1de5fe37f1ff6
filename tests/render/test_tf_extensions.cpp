// test_tf_extensions.cpp -- the opt-in TF extensions of docs/method.md §3 (level floor
// --min-levels K, log scale --scale log) and the palette names (the cmocean set, _r,
// case-insensitivity), checked analytically and through the real binary.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "geometry/error.h"
#include "render/histogram.h"
#include "render/palette.h"
#include "render/transfer_function.h"
#include "tests/io/nc_fixture.h"
#include "tests/support/cli.h"

using namespace lakecast;

namespace {

std::string errorOf(const std::function<void()> &f) {
    try {
        f();
    } catch (const Error &e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("level floor: sum P, every non-empty bin >= K, empty bins 0, K = 0 is the paper's",
          "[tf][min-levels]") {
    std::mt19937 rng(7);
    for (int trial = 0; trial < 200; ++trial) {
        const int n = 1 + int(rng() % 20);
        std::vector<std::uint64_t> counts(static_cast<std::size_t>(n), 0);
        for (auto &c : counts) c = (rng() % 3 == 0) ? 0 : (rng() % 100000);
        if (std::all_of(counts.begin(), counts.end(), [](auto c) { return c == 0; })) counts[0] = 1;
        const int P = 1 + int(rng() % 512);
        const int nonEmpty =
            int(std::count_if(counts.begin(), counts.end(), [](auto c) { return c > 0; }));
        // K = 0 reduces to the paper's allocation exactly
        CHECK(allocatePixelsWithFloor(counts, P, 0) == allocatePixels(counts, P));
        const int kMax = P / nonEmpty;
        for (int K : {1, kMax / 2, kMax}) {
            if (K < 1 || K > kMax) continue;
            const auto m = allocatePixelsWithFloor(counts, P, K);
            CHECK(std::accumulate(m.begin(), m.end(), 0) == P);
            // m_i = K + LR_i(P - K n) with LR the paper's rule over the same counts
            const auto rest = allocatePixels(counts, P - K * nonEmpty);
            for (int i = 0; i < n; ++i) {
                if (counts[i] > 0) {
                    CHECK(m[i] >= K);
                    CHECK(m[i] == K + rest[i]);
                } else {
                    CHECK(m[i] == 0);
                }
            }
        }
    }
    // A hand example: counts 90, 0, 9, 1 with P = 20, K = 2: n = 3, 14 pixels shared by
    // 14*90/100 = 12.6, 1.26, 0.14 -> floors 12, 1, 0 (13), the one left to the largest
    // remainder (0.6, bin 0): 13, 1, 0 -> m = 15, 0, 3, 2.
    CHECK(allocatePixelsWithFloor({90, 0, 9, 1}, 20, 2) == std::vector<int>{15, 0, 3, 2});
    CHECK(allocatePixels({90, 0, 9, 1}, 20) == std::vector<int>{18, 0, 2, 0});
}

TEST_CASE("level floor: K n > P is an error naming K, n and P", "[tf][min-levels]") {
    const std::string e = errorOf([] { allocatePixelsWithFloor({5, 0, 7, 1}, 8, 3); });
    INFO(e);
    CHECK(e.find("--min-levels 3") != std::string::npos);
    CHECK(e.find("n = 3") != std::string::npos);
    CHECK(e.find("P = 8") != std::string::npos);
    CHECK(errorOf([] { allocatePixelsWithFloor({5, 0, 7, 1}, 9, 3); }).empty());
    // Through the TF: the frequency TF takes the floor, u(v) stays monotone and covers [0, 1]
    Histogram h;
    h.lo = 0.0;
    h.hi = 10.0;
    h.counts = {1000, 1, 0, 1, 1000};
    const TransferFunction tf(TfKind::Frequency, h, paperPalette(), 64, {}, 4);
    // n = 4, 64 - 16 = 48 shared: 23.98, 0.02, 0, 0.02, 23.98 -> 24, 0, 0, 0, 24
    CHECK(tf.pixels() == std::vector<int>{28, 4, 0, 4, 28});
    CHECK(tf.u(0.0) == 0.0);
    CHECK(tf.u(1.0) == Approx(1.0));
    double last = -1.0;
    for (int k = 0; k <= 1000; ++k) {
        const double u = tf.u(k / 1000.0);
        CHECK(u >= last);
        last = u;
    }
}

TEST_CASE("log scale: v = (ln x - ln lo)/(ln hi - ln lo), x <= 0 -> 0, log bin edges",
          "[tf][log]") {
    const double lo = 0.1, hi = 1000.0;
    CHECK(normaliseValue(0.1, lo, hi, ValueScale::Log) == 0.0);
    CHECK(normaliseValue(1000.0, lo, hi, ValueScale::Log) == Approx(1.0));
    CHECK(normaliseValue(1.0, lo, hi, ValueScale::Log) == Approx(0.25));
    CHECK(normaliseValue(10.0, lo, hi, ValueScale::Log) == Approx(0.5));
    CHECK(normaliseValue(0.0, lo, hi, ValueScale::Log) == 0.0);
    CHECK(normaliseValue(-3.0, lo, hi, ValueScale::Log) == 0.0);
    CHECK(normaliseValue(1e6, lo, hi, ValueScale::Log) == 1.0);
    // Linear stays the default and unchanged
    CHECK(normaliseValue(500.05, lo, hi, ValueScale::Linear) == normaliseValue(500.05, lo, hi));

    // One value per decade: 4 bins of a decade each hold one value each
    const ValueSource src = memorySource({0.2f, 2.f, 20.f, 200.f, 0.f, -1.f, NAN});
    const ValueStats st = scanValues(src);
    CHECK(st.minPositive == Approx(0.2));
    CHECK(st.nonPositive == 2);
    const ResolvedRange r = resolveRange(RangeSpec::parse("minmax"), src, st, ValueScale::Log);
    CHECK(r.lo == Approx(0.2));  // automatic lo = the smallest positive value
    CHECK(r.hi == Approx(200.0));
    const Histogram h = buildHistogram(src, 0.2, 2000.0, 4, ValueScale::Log);
    CHECK(h.counts == std::vector<std::uint64_t>{1 + 2, 1, 1, 1});  // 0 and -1 -> v = 0
    CHECK(h.nonPositive == 2);
    CHECK(h.binLo(1) == Approx(2.0));
    CHECK(h.binLo(2) == Approx(20.0));
    CHECK(h.binHi(2) == Approx(200.0));
    const TransferFunction tf(TfKind::Linear, h, paperPalette(), 256);
    CHECK(tf.boundaryValue(3) == Approx(200.0));
    CHECK(tf.normalise(20.0) == Approx(0.5));

    // Explicit lo <= 0 (also a percentile that resolves to it) is an error
    const std::string e =
        errorOf([&] { resolveRange(RangeSpec::parse("0:100"), src, st, ValueScale::Log); });
    CHECK(e.find("--scale log") != std::string::npos);
    CHECK(e.find("lo > 0") != std::string::npos);
    CHECK(!errorOf([&] { buildHistogram(src, -1.0, 10.0, 4, ValueScale::Log); }).empty());
    CHECK(!errorOf([] { parseValueScale("ln"); }).empty());

    // The marcher's form: ln x against a table over [ln lo, ln hi] gives the same v
    std::vector<float> vals{0.2f, 2.f, 20.f, 0.f, NAN};
    toLogValues(vals, 0.2);
    const TfTable t = bakeTfTable(tf, 0.0, 1.0);
    CHECK(t.normalise(vals[0]) == Approx(0.0).margin(1e-6));
    CHECK(t.normalise(vals[1]) == Approx(tf.normalise(2.0)).margin(1e-6));
    CHECK(t.normalise(vals[2]) == Approx(0.5).margin(1e-6));
    CHECK(t.normalise(vals[3]) == Approx(0.0).margin(1e-6));
    CHECK(std::isnan(vals[4]));
}

TEST_CASE("palettes: the cmocean set, case-insensitive names, _r reverses the stops",
          "[tf][palette]") {
    for (const char *name :
         {"thermal", "haline", "solar",  "ice",   "gray", "oxy",   "deep", "dense",
          "algae",   "matter", "turbid", "speed", "amp",  "tempo", "rain", "phase",
          "balance", "delta",  "curl",   "diff",  "tarn", "topo"}) {
        INFO(name);
        const Palette p = builtinPalette(name);
        CHECK(p.stops.size() == 256);
        CHECK(p.name == name);
        for (const auto &c : p.stops)
            for (int k = 0; k < 3; ++k) CHECK((c[k] >= 0.0 && c[k] <= 1.0));
    }
    // Sequential maps run dark -> light or light -> dark monotonically in luma; check two
    auto luma = [](const glm::dvec3 &c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; };
    const Palette gray = builtinPalette("gray");
    CHECK(luma(gray.stops.front()) < 0.1);
    CHECK(luma(gray.stops.back()) > 0.9);
    const Palette balance = builtinPalette("balance");  // diverging: light in the middle
    CHECK(luma(balance.stops[128]) > luma(balance.stops.front()) + 0.5);
    CHECK(luma(balance.stops[128]) > luma(balance.stops.back()) + 0.5);

    CHECK(builtinPalette("THERMAL").stops == builtinPalette("thermal").stops);
    CHECK(resolvePalette("Paper").stops == paperPalette().stops);
    for (const char *name : {"thermal", "paper", "balance", "viridis"}) {
        const Palette p = builtinPalette(name);
        for (const std::string &rname : {std::string(name) + "_r", std::string(name) + "_R"}) {
            const Palette r = resolvePalette(rname);
            std::vector<glm::dvec3> rev(p.stops.rbegin(), p.stops.rend());
            CHECK(r.stops == rev);
            CHECK(r.name == std::string(name) + "_r");
            // Ramp of the reversed palette = Ramp(1 - u) of the original
            for (double u : {0.0, 0.13, 0.5, 0.77, 1.0}) {
                const glm::dvec3 a = r.ramp(u), b = p.ramp(1.0 - u);
                CHECK(a.r == Approx(b.r).margin(1e-12));
                CHECK(a.g == Approx(b.g).margin(1e-12));
                CHECK(a.b == Approx(b.b).margin(1e-12));
            }
        }
    }
    const std::string e = errorOf([] { resolvePalette("nosuch_r"); });
    CHECK(e.find("unknown palette") != std::string::npos);
    CHECK(e.find("topo") != std::string::npos);
    CHECK(e.find("_r") != std::string::npos);
}

TEST_CASE("a palette file with _r is read reversed", "[tf][palette]") {
    lakecast::test::TempDir dir("palette_r");
    const std::string f = dir.file("two.pal");
    { std::ofstream(f) << "#ff0000\n#0000ff\n"; }
    const Palette p = resolvePalette(f + "_r");
    REQUIRE(p.stops.size() == 2);
    CHECK(p.stops[0] == glm::dvec3(0, 0, 1));
    CHECK(p.stops[1] == glm::dvec3(1, 0, 0));
}

TEST_CASE("TF extensions through the binary: errors exit 2, warnings count voxels",
          "[tf][cli][min-levels][log]") {
    using lakecast::test::runLakecast;
    lakecast::test::TempDir dir("tf_ext");
    const std::string band = dir.file("band.png");
    {
        const auto r = runLakecast("tf --no-metrics --min-levels 200 -o " + band);
        INFO(r.out);
        CHECK(r.status == 2);
        CHECK(r.out.find("--min-levels 200") != std::string::npos);
        CHECK(r.out.find("P = 256") != std::string::npos);
        CHECK(r.out.find("n = ") != std::string::npos);
    }
    {
        const auto r = runLakecast("tf --no-metrics --scale log --range 0:30 -o " + band);
        INFO(r.out);
        CHECK(r.status == 2);
        CHECK(r.out.find("--scale log") != std::string::npos);
    }
    {
        const auto r = runLakecast("tf --no-metrics --scale ln -o " + band);
        INFO(r.out);
        CHECK(r.status == 2);
        CHECK(r.out.find("linear, log") != std::string::npos);
    }
    {
        const auto r = runLakecast("tf --no-metrics --palette NoSuch -o " + band);
        INFO(r.out);
        CHECK(r.status == 2);
        CHECK(r.out.find("unknown palette") != std::string::npos);
    }
    {
        const std::string json = dir.file("tf.json");
        const auto r = runLakecast(
            "tf --no-metrics --min-levels 8 --scale log --palette Thermal_R "
            "-o " +
            band + " --json " + json);
        INFO(r.out);
        CHECK(r.status == 0);
        CHECK(r.out.find("palette thermal_r") != std::string::npos);
        std::ifstream in(json);
        const std::string text((std::istreambuf_iterator<char>(in)), {});
        CHECK(text.find("\"scale\": \"log\"") != std::string::npos);
        CHECK(text.find("\"min_levels\": 8") != std::string::npos);
    }
    {
        // A field with non-positive values on the log scale: a warning that counts them
        const std::string nc = dir.file("signed.nc");
        {
            lakecast::test::NcOut out(nc);
            int dims[4], v = -1;
            lakecast::test::ncCheck(nc_def_dim(out.id, "time", 1, &dims[0]));
            lakecast::test::ncCheck(nc_def_dim(out.id, "layer", 2, &dims[1]));
            lakecast::test::ncCheck(nc_def_dim(out.id, "y", 3, &dims[2]));
            lakecast::test::ncCheck(nc_def_dim(out.id, "x", 4, &dims[3]));
            lakecast::test::ncCheck(nc_def_var(out.id, "chl", NC_FLOAT, 4, dims, &v));
            std::vector<float> vals(24);
            for (int i = 0; i < 24; ++i) vals[i] = float(i) - 4.f;  // -4..19: 5 values <= 0
            lakecast::test::ncCheck(nc_enddef(out.id));
            lakecast::test::ncCheck(nc_put_var_float(out.id, v, vals.data()));
        }
        const auto r = runLakecast("tf " + nc + " --no-metrics --scale log -o " + band);
        INFO(r.out);
        CHECK(r.status == 0);
        CHECK(r.out.find("warning: --scale log: 5 valid voxel(s)") != std::string::npos);
    }
}

TEST_CASE("render takes --scale, --min-levels and the colour bar options; bad values exit 2",
          "[tf][cli][log][colour-bar]") {
    using lakecast::test::runLakecast;
    lakecast::test::TempDir dir("render_ext");
    const std::string img = dir.file("r.png");
    {
        const auto r = runLakecast(
            "render --size 320x180 --scale log --min-levels 4 "
            "--bar-orientation horizontal --bar-label Chl --units 'mg m-3' "
            "--palette ALGAE_r -o " +
            img);
        INFO(r.out);
        CHECK(r.status == 0);
        CHECK(std::filesystem::exists(img));
    }
    {
        const auto r = runLakecast("render --size 320x180 --bar-orientation diagonal -o " + img);
        INFO(r.out);
        CHECK(r.status == 2);
        CHECK(r.out.find("overlays.bar_orientation") != std::string::npos);
    }
    {
        const auto r = runLakecast("render --size 320x180 --scale log --range=-1:30 -o " + img);
        INFO(r.out);
        CHECK(r.status == 2);
        CHECK(r.out.find("--scale log") != std::string::npos);
    }
    {
        const auto r = runLakecast("render --size 320x180 --min-levels 100 -o " + img);
        INFO(r.out);
        CHECK(r.status == 2);
        CHECK(r.out.find("--min-levels 100") != std::string::npos);
    }
}
