// colour_bar.cpp -- the colour-bar overlay.
#include "render/colour_bar.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "render/chart.h"

namespace lakecast {

namespace {

struct Tick {
    double pos;  // fraction along the bar, 0 = low end
    std::string label;
    bool shown;
};

std::vector<Tick> layoutTicks(const TransferFunction &tf, const Font &font,
                              const ColourBarOptions &o) {
    const int n = tf.bins();
    const double step = (tf.hi() - tf.lo()) / n;
    std::vector<Tick> ticks;
    for (int i = 0; i <= n; ++i)
        ticks.push_back(
            {tf.boundaryPosition(i), formatTickValue(tf.boundaryValue(i), step), false});
    // Keep the ends, then fill in labels with room around them, low to high
    auto extentAlong = [&](const Tick &t) {
        const TextExtent e = measureText(font, t.label, o.fontPx);
        return (o.vertical ? e.height() : e.width) + 4;
    };
    auto fits = [&](std::size_t k) {
        for (std::size_t j = 0; j < ticks.size(); ++j) {
            if (j == k || !ticks[j].shown) continue;
            const double d = std::abs(ticks[j].pos - ticks[k].pos) * o.length;
            if (d < 0.5 * (extentAlong(ticks[j]) + extentAlong(ticks[k]))) return false;
        }
        return true;
    };
    ticks.front().shown = true;
    ticks.back().shown = true;  // both ends, even on a bar too short for more
    for (std::size_t k = 1; k + 1 < ticks.size(); ++k) ticks[k].shown = fits(k);
    return ticks;
}

int labelSpan(const std::vector<Tick> &ticks, const Font &font, const ColourBarOptions &o) {
    int m = 0;
    for (const auto &t : ticks) {
        const TextExtent e = measureText(font, t.label, o.fontPx);
        m = std::max(m, o.vertical ? e.width : e.height());
    }
    return m;
}

constexpr int kTickLen = 6, kGap = 4;

}  // namespace

PixelRect colourBarExtent(const TransferFunction &tf, const Font &font, const ColourBarOptions &o) {
    const auto ticks = layoutTicks(tf, font, o);
    const int labels = labelSpan(ticks, font, o);
    const TextExtent title = measureText(font, o.title, o.fontPx * 1.1f);
    const int titleH = o.title.empty() ? 0 : title.height() + 6;
    const TextExtent half = measureText(font, "0", o.fontPx);
    PixelRect r{o.x, o.y, 0, 0};
    if (o.vertical) {
        r.w = 2 * o.padding + std::max(o.thickness + kTickLen + kGap + labels, title.width);
        r.h = 2 * o.padding + titleH + o.length + half.height();  // half a label over each end
    } else {
        const int endOverhang = measureText(font, ticks.back().label, o.fontPx).width;
        r.w = 2 * o.padding + std::max(o.length + endOverhang, title.width);
        r.h = 2 * o.padding + titleH + o.thickness + kTickLen + kGap + labels;
    }
    return r;
}

PixelRect drawColourBar(Framebuffer &fb, const TransferFunction &tf, const Font &font,
                        const ColourBarOptions &o) {
    const PixelRect r = colourBarExtent(tf, font, o);
    const auto ticks = layoutTicks(tf, font, o);
    if (o.panelColour.a > 0.f) fillRect(fb, r.x, r.y, r.w, r.h, o.panelColour);
    const float titlePx = o.fontPx * 1.1f;
    const TextExtent titleE = measureText(font, o.title, titlePx);
    const int titleH = o.title.empty() ? 0 : titleE.height() + 6;
    const int halfLabel = measureText(font, "0", o.fontPx).height() / 2;
    if (!o.title.empty())
        drawText(fb, font, r.x + o.padding, r.y + o.padding, o.title, titlePx, o.textColour);

    // Bar origin: bx, by = top-left of the coloured bar
    const int bx = r.x + o.padding;
    const int by = r.y + o.padding + titleH + (o.vertical ? halfLabel : 0);
    const int p = tf.levels();
    auto colourAt = [&](double s) {
        s = std::clamp(s, 0.0, 1.0);
        if (tf.kind() == TfKind::Segment) return tf.colour(s);
        return tf.band()[std::size_t(std::min(int(s * p), p - 1))];
    };
    for (int k = 0; k < o.length; ++k) {
        const double s = (k + 0.5) / o.length;
        const glm::vec4 c(glm::vec3(colourAt(s)), 1.f);
        if (o.vertical)
            fillRect(fb, bx, by + o.length - 1 - k, o.thickness, 1, c);
        else
            fillRect(fb, bx + k, by, 1, o.thickness, c);
    }
    // Outline and ticks
    const glm::vec4 line = o.textColour;
    if (o.vertical) {
        fillRect(fb, bx - 1, by - 1, o.thickness + 2, 1, line);
        fillRect(fb, bx - 1, by + o.length, o.thickness + 2, 1, line);
        fillRect(fb, bx - 1, by, 1, o.length, line);
        fillRect(fb, bx + o.thickness, by, 1, o.length, line);
    } else {
        fillRect(fb, bx - 1, by - 1, o.length + 2, 1, line);
        fillRect(fb, bx - 1, by + o.thickness, o.length + 2, 1, line);
        fillRect(fb, bx - 1, by, 1, o.thickness, line);
        fillRect(fb, bx + o.length, by, 1, o.thickness, line);
    }
    for (const auto &t : ticks) {
        const int along = int(std::lround(t.pos * o.length));
        if (o.vertical) {
            const int y = std::min(by + o.length - along, by + o.length);
            fillRect(fb, bx + o.thickness, y, t.shown ? kTickLen : kTickLen / 2, 1, line);
            if (t.shown)
                drawText(fb, font, bx + o.thickness + kTickLen + kGap, y, t.label, o.fontPx,
                         o.textColour, {0.f, 0.5f});
        } else {
            const int x = std::min(bx + along, bx + o.length);
            fillRect(fb, x, by + o.thickness, 1, t.shown ? kTickLen : kTickLen / 2, line);
            if (t.shown)
                drawText(fb, font, x, by + o.thickness + kTickLen + kGap, t.label, o.fontPx,
                         o.textColour, {0.5f, 0.f});
        }
    }
    return r;
}

}  // namespace lakecast
