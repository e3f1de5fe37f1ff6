// colour_bar.h -- a colour-bar overlay for rendered images: the TF's colours with tick
// labels where their data values fall, and the variable's name and units.
#pragma once

#include <glm/vec4.hpp>
#include <string>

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
    int length = 320;      // bar length in pixels
    int thickness = 22;
    float fontPx = 14.f;
    std::string title;                            // e.g. "chla (ug/L)"; drawn above the bar
    glm::vec4 textColour{1.f, 1.f, 1.f, 1.f};     // straight sRGB + alpha
    glm::vec4 panelColour{0.f, 0.f, 0.f, 0.45f};  // behind everything; alpha 0 = none
    int padding = 8;
};

/// The overlay's extent (panel included) for these options, without drawing, so a
/// caller can place it (e.g. x = fb.width - rect.w - 16).
PixelRect colourBarExtent(const TransferFunction &tf, const Font &font, const ColourBarOptions &o);

/// Draws the bar: position s along the bar (0 = low end) shows band[floor(s P)] for the
/// linear and frequency TFs (the segment TF: its colour at v = s). Ticks sit at the bin
/// boundaries: at S_i / P for the frequency TF (so they are not evenly spaced), i / N
/// otherwise, labelled with the boundary's data value; labels that would overlap a
/// previous one are left out (the ends are kept). Returns the extent drawn.
PixelRect drawColourBar(Framebuffer &fb, const TransferFunction &tf, const Font &font,
                        const ColourBarOptions &o);

}  // namespace lakecast
