#include "src/figures_cairo.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "geometry/error.h"

namespace lakecast {

namespace {

std::string lowerExtension(const std::string &path) {
    const auto dot = path.find_last_of('.');
    if (dot == std::string::npos || path.find('/', dot) != std::string::npos) return "";
    std::string ext = path.substr(dot);
    for (char &c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

cairo_status_t appendBytes(void *closure, const unsigned char *data, unsigned int length) {
    static_cast<std::string *>(closure)->append(reinterpret_cast<const char *>(data), length);
    return CAIRO_STATUS_SUCCESS;
}

/// A vector page of w x h points; finish() returns the file's bytes.
class Page {
  public:
    Page(const std::string &path, double w, double h, const std::string &title) {
        const std::string ext = lowerExtension(path);
        if (ext == ".svg") {
            m_surface = cairo_svg_surface_create_for_stream(appendBytes, &m_bytes, w, h);
        } else if (ext == ".pdf") {
            m_surface = cairo_pdf_surface_create_for_stream(appendBytes, &m_bytes, w, h);
            cairo_pdf_surface_set_metadata(m_surface, CAIRO_PDF_METADATA_TITLE, title.c_str());
            cairo_pdf_surface_set_metadata(m_surface, CAIRO_PDF_METADATA_CREATOR, "lakecast");
        } else {
            throw Error(path + ": a vector figure is written as .svg or .pdf, found '" + ext + "'");
        }
        m_cr = cairo_create(m_surface);
        cairo_select_font_face(m_cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                               CAIRO_FONT_WEIGHT_NORMAL);
        cairo_set_line_width(m_cr, 1.0);
        m_path = path;
    }
    ~Page() {
        if (m_cr) cairo_destroy(m_cr);
        if (m_surface) cairo_surface_destroy(m_surface);
    }
    Page(const Page &) = delete;
    Page &operator=(const Page &) = delete;

    cairo_t *cr() { return m_cr; }

    std::string finish() {
        const cairo_status_t drawn = cairo_status(m_cr);
        cairo_destroy(m_cr);
        m_cr = nullptr;
        cairo_surface_finish(m_surface);
        const cairo_status_t status =
            drawn != CAIRO_STATUS_SUCCESS ? drawn : cairo_surface_status(m_surface);
        cairo_surface_destroy(m_surface);
        m_surface = nullptr;
        if (status != CAIRO_STATUS_SUCCESS)
            throw Error(m_path +
                        ": Cairo could not draw the figure: " + cairo_status_to_string(status));
        return std::move(m_bytes);
    }

    void colour(double r, double g, double b, double a = 1.0) {
        cairo_set_source_rgba(m_cr, r, g, b, a);
    }
    void colour(const glm::dvec3 &c) { colour(c.r, c.g, c.b); }
    void rect(double x, double y, double w, double h) {
        cairo_rectangle(m_cr, x, y, w, h);
        cairo_fill(m_cr);
    }
    void line(double x0, double y0, double x1, double y1) {
        cairo_move_to(m_cr, x0, y0);
        cairo_line_to(m_cr, x1, y1);
        cairo_stroke(m_cr);
    }
    double textWidth(const std::string &s, double size) {
        cairo_set_font_size(m_cr, size);
        cairo_text_extents_t e;
        cairo_text_extents(m_cr, s.c_str(), &e);
        return e.x_advance;
    }
    /// Text with its anchor (ax, ay) at (x, y): ax 0 left .. 1 right, ay 0 top .. 1 bottom
    /// of the font's ascent..descent box.
    void text(double x, double y, const std::string &s, double size, double ax = 0.0,
              double ay = 0.0, bool vertical = false) {
        if (s.empty()) return;
        cairo_set_font_size(m_cr, size);
        cairo_font_extents_t fe;
        cairo_font_extents(m_cr, &fe);
        const double w = textWidth(s, size), h = fe.ascent + fe.descent;
        cairo_save(m_cr);
        cairo_translate(m_cr, x, y);
        if (vertical) cairo_rotate(m_cr, -M_PI / 2);
        cairo_move_to(m_cr, -ax * w, -ay * h + fe.ascent);
        cairo_show_text(m_cr, s.c_str());
        cairo_restore(m_cr);
    }

  private:
    std::string m_bytes, m_path;
    cairo_surface_t *m_surface = nullptr;
    cairo_t *m_cr = nullptr;
};

const glm::dvec3 kInk(0.1, 0.1, 0.1), kGrey(0.45, 0.45, 0.45), kGridLine(0.88, 0.88, 0.88);

/// The TF's colour of level q of P (the segment TF: its flat colour there).
glm::dvec3 levelColour(const TransferFunction &tf, int q) {
    const int p = tf.levels();
    return tf.kind() == TfKind::Segment ? tf.colour((q + 0.5) / p) : tf.band()[q];
}

/// Fills the rectangle (x, y, w, h) with the TF's P levels as one linear gradient with a
/// hard step at every level edge (two stops there: the colour below and the colour above),
/// level 0 at the left (horizontal) or at the bottom. One shape, so a viewer's
/// anti-aliasing leaves no seams between levels (P abutting rectangles did).
void fillLevels(Page &page, const TransferFunction &tf, double x, double y, double w, double h,
                bool horizontal) {
    const int p = tf.levels();
    cairo_pattern_t *g = horizontal ? cairo_pattern_create_linear(x, 0, x + w, 0)
                                    : cairo_pattern_create_linear(0, y + h, 0, y);
    for (int q = 0; q < p; ++q) {
        const glm::dvec3 c = levelColour(tf, q);
        cairo_pattern_add_color_stop_rgb(g, double(q) / p, c.r, c.g, c.b);
        cairo_pattern_add_color_stop_rgb(g, double(q + 1) / p, c.r, c.g, c.b);
    }
    cairo_set_source(page.cr(), g);
    cairo_rectangle(page.cr(), x, y, w, h);
    cairo_fill(page.cr());
    cairo_pattern_destroy(g);
}

}  // namespace

bool isVectorFigurePath(const std::string &path) {
    const std::string ext = lowerExtension(path);
    return ext == ".svg" || ext == ".pdf";
}

std::string vectorHistogramChart(const std::string &path, const Histogram &hist,
                                 const HistogramChartOptions &o) {
    const double W = o.width, H = o.height;
    Page page(path, W, H, o.title);
    const int n = hist.bins();
    const double titlePx = 22, labelPx = 14, smallPx = 12;
    const HistogramChartLayout L = histogramChartLayout(hist, o);  // as the PNG chart
    const double top = L.top, plotW = L.plotW, plotH = L.plotH, x0 = L.x0, y0 = L.y0;
    page.colour(1, 1, 1);
    page.rect(0, 0, W, H);
    page.colour(kInk);
    page.text(W / 2, 16, o.title, titlePx, 0.5, 0.0);
    page.colour(kGrey);
    page.text(W / 2, 48, o.subtitle, labelPx, 0.5, 0.0);

    const double yStep = L.yStep, yMax = L.yMax;
    auto yOf = [&](double c) { return y0 - c / yMax * plotH; };
    for (double c = 0.0; c <= yMax + 1e-9; c += yStep) {
        const double y = yOf(c);
        page.colour(kGridLine);
        page.line(x0, y, x0 + plotW, y);
        page.colour(kInk);
        page.line(x0 - 6, y, x0, y);
        page.text(x0 - 10, y, formatCount(std::uint64_t(std::llround(c))), labelPx, 1.0, 0.5);
    }
    page.text(22, top + plotH / 2, o.yLabel, labelPx + 1, 0.5, 0.5, /*vertical=*/true);

    const std::uint64_t total = std::max<std::uint64_t>(hist.total(), 1);
    const double binW = L.binW, gap = std::max(1.0, binW * 0.08);
    for (int i = 0; i < n; ++i) {
        const double bx0 = x0 + i * binW + gap, bx1 = x0 + (i + 1) * binW - gap;
        const double by = yOf(double(hist.counts[i]));
        if (o.barPalette)
            page.colour(o.barPalette->ramp((i + 0.5) / n));
        else
            page.colour(0.36, 0.52, 0.72);
        page.rect(bx0, by, bx1 - bx0, y0 - by);
        if (hist.counts[i] > 0) {
            page.colour(kInk);
            cairo_rectangle(page.cr(), bx0, by, bx1 - bx0, y0 - by);
            cairo_stroke(page.cr());
        }
        char pct[32];
        const double share = 100.0 * double(hist.counts[i]) / double(total);
        if (hist.counts[i] > 0 && share < 0.05)
            std::snprintf(pct, sizeof pct, "<0.1%%");
        else
            std::snprintf(pct, sizeof pct, "%.1f%%", share);
        const std::string cnt = formatCount(hist.counts[i]);
        double px = labelPx;
        while (px > 8 && page.textWidth(cnt, px) > bx1 - bx0 + gap) px -= 1;
        const double cx = 0.5 * (bx0 + bx1);
        page.colour(kGrey);
        page.text(cx, by - 4, pct, std::min(px, smallPx), 0.5, 1.0);
        page.colour(kInk);
        page.text(cx, by - 6 - smallPx * 1.2, cnt, px, 0.5, 1.0);
    }
    page.colour(kInk);
    page.line(x0, y0, x0 + plotW, y0);
    page.line(x0, top, x0, y0);
    const double edgeStep = (hist.hi - hist.lo) / n;
    double lastRight = -1e9;
    for (int i = 0; i <= n; ++i) {
        const double x = x0 + i * binW;
        page.line(x, y0, x, y0 + 6);
        const std::string t = formatTickValue(i == n ? hist.hi : hist.binLo(i), edgeStep);
        const double w = page.textWidth(t, labelPx);
        if (x - w / 2 > lastRight + 4 || i == n) {
            page.text(x, y0 + 9, t, labelPx, 0.5, 0.0);
            lastRight = x + w / 2;
        }
    }
    page.text(x0 + plotW / 2, y0 + 40, o.xLabel, labelPx + 1, 0.5, 0.0);
    if (hist.below + hist.above > 0) {
        char b[160];
        std::snprintf(b, sizeof b, "clamped into the end bins: %s below, %s above the range",
                      formatCount(hist.below).c_str(), formatCount(hist.above).c_str());
        page.colour(kGrey);
        page.text(x0 + plotW / 2, y0 + 64, b, smallPx, 0.5, 0.0);
    }
    return page.finish();
}

std::string vectorTfBand(const std::string &path, const TransferFunction &tf,
                         const BandImageOptions &o) {
    const int p = tf.levels(), n = tf.bins();
    const TfBandLayout L = tfBandLayout(tf, o);  // as the PNG band
    const double margin = L.margin, bandW = L.bandW, bandH = L.bandH, bandTop = L.bandTop;
    const double titlePx = 18, labelPx = 13, smallPx = 11;
    const double W = L.width, H = L.height;
    std::string title = o.title;
    if (title.empty())
        title = toString(tf.kind()) + " TF: P = " + std::to_string(p) +
                " levels, N = " + std::to_string(n) + " bins, palette " + tf.palette().name;
    Page page(path, W, H, title);
    page.colour(1, 1, 1);
    page.rect(0, 0, W, H);
    page.colour(kInk);
    page.text(W / 2, 8, title, titlePx, 0.5, 0.0);
    fillLevels(page, tf, margin, bandTop, bandW, bandH, /*horizontal=*/true);
    page.colour(kInk);
    cairo_rectangle(page.cr(), margin - 0.5, bandTop - 0.5, bandW + 1, bandH + 1);
    cairo_stroke(page.cr());
    const double step = (tf.hi() - tf.lo()) / n;
    LabelRows rows;
    std::vector<int> order{0, n};
    for (int i = 1; i < n; ++i) order.push_back(i);
    for (int i : order) {
        const double x = std::min(margin + tf.boundaryPosition(i) * bandW, margin + bandW);
        page.colour(kInk);
        page.line(x, bandTop - 6, x, bandTop + 10);
        page.line(x, bandTop + bandH - 10, x, bandTop + bandH + 7);
        if (i > 0 && i < n) {
            page.colour(1, 1, 1, 0.55);
            page.line(x, bandTop + 10, x, bandTop + bandH - 10);
        }
        const std::string t = formatTickValue(tf.boundaryValue(i), step);
        const double w = page.textWidth(t, labelPx);
        const int row = rows.place(x - w / 2 - 3, x + w / 2 + 3);
        if (row < 0) continue;
        page.colour(row == 0 ? kInk : kGrey);
        if (row == 1) page.line(x, bandTop + bandH + 7, x, bandTop + bandH + 26);
        page.text(x, bandTop + bandH + 9 + row * 19, t, labelPx, 0.5, 0.0);
    }
    page.colour(kGrey);
    for (int i = 0; i < n; ++i) {
        const double xa = margin + tf.boundaryPosition(i) * bandW,
                     xb = margin + tf.boundaryPosition(i + 1) * bandW;
        const std::string m = std::to_string(tf.pixels()[i]);
        if (page.textWidth(m, smallPx) + 2 <= xb - xa)
            page.text(0.5 * (xa + xb), bandTop - 6, m, smallPx, 0.5, 1.0);
    }
    page.text(margin - 6, bandTop - 6, tf.kind() == TfKind::Frequency ? "m_i:" : "pixels:", smallPx,
              1.0, 1.0);
    page.colour(kInk);
    page.text(W / 2, bandTop + bandH + 52, o.xLabel, labelPx + 1, 0.5, 0.0);
    return page.finish();
}

std::string vectorColourBar(const std::string &path, const TransferFunction &tf,
                            const std::vector<ColourBarTick> &ticks, const std::string &title,
                            bool horizontal) {
    const double length = 320, thick = 22, fontPx = 14, pad = 12;
    double labelW = 0, titleW = 0;
    {
        Page probe("probe.svg", 10, 10, "");
        for (const auto &t : ticks) labelW = std::max(labelW, probe.textWidth(t.label, fontPx));
        titleW = probe.textWidth(title, fontPx);
    }
    const double titleH = title.empty() ? 0 : fontPx * 1.6;
    double W, H;
    if (horizontal) {
        W = length + 2 * pad + labelW;
        H = pad + titleH + thick + 8 + fontPx * 1.4 + pad;
    } else {
        W = pad + thick + 8 + labelW + pad;
        H = pad + titleH + length + fontPx + pad;
    }
    W = std::max(W, pad + titleW + pad);
    Page page(path, W, H, title.empty() ? "colour bar" : title);
    page.colour(kInk);
    page.text(pad, pad, title, fontPx, 0.0, 0.0);
    const double bx = horizontal ? pad + labelW / 2 : pad;
    const double by = pad + titleH + (horizontal ? 0 : fontPx / 2);
    // Position s along the bar (0 = low end) -> page coordinates
    auto at = [&](double s) { return horizontal ? bx + s * length : by + (1.0 - s) * length; };
    if (horizontal)
        fillLevels(page, tf, bx, by, length, thick, true);
    else
        fillLevels(page, tf, bx, by, thick, length, false);
    page.colour(kInk);
    if (horizontal)
        cairo_rectangle(page.cr(), bx, by, length, thick);
    else
        cairo_rectangle(page.cr(), bx, by, thick, length);
    cairo_stroke(page.cr());
    // Bin boundaries: short marks on the far side (frequency and segment TFs)
    if (tf.kind() != TfKind::Linear)
        for (int i = 1; i < tf.bins(); ++i) {
            const double s = tf.boundaryPosition(i);
            if (horizontal)
                page.line(at(s), by, at(s), by - 4);
            else
                page.line(bx, at(s), bx - 4, at(s));
        }
    for (const auto &t : ticks) {
        const double c = at(std::clamp(t.pos, 0.0, 1.0));
        if (horizontal) {
            page.line(c, by + thick, c, by + thick + 5);
            page.text(c, by + thick + 8, t.label, fontPx, 0.5, 0.0);
        } else {
            page.line(bx + thick, c, bx + thick + 5, c);
            page.text(bx + thick + 8, c, t.label, fontPx, 0.0, 0.5);
        }
    }
    return page.finish();
}

}  // namespace lakecast
