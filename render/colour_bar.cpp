// colour_bar.cpp -- the colour-bar overlay: round-number ticks placed where their values
// fall on the bar, bin boundary marks, beyond-range triangles; and unit pretty-printing.
#include "render/colour_bar.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "render/chart.h"

namespace lakecast {

double colourBarPosition(const TransferFunction &tf, double x) {
    const double v = tf.normalise(x);
    return tf.kind() == TfKind::Frequency ? tf.u(v) : v;
}

double colourBarValueAt(const TransferFunction &tf, double s) {
    s = std::clamp(s, 0.0, 1.0);
    double v = s;
    if (tf.kind() == TfKind::Frequency) {
        const double q = s * tf.levels();
        const int n = tf.bins();
        v = 1.0;
        for (int i = 0; i < n; ++i) {
            const int m = tf.pixels()[i], st = tf.starts()[i];
            if (m <= 0) continue;
            if (q <= double(st + m)) {
                const double t = std::clamp((q - st) / double(m), 0.0, 1.0);
                v = (double(i) + t) / double(n);
                break;
            }
        }
    }
    return tf.histogram().valueAt(v);
}

namespace {

/// The roundest value in [a, b] (a multiple of 5, 2 or 1 x 10^k, largest step first),
/// the multiple nearest `target` when several; `step` gets the step used.
double roundestIn(double a, double b, double target, double &step) {
    if (a > b) std::swap(a, b);
    const double span = b - a;
    if (!(span > 0.0) || !std::isfinite(span)) {
        step = std::max(std::abs(a), 1.0) * 1e-3;
        return a;
    }
    for (int k = int(std::floor(std::log10(span))) + 1; k > -300; --k) {
        const double p = std::pow(10.0, k);
        for (double m : {5.0, 2.0, 1.0}) {
            const double st = m * p;
            const double first = std::ceil(a / st - 1e-9), last = std::floor(b / st + 1e-9);
            if (first > last) continue;
            step = st;
            const double nearest = std::clamp(std::round(target / st), first, last);
            const double x = nearest * st;
            return std::abs(x) < 1e-12 * st ? 0.0 : x;
        }
    }
    step = span;
    return a;
}

std::string formatRound(double x, double step) {
    char b[48];
    const double ax = std::abs(x);
    if ((ax >= 1e6 || (ax > 0 && step < 1e-5)) && ax > 0) {
        std::snprintf(b, sizeof b, "%.3g", x);
        return b;
    }
    const int decimals = std::clamp(int(std::ceil(-std::log10(step) - 1e-9)), 0, 8);
    std::snprintf(b, sizeof b, "%.*f", decimals, x);
    std::string s = b;
    if (s.rfind("-0", 0) == 0 && std::strtod(s.c_str(), nullptr) == 0.0) s = s.substr(1);
    return s;
}

int alongExtent(const Font &font, const std::string &label, const ColourBarOptions &o) {
    const TextExtent e = measureText(font, label, o.fontPx);
    return (o.vertical ? e.height() : e.width) + 4;
}

constexpr int kTickLen = 6, kGap = 4, kMarkLen = 4;

int triangleSize(const ColourBarOptions &o) {
    return std::max(4, int(std::lround(o.thickness * 0.9)));
}

struct Ends {
    bool low = false, high = false;
};
Ends clippedEnds(const TransferFunction &tf, const ColourBarOptions &o) {
    if (!o.triangles) return {};
    return {tf.histogram().below > 0, tf.histogram().above > 0};
}

struct Layout {
    std::vector<ColourBarTick> ticks;
    int labelSpan = 0;  // across the bar: the widest (vertical) / tallest (horizontal) label
    int lowOver = 0, highOver = 0;  // label overhang beyond the bar's ends (horizontal)
    int titleH = 0, halfLabel = 0, tri = 0;
    Ends ends;
    PixelRect rect;
    int bx = 0, by = 0;  // the coloured bar's top-left corner
};

Layout layout(const TransferFunction &tf, const Font &font, const ColourBarOptions &o) {
    Layout L;
    L.ticks = colourBarTicks(tf, font, o);
    for (const auto &t : L.ticks) {
        const TextExtent e = measureText(font, t.label, o.fontPx);
        L.labelSpan = std::max(L.labelSpan, o.vertical ? e.width : e.height());
        if (!o.vertical) {
            const int along = int(std::lround(t.pos * o.length));
            L.lowOver = std::max(L.lowOver, e.width / 2 - along);
            L.highOver = std::max(L.highOver, e.width / 2 - (o.length - along));
        }
    }
    const TextExtent title = measureText(font, o.title, o.fontPx * 1.1f);
    L.titleH = o.title.empty() ? 0 : title.height() + 6;
    L.halfLabel = measureText(font, "0", o.fontPx).height() / 2;
    L.ends = clippedEnds(tf, o);
    L.tri = triangleSize(o);
    const int triLow = L.ends.low ? L.tri : 0, triHigh = L.ends.high ? L.tri : 0;
    PixelRect &r = L.rect;
    r.x = o.x;
    r.y = o.y;
    const int mark = o.binMarks ? kMarkLen : 0;
    if (o.vertical) {
        r.w = 2 * o.padding +
              std::max(mark + o.thickness + kTickLen + kGap + L.labelSpan, title.width);
        // half a label over each end, or the triangle if it is longer
        r.h = 2 * o.padding + L.titleH + o.length + std::max(L.halfLabel, triHigh) +
              std::max(L.halfLabel, triLow);
        L.bx = r.x + o.padding + mark;
        L.by = r.y + o.padding + L.titleH + std::max(L.halfLabel, triHigh);
    } else {
        const int lowSide = std::max(std::max(L.lowOver, 0), triLow);
        const int highSide = std::max(std::max(L.highOver, 0), triHigh);
        r.w = 2 * o.padding + std::max(lowSide + o.length + highSide, title.width);
        r.h = 2 * o.padding + L.titleH + mark + o.thickness + kTickLen + kGap + L.labelSpan;
        L.bx = r.x + o.padding + lowSide;
        L.by = r.y + o.padding + L.titleH + mark;
    }
    return L;
}

}  // namespace

std::vector<ColourBarTick> colourBarTicks(const TransferFunction &tf, const Font &font,
                                          const ColourBarOptions &o) {
    std::vector<ColourBarTick> out;
    if (tf.constantField() || o.length < 2) {
        double step = 1.0;
        roundestIn(tf.lo(), tf.lo(), tf.lo(), step);
        out.push_back({tf.lo(), 0.5, formatTickValue(tf.lo(), std::abs(tf.lo()) * 1e-3)});
        return out;
    }
    // One slot per ~2.6 label sizes of bar (5..12 intervals); in each, the roundest value
    const int labelSize =
        alongExtent(font, formatTickValue(tf.hi(), (tf.hi() - tf.lo()) / 10.0), o);
    const int minIntervals = o.length >= 5 * labelSize ? 4 : 1;  // >= 5 labels when there is room
    const int intervals = std::clamp(int(o.length / (2.6 * labelSize)), minIntervals, 12);
    struct Cand {
        double value, pos, step;
    };
    std::vector<Cand> cands;
    for (int j = 0; j <= intervals; ++j) {
        const double s = double(j) / intervals, w = 0.5 / intervals;
        const double a = colourBarValueAt(tf, s - w), b = colourBarValueAt(tf, s + w);
        double step = 0.0;
        const double x = roundestIn(a, b, colourBarValueAt(tf, s), step);
        if (x < tf.lo() - 1e-12 * std::abs(tf.lo()) || x > tf.hi() + 1e-12 * std::abs(tf.hi()))
            continue;
        if (std::any_of(cands.begin(), cands.end(), [&](const Cand &c) { return c.value == x; }))
            continue;
        cands.push_back({x, colourBarPosition(tf, x), step});
    }
    // Keep the roundest first, leaving out any label that would overlap a kept one
    std::vector<std::size_t> order(cands.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return cands[a].step > cands[b].step; });
    std::vector<Cand> kept;
    for (std::size_t k : order) {
        const Cand &c = cands[k];
        const int ext = labelSize;
        const bool overlaps = std::any_of(kept.begin(), kept.end(), [&](const Cand &q) {
            return std::abs(q.pos - c.pos) * o.length < ext;
        });
        if (!overlaps) kept.push_back(c);
    }
    std::sort(kept.begin(), kept.end(), [](const Cand &a, const Cand &b) { return a.pos < b.pos; });
    double finest = 1e300;
    for (const auto &c : kept) finest = std::min(finest, c.step);
    for (const auto &c : kept) out.push_back({c.value, c.pos, formatRound(c.value, finest)});
    return out;
}

PixelRect colourBarExtent(const TransferFunction &tf, const Font &font, const ColourBarOptions &o) {
    return layout(tf, font, o).rect;
}

PixelRect drawColourBar(Framebuffer &fb, const TransferFunction &tf, const Font &font,
                        const ColourBarOptions &o) {
    const Layout L = layout(tf, font, o);
    const PixelRect &r = L.rect;
    if (o.panelColour.a > 0.f) fillRect(fb, r.x, r.y, r.w, r.h, o.panelColour);
    const float titlePx = o.fontPx * 1.1f;
    if (!o.title.empty())
        drawText(fb, font, r.x + o.padding, r.y + o.padding, o.title, titlePx, o.textColour);

    const int bx = L.bx, by = L.by;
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
    // Beyond-range triangles, pointing outwards, in the end colours
    auto triangle = [&](bool high) {
        const glm::vec4 c(glm::vec3(colourAt(high ? 1.0 : 0.0)), 1.f);
        const glm::vec4 line = o.textColour;
        for (int d = 0; d < L.tri; ++d) {
            // half-width of the triangle d pixels beyond the bar's end
            const double half = 0.5 * o.thickness * (1.0 - (d + 0.5) / L.tri);
            const int a = int(std::lround(0.5 * o.thickness - half));
            const int w = std::max(1, int(std::lround(2.0 * half)));
            if (o.vertical) {
                const int y = high ? by - 1 - d : by + o.length + d;
                fillRect(fb, bx + a, y, w, 1, c);
                fillRect(fb, bx + a - 1, y, 1, 1, line);
                fillRect(fb, bx + a + w, y, 1, 1, line);
            } else {
                const int x = high ? bx + o.length + d : bx - 1 - d;
                fillRect(fb, x, by + a, 1, w, c);
                fillRect(fb, x, by + a - 1, 1, 1, line);
                fillRect(fb, x, by + a + w, 1, 1, line);
            }
        }
    };
    if (L.ends.low) triangle(false);
    if (L.ends.high) triangle(true);
    // Outline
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
    // Bin boundary marks on the other side (where the boundaries decide the colours)
    if (o.binMarks && tf.kind() != TfKind::Linear) {
        const glm::vec4 mark(line.r, line.g, line.b, line.a * 0.7f);
        int last = -1000;
        for (int i = 1; i < tf.bins(); ++i) {
            const int along = int(std::lround(tf.boundaryPosition(i) * o.length));
            if (along <= 0 || along >= o.length || along - last < 2) continue;
            last = along;
            if (o.vertical)
                fillRect(fb, bx - 1 - kMarkLen, by + o.length - along, kMarkLen, 1, mark);
            else
                fillRect(fb, bx + along, by - 1 - kMarkLen, 1, kMarkLen, mark);
        }
    }
    // Labelled round-number ticks
    for (const auto &t : L.ticks) {
        const int along = int(std::lround(t.pos * o.length));
        if (o.vertical) {
            const int y = std::min(by + o.length - along, by + o.length);
            fillRect(fb, bx + o.thickness, y, kTickLen, 1, line);
            drawText(fb, font, bx + o.thickness + kTickLen + kGap, y, t.label, o.fontPx,
                     o.textColour, {0.f, 0.5f});
        } else {
            const int x = std::min(bx + along, bx + o.length);
            fillRect(fb, x, by + o.thickness, 1, kTickLen, line);
            drawText(fb, font, x, by + o.thickness + kTickLen + kGap, t.label, o.fontPx,
                     o.textColour, {0.5f, 0.f});
        }
    }
    return r;
}

// ---------------------------------------------------------------------------------
// One bar for several TFs over the same values

namespace {

struct ComparisonLayout {
    std::vector<ColourBarTick> ticks;
    PixelRect rect;
    int bx = 0, by = 0;  // the first strip's top-left corner
    int stripW = 0, stripGap = 0, labelSpan = 0, stripLabelH = 0, titleH = 0, tri = 0;
    Ends ends;
};

/// The shared value axis: a linear TF on the TFs' histogram (its positions are v itself).
TransferFunction comparisonAxis(const std::vector<const TransferFunction *> &tfs) {
    if (tfs.empty()) throw std::invalid_argument("comparison colour bar: no transfer function");
    const TransferFunction &a = *tfs.front();
    for (const TransferFunction *t : tfs)
        if (t->lo() != a.lo() || t->hi() != a.hi() || t->scale() != a.scale() ||
            t->bins() != a.bins())
            throw std::invalid_argument(
                "comparison colour bar: the TFs must share one range, scale and bins");
    return TransferFunction(TfKind::Linear, a.histogram(), a.palette(), 16, a.opacity());
}

ComparisonLayout comparisonLayout(const TransferFunction &axis, std::size_t strips,
                                  const std::vector<std::string> &stripLabels, const Font &font,
                                  const ColourBarOptions &o) {
    ComparisonLayout L;
    L.ticks = colourBarTicks(axis, font, o);
    for (const auto &t : L.ticks)
        L.labelSpan = std::max(L.labelSpan, measureText(font, t.label, o.fontPx).width);
    L.stripGap = std::max(2, o.thickness / 6);
    int labelW = 0;
    for (const std::string &s : stripLabels) {
        const TextExtent e = measureText(font, s, o.fontPx);
        labelW = std::max(labelW, e.width);
        L.stripLabelH = std::max(L.stripLabelH, e.height() + 4);
    }
    L.stripW = std::max(o.thickness, labelW + 2);
    const int n = int(std::max<std::size_t>(strips, 1));
    const int barsW = n * L.stripW + (n - 1) * L.stripGap;
    const TextExtent title = measureText(font, o.title, o.fontPx * 1.1f);
    L.titleH = o.title.empty() ? 0 : title.height() + 6;
    const int halfLabel = measureText(font, "0", o.fontPx).height() / 2;
    L.ends = clippedEnds(axis, o);
    L.tri = triangleSize(o);
    const int triLow = L.ends.low ? L.tri : 0, triHigh = L.ends.high ? L.tri : 0;
    const int mark = o.binMarks ? kMarkLen : 0;
    PixelRect &r = L.rect;
    r.x = o.x;
    r.y = o.y;
    r.w = 2 * o.padding + std::max(mark + barsW + kTickLen + kGap + L.labelSpan, title.width);
    r.h = 2 * o.padding + L.titleH + o.length + std::max(halfLabel, triHigh) +
          std::max(halfLabel, triLow) + L.stripLabelH;
    L.bx = r.x + o.padding + mark;
    L.by = r.y + o.padding + L.titleH + std::max(halfLabel, triHigh);
    return L;
}

}  // namespace

PixelRect comparisonColourBarExtent(const std::vector<const TransferFunction *> &tfs,
                                    const std::vector<std::string> &stripLabels, const Font &font,
                                    const ColourBarOptions &o) {
    const TransferFunction axis = comparisonAxis(tfs);
    return comparisonLayout(axis, tfs.size(), stripLabels, font, o).rect;
}

PixelRect drawComparisonColourBar(Framebuffer &fb, const std::vector<const TransferFunction *> &tfs,
                                  const std::vector<std::string> &stripLabels, const Font &font,
                                  const ColourBarOptions &o) {
    const TransferFunction axis = comparisonAxis(tfs);
    const ComparisonLayout L = comparisonLayout(axis, tfs.size(), stripLabels, font, o);
    const PixelRect &r = L.rect;
    if (o.panelColour.a > 0.f) fillRect(fb, r.x, r.y, r.w, r.h, o.panelColour);
    if (!o.title.empty())
        drawText(fb, font, r.x + o.padding, r.y + o.padding, o.title, o.fontPx * 1.1f,
                 o.textColour);
    const glm::vec4 line = o.textColour;
    const int stripW = L.stripW;
    const int n = int(tfs.size());
    for (int k = 0; k < n; ++k) {
        const TransferFunction &tf = *tfs[std::size_t(k)];
        const int sx = L.bx + k * (stripW + L.stripGap);
        for (int j = 0; j < o.length; ++j) {
            const double v = (j + 0.5) / o.length;
            fillRect(fb, sx, L.by + o.length - 1 - j, stripW, 1,
                     glm::vec4(glm::vec3(tf.colour(v)), 1.f));
        }
        // Beyond-range triangles, as drawColourBar's, in each strip's end colours
        for (int end = 0; end < 2; ++end) {
            const bool high = end == 1;
            if (!(high ? L.ends.high : L.ends.low)) continue;
            const glm::vec4 c(glm::vec3(tf.colour(high ? 1.0 : 0.0)), 1.f);
            for (int d = 0; d < L.tri; ++d) {
                const double half = 0.5 * stripW * (1.0 - (d + 0.5) / L.tri);
                const int a = int(std::lround(0.5 * stripW - half));
                const int w = std::max(1, int(std::lround(2.0 * half)));
                const int y = high ? L.by - 1 - d : L.by + o.length + d;
                fillRect(fb, sx + a, y, w, 1, c);
                fillRect(fb, sx + a - 1, y, 1, 1, line);
                fillRect(fb, sx + a + w, y, 1, 1, line);
            }
        }
        fillRect(fb, sx - 1, L.by - 1, stripW + 2, 1, line);
        fillRect(fb, sx - 1, L.by + o.length, stripW + 2, 1, line);
        fillRect(fb, sx - 1, L.by, 1, o.length, line);
        fillRect(fb, sx + stripW, L.by, 1, o.length, line);
        if (std::size_t(k) < stripLabels.size())
            drawText(fb, font, sx + stripW / 2,
                     L.by + o.length + std::max(L.ends.low ? L.tri : 0, 2) + 2, stripLabels[k],
                     o.fontPx, o.textColour, {0.5f, 0.f});
    }
    const int barsW = n * stripW + (n - 1) * L.stripGap;
    if (o.binMarks) {
        const glm::vec4 mark(line.r, line.g, line.b, line.a * 0.7f);
        int last = -1000;
        for (int i = 1; i < axis.bins(); ++i) {
            const int along = int(std::lround(axis.boundaryPosition(i) * o.length));
            if (along <= 0 || along >= o.length || along - last < 2) continue;
            last = along;
            fillRect(fb, L.bx - 1 - kMarkLen, L.by + o.length - along, kMarkLen, 1, mark);
        }
    }
    for (const auto &t : L.ticks) {
        const int along = int(std::lround(t.pos * o.length));
        const int y = std::min(L.by + o.length - along, L.by + o.length);
        fillRect(fb, L.bx + barsW, y, kTickLen, 1, line);
        drawText(fb, font, L.bx + barsW + kTickLen + kGap, y, t.label, o.fontPx, o.textColour,
                 {0.f, 0.5f});
    }
    return r;
}

// ---------------------------------------------------------------------------------
// Units

namespace {

std::string lowerAscii(std::string s) {
    for (char &c : s) c = char(std::tolower((unsigned char)c));
    return s;
}

std::string superscript(int e) {
    static const char *kDigits[] = {"\u2070", "\u00B9", "\u00B2", "\u00B3", "\u2074",
                                    "\u2075", "\u2076", "\u2077", "\u2078", "\u2079"};
    std::string out = e < 0 ? "\u207B" : "";
    for (char c : std::to_string(std::abs(e))) out += kDigits[c - '0'];
    return out;
}

/// "ug" -> "µg" and the like: a leading 'u' micro prefix on a known unit symbol.
std::string microPrefix(const std::string &sym) {
    static const char *kUnits[] = {"g", "mol", "m", "S", "E", "L", "l", "M", "W", "s", "Pa"};
    if (sym.size() >= 2 && sym[0] == 'u')
        for (const char *u : kUnits)
            if (sym.compare(1, std::string::npos, u) == 0) return "\u00B5" + sym.substr(1);
    if (sym == "l") return "L";  // litre
    return sym;
}

}  // namespace

std::string prettyUnits(const std::string &units) {
    std::string s = units;
    while (!s.empty() && std::isspace((unsigned char)s.front())) s.erase(s.begin());
    while (!s.empty() && std::isspace((unsigned char)s.back())) s.pop_back();
    const std::string low = lowerAscii(s);
    if (low.empty() || low == "1") return "";
    for (const char *c : {"degc", "deg_c", "degreec", "degree_c", "degrees_c", "degree_celsius",
                          "degrees_celsius", "celsius", "deg c", "degree c", "degrees c"})
        if (low == c) return "\u00B0C";
    for (const char *c : {"1e-3", "1.e-3", "1e-03", "0.001", "1.0e-3", "10-3", "10^-3", "ppt"})
        if (low == c) return "\u2030";
    if (low == "kelvin" || low == "degk" || low == "deg_k") return "K";
    if (low == "percent") return "%";

    // Terms: SYMBOL[^|**][EXP], separated by blanks, '.', '*' or '·'; '/' negates the next
    std::vector<std::pair<std::string, int>> terms;
    std::string text = s;
    for (std::size_t k = 0; k < text.size(); ++k)
        if (text[k] == '*' && (k + 1 >= text.size() || text[k + 1] != '*')) text[k] = ' ';
    std::size_t i = 0;
    bool negateNext = false;
    while (i < text.size()) {
        const char c = text[i];
        if (c == ' ' || c == '.' || c == '\t') {
            ++i;
            continue;
        }
        if (c == '/') {
            negateNext = true;
            ++i;
            continue;
        }
        std::string sym;
        while (i < text.size() && (std::isalpha((unsigned char)text[i]) || text[i] == '_' ||
                                   text[i] == '%' || (unsigned char)text[i] >= 0x80))
            sym += text[i++];
        if (sym.empty()) return units;  // a number or something else: leave it alone
        int e = 1;
        if (i < text.size() && text[i] == '^') ++i;
        if (i + 1 < text.size() && text[i] == '*' && text[i + 1] == '*') i += 2;
        if (i < text.size() &&
            (text[i] == '-' || text[i] == '+' || std::isdigit((unsigned char)text[i]))) {
            std::size_t j = i + 1;
            while (j < text.size() && std::isdigit((unsigned char)text[j])) ++j;
            const std::string num = text.substr(i, j - i);
            if (num == "-" || num == "+") return units;
            e = std::stoi(num);
            i = j;
        }
        if (negateNext) e = -e;
        negateNext = false;
        terms.emplace_back(microPrefix(sym), e);
    }
    if (terms.empty()) return units;
    // mg m-3 is the same quantity as µg/L (chlorophyll's usual unit)
    auto is = [&](std::initializer_list<std::pair<const char *, int>> want) {
        if (terms.size() != want.size()) return false;
        std::size_t k = 0;
        for (const auto &w : want) {
            if (terms[k].first != w.first || terms[k].second != w.second) return false;
            ++k;
        }
        return true;
    };
    if (is({{"mg", 1}, {"m", -3}})) return "\u00B5g/L";
    std::vector<std::pair<std::string, int>> num, den;
    for (const auto &t : terms) (t.second >= 0 ? num : den).push_back(t);
    auto join = [](const std::vector<std::pair<std::string, int>> &ts, bool absExp) {
        std::string out;
        for (const auto &[sym, e] : ts) {
            const int ee = absExp ? std::abs(e) : e;
            out += (out.empty() ? "" : "\u00B7") + sym + (ee == 1 ? "" : superscript(ee));
        }
        return out;
    };
    if (den.empty()) return join(num, false);
    if (den.size() == 1 && !num.empty()) return join(num, false) + "/" + join(den, true);
    return join(terms, false);
}

}  // namespace lakecast
