// section_plot.cpp -- section and slice plots (docs/method.md §8), drawn with render/text
// and the colour-bar overlay.
#include "src/section_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/common.hpp>
#include <stdexcept>

#include "render/chart.h"
#include "render/color_metrics.h"

namespace lakecast {

namespace {

const glm::vec4 kInk(0.12f, 0.12f, 0.12f, 1.f);
const glm::vec4 kGrey(0.4f, 0.4f, 0.4f, 1.f);
const glm::dvec3 kLand(0.90, 0.90, 0.90);      // land / outside the grid
const glm::dvec3 kBelowBed(0.80, 0.80, 0.80);  // below the bed (sections), shallower (slices)
const glm::dvec3 kBlankWater(1.0, 1.0, 1.0);   // water whose voxels are blank

/// 1, 2, 2.5, 5 x 10^k giving about `target` intervals over `span`.
double niceStep(double span, int target) {
    if (!(span > 0.0) || !std::isfinite(span)) return 1.0;
    const double raw = span / std::max(target, 1);
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
        if (m * mag >= raw * (1.0 - 1e-9)) return m * mag;
    return 10.0 * mag;
}

/// Multiples of step inside [a, b] (a <= b), robust to rounding.
std::vector<double> ticksIn(double a, double b, double step) {
    std::vector<double> t;
    const double first = std::ceil(a / step - 1e-9) * step;
    for (double v = first; v <= b + step * 1e-9; v += step)
        t.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
    return t;
}

glm::vec4 opaque(const glm::dvec3 &srgb) {
    return glm::vec4(srgbToLinear(float(srgb.r)), srgbToLinear(float(srgb.g)),
                     srgbToLinear(float(srgb.b)), 1.f);
}

/// Anti-aliased strokes: the coverage of each stroke is accumulated with max() (joints do
/// not darken) and composited once.
class Stroke {
  public:
    Stroke(Framebuffer &fb, PixelRect clip) : m_fb(fb), m_clip(clip) {
        m_cov.assign(std::size_t(std::max(clip.w, 0)) * std::max(clip.h, 0), 0.f);
    }
    void segment(glm::dvec2 a, glm::dvec2 b, double width) {
        const double r = 0.5 * width + 1.0;
        const int x0 = std::max(m_clip.x, int(std::floor(std::min(a.x, b.x) - r)));
        const int x1 = std::min(m_clip.x + m_clip.w - 1, int(std::ceil(std::max(a.x, b.x) + r)));
        const int y0 = std::max(m_clip.y, int(std::floor(std::min(a.y, b.y) - r)));
        const int y1 = std::min(m_clip.y + m_clip.h - 1, int(std::ceil(std::max(a.y, b.y) + r)));
        const glm::dvec2 ab = b - a;
        const double len2 = ab.x * ab.x + ab.y * ab.y;
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                const glm::dvec2 p(x + 0.5, y + 0.5);
                double t = len2 > 0.0 ? ((p.x - a.x) * ab.x + (p.y - a.y) * ab.y) / len2 : 0.0;
                t = std::clamp(t, 0.0, 1.0);
                const glm::dvec2 q = a + t * ab;
                const double dist = std::hypot(p.x - q.x, p.y - q.y);
                const float cov = float(std::clamp(0.5 * width + 0.5 - dist, 0.0, 1.0));
                float &c = m_cov[std::size_t(y - m_clip.y) * m_clip.w + (x - m_clip.x)];
                c = std::max(c, cov);
            }
    }
    void polyline(const std::vector<glm::dvec2> &pts, double width) {
        for (std::size_t i = 1; i < pts.size(); ++i) segment(pts[i - 1], pts[i], width);
        if (pts.size() == 1) segment(pts[0], pts[0], width);
    }
    /// Composites colour (straight sRGB + alpha) with the accumulated coverage.
    void paint(const glm::vec4 &colourSrgb) {
        const glm::vec4 src = premultipliedLinear(colourSrgb);
        for (int y = 0; y < m_clip.h; ++y)
            for (int x = 0; x < m_clip.w; ++x) {
                const float c = m_cov[std::size_t(y) * m_clip.w + x];
                if (c > 0.f) blendPixel(m_fb, m_clip.x + x, m_clip.y + y, src * c);
            }
        std::fill(m_cov.begin(), m_cov.end(), 0.f);
    }

  private:
    Framebuffer &m_fb;
    PixelRect m_clip;
    std::vector<float> m_cov;
};

/// Splits a column series into runs of finite values and strokes each as a polyline.
void strokeSeries(Stroke &st, const std::vector<float> &depth, const PlotAxes &a, double depthMax,
                  double width) {
    std::vector<glm::dvec2> run;
    auto flush = [&] {
        if (run.size() >= 2) st.polyline(run, width);
        run.clear();
    };
    for (std::size_t c = 0; c < depth.size(); ++c) {
        if (!std::isfinite(depth[c])) {
            flush();
            continue;
        }
        run.emplace_back(a.plot.x + c + 0.5, a.plot.y + depth[c] / depthMax * a.plot.h);
    }
    flush();
}

struct Layout {
    float scale = 1.f;
    int margin = 16;
    float titlePx = 20.f, subPx = 14.f, labelPx = 14.f, tickPx = 13.f;
};

Layout makeLayout(int height) {
    Layout l;
    l.scale = std::max(0.6f, height / 720.f);
    l.margin = int(16 * l.scale);
    l.titlePx = 20.f * l.scale;
    l.subPx = 14.f * l.scale;
    l.labelPx = 14.f * l.scale;
    l.tickPx = 13.f * l.scale;
    return l;
}

ColourBarOptions barOptions(const TransferFunction &tf, const Font &font, const Layout &l,
                            const std::string &title, int length) {
    ColourBarOptions o;
    o.vertical = true;
    o.length = length;
    o.thickness = int(20 * l.scale);
    o.fontPx = l.tickPx;
    o.title = title;
    o.textColour = kInk;
    o.panelColour = glm::vec4(0.f);
    o.padding = int(4 * l.scale);
    (void)tf;
    (void)font;
    return o;
}

/// A tick label with as many decimals as the step needs (step 0.5 -> "1.5", step 1 -> "2").
std::string axisNumber(double v, double step) {
    int decimals = 0;
    while (decimals < 6) {
        const double scaled = step * std::pow(10.0, decimals);
        if (std::abs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled)) break;
        ++decimals;
    }
    char b[64];
    std::snprintf(b, sizeof b, "%.*f", decimals, std::abs(v) < 1e-12 ? 0.0 : v);
    return b;
}

/// Frame, ticks and labels of a plot.
void drawAxes(Framebuffer &fb, const Font &font, const Layout &l, const PlotAxes &a, double xStep,
              double yStep) {
    const PixelRect &p = a.plot;
    const int tick = std::max(3, int(5 * l.scale));
    fillRect(fb, p.x - 1, p.y - 1, p.w + 2, 1, kInk);
    fillRect(fb, p.x - 1, p.y + p.h, p.w + 2, 1, kInk);
    fillRect(fb, p.x - 1, p.y - 1, 1, p.h + 2, kInk);
    fillRect(fb, p.x + p.w, p.y - 1, 1, p.h + 2, kInk);
    const double xs = (a.xRight - a.xLeft), ys = (a.yBottom - a.yTop);
    for (double v : a.xTicks) {
        const int x = p.x + int(std::lround((v - a.xLeft) / xs * p.w));
        fillRect(fb, std::min(x, p.x + p.w - 1), p.y + p.h, 1, tick, kInk);
        drawText(fb, font, x, p.y + p.h + tick + int(3 * l.scale), axisNumber(v / a.unit, xStep),
                 l.tickPx, kInk, {0.5f, 0.f});
    }
    for (double v : a.yTicks) {
        const int y = p.y + int(std::lround((v - a.yTop) / ys * p.h));
        fillRect(fb, p.x - 1 - tick, std::min(y, p.y + p.h - 1), tick, 1, kInk);
        drawText(fb, font, p.x - tick - int(5 * l.scale), y, axisNumber(v, yStep), l.tickPx, kInk,
                 {1.f, 0.5f});
    }
    const TextExtent te = measureText(font, "0", l.tickPx);
    drawText(fb, font, p.x + p.w / 2, p.y + p.h + tick + te.height() + int(10 * l.scale), a.xLabel,
             l.labelPx, kInk, {0.5f, 0.f});
    int widest = 0;
    for (double v : a.yTicks)
        widest = std::max(widest, measureText(font, axisNumber(v, yStep), l.tickPx).width);
    drawTextVertical(fb, font, p.x - tick - widest - int(14 * l.scale), p.y + p.h / 2, a.yLabel,
                     l.labelPx, kInk, {1.f, 0.5f});
}

void drawTitles(Framebuffer &fb, const Font &font, const Layout &l, int x, const std::string &title,
                const std::string &subtitle) {
    int y = l.margin;
    if (!title.empty()) {
        drawText(fb, font, x, y, title, l.titlePx, kInk);
        y += measureText(font, title, l.titlePx).height() + int(2 * l.scale);
    }
    if (!subtitle.empty()) drawText(fb, font, x, y, subtitle, l.subPx, kGrey);
}

int titleBlockHeight(const Font &font, const Layout &l) {
    return l.margin + measureText(font, "Ag", l.titlePx).height() + int(2 * l.scale) +
           measureText(font, "Ag", l.subPx).height() + int(14 * l.scale);
}

/// The frame of a plot image: the title block above, the axis labels below, and the colour
/// bar of the right column (its length `barShare` of the height left between them).
struct PlotFrame {
    int top = 0, bottom = 0, availH = 0;
    ColourBarOptions bar;
    PixelRect barRect;
};

PlotFrame plotFrame(const TransferFunction &tf, const Font &font, const Layout &l,
                    const SectionPlotOptions &o, float barShare) {
    PlotFrame f;
    f.top = titleBlockHeight(font, l);
    f.bottom = int(l.tickPx * 1.3f + l.labelPx * 1.3f + 30 * l.scale);
    f.availH = o.height - f.top - f.bottom;
    f.bar = barOptions(tf, font, l, o.colourBarTitle, int(f.availH * barShare));
    f.barRect = colourBarExtent(tf, font, f.bar);
    return f;
}

/// The bounding box (lake-local metres, whole cells) of the grid's water columns.
bool waterExtent(const Volume &volume, glm::dvec2 &lo, glm::dvec2 &hi) {
    const GridGeometry &g = volume.grid();
    lo = glm::dvec2(1e300);
    hi = glm::dvec2(-1e300);
    bool any = false;
    for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
            const float h = g.depth[g.columnIndex(i, j)];
            if (!(std::isfinite(h) && h > 0.f)) continue;
            const double x = g.x0 + i * double(g.dx), y = g.y0 + j * double(g.dy);
            lo = glm::min(lo, glm::dvec2(x - 0.5 * g.dx, y - 0.5 * g.dy));
            hi = glm::max(hi, glm::dvec2(x + 0.5 * g.dx, y + 0.5 * g.dy));
            any = true;
        }
    return any;
}

/// Widens [lo, hi] about its centre to the aspect w / h (metres per pixel equal).
void fitAspect(glm::dvec2 &lo, glm::dvec2 &hi, double w, double h) {
    const glm::dvec2 c = 0.5 * (lo + hi);
    glm::dvec2 ext = hi - lo;
    if (ext.x / ext.y < w / h)
        ext.x = ext.y * w / h;
    else
        ext.y = ext.x * h / w;
    lo = c - 0.5 * ext;
    hi = c + 0.5 * ext;
}

/// The lake (water shaded by depth) and the transect, A at its start, B at its end.
void drawInset(Framebuffer &fb, const Font &font, const Layout &l, const Volume &volume,
               const std::vector<glm::dvec2> &polyline, PixelRect box) {
    glm::dvec2 lo, hi;
    if (!waterExtent(volume, lo, hi)) {
        lo = glm::dvec2(volume.renderBounds().lo);
        hi = glm::dvec2(volume.renderBounds().hi);
    }
    for (const auto &p : polyline) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    const glm::dvec2 pad = 0.06 * (hi - lo) + glm::dvec2(1.0);
    lo -= pad;
    hi += pad;
    fitAspect(lo, hi, box.w, box.h);
    const double hMax = std::max(volume.maxDepth(), 1e-6f);
    const glm::dvec3 shallow(0.80, 0.89, 0.96), deep(0.30, 0.52, 0.74);
    for (int y = 0; y < box.h; ++y)
        for (int x = 0; x < box.w; ++x) {
            const double wx = lo.x + (x + 0.5) / box.w * (hi.x - lo.x);
            const double wy = hi.y - (y + 0.5) / box.h * (hi.y - lo.y);
            const float h = volume.depthAt(float(wx), float(wy));
            const glm::dvec3 c = std::isfinite(h) && h > 0.f
                                     ? glm::mix(shallow, deep, std::min(1.0, h / hMax))
                                     : glm::dvec3(0.97, 0.97, 0.95);
            fb.at(box.x + x, box.y + y) = opaque(c);
        }
    auto toPx = [&](glm::dvec2 p) {
        return glm::dvec2(box.x + (p.x - lo.x) / (hi.x - lo.x) * box.w,
                          box.y + (hi.y - p.y) / (hi.y - lo.y) * box.h);
    };
    std::vector<glm::dvec2> px;
    for (const auto &p : polyline) px.push_back(toPx(p));
    Stroke st(fb, box);
    st.polyline(px, 2.0 * l.scale + 0.5);
    st.paint(glm::vec4(0.85f, 0.1f, 0.1f, 1.f));
    st.segment(px.front(), px.front(), 5.0 * l.scale);
    st.segment(px.back(), px.back(), 5.0 * l.scale);
    st.paint(glm::vec4(0.85f, 0.1f, 0.1f, 1.f));
    // Labels beside the ends, pushed away from the line
    auto label = [&](const glm::dvec2 &at, const glm::dvec2 &away, const std::string &s) {
        glm::dvec2 dir = away;
        const double n = std::hypot(dir.x, dir.y);
        dir = n > 0 ? dir / n : glm::dvec2(-1.0, 0.0);
        const glm::dvec2 q = at + dir * double(9.f * l.scale);
        const int tx =
            std::clamp(int(q.x), box.x + int(6 * l.scale), box.x + box.w - int(6 * l.scale));
        const int ty =
            std::clamp(int(q.y), box.y + int(7 * l.scale), box.y + box.h - int(7 * l.scale));
        drawText(fb, font, tx, ty, s, l.tickPx, glm::vec4(0.6f, 0.f, 0.f, 1.f), {0.5f, 0.5f});
    };
    label(px.front(), px.front() - px[1], "A");
    label(px.back(), px.back() - px[px.size() - 2], "B");
    // North arrow, top right
    const int ax = box.x + box.w - int(10 * l.scale), ay = box.y + int(6 * l.scale);
    drawText(fb, font, ax, ay, "N", l.tickPx * 0.9f, kInk, {0.5f, 0.f});
    Stroke arrow(fb, box);
    const double top = ay + measureText(font, "N", l.tickPx * 0.9f).height() + 1.0;
    arrow.segment({ax + 0.0, top + 14.0 * l.scale}, {ax + 0.0, top}, 1.5);
    arrow.segment({ax + 0.0, top}, {ax - 3.5 * l.scale, top + 5.0 * l.scale}, 1.5);
    arrow.segment({ax + 0.0, top}, {ax + 3.5 * l.scale, top + 5.0 * l.scale}, 1.5);
    arrow.paint(kInk);
    // Frame
    fillRect(fb, box.x - 1, box.y - 1, box.w + 2, 1, kGrey);
    fillRect(fb, box.x - 1, box.y + box.h, box.w + 2, 1, kGrey);
    fillRect(fb, box.x - 1, box.y - 1, 1, box.h + 2, kGrey);
    fillRect(fb, box.x + box.w, box.y - 1, 1, box.h + 2, kGrey);
}

std::string fmtShort(double v, int precision = 3) {
    char b[64];
    std::snprintf(b, sizeof b, "%.*g", precision, v);
    return b;
}

/// "x 8100" (two significant digits), "x 3.5" for small ones.
std::string exaggerationText(double e) {
    if (!(e > 0.0) || !std::isfinite(e)) return "?";
    const double mag = std::pow(10.0, std::floor(std::log10(e)) - 1.0);
    const double r = std::round(e / mag) * mag;
    char b[64];
    std::snprintf(b, sizeof b, r >= 10.0 ? "\u00d7%.0f" : "\u00d7%.2g", r);
    return b;
}

}  // namespace

double axisUnit(double spanMetres) { return spanMetres >= 2000.0 ? 1000.0 : 1.0; }

glm::dvec3 sectionColour(const TransferFunction &tf, float value, bool logValues) {
    const double x = logValues ? std::exp(double(value)) : double(value);
    return tf.colour(tf.normalise(x));
}

double meanLayerDeltaE76(const Volume &volume, const Section &section, const TransferFunction &tf,
                         bool logValues, std::size_t *pairs, double valueLo, double valueHi) {
    const bool filter = valueLo < valueHi;
    auto inRange = [&](float v) {
        const double x = logValues ? std::exp(double(v)) : double(v);
        return x >= valueLo && x < valueHi;
    };
    const int nk = int(section.layerDepth.size());
    const float e = volume.exaggeration();
    double sum = 0.0;
    std::size_t n = 0;
    auto quantised = [](const glm::dvec3 &c) {
        return glm::dvec3(toByte(c.r), toByte(c.g), toByte(c.b)) / 255.0;
    };
    for (int c = 0; c < section.columns; ++c) {
        const glm::dvec2 p = section.position[c];
        for (int k = 0; k + 1 < nk; ++k) {
            const float d0 = section.layerDepth[k][c], d1 = section.layerDepth[k + 1][c];
            if (!std::isfinite(d0) || !std::isfinite(d1)) continue;
            const float v0 = volume.sample(glm::vec3(float(p.x), float(p.y), -d0 * e));
            const float v1 = volume.sample(glm::vec3(float(p.x), float(p.y), -d1 * e));
            if (!std::isfinite(v0) || !std::isfinite(v1)) continue;
            if (filter && !(inRange(v0) && inRange(v1))) continue;
            sum += deltaE76(quantised(sectionColour(tf, v0, logValues)),
                            quantised(sectionColour(tf, v1, logValues)));
            ++n;
        }
    }
    if (pairs) *pairs = n;
    return n ? sum / double(n) : 0.0;
}

SectionPlot plotSection(const Volume &volume, const std::vector<glm::dvec2> &polyline,
                        const TransferFunction &tf, const Font &font, const SectionPlotOptions &o) {
    if (polyline.size() < 2)
        throw std::invalid_argument("plotSection: a transect needs at least 2 vertices");
    const Layout l = makeLayout(o.height);
    SectionPlot out;
    out.image = Framebuffer(o.width, o.height, glm::vec4(1.f));
    Framebuffer &fb = out.image;

    // Right column: the colour bar above the map inset
    PlotFrame frame = plotFrame(tf, font, l, o, 0.5f);
    const int top = frame.top, availH = frame.availH;
    ColourBarOptions &bar = frame.bar;
    const PixelRect barRect = frame.barRect;
    const int insetW = o.inset ? int(o.width * 0.2f) : 0;
    const int rightW = std::max(o.colourBar ? barRect.w : 0, insetW);
    const int left = int(88 * l.scale);
    PlotAxes &a = out.axes;
    a.plot = {left, top, o.width - left - rightW - 3 * l.margin, availH};
    if (a.plot.w < 16 || a.plot.h < 16)
        throw std::invalid_argument("plotSection: the image is too small for a plot");

    // Axes: distance along the transect, depth down to the deepest bed (rounded up)
    const double length = polylineLength(polyline);
    SectionSampling probe;
    probe.columns = a.plot.w;
    probe.rows = 1;
    probe.layers = o.layers;
    const Section bedOnly = sampleSection(volume, polyline, probe);
    const double maxBed = std::max(double(bedOnly.maxBed()), 1e-3);
    const double yStep = niceStep(maxBed, 7);
    const double depthMax = std::ceil(maxBed / yStep - 1e-9) * yStep;
    SectionSampling sampling = probe;
    sampling.rows = a.plot.h;
    sampling.depthMax = depthMax;
    out.section = sampleSection(volume, polyline, sampling);
    const Section &s = out.section;
    a.unit = axisUnit(length);
    const double xStep = niceStep(length / a.unit, 8) * a.unit;
    a.xLeft = 0.0;
    a.xRight = length;
    a.yTop = 0.0;
    a.yBottom = depthMax;
    a.xTicks = ticksIn(0.0, length, xStep);
    a.yTicks = ticksIn(0.0, depthMax, yStep);
    a.xLabel =
        std::string("distance along the transect from A (") + (a.unit == 1000.0 ? "km" : "m") + ")";
    a.yLabel = "depth (m)";

    // The raster
    for (int r = 0; r < s.rows; ++r) {
        const double d = (r + 0.5) / s.rows * s.depthMax;
        for (int c = 0; c < s.columns; ++c) {
            const float v = s.value(r, c);
            const float h = s.bed[c];
            glm::dvec3 col;
            if (std::isfinite(v))
                col = sectionColour(tf, v, o.logValues);
            else if (!(h > 0.f))
                col = kLand;
            else if (d > h)
                col = kBelowBed;
            else
                col = kBlankWater;
            fb.at(a.plot.x + c, a.plot.y + r) = opaque(col);
        }
    }
    // Layer interfaces, faint; then the bed, closed to the surface at the shores
    Stroke st(fb, a.plot);
    if (o.interfaces) {
        for (const auto &q : s.interfaceDepth) strokeSeries(st, q, a, s.depthMax, 1.0 * l.scale);
        st.paint(glm::vec4(0.f, 0.f, 0.f, 0.35f));
    }
    strokeSeries(st, s.bed, a, s.depthMax, 2.0 * l.scale);
    for (int c = 0; c < s.columns; ++c) {
        const bool water = s.bed[c] > 0.f;
        const bool prev = c > 0 && s.bed[c - 1] > 0.f,
                   next = c + 1 < s.columns && s.bed[c + 1] > 0.f;
        if (water && (!prev || !next)) {
            const double x = a.plot.x + c + (prev ? 1.0 : 0.0);
            st.segment({x, double(a.plot.y)}, {x, a.plot.y + s.bed[c] / s.depthMax * a.plot.h},
                       2.0 * l.scale);
        }
    }
    st.paint(glm::vec4(0.15f, 0.15f, 0.15f, 1.f));

    drawAxes(fb, font, l, a, xStep / a.unit, yStep);
    // The ends and inner vertices of the transect along the top edge
    drawText(fb, font, a.plot.x, a.plot.y - int(3 * l.scale), "A", l.labelPx, kInk, {0.5f, 1.f});
    drawText(fb, font, a.plot.x + a.plot.w, a.plot.y - int(3 * l.scale), "B", l.labelPx, kInk,
             {0.5f, 1.f});
    {
        Stroke v(fb, {0, 0, fb.width, fb.height});
        for (std::size_t i = 1; i + 1 < s.vertexDistance.size(); ++i) {
            const double x = a.plot.x + s.vertexDistance[i] / length * a.plot.w;
            const double y = a.plot.y - 1.0;
            v.segment({x - 4.0 * l.scale, y - 6.0 * l.scale}, {x, y}, 1.2);
            v.segment({x + 4.0 * l.scale, y - 6.0 * l.scale}, {x, y}, 1.2);
        }
        v.paint(kInk);
    }

    // Titles
    std::string subtitle = o.subtitle;
    if (subtitle.empty()) {
        const GridGeometry &g = volume.grid();
        const double pxPerMz = a.plot.h / depthMax, pxPerMx = a.plot.w / length;
        subtitle = "transect A-B, " + std::to_string(polyline.size()) + " vertices, " +
                   fmtShort(length / a.unit) + (a.unit == 1000.0 ? " km" : " m") + "; " +
                   std::to_string(g.nk) +
                   (g.vertical == VerticalKind::Sigma ? " sigma layers" : " z levels") +
                   (o.interfaces ? " (interfaces: faint lines)" : "") +
                   (o.layers == LayerSampling::Cells ? ", one value per layer" : "") +
                   "; vertical exaggeration " + exaggerationText(pxPerMz / pxPerMx) +
                   " in this plot";
    }
    drawTitles(fb, font, l, a.plot.x, o.title, subtitle);

    // Colour bar and inset in the right column
    const int colX = a.plot.x + a.plot.w + 2 * l.margin;
    if (o.colourBar) {
        bar.x = colX;
        bar.y = a.plot.y;
        drawColourBar(fb, tf, font, bar);
    }
    if (o.inset) {
        glm::dvec2 lo, hi;
        if (!waterExtent(volume, lo, hi)) {
            lo = glm::dvec2(volume.renderBounds().lo);
            hi = glm::dvec2(volume.renderBounds().hi);
        }
        const double aspect = std::clamp((hi.y - lo.y) / (hi.x - lo.x), 0.3, 1.2);
        const int spaceBelowBar =
            a.plot.y + a.plot.h - (o.colourBar ? bar.y + barRect.h : a.plot.y);
        const int ih =
            std::min(int(insetW * aspect), std::max(spaceBelowBar - l.margin, int(40 * l.scale)));
        PixelRect box{o.width - l.margin - insetW, a.plot.y + a.plot.h - ih, insetW, ih};
        drawInset(fb, font, l, volume, polyline, box);
    }
    return out;
}

SlicePlot plotSlice(const Volume &volume, const SliceSampling &sampling, const TransferFunction &tf,
                    const Font &font, const SectionPlotOptions &o) {
    const Layout l = makeLayout(o.height);
    SlicePlot out;
    out.image = Framebuffer(o.width, o.height, glm::vec4(1.f));
    Framebuffer &fb = out.image;
    PlotFrame frame = plotFrame(tf, font, l, o, 0.6f);
    const int top = frame.top, availH = frame.availH;
    ColourBarOptions &bar = frame.bar;
    const PixelRect barRect = frame.barRect;
    const int left = int(96 * l.scale);
    PlotAxes &a = out.axes;
    a.plot = {left, top, o.width - left - (o.colourBar ? barRect.w : 0) - 3 * l.margin, availH};
    if (a.plot.w < 16 || a.plot.h < 16)
        throw std::invalid_argument("plotSlice: the image is too small for a plot");

    glm::dvec2 lo, hi;
    if (!waterExtent(volume, lo, hi)) {
        lo = glm::dvec2(volume.renderBounds().lo);
        hi = glm::dvec2(volume.renderBounds().hi);
    }
    const glm::dvec2 pad = 0.03 * (hi - lo);
    lo -= pad;
    hi += pad;
    fitAspect(lo, hi, a.plot.w, a.plot.h);
    SliceSampling sp = sampling;
    sp.columns = a.plot.w;
    sp.rows = a.plot.h;
    sp.lo = lo;
    sp.hi = hi;
    out.slice = sampleSlice(volume, sp);
    const Slice &s = out.slice;

    for (int r = 0; r < s.rows; ++r)
        for (int c = 0; c < s.columns; ++c) {
            const float v = s.value(r, c);
            const float h = s.bed[std::size_t(r) * s.columns + c];
            glm::dvec3 col;
            if (std::isfinite(v))
                col = sectionColour(tf, v, o.logValues);
            else if (!(h > 0.f))
                col = kLand;
            else if (!sampling.byLayer && sampling.depth > h)
                col = kBelowBed;
            else
                col = kBlankWater;
            fb.at(a.plot.x + c, a.plot.y + r) = opaque(col);
        }

    // Axes in the grid's CRS: eastings / northings
    const glm::dvec2 clo = lo + o.crsOrigin, chi = hi + o.crsOrigin;
    a.unit = axisUnit(std::max(chi.x - clo.x, chi.y - clo.y));
    const double step = niceStep(std::max(chi.x - clo.x, chi.y - clo.y) / a.unit, 9) * a.unit;
    a.xLeft = clo.x;
    a.xRight = chi.x;
    a.yTop = chi.y;
    a.yBottom = clo.y;
    a.xTicks = ticksIn(clo.x, chi.x, step);
    for (double v : ticksIn(clo.y, chi.y, step)) a.yTicks.push_back(v);
    const std::string unit = a.unit == 1000.0 ? "km" : "m";
    const std::string crs = o.crsName.empty() ? "" : ", " + o.crsName;
    a.xLabel = "easting (" + unit + crs + ")";
    a.yLabel = "northing (" + unit + ")";
    {
        // drawAxes prints x ticks / unit but y ticks as they are: scale y for display
        PlotAxes disp = a;
        disp.yTop = a.yTop / a.unit;
        disp.yBottom = a.yBottom / a.unit;
        for (double &v : disp.yTicks) v /= a.unit;
        drawAxes(fb, font, l, disp, step / a.unit, step / a.unit);
    }
    // North arrow, top right inside the map
    {
        const int ax = a.plot.x + a.plot.w - int(16 * l.scale), ay = a.plot.y + int(8 * l.scale);
        drawText(fb, font, ax, ay, "N", l.labelPx, kInk, {0.5f, 0.f});
        const double t = ay + measureText(font, "N", l.labelPx).height() + 1.0;
        Stroke arrow(fb, a.plot);
        arrow.segment({double(ax), t + 18.0 * l.scale}, {double(ax), t}, 2.0);
        arrow.segment({double(ax), t}, {ax - 5.0 * l.scale, t + 7.0 * l.scale}, 2.0);
        arrow.segment({double(ax), t}, {ax + 5.0 * l.scale, t + 7.0 * l.scale}, 2.0);
        arrow.paint(kInk);
    }
    std::string subtitle = o.subtitle;
    if (subtitle.empty()) {
        const GridGeometry &g = volume.grid();
        if (sampling.byLayer)
            subtitle =
                std::string(g.vertical == VerticalKind::Sigma ? "sigma layer " : "z level ") +
                std::to_string(sampling.layer) + " of " + std::to_string(g.nk) +
                " (0 = surface), at its centre depth";
        else
            subtitle = "horizontal slice at " + fmtShort(sampling.depth) +
                       " m depth; grey: water shallower than that";
        subtitle += "; north up";
    }
    drawTitles(fb, font, l, a.plot.x, o.title, subtitle);
    if (o.colourBar) {
        bar.x = a.plot.x + a.plot.w + 2 * l.margin;
        bar.y = a.plot.y + (a.plot.h - barRect.h) / 2;
        drawColourBar(fb, tf, font, bar);
    }
    return out;
}

}  // namespace lakecast
