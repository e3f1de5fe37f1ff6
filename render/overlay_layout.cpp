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

namespace {

std::vector<std::pair<std::string, float>> titleLines(const OverlayLayout &layout,
                                                      const OverlayContent &content) {
    std::vector<std::pair<std::string, float>> lines;
    if (!content.title.empty()) lines.emplace_back(content.title, layout.titlePx());
    if (!content.timeLabel.empty()) lines.emplace_back(content.timeLabel, layout.timePx());
    return lines;
}

ColourBarOptions placedColourBar(const OverlayLayout &layout, const OverlayContent &content,
                                 const TransferFunction &tf, const Font &font) {
    ColourBarOptions o = layout.colourBar(tf, font, content.colourBarTitle);
    if (content.colourBarHorizontal) {  // bottom right, 40 % of the width
        o.vertical = false;
        o.length = int(layout.width() * 0.4f);
        const PixelRect r = colourBarExtent(tf, font, o);
        o.x = layout.width() - r.w - layout.margin();
        o.y = layout.height() - r.h - layout.margin();
    }
    return o;
}

struct ScaleBarPlacement {
    PixelRect box{0, 0, 0, 0};  // w = 0: none (no scale to show)
    int barPixels = 0;
    std::string label;
};

/// Bottom left: exact for orthographic views, at the view centre otherwise.
ScaleBarPlacement placedScaleBar(const OverlayLayout &layout, const Camera &camera,
                                 const Font &font) {
    ScaleBarPlacement b;
    const int w = layout.width(), h = layout.height();
    double metresPerPixel = 0.0;
    if (camera.orthographic)
        metresPerPixel = camera.orthoHeight / h;
    else
        metresPerPixel = 2.0 * glm::length(camera.target - camera.position) *
                         std::tan(glm::radians(double(camera.fovDegrees)) / 2.0) / h;
    if (!(metresPerPixel > 0)) return b;
    const double len = niceLength(metresPerPixel * w * 0.18);
    b.barPixels = int(std::lround(len / metresPerPixel));
    b.label = formatDistance(len) + (camera.orthographic ? "" : " (at view centre)");
    const TextExtent e = measureText(font, b.label, layout.labelPx());
    const float scale = layout.scale();
    const int pad = int(8 * scale), barH = std::max(3, int(5 * scale));
    const int boxW = std::max(b.barPixels, e.width) + 2 * pad, boxH = e.height() + barH + 3 * pad;
    b.box = PixelRect{layout.margin(), h - layout.margin() - boxH, boxW, boxH};
    return b;
}

}  // namespace

OverlayRects overlayRects(const OverlayLayout &layout, const OverlayContent &content,
                          const TransferFunction &tf, const Camera &camera, const Font &font) {
    OverlayRects r;
    const float scale = layout.scale();
    const auto lines = titleLines(layout, content);
    if (!lines.empty()) {
        int w = 0, h = 0;
        for (const auto &[text, px] : lines) {
            const TextExtent e = measureText(font, text, px);
            w = std::max(w, e.width);
            h += e.height() + int(4 * scale);
        }
        const int pad = int(8 * scale);
        r.title =
            PixelRect{layout.margin(), layout.margin(), w + 2 * pad, h + 2 * pad - int(4 * scale)};
    }
    if (content.colourBar) {
        const ColourBarOptions o = placedColourBar(layout, content, tf, font);
        const PixelRect e = colourBarExtent(tf, font, o);
        r.colourBar = PixelRect{o.x, o.y, e.w, e.h};
    }
    if (content.northArrow &&
        glm::length(northOnImage(camera, layout.width(), layout.height())) > 0.f)
        r.northArrow = northArrowBox(layout);
    if (content.scaleBar) r.scaleBar = placedScaleBar(layout, camera, font).box;
    return r;
}

std::vector<PixelRect> OverlayRects::all() const {
    std::vector<PixelRect> out;
    for (const PixelRect &q : {title, colourBar, northArrow, scaleBar})
        if (q.w > 0 && q.h > 0) out.push_back(q);
    return out;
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
    const OverlayRects rects = overlayRects(layout, content, tf, camera, font);
    if (rects.title.w > 0) {
        fillRect(fb, rects.title.x, rects.title.y, rects.title.w, rects.title.h, panel);
        const int pad = int(8 * scale);
        int y = margin + pad;
        for (const auto &[text, px] : titleLines(layout, content)) {
            drawText(fb, font, margin + pad, y, text, px, white);
            y += measureText(font, text, px).height() + int(4 * scale);
        }
    }

    // Colour bar, right edge
    if (content.colourBar) {
        drawColourBar(fb, tf, font, placedColourBar(layout, content, tf, font));
    }

    // North arrow, top right (above the colour bar)
    if (content.northArrow) {
        const glm::vec2 dir = northOnImage(camera, fb.width, fb.height);
        const PixelRect box = northArrowBox(layout);
        if (glm::length(dir) > 0.f) {
            fillRect(fb, box.x, box.y, box.w, box.h, panel);
            const glm::vec2 c(box.x + 0.5f * box.w, box.y + 0.5f * box.h + 0.08f * box.h);
            const float r = 0.3f * box.w, half = std::max(1.f, 1.5f * scale);
            const glm::vec2 tip = c + r * dir, tail = c - r * dir;
            const glm::vec2 side(-dir.y, dir.x);
            const glm::vec2 b1 = tip - 0.45f * r * dir + 0.3f * r * side;
            const glm::vec2 b2 = tip - 0.45f * r * dir - 0.3f * r * side;
            // the shaft and the head, antialiased by 4 x 4 coverage
            for (int y = box.y; y < box.y + box.h; ++y)
                for (int x = box.x; x < box.x + box.w; ++x) {
                    int hits = 0;
                    for (int sy = 0; sy < 4; ++sy)
                        for (int sx = 0; sx < 4; ++sx) {
                            const glm::vec2 p(x + (sx + 0.5f) / 4.f, y + (sy + 0.5f) / 4.f);
                            const glm::vec2 ab = tip - 0.4f * r * dir - tail;
                            const float u =
                                std::clamp(glm::dot(p - tail, ab) / glm::dot(ab, ab), 0.f, 1.f);
                            bool in = glm::length(p - (tail + u * ab)) <= half;
                            auto edge = [&](glm::vec2 a, glm::vec2 b) {
                                return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
                            };
                            const float e0 = edge(tip, b1), e1 = edge(b1, b2), e2 = edge(b2, tip);
                            in = in || (e0 >= 0.f && e1 >= 0.f && e2 >= 0.f) ||
                                 (e0 <= 0.f && e1 <= 0.f && e2 <= 0.f);
                            hits += in;
                        }
                    if (hits) fillRect(fb, x, y, 1, 1, glm::vec4(1.f, 1.f, 1.f, hits / 16.f));
                }
            const glm::vec2 label = c + (r + 0.12f * box.w) * dir;
            drawText(fb, font, int(std::lround(label.x)), int(std::lround(label.y)), "N",
                     layout.labelPx(), white, TextAlign{0.5f, 0.5f});
        }
    }

    // Scale bar, bottom left: exact for orthographic views, at the view centre otherwise
    if (content.scaleBar) {
        const ScaleBarPlacement b = placedScaleBar(layout, camera, font);
        if (b.box.w > 0) {
            const int pad = int(8 * scale), barH = std::max(3, int(5 * scale));
            fillRect(fb, b.box.x, b.box.y, b.box.w, b.box.h, panel);
            fillRect(fb, b.box.x + pad, b.box.y + pad, b.barPixels, barH, white);
            drawText(fb, font, b.box.x + pad, b.box.y + 2 * pad + barH, b.label, layout.labelPx(),
                     white);
        }
    }
}

glm::vec2 northOnImage(const Camera &camera, int width, int height) {
    const CameraRays rays(camera, width, height);
    const float reach = camera.orthographic ? 0.1f * camera.orthoHeight
                                            : 0.1f * glm::length(camera.target - camera.position);
    float x0, y0, x1, y1;
    if (!rays.project(camera.target, x0, y0) ||
        !rays.project(camera.target + glm::vec3(0.f, reach, 0.f), x1, y1))
        return glm::vec2(0.f);
    const glm::vec2 d(x1 - x0, y1 - y0);
    const float l = glm::length(d);
    return l > 1e-3f * float(height) ? d / l : glm::vec2(0.f);
}

PixelRect northArrowBox(const OverlayLayout &layout) {
    const int side = int(std::lround(64 * layout.scale()));
    return PixelRect{layout.width() - layout.margin() - side, layout.margin(), side, side};
}

}  // namespace lakecast
