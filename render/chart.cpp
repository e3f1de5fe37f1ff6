// chart.cpp -- histogram chart and colour-band image, drawn with render/text.
#include "render/chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace lakecast {

namespace {

const glm::vec4 kInk(0.1f, 0.1f, 0.1f, 1.f);
const glm::vec4 kGrey(0.45f, 0.45f, 0.45f, 1.f);
const glm::vec4 kGrid(0.88f, 0.88f, 0.88f, 1.f);
const glm::vec4 kWhite(1.f, 1.f, 1.f, 1.f);

void hLine(Framebuffer &fb, int x0, int x1, int y, const glm::vec4 &c) {
    fillRect(fb, x0, y, x1 - x0, 1, c);
}
void vLine(Framebuffer &fb, int x, int y0, int y1, const glm::vec4 &c) {
    fillRect(fb, x, y0, 1, y1 - y0, c);
}

}  // namespace

double niceTickStep(double span, int target) {
    if (!(span > 0.0)) return 1.0;
    const double raw = span / std::max(target, 1);
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
        if (m * mag >= raw) return m * mag;
    return 10.0 * mag;
}

HistogramChartLayout histogramChartLayout(const Histogram &hist, const HistogramChartOptions &o) {
    HistogramChartLayout l;
    l.top = o.subtitle.empty() ? 60 : 84;
    l.plotW = o.width - l.left - l.right;
    l.plotH = o.height - l.top - l.bottom;
    l.x0 = l.left;
    l.y0 = l.top + l.plotH;
    std::uint64_t maxCount = 1;
    for (auto c : hist.counts) maxCount = std::max(maxCount, c);
    l.yStep = niceTickStep(double(maxCount) * 1.12, 6);
    l.yMax = std::ceil(double(maxCount) * 1.12 / l.yStep) * l.yStep;
    l.binW = double(l.plotW) / hist.bins();
    return l;
}

TfBandLayout tfBandLayout(const TransferFunction &tf, const BandImageOptions &o) {
    TfBandLayout l;
    const int titleH = 36, countsH = 24, axisH = 64 + (o.xLabel.empty() ? 0 : 22);
    l.bandTop = titleH + countsH;
    l.bandW = tf.levels() * std::max(1, o.pixelWidth);
    l.bandH = o.bandHeight;
    l.width = l.bandW + 2 * l.margin;
    l.height = l.bandTop + l.bandH + axisH;
    return l;
}

int LabelRows::place(double a, double b) {
    for (int row = 0; row < 2; ++row) {
        bool free = true;
        for (const auto &[pa, pb] : m_rows[row]) free = free && (b <= pa || a >= pb);
        if (!free) continue;
        m_rows[row].push_back({a, b});
        return row;
    }
    return -1;
}

std::string formatCount(std::uint64_t n) {
    std::string s = std::to_string(n), out;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (i && (s.size() - i) % 3 == 0) out += ',';
        out += s[i];
    }
    return out;
}

std::string formatTickValue(double x, double step) {
    int decimals = 0;
    if (step > 0.0 && std::isfinite(step))
        decimals = std::clamp(int(std::ceil(-std::log10(step))) + 1, 0, 8);
    if (std::abs(x) >= 1e6 || (std::abs(x) > 0 && std::abs(x) < 1e-4 && decimals >= 8)) {
        char b[32];
        std::snprintf(b, sizeof b, "%.3g", x);
        return b;
    }
    char b[48];
    std::snprintf(b, sizeof b, "%.*f", decimals, x);
    std::string s = b;
    if (s.find('.') != std::string::npos) {  // trim trailing zeros, keep one decimal
        while (s.size() > 1 && s.back() == '0' && s[s.size() - 2] != '.') s.pop_back();
    }
    if (s == "-0" || s == "-0.0") s = s.substr(1);
    return s;
}

Framebuffer drawHistogramChart(const Histogram &hist, const Font &font,
                               const HistogramChartOptions &o) {
    Framebuffer fb(o.width, o.height, glm::vec4(1.f));
    const int n = hist.bins();
    const float titlePx = 22.f, labelPx = 14.f, smallPx = 12.f;
    const HistogramChartLayout L = histogramChartLayout(hist, o);
    const int top = L.top, plotW = L.plotW, plotH = L.plotH;
    const int x0 = L.x0, y0 = L.y0;  // plot origin (bottom-left)

    // Title and subtitle
    drawText(fb, font, o.width / 2, 16, o.title, titlePx, kInk, {0.5f, 0.f});
    if (!o.subtitle.empty())
        drawText(fb, font, o.width / 2, 48, o.subtitle, labelPx, kGrey, {0.5f, 0.f});

    // Y axis: nice ticks, grid lines, labels
    const double yStep = L.yStep, yMax = L.yMax;
    auto yOf = [&](double c) { return y0 - int(std::lround(c / yMax * plotH)); };
    for (double c = 0.0; c <= yMax + 1e-9; c += yStep) {
        const int y = yOf(c);
        hLine(fb, x0, x0 + plotW, y, kGrid);
        hLine(fb, x0 - 6, x0, y, kInk);
        drawText(fb, font, x0 - 10, y, formatCount(std::uint64_t(std::llround(c))), labelPx, kInk,
                 {1.f, 0.5f});
    }
    drawTextVertical(fb, font, 22, top + plotH / 2, o.yLabel, labelPx + 1, kInk, {0.5f, 0.5f});

    // Bars, counts and percentages
    const std::uint64_t total = std::max<std::uint64_t>(hist.total(), 1);
    const double binW = L.binW;
    const int gap = std::max(1, int(binW * 0.08));
    for (int i = 0; i < n; ++i) {
        const int bx0 = x0 + int(std::lround(i * binW)) + gap,
                  bx1 = x0 + int(std::lround((i + 1) * binW)) - gap;
        const int by = yOf(double(hist.counts[i]));
        const glm::vec4 fill = o.barPalette
                                   ? glm::vec4(glm::vec3(o.barPalette->ramp((i + 0.5) / n)), 1.f)
                                   : glm::vec4(0.36f, 0.52f, 0.72f, 1.f);
        fillRect(fb, bx0, by, bx1 - bx0, y0 - by, fill);
        if (hist.counts[i] > 0) {  // outline
            hLine(fb, bx0, bx1, by, kInk);
            vLine(fb, bx0, by, y0, kInk);
            vLine(fb, bx1 - 1, by, y0, kInk);
        }
        const int cx = (bx0 + bx1) / 2;
        char pct[32];
        const double share = 100.0 * double(hist.counts[i]) / double(total);
        if (hist.counts[i] > 0 && share < 0.05)
            std::snprintf(pct, sizeof pct, "<0.1%%");
        else
            std::snprintf(pct, sizeof pct, "%.1f%%", share);
        const std::string cnt = formatCount(hist.counts[i]);
        float px = labelPx;
        while (px > 8.f && measureText(font, cnt, px).width > bx1 - bx0 + gap) px -= 1.f;
        drawText(fb, font, cx, by - 4, pct, std::min(px, smallPx), kGrey, {0.5f, 1.f});
        drawText(fb, font, cx, by - 4 - measureText(font, pct, smallPx).height(), cnt, px, kInk,
                 {0.5f, 1.f});
    }

    // X axis: bin edges in data units
    hLine(fb, x0, x0 + plotW, y0, kInk);
    vLine(fb, x0, top, y0 + 1, kInk);
    const double edgeStep = (hist.hi - hist.lo) / n;
    int lastRight = -100000;
    for (int i = 0; i <= n; ++i) {
        const int x = x0 + int(std::lround(i * binW));
        vLine(fb, x, y0, y0 + 6, kInk);
        const std::string t = formatTickValue(i == n ? hist.hi : hist.binLo(i), edgeStep);
        const int w = measureText(font, t, labelPx).width;
        if (x - w / 2 > lastRight + 4 || i == n) {
            drawText(fb, font, x, y0 + 9, t, labelPx, kInk, {0.5f, 0.f});
            lastRight = x + w / 2;
        }
    }
    drawText(fb, font, x0 + plotW / 2, y0 + 40, o.xLabel, labelPx + 1, kInk, {0.5f, 0.f});
    if (hist.below + hist.above > 0) {
        char b[160];
        std::snprintf(b, sizeof b, "clamped into the end bins: %s below, %s above the range",
                      formatCount(hist.below).c_str(), formatCount(hist.above).c_str());
        drawText(fb, font, x0 + plotW / 2, y0 + 64, b, smallPx, kGrey, {0.5f, 0.f});
    }
    return fb;
}

Framebuffer drawTfBandImage(const TransferFunction &tf, const Font &font,
                            const BandImageOptions &o) {
    const int p = tf.levels(), n = tf.bins();
    const int pw = std::max(1, o.pixelWidth);
    const TfBandLayout L = tfBandLayout(tf, o);
    const int margin = L.margin, bandW = L.bandW, bandTop = L.bandTop;
    const float titlePx = 18.f, labelPx = 13.f, smallPx = 11.f;
    Framebuffer fb(L.width, L.height, glm::vec4(1.f));

    std::string title = o.title;
    if (title.empty()) {
        title = toString(tf.kind()) + " TF: P = " + std::to_string(p) +
                " levels, N = " + std::to_string(n) + " bins, palette " + tf.palette().name;
    }
    drawText(fb, font, fb.width / 2, 8, title, titlePx, kInk, {0.5f, 0.f});

    // The band: column q = the TF's colour at v_q
    for (int q = 0; q < p; ++q) {
        const glm::dvec3 c = tf.kind() == TfKind::Segment ? tf.colour((q + 0.5) / p) : tf.band()[q];
        fillRect(fb, margin + q * pw, bandTop, pw, o.bandHeight, glm::vec4(glm::vec3(c), 1.f));
    }
    // Frame
    hLine(fb, margin - 1, margin + bandW + 1, bandTop - 1, kInk);
    hLine(fb, margin - 1, margin + bandW + 1, bandTop + o.bandHeight, kInk);
    vLine(fb, margin - 1, bandTop - 1, bandTop + o.bandHeight + 1, kInk);
    vLine(fb, margin + bandW, bandTop - 1, bandTop + o.bandHeight + 1, kInk);

    // Bin boundaries: marks through the band edges, values below, pixels per bin above
    auto xOf = [&](double frac) { return margin + int(std::lround(frac * bandW)); };
    const double step = (tf.hi() - tf.lo()) / n;
    LabelRows rows;                // crowded narrow bins (frequency TF) use a second row
    std::vector<int> order{0, n};  // the ends first, so they always show
    for (int i = 1; i < n; ++i) order.push_back(i);
    for (int i : order) {
        const int x = std::min(xOf(tf.boundaryPosition(i)), margin + bandW);
        vLine(fb, x, bandTop - 6, bandTop + 10, kInk);
        vLine(fb, x, bandTop + o.bandHeight - 10, bandTop + o.bandHeight + 7, kInk);
        if (i > 0 && i < n)  // a light hairline through the band
            vLine(fb, x, bandTop + 10, bandTop + o.bandHeight - 10,
                  glm::vec4(1.f, 1.f, 1.f, 0.55f));
        // Labels: the first row that has room (frequency TF: crowded narrow bins)
        const std::string t = formatTickValue(tf.boundaryValue(i), step);
        const int w = measureText(font, t, labelPx).width;
        const int row = rows.place(x - w / 2 - 3, x + (w + 1) / 2 + 3);
        if (row < 0) continue;
        if (row == 1) vLine(fb, x, bandTop + o.bandHeight + 7, bandTop + o.bandHeight + 26, kGrey);
        drawText(fb, font, x, bandTop + o.bandHeight + 9 + row * 19, t, labelPx,
                 row == 0 ? kInk : kGrey, {0.5f, 0.f});
    }
    for (int i = 0; i < n; ++i) {
        const int xa = xOf(tf.boundaryPosition(i)), xb = xOf(tf.boundaryPosition(i + 1));
        const std::string m = std::to_string(tf.pixels()[i]);
        if (measureText(font, m, smallPx).width + 2 <= xb - xa)
            drawText(fb, font, (xa + xb) / 2, bandTop - 6, m, smallPx, kGrey, {0.5f, 1.f});
    }
    drawText(fb, font, margin - 6, bandTop - 6,
             tf.kind() == TfKind::Frequency ? "m_i:" : "pixels:", smallPx, kGrey, {1.f, 1.f});
    if (!o.xLabel.empty())
        drawText(fb, font, fb.width / 2, bandTop + o.bandHeight + 52, o.xLabel, labelPx + 1, kInk,
                 {0.5f, 0.f});
    return fb;
}

}  // namespace lakecast
