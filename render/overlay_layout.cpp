// overlay_layout.cpp -- overlay placement and drawing.
#include "render/overlay_layout.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <stdexcept>
#include <utility>
#include <vector>

namespace lakecast {

OverlayLayout::OverlayLayout(int width, int height, bool colourBar)
    : m_width(width), m_height(height), m_colourBar(colourBar) {
    m_scale = std::max(0.6f, height / 720.f);
    m_margin = int(16 * m_scale);
}

ColourBarOptions OverlayLayout::colourBar(const TransferFunction &tf, const Font &font,
                                          const std::string &title) const {
    ColourBarOptions o;
    o.vertical = true;
    o.length = int(m_height * 0.55f);
    o.thickness = int(22 * m_scale);
    o.fontPx = labelPx();
    o.title = title;
    const PixelRect r = colourBarExtent(tf, font, o);
    o.x = m_width - r.w - m_margin;
    o.y = std::max(m_margin, (m_height - r.h) / 2);
    return o;
}

double niceLength(double target) {
    const double p = std::pow(10.0, std::floor(std::log10(target)));
    for (double m : {5.0, 2.0, 1.0})
        if (m * p <= target) return m * p;
    return p;
}

std::string formatDistance(double metres) {
    char buf[64];
    if (metres >= 1000.0)
        std::snprintf(buf, sizeof buf, "%g km", metres / 1000.0);
    else
        std::snprintf(buf, sizeof buf, "%g m", metres);
    return buf;
}

void drawOverlays(Framebuffer &fb, const OverlayLayout &layout, const OverlayContent &content,
                  const TransferFunction &tf, const Camera &camera, const Font &font) {
    if (fb.width != layout.width() || fb.height != layout.height())
        throw std::invalid_argument("drawOverlays: the image is " + std::to_string(fb.width) +
                                    " x " + std::to_string(fb.height) + ", the layout " +
                                    std::to_string(layout.width()) + " x " +
                                    std::to_string(layout.height()));
    const float scale = layout.scale();
    const glm::vec4 white(1.f), panel(0.f, 0.f, 0.f, 0.45f);
    const int margin = layout.margin();

    // Title and time stamp, top left on a translucent panel
    std::vector<std::pair<std::string, float>> lines;
    if (!content.title.empty()) lines.emplace_back(content.title, layout.titlePx());
    if (!content.timeLabel.empty()) lines.emplace_back(content.timeLabel, layout.timePx());
    if (!lines.empty()) {
        int w = 0, h = 0;
        for (const auto &[text, px] : lines) {
            const TextExtent e = measureText(font, text, px);
            w = std::max(w, e.width);
            h += e.height() + int(4 * scale);
        }
        const int pad = int(8 * scale);
        fillRect(fb, margin, margin, w + 2 * pad, h + 2 * pad - int(4 * scale), panel);
        int y = margin + pad;
        for (const auto &[text, px] : lines) {
            drawText(fb, font, margin + pad, y, text, px, white);
            y += measureText(font, text, px).height() + int(4 * scale);
        }
    }

    // Colour bar, right edge
    if (content.colourBar)
        drawColourBar(fb, tf, font, layout.colourBar(tf, font, content.colourBarTitle));

    // Scale bar, bottom left: exact for orthographic views, at the view centre otherwise
    if (content.scaleBar) {
        double metresPerPixel = 0.0;
        if (camera.orthographic)
            metresPerPixel = camera.orthoHeight / fb.height;
        else
            metresPerPixel = 2.0 * glm::length(camera.target - camera.position) *
                             std::tan(glm::radians(double(camera.fovDegrees)) / 2.0) / fb.height;
        if (metresPerPixel > 0) {
            const double len = niceLength(metresPerPixel * fb.width * 0.18);
            const int px = int(std::lround(len / metresPerPixel));
            const std::string label =
                formatDistance(len) + (camera.orthographic ? "" : " (at view centre)");
            const float fontPx = layout.labelPx();
            const TextExtent e = measureText(font, label, fontPx);
            const int pad = int(8 * scale), barH = std::max(3, int(5 * scale));
            const int boxW = std::max(px, e.width) + 2 * pad, boxH = e.height() + barH + 3 * pad;
            const int x0 = margin, y0 = fb.height - margin - boxH;
            fillRect(fb, x0, y0, boxW, boxH, panel);
            fillRect(fb, x0 + pad, y0 + pad, px, barH, white);
            drawText(fb, font, x0 + pad, y0 + 2 * pad + barH, label, fontPx, white);
        }
    }
}

}  // namespace lakecast
