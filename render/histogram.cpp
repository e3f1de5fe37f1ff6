// histogram.cpp -- streaming statistics, exact percentiles and the bin histogram.
#include "render/histogram.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "geometry/error.h"

namespace lakecast {

ValueSource memorySource(std::vector<float> values) {
    auto shared = std::make_shared<std::vector<float>>(std::move(values));
    return ValueSource{1, [shared](int) { return *shared; }};
}

ValueStats scanValues(const ValueSource &source) {
    ValueStats s;
    double mn = INFINITY, mx = -INFINITY, mnPos = INFINITY;
    for (int t = 0; t < source.steps; ++t) {
        const std::vector<float> values = source.read(t);
        for (float x : values) {
            if (!std::isfinite(x)) {
                ++s.blank;
                continue;
            }
            ++s.valid;
            mn = std::min(mn, double(x));
            mx = std::max(mx, double(x));
            if (x > 0.f)
                mnPos = std::min(mnPos, double(x));
            else
                ++s.nonPositive;
        }
    }
    if (s.valid > 0) {
        s.min = mn;
        s.max = mx;
        if (std::isfinite(mnPos)) s.minPositive = mnPos;
    }
    return s;
}

std::uint64_t Histogram::total() const {
    std::uint64_t n = 0;
    for (auto c : counts) n += c;
    return n;
}

std::string toString(ValueScale s) { return s == ValueScale::Log ? "log" : "linear"; }

ValueScale parseValueScale(const std::string &text) {
    if (text == "linear") return ValueScale::Linear;
    if (text == "log") return ValueScale::Log;
    throw Error("--scale '" + text + "': unknown value scale; available: linear, log");
}

double Histogram::valueAt(double v) const {
    if (scale == ValueScale::Log && lo > 0.0 && hi > 0.0) return lo * std::pow(hi / lo, v);
    return lo + (hi - lo) * v;
}

double Histogram::binLo(int i) const {
    if (i <= 0) return lo;
    if (scale == ValueScale::Log) return valueAt(double(i) / double(bins()));
    return lo + (hi - lo) * double(i) / double(bins());
}

double Histogram::binHi(int i) const {
    if (i >= bins() - 1) return hi;
    if (scale == ValueScale::Log) return valueAt(double(i + 1) / double(bins()));
    return lo + (hi - lo) * double(i + 1) / double(bins());
}

int Histogram::mostPopulatedBin() const {
    int best = 0;
    for (int i = 1; i < bins(); ++i)
        if (counts[i] > counts[best]) best = i;
    return best;
}

std::ostream &operator<<(std::ostream &os, const Histogram &h) {
    os << "Histogram{[" << h.lo << ", " << h.hi << "], counts:";
    for (auto c : h.counts) os << " " << c;
    return os << ", blank " << h.blank << ", below " << h.below << ", above " << h.above << "}";
}

HistogramAccumulator::HistogramAccumulator(double lo, double hi, int bins, ValueScale scale) {
    if (bins < 1) throw Error("--bins: expected at least 1 bin, found " + std::to_string(bins));
    if (!(lo <= hi) || !std::isfinite(lo) || !std::isfinite(hi)) {
        std::ostringstream ss;
        ss << "histogram range: expected finite lo <= hi, found [" << lo << ", " << hi << "]";
        throw Error(ss.str());
    }
    if (scale == ValueScale::Log && !(lo > 0.0)) {
        std::ostringstream ss;
        ss << "--scale log: the range's lo must be > 0, found " << lo;
        throw Error(ss.str());
    }
    m_hist.lo = lo;
    m_hist.hi = hi;
    m_hist.scale = scale;
    m_hist.counts.assign(std::size_t(bins), 0);
}

void HistogramAccumulator::addRepeated(float x, std::uint64_t count) {
    const int n = m_hist.bins();
    const double lo = m_hist.lo, hi = m_hist.hi;
    if (x < lo) m_hist.below += count;
    if (x > hi) m_hist.above += count;
    if (m_hist.scale == ValueScale::Log) {
        if (!(x > 0.f)) m_hist.nonPositive += count;
        m_hist.counts[std::size_t(binOf(normaliseValue(x, lo, hi, ValueScale::Log), n))] += count;
    } else {
        m_hist.counts[std::size_t(binOf(normaliseValue(x, lo, hi), n))] += count;
    }
}

void HistogramAccumulator::add(const float *values, std::size_t count) {
    const int n = m_hist.bins();
    const double lo = m_hist.lo, hi = m_hist.hi;
    for (std::size_t k = 0; k < count; ++k) {
        const float x = values[k];
        if (!std::isfinite(x)) {
            ++m_hist.blank;
            continue;
        }
        if (x < lo) ++m_hist.below;
        if (x > hi) ++m_hist.above;
        if (m_hist.scale == ValueScale::Log) {
            if (!(x > 0.f)) ++m_hist.nonPositive;
            ++m_hist.counts[std::size_t(binOf(normaliseValue(x, lo, hi, ValueScale::Log), n))];
        } else {
            ++m_hist.counts[std::size_t(binOf(normaliseValue(x, lo, hi), n))];
        }
    }
}

Histogram buildHistogram(const ValueSource &source, double lo, double hi, int bins,
                         ValueScale scale) {
    HistogramAccumulator acc(lo, hi, bins, scale);
    for (int t = 0; t < source.steps; ++t) {
        const std::vector<float> values = source.read(t);
        acc.add(values.data(), values.size());
    }
    return acc.histogram();
}

// ---------------------------------------------------------------------------------
// Exact percentiles

std::vector<double> percentiles(const ValueSource &source, const ValueStats &stats,
                                const std::vector<double> &ps) {
    if (stats.valid == 0) throw Error("percentiles: the data has no valid (finite) value");
    for (double p : ps)
        if (!(p >= 0.0 && p <= 100.0)) {
            std::ostringstream ss;
            ss << "percentile " << p << ": expected a value in [0, 100]";
            throw Error(ss.str());
        }
    const std::uint64_t n = stats.valid;
    std::vector<double> out(ps.size(), stats.min);
    if (!(stats.max > stats.min)) return out;  // constant: every percentile is the value

    // Order statistics needed: floor(h) and floor(h) + 1 for each p
    std::vector<std::uint64_t> ranks;
    for (double p : ps) {
        const double h = double(n - 1) * p / 100.0;
        const auto r = std::uint64_t(std::floor(h));
        ranks.push_back(r);
        ranks.push_back(std::min(r + 1, n - 1));
    }

    // Pass 1: fine histogram over [min, max]; the fine bin is monotone in x
    constexpr int kFine = 1 << 20;
    const double mn = stats.min, scale = double(kFine) / (stats.max - stats.min);
    auto fineBin = [&](double x) { return std::min(int((x - mn) * scale), kFine - 1); };
    std::vector<std::uint64_t> fine(kFine, 0);
    for (int t = 0; t < source.steps; ++t) {
        const std::vector<float> values = source.read(t);
        for (float x : values)
            if (std::isfinite(x)) ++fine[std::size_t(fineBin(x))];
    }
    std::vector<std::uint64_t> before(kFine + 1, 0);  // values in fine bins < b
    for (int b = 0; b < kFine; ++b) before[b + 1] = before[b] + fine[b];
    auto binOfRank = [&](std::uint64_t r) {
        return int(std::upper_bound(before.begin(), before.end(), r) - before.begin()) - 1;
    };

    // Pass 2: distinct values (with multiplicity) of the needed fine bins only
    std::unordered_map<int, std::map<float, std::uint64_t>> needed;
    for (auto r : ranks) needed[binOfRank(r)];
    for (int t = 0; t < source.steps; ++t) {
        const std::vector<float> values = source.read(t);
        for (float x : values) {
            if (!std::isfinite(x)) continue;
            auto it = needed.find(fineBin(x));
            if (it != needed.end()) ++it->second[x];
        }
    }
    auto orderStatistic = [&](std::uint64_t r) {
        const int b = binOfRank(r);
        std::uint64_t k = r - before[b];
        for (const auto &[value, mult] : needed[b]) {
            if (k < mult) return double(value);
            k -= mult;
        }
        return stats.max;  // unreachable when the passes saw the same data
    };
    for (std::size_t i = 0; i < ps.size(); ++i) {
        const double h = double(n - 1) * ps[i] / 100.0;
        const double f = h - std::floor(h);
        const double a = orderStatistic(ranks[2 * i]), b = orderStatistic(ranks[2 * i + 1]);
        out[i] = a + f * (b - a);
    }
    return out;
}

// ---------------------------------------------------------------------------------
// Range specification

namespace {

RangeSpec::End parseEnd(const std::string &text, double &value, bool isLo,
                        const std::string &optionName, const std::string &whole) {
    auto bad = [&](const std::string &why) {
        return Error(optionName + " '" + whole + "': " + why +
                     "; expected LO:HI with each end a number, a percentile 'pN' (0..100), "
                     "or '" +
                     std::string(isLo ? "min" : "max") + "' (e.g. 0:40, p1:p99, min:p95)");
    };
    if (text.empty() || text == (isLo ? "min" : "max") || text == "auto")
        return RangeSpec::End::Auto;
    const bool pct = text[0] == 'p' || text[0] == 'P';
    const std::string num = pct ? text.substr(1) : text;
    const char *b = num.c_str();
    char *e = nullptr;
    errno = 0;
    const double x = std::strtod(b, &e);
    if (num.empty() || e == b || *e != '\0' || errno != 0 || !std::isfinite(x))
        throw bad("'" + text + "' is not a number");
    if (pct && !(x >= 0.0 && x <= 100.0)) throw bad("percentile '" + text + "' is outside 0..100");
    value = x;
    return pct ? RangeSpec::End::Percentile : RangeSpec::End::Value;
}

}  // namespace

RangeSpec RangeSpec::parse(const std::string &text, const std::string &optionName) {
    RangeSpec s;
    if (text.empty() || text == "auto" || text == "minmax") return s;
    // A ':' separates the ends; a leading '-' belongs to the number
    const auto colon = text.find(':');
    if (colon == std::string::npos || text.find(':', colon + 1) != std::string::npos)
        throw Error(optionName + " '" + text +
                    "': expected LO:HI (e.g. 0:40, p1:p99, min:p95) or 'auto'");
    s.loKind = parseEnd(text.substr(0, colon), s.loValue, true, optionName, text);
    s.hiKind = parseEnd(text.substr(colon + 1), s.hiValue, false, optionName, text);
    if (s.loKind == s.hiKind && s.loKind != End::Auto && s.loValue > s.hiValue)
        throw Error(optionName + " '" + text + "': LO is greater than HI");
    return s;
}

namespace {

ResolvedRange resolveRangeWith(
    const RangeSpec &spec, const ValueStats &stats, ValueScale scale,
    const std::function<std::vector<double>(const std::vector<double> &)> &percentilesOf) {
    if (stats.valid == 0) throw Error("range: the data has no valid (finite) value");
    std::vector<double> ps;
    if (spec.loKind == RangeSpec::End::Percentile) ps.push_back(spec.loValue);
    if (spec.hiKind == RangeSpec::End::Percentile) ps.push_back(spec.hiValue);
    const std::vector<double> pv = ps.empty() ? std::vector<double>{} : percentilesOf(ps);
    std::size_t next = 0;
    auto resolve = [&](RangeSpec::End kind, double value, double automatic) {
        switch (kind) {
            case RangeSpec::End::Auto:
                return automatic;
            case RangeSpec::End::Value:
                return value;
            case RangeSpec::End::Percentile:
                return pv[next++];
        }
        return automatic;
    };
    const bool log = scale == ValueScale::Log;
    if (log && !(stats.minPositive > 0.0))
        throw Error("--scale log: the data has no positive value (min " +
                    std::to_string(stats.min) + ", max " + std::to_string(stats.max) + ")");
    ResolvedRange r;
    r.lo = resolve(spec.loKind, spec.loValue, log ? stats.minPositive : stats.min);
    r.hi = resolve(spec.hiKind, spec.hiValue, stats.max);
    if (log && !(r.lo > 0.0)) {
        std::ostringstream ss;
        ss << "--range: lo = " << r.lo << " with --scale log; the log scale needs lo > 0 (give a "
           << "positive lo, or leave it automatic: the smallest positive value, "
           << stats.minPositive << ")";
        throw Error(ss.str());
    }
    if (r.lo > r.hi) {
        std::ostringstream ss;
        ss << "--range: resolves to lo = " << r.lo << " > hi = " << r.hi << " (data min "
           << stats.min << ", max " << stats.max << ")";
        throw Error(ss.str());
    }
    return r;
}

}  // namespace

ResolvedRange resolveRange(const RangeSpec &spec, const ValueSource &source,
                           const ValueStats &stats, ValueScale scale) {
    return resolveRangeWith(spec, stats, scale, [&](const std::vector<double> &ps) {
        return percentiles(source, stats, ps);
    });
}

ResolvedRange resolveRange(const RangeSpec &spec, const ValueTable &table, ValueScale scale) {
    if (!table.complete()) throw std::logic_error("resolveRange: incomplete ValueTable");
    return resolveRangeWith(spec, table.stats(), scale,
                            [&](const std::vector<double> &ps) { return table.percentiles(ps); });
}

// ---------------------------------------------------------------------------------
// ValueTable: one pass

namespace {

// Order-preserving map of a float's bits to an unsigned key (finite values; -0 -> +0)
inline std::uint32_t orderedKey(float x) {
    if (x == 0.f) x = 0.f;
    std::uint32_t b;
    std::memcpy(&b, &x, 4);
    return (b & 0x80000000u) ? ~b : (b | 0x80000000u);
}
inline float keyValue(std::uint32_t k) {
    const std::uint32_t b = (k & 0x80000000u) ? (k & 0x7fffffffu) : ~k;
    float x;
    std::memcpy(&x, &b, 4);
    return x;
}

// LSD radix sort of 32-bit keys, two 16-bit digits
void radixSort(std::vector<std::uint32_t> &keys, std::vector<std::uint32_t> &tmp) {
    tmp.resize(keys.size());
    std::vector<std::uint32_t> count(65537);
    for (int shift : {0, 16}) {
        std::fill(count.begin(), count.end(), 0u);
        for (std::uint32_t k : keys) ++count[((k >> shift) & 0xffffu) + 1];
        for (std::size_t i = 1; i < count.size(); ++i) count[i] += count[i - 1];
        for (std::uint32_t k : keys) tmp[count[(k >> shift) & 0xffffu]++] = k;
        keys.swap(tmp);
    }
}

}  // namespace

ValueTable ValueTable::scan(const ValueSource &source, std::size_t maxDistinct) {
    ValueTable t;
    std::vector<std::uint32_t> tableKeys;  // distinct, ascending
    std::vector<std::uint64_t> tableCounts;
    std::vector<std::uint32_t> keys, tmp, mergedKeys;
    std::vector<std::uint64_t> mergedCounts;
    ValueStats &s = t.m_stats;
    for (int step = 0; step < source.steps; ++step) {
        const std::vector<float> values = source.read(step);
        // Default cap: as many distinct values as one step has voxels (memory stays a small
        // multiple of one step, whatever the series' length), within [2^12, 2^23]
        if (maxDistinct == 0)
            maxDistinct =
                std::clamp<std::size_t>(values.size(), std::size_t(1) << 12, std::size_t(1) << 23);
        keys.clear();
        keys.reserve(values.size());
        for (float x : values) {
            if (!std::isfinite(x)) {
                ++s.blank;
                continue;
            }
            keys.push_back(orderedKey(x));
        }
        s.valid += keys.size();
        radixSort(keys, tmp);
        // Merge the step's sorted keys (run-length) into the table
        mergedKeys.clear();
        mergedCounts.clear();
        std::size_t a = 0, b = 0;
        while (a < tableKeys.size() || b < keys.size()) {
            if (b >= keys.size() || (a < tableKeys.size() && tableKeys[a] < keys[b])) {
                mergedKeys.push_back(tableKeys[a]);
                mergedCounts.push_back(tableCounts[a]);
                ++a;
                continue;
            }
            const std::uint32_t k = keys[b];
            std::uint64_t c = 0;
            while (b < keys.size() && keys[b] == k) ++b, ++c;
            if (a < tableKeys.size() && tableKeys[a] == k) c += tableCounts[a++];
            mergedKeys.push_back(k);
            mergedCounts.push_back(c);
        }
        tableKeys.swap(mergedKeys);
        tableCounts.swap(mergedCounts);
        if (tableKeys.size() > maxDistinct) return t;  // incomplete: too many distinct values
    }
    t.m_values.resize(tableKeys.size());
    t.m_cumulative.resize(tableKeys.size());
    std::uint64_t run = 0;
    for (std::size_t i = 0; i < tableKeys.size(); ++i) {
        t.m_values[i] = keyValue(tableKeys[i]);
        run += tableCounts[i];
        t.m_cumulative[i] = run;
    }
    if (s.valid > 0) {
        s.min = t.m_values.front();
        s.max = t.m_values.back();
        // The first value > 0, and the count of values <= 0
        const auto firstPositive = std::upper_bound(t.m_values.begin(), t.m_values.end(), 0.f);
        const std::size_t i = std::size_t(firstPositive - t.m_values.begin());
        if (i < t.m_values.size()) s.minPositive = t.m_values[i];
        s.nonPositive = i == 0 ? 0 : t.m_cumulative[i - 1];
    }
    t.m_complete = true;
    return t;
}

Histogram ValueTable::histogram(double lo, double hi, int bins, ValueScale scale) const {
    if (!m_complete) throw std::logic_error("ValueTable::histogram: incomplete table");
    HistogramAccumulator acc(lo, hi, bins, scale);
    std::uint64_t previous = 0;
    for (std::size_t i = 0; i < m_values.size(); ++i) {
        acc.addRepeated(m_values[i], m_cumulative[i] - previous);
        previous = m_cumulative[i];
    }
    Histogram h = acc.histogram();
    h.blank = m_stats.blank;
    return h;
}

std::vector<double> ValueTable::percentiles(const std::vector<double> &ps) const {
    if (!m_complete) throw std::logic_error("ValueTable::percentiles: incomplete table");
    if (m_stats.valid == 0) throw Error("percentiles: the data has no valid (finite) value");
    for (double p : ps)
        if (!(p >= 0.0 && p <= 100.0)) {
            std::ostringstream ss;
            ss << "percentile " << p << ": expected a value in [0, 100]";
            throw Error(ss.str());
        }
    const std::uint64_t n = m_stats.valid;
    std::vector<double> out(ps.size(), m_stats.min);
    if (!(m_stats.max > m_stats.min)) return out;
    auto orderStatistic = [&](std::uint64_t r) {  // the value of rank r (0-based)
        const auto it = std::upper_bound(m_cumulative.begin(), m_cumulative.end(), r);
        return double(m_values[std::size_t(it - m_cumulative.begin())]);
    };
    for (std::size_t i = 0; i < ps.size(); ++i) {
        const double h = double(n - 1) * ps[i] / 100.0;
        const auto r = std::uint64_t(std::floor(h));
        const double f = h - std::floor(h);
        const double a = orderStatistic(r), b = orderStatistic(std::min(r + 1, n - 1));
        out[i] = a + f * (b - a);
    }
    return out;
}

}  // namespace lakecast
