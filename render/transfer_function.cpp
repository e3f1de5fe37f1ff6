// transfer_function.cpp -- segment / linear / frequency TFs, the LUT, JSON and baking.
#include "render/transfer_function.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <sstream>

#include "geometry/error.h"
#include "render/framebuffer.h"

namespace lakecast {

std::string toString(TfKind kind) {
    switch (kind) {
        case TfKind::Segment:
            return "segment";
        case TfKind::Linear:
            return "linear";
        case TfKind::Frequency:
            return "frequency";
    }
    return "?";
}

TfKind parseTfKind(const std::string &text) {
    if (text == "segment") return TfKind::Segment;
    if (text == "linear") return TfKind::Linear;
    if (text == "frequency") return TfKind::Frequency;
    throw Error("--tf '" + text +
                "': unknown transfer function; available: segment, linear, frequency");
}

std::vector<int> allocatePixels(const std::vector<std::uint64_t> &counts, int levels) {
    const std::size_t n = counts.size();
    std::vector<int> m(n, 0);
    std::uint64_t total = 0;
    for (auto c : counts) total += c;
    if (total == 0 || levels <= 0) return m;
    if (levels > kMaxLevels || total >= (std::uint64_t(1) << 47))
        throw Error("pixel allocation: too many levels or voxels for exact arithmetic");
    // P F_i = m_i sum F + r_i exactly (P <= 2^16 and sum F < 2^47 keep this in 64 bits)
    std::vector<std::uint64_t> rem(n);
    std::uint64_t given = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint64_t prod = std::uint64_t(levels) * counts[i];
        m[i] = int(prod / total);
        rem[i] = std::uint64_t(prod % total);
        given += std::uint64_t(m[i]);
    }
    // The remaining pixels go one each to the largest remainders, ties to the lower i
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return rem[a] > rem[b]; });
    for (std::uint64_t k = 0; k < std::uint64_t(levels) - given; ++k) ++m[order[k]];
    return m;
}

std::vector<int> allocatePixelsWithFloor(const std::vector<std::uint64_t> &counts, int levels,
                                         int minLevels) {
    if (minLevels == 0) return allocatePixels(counts, levels);
    std::int64_t n = 0;
    for (auto c : counts) n += c > 0 ? 1 : 0;
    if (minLevels < 0 || std::int64_t(minLevels) * n > std::int64_t(levels))
        throw Error(
            "--min-levels " + std::to_string(minLevels) + ": " +
            (minLevels < 0
                 ? std::string("expected K >= 0")
                 : "K = " + std::to_string(minLevels) +
                       " levels for each of the n = " + std::to_string(n) +
                       " non-empty bins need K*n = " + std::to_string(std::int64_t(minLevels) * n) +
                       " pixels, more than the P = " + std::to_string(levels) + " colour levels"));
    std::vector<int> m = allocatePixels(counts, levels - int(std::int64_t(minLevels) * n));
    for (std::size_t i = 0; i < counts.size(); ++i)
        if (counts[i] > 0) m[i] += minLevels;
    return m;
}

void toLogValues(std::vector<float> &values, double lo) {
    const float floorValue = float(std::log(lo));
    for (float &x : values) {
        if (!std::isfinite(x)) continue;
        x = x > 0.f ? std::log(x) : floorValue;
    }
}

int toByte(double c) {
    c = std::clamp(c, 0.0, 1.0);
    return int(std::lround(255.0 * c));
}

double defaultDepthK(double maxDepthMetres) {
    return maxDepthMetres > 0.0 ? std::log(4.0) / maxDepthMetres : 0.0;
}

double stepAlpha(double alpha, double ds, double refLength) {
    if (!(refLength > 0.0)) return alpha;
    return 1.0 - std::pow(1.0 - std::clamp(alpha, 0.0, 1.0), ds / refLength);
}

TransferFunction::TransferFunction(TfKind kind, Histogram histogram, Palette palette, int levels,
                                   ValueOpacity opacity, int minLevels)
    : m_kind(kind),
      m_hist(std::move(histogram)),
      m_palette(std::move(palette)),
      m_opacity(opacity),
      m_minLevels(minLevels) {
    if (levels < 1 || levels > kMaxLevels)
        throw Error("--levels: expected 1.." + std::to_string(kMaxLevels) + " levels, found " +
                    std::to_string(levels));
    if (m_hist.bins() < 1) throw Error("--bins: expected at least 1 bin");
    if (m_palette.stops.size() < 2)
        throw Error("palette '" + m_palette.name + "': needs at least 2 colours");
    if (m_hist.total() == 0)
        throw Error("transfer function: the histogram holds no valid voxel (all blank)");
    auto inUnit = [](double a) { return a >= 0.0 && a <= 1.0; };
    if (!inUnit(opacity.alphaMin) || !inUnit(opacity.alphaMax))
        throw Error("--alpha-min/--alpha-max: expected values in [0, 1]");
    if (!(opacity.gamma > 0.0) || !std::isfinite(opacity.gamma))
        throw Error("--gamma: expected a positive number");

    // The P-pixel colour band shared by the linear and frequency TFs
    m_band.resize(std::size_t(levels));
    for (int p = 0; p < levels; ++p) m_band[p] = m_palette.ramp((p + 0.5) / double(levels));

    const int n = bins();
    m_starts.assign(std::size_t(n) + 1, 0);
    if (m_kind == TfKind::Frequency) {
        m_pixels = allocatePixelsWithFloor(m_hist.counts, levels, m_minLevels);
        for (int i = 0; i < n; ++i) m_starts[i + 1] = m_starts[i] + m_pixels[i];
    } else {
        m_pixels.assign(std::size_t(n), 0);
        for (int q = 0; q < levels; ++q) ++m_pixels[bin((q + 0.5) / double(levels))];
    }
}

double TransferFunction::u(double v) const {
    if (m_kind != TfKind::Frequency) return v;
    const int i = bin(v);
    const double t = v * double(bins()) - double(i);
    return (double(m_starts[i]) + t * double(m_pixels[i])) / double(levels());
}

int TransferFunction::colourIndex(double v) const {
    const int p = levels();
    switch (m_kind) {
        case TfKind::Segment:
            return bin(v);
        case TfKind::Linear:
            return std::min(int(std::floor(v * double(p))), p - 1);
        case TfKind::Frequency: {
            const int i = bin(v);
            const double t = v * double(bins()) - double(i);
            return std::min(int(std::floor(double(m_starts[i]) + t * double(m_pixels[i]))), p - 1);
        }
    }
    return 0;
}

glm::dvec3 TransferFunction::colour(double v) const {
    if (m_kind == TfKind::Segment) return m_palette.ramp((bin(v) + 0.5) / double(bins()));
    return m_band[std::size_t(colourIndex(v))];
}

double TransferFunction::weight(double v) const { return m_kind == TfKind::Frequency ? u(v) : v; }

double TransferFunction::valueAlpha(double v) const {
    const double w = std::clamp(weight(v), 0.0, 1.0);
    const double wg = m_opacity.gamma == 1.0 ? w : std::pow(w, m_opacity.gamma);
    return m_opacity.alphaMin + (m_opacity.alphaMax - m_opacity.alphaMin) * wg;
}

double TransferFunction::boundaryPosition(int i) const {
    i = std::clamp(i, 0, bins());
    if (m_kind == TfKind::Frequency) return double(m_starts[i]) / double(levels());
    return double(i) / double(bins());
}

double TransferFunction::boundaryValue(int i) const {
    i = std::clamp(i, 0, bins());
    return i == bins() ? m_hist.hi : m_hist.binLo(i);
}

std::vector<TransferFunction::LutEntry> TransferFunction::lut() const {
    std::vector<LutEntry> out(static_cast<std::size_t>(levels()));
    for (int q = 0; q < levels(); ++q) {
        const double v = (q + 0.5) / double(levels());
        const glm::dvec3 c = colour(v);
        out[q] = {toByte(c.r), toByte(c.g), toByte(c.b), valueAlpha(v)};
    }
    return out;
}

std::ostream &operator<<(std::ostream &os, const TransferFunction &tf) {
    os << "TransferFunction{" << toString(tf.kind()) << ", [" << tf.lo() << ", " << tf.hi()
       << "], N " << tf.bins() << ", P " << tf.levels() << ", palette " << tf.palette().name
       << ", pixels:";
    for (int m : tf.pixels()) os << " " << m;
    return os << "}";
}

TfTable bakeTfTable(const TransferFunction &tf, double depthK, double refLength) {
    TfTable t;
    const int n = tf.bins(), p = tf.levels();
    const bool log = tf.scale() == ValueScale::Log && tf.lo() > 0.0 && tf.hi() > 0.0;
    t.lo = float(log ? std::log(tf.lo()) : tf.lo());
    t.hi = float(log ? std::log(tf.hi()) : tf.hi());
    t.bins = n;
    t.colBase.resize(n);
    t.colSlope.resize(n);
    t.wBase.resize(n);
    t.wSlope.resize(n);
    auto toLinear = [](const glm::dvec3 &c) {
        return glm::vec3(srgbToLinear(toByte(c.r) / 255.f), srgbToLinear(toByte(c.g) / 255.f),
                         srgbToLinear(toByte(c.b) / 255.f));
    };
    if (tf.kind() == TfKind::Segment) {
        for (int i = 0; i < n; ++i) {
            t.colBase[i] = float(i);
            t.colSlope[i] = 0.f;
            t.coloursLinear.push_back(toLinear(tf.palette().ramp((i + 0.5) / double(n))));
        }
    } else {
        for (const auto &c : tf.band()) t.coloursLinear.push_back(toLinear(c));
        for (int i = 0; i < n; ++i) {
            if (tf.kind() == TfKind::Linear) {
                t.colBase[i] = float(double(i) * p / n);
                t.colSlope[i] = float(double(p) / n);
            } else {
                t.colBase[i] = float(tf.starts()[i]);
                t.colSlope[i] = float(tf.pixels()[i]);
            }
        }
    }
    for (int i = 0; i < n; ++i) {
        if (tf.kind() == TfKind::Frequency) {
            t.wBase[i] = float(double(tf.starts()[i]) / p);
            t.wSlope[i] = float(double(tf.pixels()[i]) / p);
        } else {
            t.wBase[i] = float(double(i) / n);
            t.wSlope[i] = float(1.0 / n);
        }
    }
    t.alphaMin = float(tf.opacity().alphaMin);
    t.alphaMax = float(tf.opacity().alphaMax);
    t.gamma = float(tf.opacity().gamma);
    t.depthK = float(depthK);
    t.refLength = float(refLength);
    return t;
}

// ---------------------------------------------------------------------------------
// JSON

std::string jsonString(const std::string &s) {
    std::string out = "\"";
    for (unsigned char c : s) {
        switch (c) {
            case '"':
                out += "\\\"";
                break;
            case '\\':
                out += "\\\\";
                break;
            case '\n':
                out += "\\n";
                break;
            case '\r':
                out += "\\r";
                break;
            case '\t':
                out += "\\t";
                break;
            default:
                if (c < 0x20) {
                    char buf[8];
                    std::snprintf(buf, sizeof buf, "\\u%04x", c);
                    out += buf;
                } else {
                    out += char(c);
                }
        }
    }
    return out + "\"";
}

std::string jsonNumber(double x) {
    if (!std::isfinite(x)) return "null";
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    // Prefer the shortest text that reads back to the same double
    for (int prec = 6; prec < 17; ++prec) {
        char b2[40];
        std::snprintf(b2, sizeof b2, "%.*g", prec, x);
        if (std::strtod(b2, nullptr) == x) return b2;
    }
    return buf;
}

std::string tfToJson(const TransferFunction &tf, const JsonMembers &extra) {
    std::ostringstream os;
    const Histogram &h = tf.histogram();
    os << "{\n  \"tf\": " << jsonString(toString(tf.kind())) << ",\n";
    os << "  \"range\": [" << jsonNumber(h.lo) << ", " << jsonNumber(h.hi) << "],\n";
    os << "  \"bins\": [\n";
    for (int i = 0; i < tf.bins(); ++i)
        os << "    {\"lo\": " << jsonNumber(h.binLo(i)) << ", \"hi\": " << jsonNumber(h.binHi(i))
           << ", \"count\": " << h.counts[i] << ", \"pixels\": " << tf.pixels()[i] << "}"
           << (i + 1 < tf.bins() ? ",\n" : "\n");
    os << "  ],\n  \"lut\": [\n";
    const auto lut = tf.lut();
    for (std::size_t q = 0; q < lut.size(); ++q)
        os << "    [" << lut[q].r << ", " << lut[q].g << ", " << lut[q].b << ", "
           << jsonNumber(lut[q].a) << "]" << (q + 1 < lut.size() ? ",\n" : "\n");
    os << "  ],\n";
    os << "  \"levels\": " << tf.levels() << ",\n";
    os << "  \"rgb_rounding\": \"lround(255 x colour), ties away from zero\",\n";
    os << "  \"palette\": {\"name\": " << jsonString(tf.palette().name) << ", \"stops\": [";
    for (std::size_t k = 0; k < tf.palette().stops.size(); ++k) {
        const auto &c = tf.palette().stops[k];
        os << (k ? ", " : "") << "[" << jsonNumber(c.r) << ", " << jsonNumber(c.g) << ", "
           << jsonNumber(c.b) << "]";
    }
    os << "]},\n";
    os << "  \"opacity\": {\"alpha_min\": " << jsonNumber(tf.opacity().alphaMin)
       << ", \"alpha_max\": " << jsonNumber(tf.opacity().alphaMax)
       << ", \"gamma\": " << jsonNumber(tf.opacity().gamma) << "},\n";
    if (tf.scale() != ValueScale::Linear)
        os << "  \"scale\": " << jsonString(toString(tf.scale()))
           << ", \"non_positive_voxels\": " << h.nonPositive << ",\n";
    if (tf.minLevels() > 0) os << "  \"min_levels\": " << tf.minLevels() << ",\n";
    os << "  \"blank_voxels\": " << h.blank << ", \"below_range\": " << h.below
       << ", \"above_range\": " << h.above;
    for (const auto &[k, v] : extra) os << ",\n  " << jsonString(k) << ": " << v;
    os << "\n}\n";
    return os.str();
}

}  // namespace lakecast
