#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "geometry/error.h"
#include "render/histogram.h"

using namespace lakecast;

namespace {

// A multi-step source over fixed per-step arrays (exercises the streaming passes).
ValueSource stepsSource(std::vector<std::vector<float>> steps) {
    auto shared = std::make_shared<std::vector<std::vector<float>>>(std::move(steps));
    return ValueSource{int(shared->size()), [shared](int t) { return (*shared)[t]; }};
}

double numpyPercentile(std::vector<double> x, double p) {
    std::sort(x.begin(), x.end());
    const double h = double(x.size() - 1) * p / 100.0;
    const auto lo = std::size_t(std::floor(h));
    const auto hi = std::min(lo + 1, x.size() - 1);
    return x[lo] + (h - std::floor(h)) * (x[hi] - x[lo]);
}

}  // namespace

TEST_CASE("normalisation and bin index follow docs/method.md §3", "[tf]") {
    CHECK(normaliseValue(5.0, 0.0, 10.0) == 0.5);
    CHECK(normaliseValue(-1.0, 0.0, 10.0) == 0.0);
    CHECK(normaliseValue(11.0, 0.0, 10.0) == 1.0);
    CHECK(normaliseValue(3.0, 3.0, 3.0) == 0.5);  // constant field
    CHECK(binOf(0.0, 10) == 0);
    CHECK(binOf(0.0999, 10) == 0);
    CHECK(binOf(0.1, 10) == 1);
    CHECK(binOf(0.95, 10) == 9);
    CHECK(binOf(1.0, 10) == 9);  // the top edge belongs to the last bin
}

TEST_CASE("histogram counts valid voxels per bin, streamed step by step", "[tf]") {
    const float nan = std::nanf("");
    // Range [0, 10], 5 bins of width 2
    auto src = stepsSource({{0.f, 1.f, 2.f, nan, 9.99f}, {10.f, 4.5f, INFINITY, -3.f, 12.f}});
    const ValueStats s = scanValues(src);
    CHECK(s.valid == 8);
    CHECK(s.blank == 2);
    CHECK(s.min == -3.0);
    CHECK(s.max == 12.0);
    const Histogram h = buildHistogram(src, 0.0, 10.0, 5);
    // bins: 0 -> {0, 1, -3}, 1 -> {2}, 2 -> {4.5}, 4 -> {9.99, 10, 12}
    CHECK(h.counts == std::vector<std::uint64_t>{3, 1, 1, 0, 3});
    CHECK(h.total() == 8);
    CHECK(h.blank == 2);
    CHECK(h.below == 1);
    CHECK(h.above == 1);
    CHECK(h.binLo(1) == 2.0);
    CHECK(h.binHi(4) == 10.0);
    CHECK(h.mostPopulatedBin() == 0);  // tie 0 vs 4 goes to the lower bin
    SECTION("bad arguments are input errors") {
        CHECK_THROWS_AS(buildHistogram(src, 0.0, 10.0, 0), Error);
        CHECK_THROWS_AS(buildHistogram(src, 5.0, 1.0, 10), Error);
    }
}

TEST_CASE("a constant field puts every voxel at v = 0.5", "[tf]") {
    auto src = memorySource(std::vector<float>(100, 7.f));
    const Histogram h = buildHistogram(src, 7.0, 7.0, 10);
    CHECK(h.constant());
    CHECK(h.counts[5] == 100);
    CHECK(h.total() == 100);
}

TEST_CASE("percentiles are exact order statistics with linear interpolation", "[tf]") {
    std::mt19937 rng(7);
    std::vector<std::vector<float>> steps;
    std::vector<double> all;
    for (int t = 0; t < 4; ++t) {
        std::vector<float> v;
        for (int k = 0; k < 5000; ++k) {
            // concentrated values with many ties, a long tail and blanks
            float x = std::round(std::gamma_distribution<float>(2.f, 3.f)(rng) * 100.f) / 100.f;
            if (k % 97 == 0) x = std::nanf("");
            if (k % 1001 == 0) x = 500.f + float(t);
            v.push_back(x);
            if (std::isfinite(x)) all.push_back(x);
        }
        steps.push_back(v);
    }
    auto src = stepsSource(steps);
    const ValueStats s = scanValues(src);
    REQUIRE(s.valid == all.size());
    const std::vector<double> ps{0, 0.5, 1, 2.5, 25, 50, 73.3, 99, 99.9, 100};
    const auto got = percentiles(src, s, ps);
    for (std::size_t i = 0; i < ps.size(); ++i) {
        CAPTURE(ps[i]);
        CHECK(got[i] == Approx(numpyPercentile(all, ps[i])).epsilon(1e-12));
    }
    CHECK(got.front() == s.min);
    CHECK(got.back() == s.max);
}

TEST_CASE("range specifications", "[tf]") {
    auto src = memorySource({0.f, 1.f, 2.f, 3.f, 4.f, 5.f, 6.f, 7.f, 8.f, 9.f, 10.f});
    const ValueStats s = scanValues(src);
    auto resolved = [&](const std::string &t) { return resolveRange(RangeSpec::parse(t), src, s); };
    CHECK(resolved("").lo == 0.0);
    CHECK(resolved("auto").hi == 10.0);
    CHECK(resolved("2:8").lo == 2.0);
    CHECK(resolved("-2.5:8").lo == -2.5);
    CHECK(resolved("p10:p90").lo == Approx(1.0));
    CHECK(resolved("p10:p90").hi == Approx(9.0));
    CHECK(resolved("min:p50").hi == Approx(5.0));
    CHECK(resolved("p25:max").lo == Approx(2.5));
    for (const char *bad : {"5", "a:b", "p101:p99", "3:1", "1:2:3", "p:5", "1e999:2"}) {
        CAPTURE(bad);
        CHECK_THROWS_AS(RangeSpec::parse(bad), Error);
    }
    CHECK_THROWS_AS(resolved("p90:1"), Error);  // resolves to lo > hi
    const ValueStats none{};
    CHECK_THROWS_AS(resolveRange(RangeSpec{}, src, none), Error);
}
