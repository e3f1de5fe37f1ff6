// histogram.h -- value ranges, percentiles and the bin histogram F_i of docs/method.md §3, over
// a series of time steps streamed one at a time.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace lakecast {

/// A scope of values read one time step at a time (memory bounded by one step):
/// read(t) for t in [0, steps) returns that step's values, NaN (or +-inf) = blank.
/// A one-frame scope is a ValueSource with steps = 1.
struct ValueSource {
    int steps = 0;
    std::function<std::vector<float>(int)> read;
};

/// A ValueSource over values held in memory (tests, one frame already read).
ValueSource memorySource(std::vector<float> values);

/// Valid (finite) values in a scope.
struct ValueStats {
    double min = 0.0, max = 0.0;
    std::uint64_t valid = 0, blank = 0;
    double minPositive = 0.0;       // the smallest valid value > 0 (0 if there is none)
    std::uint64_t nonPositive = 0;  // valid values <= 0
};
ValueStats scanValues(const ValueSource &source);

/// docs/method.md §3: v = clamp((x - lo)/(hi - lo), 0, 1), or 0.5 when hi == lo.
inline double normaliseValue(double x, double lo, double hi) {
    if (!(hi > lo)) return 0.5;
    const double v = (x - lo) / (hi - lo);
    return v < 0.0 ? 0.0 : (v > 1.0 ? 1.0 : v);
}
/// The value scale of docs/method.md §3: linear (the default), or log (`--scale log`):
/// v = (ln x - ln lo)/(ln hi - ln lo), clamped to [0, 1]; x <= 0 maps to v = 0.
enum class ValueScale { Linear, Log };
std::string toString(ValueScale s);
/// "linear" | "log"; throws lakecast::Error naming --scale.
ValueScale parseValueScale(const std::string &text);

/// normaliseValue on the given scale (lo > 0 for the log scale).
inline double normaliseValue(double x, double lo, double hi, ValueScale scale) {
    if (scale == ValueScale::Linear) return normaliseValue(x, lo, hi);
    if (!(x > 0.0)) return 0.0;
    if (!(hi > lo)) return 0.5;
    const double v = (std::log(x) - std::log(lo)) / (std::log(hi) - std::log(lo));
    return v < 0.0 ? 0.0 : (v > 1.0 ? 1.0 : v);
}

/// docs/method.md §3: bin(v) = min(floor(v*N), N-1) for v in [0, 1].
inline int binOf(double v, int bins) {
    const int i = int(v * double(bins));
    return i < bins - 1 ? (i < 0 ? 0 : i) : bins - 1;
}

/// F_i = number of valid voxels with bin(v) = i over a scope, for the range [lo, hi].
/// Values outside the range are clamped into the end bins (v is clamped), and also
/// counted in below / above for information.
struct Histogram {
    double lo = 0.0, hi = 1.0;
    std::vector<std::uint64_t> counts;   // N entries
    std::uint64_t blank = 0;             // blank voxels met (not in counts)
    std::uint64_t below = 0, above = 0;  // valid voxels outside [lo, hi] (in counts)
    ValueScale scale = ValueScale::Linear;
    std::uint64_t nonPositive = 0;  // log scale: valid voxels <= 0 (in counts, bin 0)

    int bins() const { return int(counts.size()); }
    std::uint64_t total() const;
    /// v of a raw value on this histogram's range and scale.
    double normalise(double x) const { return normaliseValue(x, lo, hi, scale); }
    /// The raw value at normalised v: lo + v (hi - lo), or lo (hi/lo)^v on the log scale.
    double valueAt(double v) const;
    /// Bin edges in data units: lo + i*(hi - lo)/N (binHi(N-1) = hi); on the log scale
    /// lo (hi/lo)^(i/N).
    double binLo(int i) const;
    double binHi(int i) const;
    /// The bin with the largest count (the lowest such i on ties).
    int mostPopulatedBin() const;
    bool constant() const { return !(hi > lo); }
};
std::ostream &operator<<(std::ostream &os, const Histogram &h);

/// Streaming accumulation, one step at a time.
class HistogramAccumulator {
  public:
    /// The log scale needs lo > 0 (lakecast::Error otherwise).
    HistogramAccumulator(double lo, double hi, int bins, ValueScale scale = ValueScale::Linear);
    void add(const float *values, std::size_t count);
    const Histogram &histogram() const { return m_hist; }

  private:
    Histogram m_hist;
};

/// Histogram of a whole scope. Throws lakecast::Error if bins < 1 or lo > hi.
Histogram buildHistogram(const ValueSource &source, double lo, double hi, int bins,
                         ValueScale scale = ValueScale::Linear);

/// Exact percentiles of the valid values of a scope (p in [0, 100]), with linear
/// interpolation between order statistics: with n values sorted x_0..x_{n-1},
/// h = (n-1) p/100, P(p) = x_floor(h) + (h - floor(h)) (x_floor(h)+1 - x_floor(h))
/// (numpy's default). Method, memory bounded by one step plus a fixed table: pass 1 a
/// fine histogram of 2^20 bins over [min, max] finds the fine bin holding each needed
/// order statistic; pass 2 collects the distinct values (with multiplicities) of only
/// those fine bins and reads the order statistics off exactly. `stats` must come from
/// scanValues(source). Throws lakecast::Error if the scope has no valid value.
std::vector<double> percentiles(const ValueSource &source, const ValueStats &stats,
                                const std::vector<double> &ps);

/// A range request: each end is automatic (min or max), a number, or a percentile.
/// Text forms: "" or "auto" (min:max), "LO:HI", "p1:p99", mixed "0:p99", "min:p95".
struct RangeSpec {
    enum class End { Auto, Value, Percentile };
    End loKind = End::Auto, hiKind = End::Auto;
    double loValue = 0.0, hiValue = 0.0;  // a number, or a percentile in [0, 100]

    /// Throws lakecast::Error naming `optionName` on malformed text.
    static RangeSpec parse(const std::string &text, const std::string &optionName = "--range");
    bool usesPercentiles() const { return loKind == End::Percentile || hiKind == End::Percentile; }
};

/// Resolves a RangeSpec over a scope; throws lakecast::Error if lo > hi results.
struct ResolvedRange {
    double lo = 0.0, hi = 0.0;
};
/// On the log scale the automatic lo is stats.minPositive, and a lo <= 0 (explicit or a
/// percentile) is an error naming the option.
ResolvedRange resolveRange(const RangeSpec &spec, const ValueSource &source,
                           const ValueStats &stats, ValueScale scale = ValueScale::Linear);

}  // namespace lakecast
