#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <set>

#include "geometry/error.h"
#include "render/color_metrics.h"
#include "render/framebuffer.h"
#include "render/transfer_function.h"

using namespace lakecast;

namespace {

Histogram histogramOf(std::vector<std::uint64_t> counts, double lo = 0.0, double hi = 1.0) {
    Histogram h;
    h.lo = lo;
    h.hi = hi;
    h.counts = std::move(counts);
    return h;
}

}  // namespace

TEST_CASE("largest-remainder allocation", "[tf]") {
    SECTION("worked by hand") {
        // 256/3 = 85.33 each: one pixel left, the tie goes to the lowest bin
        CHECK(allocatePixels({1, 1, 1}, 256) == std::vector<int>{86, 85, 85});
        // 4*2/3 = 2.67, 4*1/3 = 1.33: floors 2 + 1, the extra pixel to bin 0
        CHECK(allocatePixels({2, 1}, 4) == std::vector<int>{3, 1});
        // 10 * {1, 2, 7}/10 exactly: no remainder
        CHECK(allocatePixels({1, 2, 7}, 10) == std::vector<int>{1, 2, 7});
        // 5*{1,1,1,1,1,1}/6 = 0.833: the five lowest bins get one each
        CHECK(allocatePixels({1, 1, 1, 1, 1, 1}, 5) == std::vector<int>{1, 1, 1, 1, 1, 0});
        CHECK(allocatePixels({0, 0, 5, 0}, 256) == std::vector<int>{0, 0, 256, 0});
        CHECK(allocatePixels({0, 0}, 256) == std::vector<int>{0, 0});
    }
    SECTION("random histograms: sum is P and the rule holds") {
        std::mt19937_64 rng(42);
        for (int trial = 0; trial < 500; ++trial) {
            const int n = 1 + int(rng() % 40);
            const int p = 1 + int(rng() % 1024);
            std::vector<std::uint64_t> c(n);
            for (auto &x : c) x = (rng() % 3 == 0) ? 0 : rng() % 100000;
            c[rng() % n] += 1;
            std::uint64_t total = 0;
            for (auto x : c) total += x;
            const auto m = allocatePixels(c, p);
            int sum = 0;
            for (int v : m) sum += v;
            CAPTURE(trial, n, p);
            REQUIRE(sum == p);
            // each m_i is floor or floor + 1; a bin with +1 has a remainder larger than
            // any bin without, or equal with a lower index
            for (int i = 0; i < n; ++i) {
                const std::uint64_t fl = std::uint64_t(p) * c[i] / total;
                REQUIRE((m[i] == int(fl) || m[i] == int(fl) + 1));
                for (int j = 0; j < n; ++j) {
                    const std::uint64_t flj = std::uint64_t(p) * c[j] / total;
                    const std::uint64_t ri = std::uint64_t(p) * c[i] % total;
                    const std::uint64_t rj = std::uint64_t(p) * c[j] % total;
                    if (m[i] == int(fl) + 1 && m[j] == int(flj))
                        REQUIRE((ri > rj || (ri == rj && i < j)));
                }
            }
        }
    }
}

TEST_CASE("u(v) of the frequency TF", "[tf]") {
    std::mt19937 rng(3);
    for (int trial = 0; trial < 50; ++trial) {
        std::vector<std::uint64_t> c(10);
        for (auto &x : c) x = rng() % 4 == 0 ? 0 : rng() % 1000;  // empty bins included
        c[trial % 10] += 1;
        const TransferFunction tf(TfKind::Frequency, histogramOf(c), paperPalette(), 256);
        CHECK(tf.u(0.0) == 0.0);
        CHECK(tf.u(1.0) == Approx(1.0).epsilon(1e-15));
        double prev = -1.0;
        for (int k = 0; k <= 10000; ++k) {
            const double v = k / 10000.0;
            const double u = tf.u(v);
            REQUIRE(u >= prev);
            prev = u;
        }
        // boundaries: u(i/N) = S_i / P
        for (int i = 0; i < 10; ++i) CHECK(tf.u(i / 10.0) == Approx(tf.starts()[i] / 256.0));
        CHECK(tf.starts()[10] == 256);
    }
}

TEST_CASE("uniform data: frequency equals linear up to quantisation", "[tf]") {
    const TransferFunction freq(
        TfKind::Frequency, histogramOf(std::vector<std::uint64_t>(10, 1000)), paperPalette(), 256);
    const TransferFunction lin(TfKind::Linear, histogramOf(std::vector<std::uint64_t>(10, 1000)),
                               paperPalette(), 256);
    // 256/10 = 25.6: floors of 25, the 6 leftover pixels go to bins 0..5 (equal
    // remainders, ties to the lower i), so S_6 = 156 against 153.6 for linear: the
    // largest drift is 2.4 pixels
    CHECK(freq.pixels() == std::vector<int>{26, 26, 26, 26, 26, 26, 25, 25, 25, 25});
    double drift = 0.0;
    for (int i = 0; i <= 10; ++i) drift = std::max(drift, std::abs(freq.starts()[i] - i * 25.6));
    CHECK(drift == Approx(2.4));
    for (int k = 0; k <= 4000; ++k) {
        const double v = k / 4000.0;
        CHECK(std::abs(freq.colourIndex(v) - lin.colourIndex(v)) <= 3);
        CHECK(std::abs(freq.u(v) - v) * 256.0 <= 2.4 + 1e-9);
    }
    // P a multiple of N: exactly equal
    const TransferFunction f250(TfKind::Frequency, histogramOf(std::vector<std::uint64_t>(10, 7)),
                                paperPalette(), 250);
    const TransferFunction l250(TfKind::Linear, histogramOf(std::vector<std::uint64_t>(10, 7)),
                                paperPalette(), 250);
    for (int q = 0; q < 250; ++q) {
        const double v = (q + 0.5) / 250.0;
        CHECK(f250.colourIndex(v) == l250.colourIndex(v));
    }
}

TEST_CASE("a two-spike histogram gives all colours to the two spikes", "[tf]") {
    // 3/4 of the voxels in bin 2, 1/4 in bin 7, the rest empty
    const TransferFunction tf(TfKind::Frequency, histogramOf({0, 0, 300, 0, 0, 0, 0, 100, 0, 0}),
                              paperPalette(), 256);
    CHECK(tf.pixels() == std::vector<int>{0, 0, 192, 0, 0, 0, 0, 64, 0, 0});
    CHECK(tf.starts()[3] == 192);
    CHECK(tf.starts()[8] == 256);
    // Empty bins are flat: bins 0-1 map to pixel 0, bins 3..6 to pixel 192, 8..9 to 255
    CHECK(tf.colourIndex(0.05) == 0);
    CHECK(tf.colourIndex(0.19) == 0);
    CHECK(tf.u(0.45) == Approx(0.75));
    CHECK(tf.colourIndex(0.45) == 192);
    CHECK(tf.colourIndex(0.95) == 255);
    // Within bin 2 the band is swept linearly: v = 0.25 (t = 0.5) -> pixel 96
    CHECK(tf.colourIndex(0.25) == 96);
    CHECK(tf.u(0.25) == Approx(96.0 / 256.0));
    // 192 distinct pixels inside bin 2, 64 inside bin 7
    std::set<int> inBin2, inBin7;
    for (int k = 0; k < 100000; ++k) {
        inBin2.insert(tf.colourIndex(0.2 + 0.1 * k / 100000.0));
        inBin7.insert(tf.colourIndex(0.7 + 0.1 * k / 100000.0));
    }
    CHECK(inBin2.size() == 192);
    CHECK(inBin7.size() == 64);
}

TEST_CASE("segment and linear TFs and the LUT", "[tf]") {
    const Histogram h = histogramOf({5, 1, 0, 0, 9, 2, 0, 0, 0, 1}, 2.0, 12.0);
    const Palette pal = paperPalette();
    const TransferFunction seg(TfKind::Segment, h, pal, 256);
    const TransferFunction lin(TfKind::Linear, h, pal, 256);
    for (int q = 0; q < 256; ++q) {
        const double v = (q + 0.5) / 256.0;
        CHECK(lin.colourIndex(v) == q);  // v_q lands on band pixel q
        CHECK(lin.colour(v) == pal.ramp(v));
        CHECK(seg.colour(v) == pal.ramp((int(v * 10) + 0.5) / 10.0));
    }
    // pixels = LUT entries per bin: 26 for bins whose range holds 26 of the v_q, else 25
    int sum = 0;
    for (int i = 0; i < 10; ++i) {
        int expect = 0;
        for (int q = 0; q < 256; ++q) expect += int((q + 0.5) / 256.0 * 10) == i;
        CHECK(lin.pixels()[i] == expect);
        CHECK(seg.pixels()[i] == expect);
        sum += expect;
    }
    CHECK(sum == 256);
    const auto lut = lin.lut();
    REQUIRE(lut.size() == 256);
    CHECK(lut[0].r == int(std::lround(255 * pal.ramp(0.5 / 256).r)));
    CHECK(lut[0].a == Approx(0.02 + 0.58 * 0.5 / 256));
    CHECK(lut[255].a == Approx(0.02 + 0.58 * 255.5 / 256));
    CHECK(lin.boundaryValue(3) == Approx(5.0));
    CHECK(lin.normalise(7.0) == 0.5);
}

TEST_CASE("a constant field and an empty one", "[tf]") {
    const TransferFunction tf(TfKind::Frequency,
                              histogramOf({0, 0, 0, 0, 0, 50, 0, 0, 0, 0}, 3.0, 3.0),
                              paperPalette(), 256);
    CHECK(tf.constantField());
    CHECK(tf.normalise(3.0) == 0.5);
    CHECK(tf.normalise(-100.0) == 0.5);
    CHECK(tf.pixels()[5] == 256);
    CHECK_THROWS_AS(
        TransferFunction(TfKind::Frequency, histogramOf(std::vector<std::uint64_t>(10, 0)),
                         paperPalette(), 256),
        Error);
    CHECK_THROWS_AS(TransferFunction(TfKind::Linear, histogramOf({1, 1}), paperPalette(), 0),
                    Error);
    CHECK_THROWS_AS(parseTfKind("freq"), Error);
    CHECK(parseTfKind("segment") == TfKind::Segment);
}

TEST_CASE("opacity: value term, depth term, step correction", "[tf]") {
    ValueOpacity op;
    op.alphaMin = 0.1;
    op.alphaMax = 0.9;
    op.gamma = 2.0;
    const TransferFunction lin(TfKind::Linear, histogramOf({1, 1, 1, 1}), paperPalette(), 64, op);
    CHECK(lin.valueAlpha(0.0) == Approx(0.1));
    CHECK(lin.valueAlpha(1.0) == Approx(0.9));
    CHECK(lin.valueAlpha(0.5) == Approx(0.1 + 0.8 * 0.25));
    const TransferFunction freq(TfKind::Frequency, histogramOf({3, 1, 0, 0}), paperPalette(), 64,
                                op);
    CHECK(freq.weight(0.125) == Approx(freq.u(0.125)));
    CHECK(freq.valueAlpha(0.25) == Approx(0.1 + 0.8 * 0.75 * 0.75));  // u(0.25) = 48/64
    // Depth: a voxel at the deepest point keeps a quarter of its opacity
    CHECK(std::exp(-defaultDepthK(4.5) * 4.5) == Approx(0.25));
    CHECK(defaultDepthK(0.0) == 0.0);
    // Step correction: two half steps make one reference step; a zero step is clear
    const double a = 0.37, half = stepAlpha(a, 0.5, 1.0);
    CHECK(1.0 - (1.0 - half) * (1.0 - half) == Approx(a));
    CHECK(stepAlpha(a, 1.0, 1.0) == Approx(a));
    CHECK(stepAlpha(a, 0.0, 2.0) == 0.0);
    ValueOpacity bad;
    bad.gamma = 0.0;
    CHECK_THROWS_AS(TransferFunction(TfKind::Linear, histogramOf({1}), paperPalette(), 8, bad),
                    Error);
}

TEST_CASE("bakeTfTable reproduces TransferFunction::colour and u", "[tf]") {
    std::mt19937 rng(11);
    const Histogram h = histogramOf({2, 40, 900, 3000, 1200, 0, 15, 7, 0, 1}, -1.5, 31.0);
    for (TfKind kind : {TfKind::Segment, TfKind::Linear, TfKind::Frequency}) {
        const TransferFunction tf(kind, h, paperPalette(), 256);
        const TfTable t = bakeTfTable(tf, 0.3, 2.0);
        CAPTURE(toString(kind));
        CHECK(t.depthK == Approx(0.3f));
        CHECK(t.refLength == 2.f);
        REQUIRE(t.coloursLinear.size() == (kind == TfKind::Segment ? 10u : 256u));
        // The linear colours are the 8-bit sRGB LUT colours: they round-trip to the bytes
        for (std::size_t q = 0; q < t.coloursLinear.size(); ++q) {
            const glm::dvec3 srgb =
                kind == TfKind::Segment ? tf.palette().ramp((q + 0.5) / 10.0) : tf.band()[q];
            for (int ch = 0; ch < 3; ++ch)
                CHECK(int(std::lround(255.f * linearToSrgb(t.coloursLinear[q][ch]))) ==
                      toByte(srgb[ch]));
        }
        std::uniform_real_distribution<double> U(-3.0, 33.0);
        int ties = 0;
        for (int k = 0; k < 20000; ++k) {
            const double x = k < 100 ? h.binLo(k % 10) : U(rng);  // include the bin edges
            const float v = t.normalise(float(x));
            CHECK(v == Approx(tf.normalise(float(x))).margin(1e-6));
            const int expect = tf.colourIndex(double(v));
            const int got = t.colourIndex(v);
            if (got != expect) {
                // Only at a float tie: the exact S_i + t m_i (or v P) is within 1e-6 of an integer
                const int i = std::min(int(double(v) * 10), 9);
                const double s = kind == TfKind::Frequency
                                     ? tf.starts()[i] + (double(v) * 10 - i) * tf.pixels()[i]
                                     : double(v) * (kind == TfKind::Linear ? 256 : 10);
                const double nearestEdge = kind == TfKind::Segment ? double(v) * 10 : s;
                CHECK(std::abs(nearestEdge - std::round(nearestEdge)) < 1e-6 * 256);
                CHECK(std::abs(got - expect) == 1);
                ++ties;
            }
            CHECK(t.weight(v) == Approx(tf.weight(double(v))).margin(1e-6));
            CHECK(t.valueAlpha(v) == Approx(tf.valueAlpha(double(v))).margin(1e-6));
        }
        CHECK(ties <= 100);
    }
}

TEST_CASE("CIELAB and the colour metrics", "[tf]") {
    // Published D65 values: white (100, 0, 0), sRGB red (53.24, 80.09, 67.20),
    // sRGB blue (32.30, 79.19, -107.86)
    const glm::dvec3 white = srgbToLab({1, 1, 1}), red = srgbToLab({1, 0, 0}),
                     blue = srgbToLab({0, 0, 1});
    CHECK(white.x == Approx(100.0).margin(0.01));
    CHECK(white.y == Approx(0.0).margin(0.01));
    CHECK(white.z == Approx(0.0).margin(0.01));
    CHECK(red.x == Approx(53.24).margin(0.02));
    CHECK(red.y == Approx(80.09).margin(0.02));
    CHECK(red.z == Approx(67.20).margin(0.02));
    CHECK(blue.z == Approx(-107.86).margin(0.03));
    CHECK(srgbToLab({0, 0, 0}).x == Approx(0.0).margin(1e-9));
    CHECK(deltaE76({1, 1, 1}, {0, 0, 0}) == Approx(100.0).margin(0.01));
    CHECK(deltaE76({0.3, 0.6, 0.2}, {0.3, 0.6, 0.2}) == 0.0);

    // Concentrated data: 80 % of the values in [0, 1), the rest spread to 10
    std::vector<float> x;
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> dense(0.f, 1.f), wide(1.f, 10.f);
    for (int k = 0; k < 20000; ++k) x.push_back(k % 5 == 0 ? wide(rng) : dense(rng));
    x.push_back(0.f);
    x.push_back(10.f);
    x.push_back(std::nanf(""));
    const ValueSource src = memorySource(x);
    const ValueStats st = scanValues(src);
    const Histogram h = buildHistogram(src, st.min, st.max, 10);
    CHECK(h.blank == 1);
    const TransferFunction seg(TfKind::Segment, h, paperPalette(), 256);
    const TransferFunction lin(TfKind::Linear, h, paperPalette(), 256);
    const TransferFunction freq(TfKind::Frequency, h, paperPalette(), 256);
    const auto m = computeColourMetrics({&seg, &lin, &freq}, src, st);
    REQUIRE(m.size() == 3);
    CHECK(m[0].topBin == 0);
    CHECK(m[0].topBinCount == h.counts[0]);
    CHECK(m[0].distinctColoursTopBin == 1);
    CHECK(m[1].distinctColoursTopBin <= 26);
    CHECK(m[2].distinctColoursTopBin > 150);  // ~ 0.81 * 256 pixels for bin 0
    CHECK(m[2].distinctColoursTopBin <= freq.pixels()[0]);
    CHECK(m[2].meanDeltaE > m[1].meanDeltaE);
    CHECK(m[1].meanDeltaE > 0.0);
    REQUIRE(m[2].percentileValues.size() == 99);
    CHECK(m[2].percentileValues[49] < 1.0);  // the median sits in the dense range
}
