// figures_cairo.h -- the histogram chart, the TF colour band and a stand-alone colour bar
// as vector figures (SVG or PDF by the output's extension), drawn with Cairo
// (figures_cairo.cpp; Cairo stays out of this header).
#pragma once

#include <string>
#include <vector>

#include "render/chart.h"
#include "render/colour_bar.h"
#include "render/histogram.h"
#include "render/transfer_function.h"

namespace lakecast {

/// True for a path ending in .svg or .pdf (any case): a vector figure.
bool isVectorFigurePath(const std::string &path);

/// The histogram chart of drawHistogramChart (bars in the palette's colours over the bin
/// edges, counts and shares above the bars, axes, titles) as SVG or PDF bytes, by the
/// extension of `path` (nothing is written). Throws lakecast::Error for another extension
/// or a Cairo failure.
std::string vectorHistogramChart(const std::string &path, const Histogram &hist,
                                 const HistogramChartOptions &options);

/// The TF's colour band of drawTfBandImage (one rectangle per level, bin boundaries
/// marked, pixels per bin above, boundary values below) as SVG or PDF bytes.
std::string vectorTfBand(const std::string &path, const TransferFunction &tf,
                         const BandImageOptions &options);

/// A stand-alone colour bar: the TF's colours along the bar (low at the bottom, or at the
/// left when horizontal), the labelled `ticks` (colourBarTicks), the bin boundaries
/// marked, `title` above. SVG or PDF bytes.
std::string vectorColourBar(const std::string &path, const TransferFunction &tf,
                            const std::vector<ColourBarTick> &ticks, const std::string &title,
                            bool horizontal);

}  // namespace lakecast
