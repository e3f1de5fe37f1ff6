// overlay_layout.h -- the overlays of a rendered image (title, time stamp, colour bar,
// scale bar): where each goes, and how much of the image the camera framing leaves free
// for the colour bar -- one object for both, so they cannot disagree.
#pragma once

#include <glm/vec2.hpp>
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/colour_bar.h"
#include "render/framebuffer.h"
#include "render/text.h"
#include "render/transfer_function.h"

namespace lakecast {

/// Which overlays an image carries (each optional) and what they say.
struct OverlayContent {
    bool colourBar = true;
    std::string colourBarTitle;        // the variable's name and units, e.g. "chla (µg/L)"
    bool colourBarHorizontal = false;  // a horizontal bar at the bottom right instead
    std::string title;                 // top left; empty = none
    std::string timeLabel;             // under the title; empty = no time stamp
    bool scaleBar = true;
    bool northArrow = false;  // top right: where north (+y) points on the image

    bool any() const {
        return colourBar || !title.empty() || !timeLabel.empty() || scaleBar || northArrow;
    }
};

/// The overlay geometry of one image size. Text, bars and margins scale with the image
/// height (scale 1 at 720 rows, never below 0.6). The colour bar sits at the right edge,
/// vertically centred, 55 % of the height long; camera framing keeps the right
/// colourBarReserve() of the width free of the lake for it.
class OverlayLayout {
  public:
    OverlayLayout(int width, int height, bool colourBar);

    int width() const { return m_width; }
    int height() const { return m_height; }
    float scale() const { return m_scale; }
    /// Pixels between an overlay and the image edge.
    int margin() const { return m_margin; }
    /// Fraction of the width at the right edge that framing leaves to the colour bar
    /// (0 without one). Pass it to frameCamera.
    float colourBarReserve() const { return m_colourBar ? kColourBarReserve : 0.f; }
    /// The colour bar's options (size, font, title), placed at the right edge.
    ColourBarOptions colourBar(const TransferFunction &tf, const Font &font,
                               const std::string &title) const;
    /// Font sizes in pixels of the title, the time stamp and the small labels.
    float titlePx() const { return 22.f * m_scale; }
    float timePx() const { return 16.f * m_scale; }
    float labelPx() const { return 14.f * m_scale; }

    /// The reserved fraction of the width (12 %).
    static constexpr float kColourBarReserve = 0.12f;

  private:
    int m_width = 0, m_height = 0;
    bool m_colourBar = false;
    float m_scale = 1.f;
    int m_margin = 16;
};

/// The pixel boxes (x, y, w, h) drawOverlays fills for `content` (w = 0: not drawn), so that
/// other marks (contour labels) can keep clear of them.
struct OverlayRects {
    PixelRect title{0, 0, 0, 0};  // the title / time stamp panel, top left
    PixelRect colourBar{0, 0, 0, 0};
    PixelRect northArrow{0, 0, 0, 0};
    PixelRect scaleBar{0, 0, 0, 0};
    /// The drawn ones.
    std::vector<PixelRect> all() const;
};
OverlayRects overlayRects(const OverlayLayout &layout, const OverlayContent &content,
                          const TransferFunction &tf, const Camera &camera, const Font &font);

/// Draws the overlays onto an image of the layout's size rendered with `camera`: title and
/// time stamp top left on a translucent panel, the colour bar of `tf` at the right edge, a
/// scale bar bottom left (exact for orthographic cameras; for perspective ones measured at
/// the view centre and labelled so). Throws std::invalid_argument if fb's size is not the
/// layout's.
void drawOverlays(Framebuffer &fb, const OverlayLayout &layout, const OverlayContent &content,
                  const TransferFunction &tf, const Camera &camera, const Font &font);

/// The unit image direction (x right, y down) in which north (+y of render space) points at
/// the camera's target; (0, 0) when north points along the view (no arrow can show it).
glm::vec2 northOnImage(const Camera &camera, int width, int height);

/// The pixel box (x, y, w, h) of the north arrow drawOverlays puts at the top right.
PixelRect northArrowBox(const OverlayLayout &layout);

/// The largest 1, 2 or 5 x 10^n not above `target` (scale-bar lengths).
double niceLength(double target);
/// "500 m", "2 km", "2.5 km".
std::string formatDistance(double metres);

}  // namespace lakecast
