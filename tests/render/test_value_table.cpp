// The one-pass ValueTable against the multi-pass scanValues / buildHistogram / percentiles:
// exactly equal results (the TF set-up switched to the table; its numbers must not move).
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "geometry/error.h"
#include "render/histogram.h"
#include "src/io/dataset.h"
#include "src/tf_setup.h"

using namespace lakecast;

namespace {

ValueSource stepsSource(const std::vector<std::vector<float>> &steps) {
    return ValueSource{int(steps.size()), [steps](int t) { return steps[std::size_t(t)]; }};
}

// Counts the reads, to show the table reads each step exactly once
struct CountingSource {
    ValueSource inner;
    std::shared_ptr<int> reads = std::make_shared<int>(0);
    ValueSource source() const {
        auto in = inner;
        auto r = reads;
        return ValueSource{inner.steps, [in, r](int t) {
                               ++*r;
                               return in.read(t);
                           }};
    }
};

void checkSameStats(const ValueStats &a, const ValueStats &b) {
    CHECK(a.min == b.min);
    CHECK(a.max == b.max);
    CHECK(a.valid == b.valid);
    CHECK(a.blank == b.blank);
    CHECK(a.minPositive == b.minPositive);
    CHECK(a.nonPositive == b.nonPositive);
}

void checkSameHistogram(const Histogram &a, const Histogram &b) {
    CHECK(a.lo == b.lo);
    CHECK(a.hi == b.hi);
    CHECK(a.counts == b.counts);
    CHECK(a.blank == b.blank);
    CHECK(a.below == b.below);
    CHECK(a.above == b.above);
    CHECK(a.nonPositive == b.nonPositive);
    CHECK(a.scale == b.scale);
}

// Everything the TF set-up asks of a scope, both ways
void checkTableEqualsMultiPass(const ValueSource &src) {
    CountingSource counted{src};
    const ValueTable table = ValueTable::scan(counted.source());
    REQUIRE(table.complete());
    CHECK(*counted.reads == src.steps);  // one pass
    const ValueStats s = scanValues(src);
    checkSameStats(table.stats(), s);
    const std::vector<double> ps{0, 0.5, 1, 2.5, 5, 25, 50, 73.3, 95, 99, 99.9, 100};
    const std::vector<double> a = table.percentiles(ps), b = percentiles(src, s, ps);
    for (std::size_t i = 0; i < ps.size(); ++i) {
        CAPTURE(ps[i]);
        CHECK(a[i] == b[i]);
    }
    for (const char *range : {"minmax", "p1:p99", "min:p95", "p5:max", "10:30"}) {
        CAPTURE(range);
        const RangeSpec spec = RangeSpec::parse(range);
        const ResolvedRange r1 = resolveRange(spec, table), r2 = resolveRange(spec, src, s);
        CHECK(r1.lo == r2.lo);
        CHECK(r1.hi == r2.hi);
        for (int bins : {1, 7, 10, 256})
            checkSameHistogram(table.histogram(r1.lo, r1.hi, bins),
                               buildHistogram(src, r2.lo, r2.hi, bins));
    }
    if (s.minPositive > 0.0) {
        const ResolvedRange r1 = resolveRange(RangeSpec{}, table, ValueScale::Log);
        const ResolvedRange r2 = resolveRange(RangeSpec{}, src, s, ValueScale::Log);
        CHECK(r1.lo == r2.lo);
        checkSameHistogram(table.histogram(r1.lo, r1.hi, 10, ValueScale::Log),
                           buildHistogram(src, r2.lo, r2.hi, 10, ValueScale::Log));
    }
}

}  // namespace

TEST_CASE("ValueTable: one pass equals the multi-pass statistics, histograms, percentiles",
          "[tf]") {
    std::mt19937 rng(11);
    std::vector<std::vector<float>> steps;
    for (int t = 0; t < 5; ++t) {
        std::vector<float> v;
        for (int k = 0; k < 4000; ++k) {
            // ties, a tail, blanks, negatives, both zeros, infinities (blank)
            float x = std::round(std::gamma_distribution<float>(2.f, 3.f)(rng) * 100.f) / 100.f;
            if (k % 97 == 0) x = std::nanf("");
            if (k % 89 == 0) x = -x;
            if (k % 301 == 0) x = 0.f;
            if (k % 307 == 0) x = -0.f;
            if (k % 503 == 0) x = INFINITY;
            if (k % 1001 == 0) x = 500.f + float(t);
            v.push_back(x);
        }
        steps.push_back(v);
    }
    checkTableEqualsMultiPass(stepsSource(steps));
    // Constant and single-value scopes
    checkTableEqualsMultiPass(stepsSource({{3.f, 3.f, NAN}, {3.f}}));
    // Too many distinct values for the cap: incomplete, the caller falls back
    CHECK_FALSE(ValueTable::scan(stepsSource(steps), 100).complete());
    // No valid value
    const ValueTable none = ValueTable::scan(stepsSource({{NAN, NAN}}));
    REQUIRE(none.complete());
    CHECK(none.stats().valid == 0);
    CHECK(none.stats().blank == 2);
    CHECK_THROWS_AS(none.percentiles({50}), Error);
}

TEST_CASE("ValueTable on the demo series equals the multi-pass TF set-up exactly", "[tf]") {
    const Dataset data = Dataset::open(LAKECAST_SOURCE_DIR "/data/demo/chaohu_chla.nc");
    const ValueSource src = datasetSource(data, "series", 0);
    REQUIRE(src.steps == data.timeCount());
    checkTableEqualsMultiPass(src);
    // The TF set-up (now one pass) against the old recipe, for the default and a
    // percentile range
    for (const char *range : {"minmax", "p2:p98"}) {
        CAPTURE(range);
        TfSettings settings;
        settings.range = range;
        const TfSetup setup = buildTfSetup(data, settings);
        const ValueStats s = scanValues(src);
        const ResolvedRange r = resolveRange(RangeSpec::parse(range), src, s);
        checkSameStats(setup.stats, s);
        checkSameHistogram(setup.histogram, buildHistogram(src, r.lo, r.hi, settings.bins));
    }
}
