// colour_bar.h -- a colour-bar overlay for rendered images: the TF's colours with
// round-number tick labels where their data values fall, the bin boundaries marked,
// "beyond range" triangles when the range clips data, and the variable's name and units.
#pragma once

#include <glm/vec4.hpp>
#include <string>
#include <vector>

#include "render/framebuffer.h"
#include "render/text.h"
#include "render/transfer_function.h"

namespace lakecast {

struct PixelRect {
    int x = 0, y = 0, w = 0, h = 0;
};

struct ColourBarOptions {
    bool vertical = true;  // vertical: low values at the bottom; horizontal: at the left
    int x = 0, y = 0;      // top-left corner of the whole overlay (panel included)
    int length = 320;      // bar length in pixels (the triangles come on top of it)
    int thickness = 22;
    float fontPx = 14.f;
    std::string title;                            // e.g. "chla (µg/L)"; drawn above the bar
    glm::vec4 textColour{1.f, 1.f, 1.f, 1.f};     // straight sRGB + alpha
    glm::vec4 panelColour{0.f, 0.f, 0.f, 0.45f};  // behind everything; alpha 0 = none
    int padding = 8;
    /// Short marks at the bin boundaries on the other side of the bar (frequency and
    /// segment TFs, where the boundaries decide the colours).
    bool binMarks = true;
    /// "Beyond range" triangles at an end whose side of the range clips data (the
    /// histogram counts valid voxels below lo / above hi), in that end's colour.
    bool triangles = true;
};

/// A labelled tick: a round data value and where it sits along the bar (0 = low end).
struct ColourBarTick {
    double value = 0.0, pos = 0.0;
    std::string label;
};

/// Where value x sits along the bar: u(v(x)) for the frequency TF, v(x) otherwise
/// (v on the TF's scale, linear or log).
double colourBarPosition(const TransferFunction &tf, double x);
/// The inverse: the data value shown at position s in [0, 1] (for the frequency TF the
/// first value whose u is s; bins with no pixel are skipped).
double colourBarValueAt(const TransferFunction &tf, double s);

/// The labelled ticks: about one per 2.6 label heights of bar (at least 5 when the bar
/// has room), each the roundest value (a multiple of 5, 2 or 1 x 10^k, the largest such
/// step first) inside its slot of the bar, so labels spread over the whole bar even where
/// the frequency TF stretches or squeezes the values; labels that would overlap are left
/// out, the roundest kept. All labels share the decimals of the finest step used.
std::vector<ColourBarTick> colourBarTicks(const TransferFunction &tf, const Font &font,
                                          const ColourBarOptions &o);

/// The overlay's extent (panel included) for these options, without drawing, so a
/// caller can place it (e.g. x = fb.width - rect.w - 16).
PixelRect colourBarExtent(const TransferFunction &tf, const Font &font, const ColourBarOptions &o);

/// Draws the bar: position s along the bar (0 = low end) shows band[floor(s P)] for the
/// linear and frequency TFs (the segment TF: its colour at v = s), ticks and labels from
/// colourBarTicks on one side, bin boundary marks (S_i / P for the frequency TF, i / N
/// for segment) on the other, the triangles where the range clips data. Returns the
/// extent drawn.
PixelRect drawColourBar(Framebuffer &fb, const TransferFunction &tf, const Font &font,
                        const ColourBarOptions &o);

/// One colour bar for panels that show the same values through different TFs (a montage of
/// the segment, linear and frequency TFs): one vertical value axis -- position s along the
/// bar is the normalised value v = s on the TFs' common scale, so round-number ticks sit
/// where their values fall, evenly for a linear scale -- and one strip per TF side by side,
/// strip k showing tfs[k]'s colour of v (a frequency TF's colours crowd where its voxels
/// are). `stripLabels[k]` (e.g. "a") is printed under strip k; the bin boundaries i / N are
/// marked on the left. Only o.vertical bars; triangles as drawColourBar's, from the shared
/// histogram. Throws std::invalid_argument when the TFs do not share one range and scale.
PixelRect comparisonColourBarExtent(const std::vector<const TransferFunction *> &tfs,
                                    const std::vector<std::string> &stripLabels, const Font &font,
                                    const ColourBarOptions &o);
PixelRect drawComparisonColourBar(Framebuffer &fb, const std::vector<const TransferFunction *> &tfs,
                                  const std::vector<std::string> &stripLabels, const Font &font,
                                  const ColourBarOptions &o);

/// CF / UDUNITS unit strings in the usual printed form: "degC", "Celsius",
/// "degree_Celsius" -> "°C"; "1e-3", "0.001" -> "‰"; "ug/L", "ug L-1", "mg m-3", "mg/m3"
/// -> "µg/L" (the same quantity); "m s-1" -> "m/s"; "W m-2" -> "W/m²"; "mmol m-3" ->
/// "mmol/m³"; "1" and "" -> "". Anything not recognised is returned unchanged.
std::string prettyUnits(const std::string &units);

}  // namespace lakecast
