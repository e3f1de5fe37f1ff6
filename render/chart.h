// chart.h -- the histogram chart (the paper's Fig. 2) and the TF colour-band image.
#pragma once

#include <cstdint>
#include <string>

#include "render/framebuffer.h"
#include "render/histogram.h"
#include "render/palette.h"
#include "render/text.h"
#include "render/transfer_function.h"

namespace lakecast {

struct HistogramChartOptions {
    int width = 1000, height = 620;
    std::string title;     // e.g. "Chlorophyll-a (ug/L): frequency distribution"
    std::string subtitle;  // e.g. scope and voxel count
    std::string xLabel;    // e.g. "chla (ug/L)"
    std::string yLabel = "Voxels";
    const Palette *barPalette = nullptr;  // bars coloured Ramp((i+0.5)/N); null = grey-blue
};

/// Bars of F_i over the bin ranges with axes, tick labels (bin edges in data units),
/// counts and percentages above the bars, title and axis labels. Opaque white.
Framebuffer drawHistogramChart(const Histogram &hist, const Font &font,
                               const HistogramChartOptions &options);

struct BandImageOptions {
    int pixelWidth = 3;  // image pixels per band pixel
    int bandHeight = 80;
    std::string title;   // drawn above; empty = a default naming the TF
    std::string xLabel;  // under the value labels, e.g. "chla (ug/L)"
};

/// The P-pixel colour band (the paper's "global colour band"): column q shows the TF's
/// colour at v_q (the band itself for linear / frequency, the N flat colours for
/// segment), with the bin boundaries marked at their band positions (S_i for the
/// frequency TF), the pixels per bin above and the boundary values below.
Framebuffer drawTfBandImage(const TransferFunction &tf, const Font &font,
                            const BandImageOptions &options);

/// A tick label for value x when neighbouring ticks are `step` apart: enough decimals
/// to tell them apart, no trailing noise.
std::string formatTickValue(double x, double step);

/// 1234567 -> "1,234,567".
std::string formatCount(std::uint64_t n);

}  // namespace lakecast
