// chart.h -- the histogram chart (the paper's Fig. 2) and the TF colour-band image.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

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

/// A "nice" step (1, 2, 2.5, 5 x 10^k) giving about `target` intervals over `span`.
double niceTickStep(double span, int target);

/// Where the histogram chart's parts go, in the figure's units (pixels for
/// drawHistogramChart, points for the vector figure), so both draw the same chart.
struct HistogramChartLayout {
    int left = 95, right = 30, top = 60, bottom = 92;  // margins around the plot box
    int plotW = 0, plotH = 0;                          // the plot box
    int x0 = 0, y0 = 0;                                // its bottom-left corner
    double yStep = 1.0, yMax = 1.0;                    // count axis: tick step and top
    double binW = 0.0;                                 // one bin's width
};
HistogramChartLayout histogramChartLayout(const Histogram &hist,
                                          const HistogramChartOptions &options);

/// Where the colour band's parts go (pixels or points): the band `bandW` wide from x =
/// margin, its top at bandTop, the whole figure width x height.
struct TfBandLayout {
    int margin = 50, bandTop = 60, bandW = 0, bandH = 0, width = 0, height = 0;
};
TfBandLayout tfBandLayout(const TransferFunction &tf, const BandImageOptions &options);

/// Labels in two rows under an axis: place() returns the first row (0 or 1) where the
/// extent [a, b] overlaps no label placed before and records it there, or -1 (no room).
class LabelRows {
  public:
    int place(double a, double b);

  private:
    std::vector<std::pair<double, double>> m_rows[2];
};

/// A tick label for value x when neighbouring ticks are `step` apart: enough decimals
/// to tell them apart, no trailing noise.
std::string formatTickValue(double x, double step);

/// 1234567 -> "1,234,567".
std::string formatCount(std::uint64_t n);

}  // namespace lakecast
