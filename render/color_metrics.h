// color_metrics.h -- colour-discrimination metrics of a transfer function on a scope of
// data (issue 4): how many colours the crowded values get, and how far apart
// neighbouring percentiles are in CIELAB.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "render/histogram.h"
#include "render/transfer_function.h"

namespace lakecast {

/// sRGB in [0, 1] -> CIELAB (D65 white, the sRGB matrix, CIE 1976).
glm::dvec3 srgbToLab(const glm::dvec3 &srgb);
/// CIE76 colour difference between two sRGB colours in [0, 1].
double deltaE76(const glm::dvec3 &srgbA, const glm::dvec3 &srgbB);

/// Metrics of one TF; colours are the 8-bit sRGB colours the TF gives the voxels.
struct ColourMetrics {
    std::string tf;                        // "segment" | "linear" | "frequency"
    int topBin = 0;                        // most populated bin
    std::uint64_t topBinCount = 0;         // its voxels
    int distinctColoursTopBin = 0;         // (a) distinct 8-bit colours among those voxels
    double meanDeltaE = 0.0;               // (b) mean CIE76 dE between percentiles 1..99
    std::vector<double> percentileValues;  // the 99 raw values P1..P99
    /// (c) mean CIE76 dE between vertically adjacent layers of a section plot
    /// (docs/method.md §8, src/section_plot.h); set only where a section was made.
    std::optional<double> meanDeltaELayers;
};
std::ostream &operator<<(std::ostream &os, const ColourMetrics &m);

/// Computes (a) and (b) for each TF over `source` (the TFs' histogram scope; all TFs
/// must share its range and bins). (a): the voxels with bin(v) = the most populated
/// bin, counted by the distinct round(255 x colour(v)) triples. (b): exact percentiles
/// P1..P99 of the valid values (render/histogram.h), each coloured by the TF and
/// quantised to 8 bits; the mean of the 98 CIE76 differences of adjacent ones.
std::vector<ColourMetrics> computeColourMetrics(const std::vector<const TransferFunction *> &tfs,
                                                const ValueSource &source, const ValueStats &stats);

/// {"segment": {...}, "linear": {...}, ...} with the metrics of each TF.
std::string colourMetricsJson(const std::vector<ColourMetrics> &metrics);
/// One TF's metrics object: {"top_bin", "top_bin_count", "distinct_colours_top_bin",
/// "mean_delta_e76_percentiles"}, and "mean_delta_e76_layers" when meanDeltaELayers is set.
std::string colourMetricsJson(const ColourMetrics &m);

}  // namespace lakecast
