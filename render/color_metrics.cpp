// color_metrics.cpp -- CIELAB conversion and the TF discrimination metrics.
#include "render/color_metrics.h"

#include <cmath>
#include <sstream>
#include <unordered_set>

#include "geometry/error.h"

namespace lakecast {

namespace {

double srgbToLinearD(double c) {
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

double labF(double t) {
    constexpr double kDelta = 6.0 / 29.0;
    return t > kDelta * kDelta * kDelta ? std::cbrt(t) : t / (3.0 * kDelta * kDelta) + 4.0 / 29.0;
}

glm::dvec3 quantised(const glm::dvec3 &c) {
    return glm::dvec3(toByte(c.r), toByte(c.g), toByte(c.b)) / 255.0;
}

}  // namespace

glm::dvec3 srgbToLab(const glm::dvec3 &srgb) {
    const double r = srgbToLinearD(srgb.r), g = srgbToLinearD(srgb.g), b = srgbToLinearD(srgb.b);
    // IEC 61966-2-1 sRGB (D65) to XYZ
    const double x = 0.4124564 * r + 0.3575761 * g + 0.1804375 * b;
    const double y = 0.2126729 * r + 0.7151522 * g + 0.0721750 * b;
    const double z = 0.0193339 * r + 0.1191920 * g + 0.9503041 * b;
    constexpr double kXn = 0.95047, kYn = 1.0, kZn = 1.08883;  // D65 white
    const double fx = labF(x / kXn), fy = labF(y / kYn), fz = labF(z / kZn);
    return {116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)};
}

double deltaE76(const glm::dvec3 &a, const glm::dvec3 &b) {
    const glm::dvec3 d = srgbToLab(a) - srgbToLab(b);
    return std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
}

std::ostream &operator<<(std::ostream &os, const ColourMetrics &m) {
    return os << "ColourMetrics{" << m.tf << ", top bin " << m.topBin << " (" << m.topBinCount
              << " voxels): " << m.distinctColoursTopBin << " colours, mean dE76 " << m.meanDeltaE
              << "}";
}

std::vector<ColourMetrics> computeColourMetrics(const std::vector<const TransferFunction *> &tfs,
                                                const ValueSource &source,
                                                const ValueStats &stats) {
    if (stats.valid == 0) throw Error("colour metrics: the data has no valid (finite) value");
    std::vector<double> ps;
    for (int p = 1; p <= 99; ++p) ps.push_back(double(p));
    const std::vector<double> pv = percentiles(source, stats, ps);

    std::vector<ColourMetrics> out(tfs.size());
    std::vector<std::unordered_set<std::uint32_t>> seen(tfs.size());
    for (std::size_t k = 0; k < tfs.size(); ++k) {
        out[k].tf = toString(tfs[k]->kind());
        out[k].topBin = tfs[k]->histogram().mostPopulatedBin();
        out[k].percentileValues = pv;
    }
    // (a) One pass: the colours given to the voxels of each TF's most populated bin
    for (int t = 0; t < source.steps; ++t) {
        const std::vector<float> values = source.read(t);
        for (float x : values) {
            if (!std::isfinite(x)) continue;
            for (std::size_t k = 0; k < tfs.size(); ++k) {
                const TransferFunction &tf = *tfs[k];
                const double v = tf.normalise(x);
                if (tf.bin(v) != out[k].topBin) continue;
                ++out[k].topBinCount;
                const glm::dvec3 c = tf.colour(v);
                seen[k].insert(std::uint32_t(toByte(c.r)) << 16 | std::uint32_t(toByte(c.g)) << 8 |
                               std::uint32_t(toByte(c.b)));
            }
        }
    }
    // (b) Mean CIE76 difference of adjacent percentiles' colours
    for (std::size_t k = 0; k < tfs.size(); ++k) {
        out[k].distinctColoursTopBin = int(seen[k].size());
        const TransferFunction &tf = *tfs[k];
        double sum = 0.0;
        for (std::size_t i = 0; i + 1 < pv.size(); ++i)
            sum += deltaE76(quantised(tf.colour(tf.normalise(pv[i]))),
                            quantised(tf.colour(tf.normalise(pv[i + 1]))));
        out[k].meanDeltaE = sum / double(pv.size() - 1);
    }
    return out;
}

std::string colourMetricsJson(const ColourMetrics &m) {
    std::ostringstream os;
    os << "{\"top_bin\": " << m.topBin << ", \"top_bin_count\": " << m.topBinCount
       << ", \"distinct_colours_top_bin\": " << m.distinctColoursTopBin
       << ", \"mean_delta_e76_percentiles\": " << jsonNumber(m.meanDeltaE);
    if (m.meanDeltaELayers)
        os << ", \"mean_delta_e76_layers\": " << jsonNumber(*m.meanDeltaELayers);
    os << "}";
    return os.str();
}

std::string colourMetricsJson(const std::vector<ColourMetrics> &metrics) {
    std::ostringstream os;
    os << "{\n";
    for (std::size_t k = 0; k < metrics.size(); ++k)
        os << "  " << jsonString(metrics[k].tf) << ": " << colourMetricsJson(metrics[k])
           << (k + 1 < metrics.size() ? ",\n" : "\n");
    os << "}\n";
    return os.str();
}

}  // namespace lakecast
