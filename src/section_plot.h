// section_plot.h -- 2-D plots of sections and slices (docs/method.md §8): a curtain along a
// transect (distance x true depth) and a horizontal slice as a north-up map, each with
// round-number axes, the scene's colour bar and (sections) a map inset of the transect.
#pragma once

#include <glm/vec2.hpp>
#include <string>
#include <vector>

#include "render/colour_bar.h"
#include "render/framebuffer.h"
#include "render/section.h"
#include "render/text.h"
#include "render/transfer_function.h"
#include "render/volume.h"

namespace lakecast {

struct SectionPlotOptions {
    int width = 1280, height = 720;
    std::string title;           // first line above the plot (e.g. variable and time)
    std::string subtitle;        // second line; empty = a default describing the cut
    std::string colourBarTitle;  // e.g. "chla (µg/L)"
    /// The Volume holds ln x (a log-scale TF): values are exp()'d before the TF.
    bool logValues = false;
    LayerSampling layers = LayerSampling::Interpolated;
    bool interfaces = true;  // layer interfaces as faint lines (sections)
    bool colourBar = true;
    bool inset = true;  // map inset with the transect (sections)
    /// Slices: the CRS coordinates of the lake-local origin and the CRS's short name, so
    /// the axes show eastings / northings (km) in the grid's CRS.
    glm::dvec2 crsOrigin{0.0};
    std::string crsName;
};

/// Where the data sits in a plot: the data rectangle and the axis ranges (metres).
struct PlotAxes {
    PixelRect plot;  // pixels of the data raster
    /// x: data value at the left and the right edge of `plot` (section: distance along the
    /// transect, 0 .. length; slice: easting in the grid's CRS).
    double xLeft = 0.0, xRight = 0.0;
    /// y: data value at the top and the bottom edge (section: true depth 0 .. depthMax,
    /// down; slice: northing, north at the top).
    double yTop = 0.0, yBottom = 0.0;
    std::vector<double> xTicks, yTicks;  // labelled tick values, metres
    double unit = 1.0;                   // metres per axis unit (1 or 1000)
    std::string xLabel, yLabel;
};

struct SectionPlot {
    Framebuffer image;
    Section section;
    PlotAxes axes;
};

/// The curtain along `polyline` (lake-local metres) as a plot: the field coloured by
/// tf (opaque, the colour bar's colours), blank (light grey) over land and below the bed,
/// the bed profile, the layer interfaces, depth (m, down) against distance along the
/// transect (m or km), ticks at round values, the colour bar at the right and a map
/// inset with the transect from A (distance 0) to B. The depth axis ends at the deepest
/// bed rounded up to its tick step. Throws std::invalid_argument as sampleSection.
SectionPlot plotSection(const Volume &volume, const std::vector<glm::dvec2> &polyline,
                        const TransferFunction &tf, const Font &font,
                        const SectionPlotOptions &options);

struct SlicePlot {
    Framebuffer image;
    Slice slice;
    PlotAxes axes;
};

/// A horizontal slice (depth or layer from `sampling`; its size and extent are chosen to
/// fill the plot with square pixels over the water's extent) as a north-up map with
/// easting / northing axes in the grid's CRS and the colour bar.
SlicePlot plotSlice(const Volume &volume, const SliceSampling &sampling, const TransferFunction &tf,
                    const Font &font, const SectionPlotOptions &options);

/// The colour a plot gives a value as the Volume stores it (sRGB in [0, 1]).
glm::dvec3 sectionColour(const TransferFunction &tf, float value, bool logValues);

/// mean_delta_e76_layers (docs/method.md §8): over every column c of the section and
/// every pair of vertically adjacent layers k, k+1 whose centres both lie in water
/// there, the CIE76 ΔE between the 8-bit sRGB colours the plot gives the values at the
/// two layer centres (Volume::sample at the column's position and the centre depths);
/// the mean over all such pairs. `pairs` returns their number (0: the mean is 0).
/// With valueLo < valueHi, only the pairs whose two raw values both lie in
/// [valueLo, valueHi) count (e.g. the most populated bin).
double meanLayerDeltaE76(const Volume &volume, const Section &section, const TransferFunction &tf,
                         bool logValues, std::size_t *pairs = nullptr, double valueLo = 0.0,
                         double valueHi = 0.0);

/// "1.5 km" / "800 m" style axis unit choice: 1000 when the span is >= 2 km, else 1.
double axisUnit(double spanMetres);

}  // namespace lakecast
