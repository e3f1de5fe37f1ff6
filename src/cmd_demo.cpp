// cmd_demo.cpp -- 'lakecast demo [-o DIR]': the paper's figure set from the embedded
// demo lake, with metrics.json and an index.html that shows everything.
//
// The demo is one table (demoSections): each section of index.html lists its files, and
// each file says its name, its caption and how it is made. The same entry writes the file
// and links it. Facts about the data in the captions (grid, layers, time steps, the value
// distribution, the plume's motion) are computed from the dataset. To add an output (a
// montage, a movie), add a DemoFigure to the section it belongs to; .mp4 / .webm files
// show as a video player, files that are not pictures as links.
//
// Files (after the paper's Fig. 2-5):
//   fig2_histogram.png        frequency distribution of the voxels (Fig. 2)
//   band_{tf}.png, tf_{tf}.json  the colour band and exported LUT of each TF
//   fig3_{tf}.png             colour expression: plan view, value opacity only (Fig. 3)
//   fig3_frequency_min_levels.png  (c) with the opt-in --min-levels 8 (not the paper's TF)
//   fig4_{tf}.png             a vertical section along a transect through the plume (distance x
//                             true depth, one value per layer, interfaces drawn), coloured by each
//                             TF, so the layers' colours can be compared (Fig. 4)
//   montage_fig4_clip.png     the 3-D view of the lake cut open at mid-lake, per TF (the earlier
//                             Fig. 4; segment / linear without, frequency with exp(-k_d d)); the
//                             cut face solid, coloured by value, layer interfaces drawn
//   fig4_exploded.png         frequency TF: the layers drawn apart as slabs, labelled by depth
//   fig4_curtain3d.png        frequency TF: the Fig. 4 transect as an opaque curtain inside the
//                             translucent 3-D volume
//   fig5_{tf}.png             every time step, each panel labelled by its date, one colour
//                             bar for all (TF scope series: one scale) (Fig. 5)
//   demo.mp4                  the Fig. 5 steps linearly interpolated in time (frequency TF,
//                             oblique view, half a second per step at 24 fps, H.264 through
//                             src/movie); without ffmpeg on PATH a note, and no video
//   montage_fig3.png, montage_fig4.png  (a) segment, (b) linear, (c) frequency together, with
//                             one colour bar: one value axis, a strip per TF (the panels have
//                             none; the TFs share the range)
//   metrics.json              colour-discrimination metrics of the three TFs (with the mean
//                             Delta-E between adjacent layers of the Fig. 4 section)
// The folder is staged (StagedFolder): it appears, or an existing one changes, only once
// every file is complete.
#include <stdlib.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <glm/vec2.hpp>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "geometry/atomic_file.h"
#include "geometry/error.h"
#include "geometry/math_constants.h"
#include "render/chart.h"
#include "render/colour_bar.h"
#include "render/image_io.h"
#include "render/text.h"
#include "render/volume.h"
#include "src/app_paths.h"
#include "src/commands.h"
#include "src/html_report.h"
#include "src/io/dataset.h"
#include "src/movie/encoder.h"
#include "src/movie/movie_renderer.h"
#include "src/movie/movie_settings.h"
#include "src/pipeline.h"
#include "src/progress.h"
#include "src/scene.h"
#include "src/section_plot.h"
#include "src/tf_setup.h"

namespace lakecast {
namespace {

struct DemoOptions {
    std::string outDir = "demo_out";
    std::string size = "1280x720";
    int spp = 2;
    int timeStep = 3;
    bool quiet = false;
};

/// One file the demo writes: its name in the output folder, its caption in index.html and
/// how it is made (`make` writes the file at the path it is given).
struct DemoFigure {
    std::string file;
    std::string caption;
    bool wide = false;  // spans the page width (montages)
    std::function<void(const std::string &path)> make;
};

/// A section of index.html. Its figures are made and shown in this order.
struct DemoSection {
    std::string title;
    std::string text;
    std::vector<DemoFigure> figures;
    std::string inlineFile;  // a file written before this section, shown as text (metrics.json)
};

/// The shared colour bar of a montage: one TF (every panel the same TF: its bar), or one per
/// panel over the same values (a comparison bar, render/colour_bar.h: one value axis, a strip
/// per TF labelled by `stripLabels`).
struct MontageBar {
    std::vector<TransferFunction> tfs;
    std::vector<std::string> stripLabels;
    std::string title;
    bool any() const { return !tfs.empty(); }
    std::vector<const TransferFunction *> pointers() const {
        std::vector<const TransferFunction *> p;
        for (const TransferFunction &t : tfs) p.push_back(&t);
        return p;
    }
    PixelRect extent(const Font &font, const ColourBarOptions &o) const {
        return tfs.size() == 1 ? colourBarExtent(tfs.front(), font, o)
                               : comparisonColourBarExtent(pointers(), stripLabels, font, o);
    }
    void draw(Framebuffer &fb, const Font &font, const ColourBarOptions &o) const {
        if (tfs.size() == 1)
            drawColourBar(fb, tfs.front(), font, o);
        else
            drawComparisonColourBar(fb, pointers(), stripLabels, font, o);
    }
};

/// Lays images side by side in `columns` columns, each with a caption below, on white;
/// with a `bar`, one colour bar for all of them at the right.
Framebuffer montage(const std::vector<const Framebuffer *> &images,
                    const std::vector<std::string> &captions, int columns, const Font &font,
                    const std::string &title, const MontageBar &bar = {}) {
    const int w = images.front()->width, h = images.front()->height;
    const int rows = int((images.size() + columns - 1) / columns);
    const float captionPx = std::max(14.f, h / 22.f);
    const int gap = int(captionPx * 0.8f), captionH = int(captionPx * 1.8f);
    const int titleH = title.empty() ? 0 : int(captionPx * 2.2f);
    const int gridW = columns * w + (columns + 1) * gap, gridH = rows * (h + captionH + gap) - gap;
    // The shared bar: dark labels, no panel, as tall as the panels allow.
    ColourBarOptions bo;
    PixelRect barRect;
    if (bar.any()) {
        bo.vertical = true;
        bo.fontPx = captionPx;
        bo.thickness = std::max(12, int(captionPx * 1.4f));
        bo.title = bar.title;
        bo.textColour = glm::vec4(0.1f, 0.1f, 0.1f, 1.f);
        bo.panelColour = glm::vec4(0.f);
        bo.length = std::max(40, int(gridH * 0.8f));
        barRect = bar.extent(font, bo);
        if (barRect.h > gridH) {
            bo.length = std::max(40, bo.length - (barRect.h - gridH));
            barRect = bar.extent(font, bo);
        }
    }
    Framebuffer m(gridW + (bar.any() ? barRect.w + gap : 0), titleH + gridH + 2 * gap,
                  glm::vec4(1.f));
    if (!title.empty())
        drawText(m, font, m.width / 2, gap + titleH / 2, title, captionPx * 1.2f,
                 glm::vec4(0.1f, 0.1f, 0.1f, 1.f), {0.5f, 0.5f});
    for (std::size_t n = 0; n < images.size(); ++n) {
        const int cx = int(n % columns), cy = int(n / columns);
        const int x0 = gap + cx * (w + gap), y0 = titleH + gap + cy * (h + captionH + gap);
        const Framebuffer &img = *images[n];
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const glm::vec4 p = img.at(x, y);
                m.at(x0 + x, y0 + y) = p + (1.f - p.a) * glm::vec4(1.f);
            }
        drawText(m, font, x0 + w / 2, y0 + h + captionH / 2, captions[n], captionPx,
                 glm::vec4(0.1f, 0.1f, 0.1f, 1.f), {0.5f, 0.5f});
    }
    if (bar.any()) {
        bo.x = gridW;
        bo.y = titleH + gap + std::max(0, (gridH - barRect.h) / 2);
        bar.draw(m, font, bo);
    }
    return m;
}

/// A panel's date: "2020-07-01" for a time stamp at midnight, else the stamp with a space
/// for the 'T' ("2020-07-01 06:00:00Z").
std::string panelDate(const std::string &label) {
    const std::string midnight = "T00:00:00Z";
    if (label.size() > midnight.size() &&
        label.compare(label.size() - midnight.size(), midnight.size(), midnight) == 0)
        return label.substr(0, label.size() - midnight.size());
    std::string s = label;
    const auto t = s.find('T');
    if (t != std::string::npos && t == 10) s[t] = ' ';
    return s;
}

/// Is `program` an executable on PATH (or, with a '/', that file)?
bool programOnPath(const std::string &program) {
    if (program.find('/') != std::string::npos) return ::access(program.c_str(), X_OK) == 0;
    const char *env = std::getenv("PATH");
    std::string path = env ? env : "";
    std::size_t start = 0;
    while (start <= path.size()) {
        const std::size_t end = std::min(path.find(':', start), path.size());
        const std::string dir = end > start ? path.substr(start, end - start) : ".";
        const std::string candidate = dir + "/" + program;
        if (::access(candidate.c_str(), X_OK) == 0 && !std::filesystem::is_directory(candidate))
            return true;
        start = end + 1;
    }
    return false;
}

/// A perspective camera for a section at mid-lake (y > 0.5 of the box kept): from the
/// south, turned 20 degrees west, 22 degrees above the horizon, the box width filling
/// ~90 % of the image.
void sectionCamera(const Bounds3 &b, SceneConfig &s) {
    const double width = b.hi.x - b.lo.x, depthMid = 0.5 * (b.lo.z + b.hi.z);
    const double cutY = 0.5 * (b.lo.y + b.hi.y);
    const double elevation = 22.0 * kPi / 180.0, azimuth = -20.0 * kPi / 180.0;
    s.fovDegrees = 30.0;
    const double aspect = double(s.width) / double(s.height);
    const double halfH = std::atan(std::tan(s.fovDegrees * kPi / 360.0) * aspect);
    const double dist = 0.5 * width / 0.9 / std::tan(halfH);
    const double tx = 0.5 * (b.lo.x + b.hi.x), ty = cutY + 0.12 * (b.hi.y - b.lo.y), tz = depthMid;
    s.target = std::vector<double>{tx, ty, tz};
    s.position = std::vector<double>{tx + dist * std::cos(elevation) * std::sin(azimuth),
                                     ty - dist * std::cos(elevation) * std::cos(azimuth),
                                     tz + dist * std::sin(elevation)};
    s.clip = "y>0.5";
    s.layerLines = true;  // the cut face is drawn solid, its layer interfaces as lines
}

const char *kTfNames[] = {"segment", "linear", "frequency"};
const char *kTfTitles[] = {"(a) Segment TF", "(b) Linear TF", "(c) Frequency TF (this method)"};
const char *kTfCaptions[] = {"Segment TF", "Linear TF", "Frequency TF"};

// ---------------------------------------------------------------------------------
// Facts about the data, for the captions

std::string fmt(double v, int precision = 3) {
    char b[64];
    std::snprintf(b, sizeof b, "%.*g", precision, v);
    return b;
}

/// "330 x 66 x 5 sigma grid" / "... z-level grid".
std::string gridPhrase(const GridGeometry &g) {
    return std::to_string(g.nx) + " x " + std::to_string(g.ny) + " x " + std::to_string(g.nk) +
           (g.vertical == VerticalKind::Sigma ? " sigma grid" : " z-level grid");
}

/// "5 sigma layers" / "12 z levels" / "1 sigma layer".
std::string layersPhrase(const GridGeometry &g) {
    const bool one = g.nk == 1;
    return std::to_string(g.nk) + (g.vertical == VerticalKind::Sigma
                                       ? (one ? " sigma layer" : " sigma layers")
                                       : (one ? " z level" : " z levels"));
}

/// "8 daily time steps" / "24 hourly time steps" / "5 time steps, every 6 h" /
/// "3 time steps from A to B" (irregular) / "1 time step".
std::string timeStepsPhrase(const Dataset &d) {
    const int n = d.timeCount();
    if (n == 1) return "1 time step (" + d.timeLabel(0) + ")";
    const double step = d.timeSeconds(1) - d.timeSeconds(0);
    bool regular = step > 0;
    for (int t = 2; t < n && regular; ++t)
        regular = std::abs(d.timeSeconds(t) - d.timeSeconds(t - 1) - step) < 1.0;
    const std::string count = std::to_string(n);
    if (!regular) return count + " time steps from " + d.timeLabel(0) + " to " + d.timeLabel(n - 1);
    if (std::abs(step - 86400.0) < 1.0) return count + " daily time steps";
    if (std::abs(step - 3600.0) < 1.0) return count + " hourly time steps";
    if (step >= 86400.0) return count + " time steps, every " + fmt(step / 86400.0) + " d";
    if (step >= 3600.0) return count + " time steps, every " + fmt(step / 3600.0) + " h";
    return count + " time steps, every " + fmt(step) + " s";
}

/// Where the high values are at the first and the last time step: the centroid of the
/// voxels above the middle of the TF range, and their share of the valid voxels.
struct PlumeTrack {
    double threshold = 0.0;
    std::optional<glm::dvec2> first, last;  // lake-local metres; none without such voxels
    double shareFirst = 0.0, shareLast = 0.0;
};

PlumeTrack trackPlume(const Dataset &d, const Histogram &h) {
    PlumeTrack p;
    p.threshold = 0.5 * (h.lo + h.hi);
    const GridGeometry &g = d.grid();
    auto at = [&](int t, double &share) -> std::optional<glm::dvec2> {
        const std::vector<float> v = d.readStep(t);
        glm::dvec2 sum(0.0);
        std::size_t above = 0, valid = 0;
        for (int k = 0; k < g.nk; ++k)
            for (int j = 0; j < g.ny; ++j)
                for (int i = 0; i < g.nx; ++i) {
                    const float x = v[g.voxelIndex(i, j, k)];
                    if (!std::isfinite(x)) continue;
                    ++valid;
                    if (x <= p.threshold) continue;
                    ++above;
                    sum += glm::dvec2(g.x0 + i * double(g.dx), g.y0 + j * double(g.dy));
                }
        share = valid ? double(above) / double(valid) : 0.0;
        if (!above) return std::nullopt;
        return sum / double(above);
    };
    p.first = at(0, p.shareFirst);
    p.last = at(d.timeCount() - 1, p.shareLast);
    return p;
}

/// "moves 12.3 km east and 1.2 km south" / "stays within 1 km".
std::string motionPhrase(glm::dvec2 from, glm::dvec2 to) {
    const glm::dvec2 m = (to - from) / 1000.0;
    if (std::hypot(m.x, m.y) < 1.0) return "stays within 1 km";
    std::string s = "moves";
    if (std::abs(m.x) >= 0.5) s += " " + fmt(std::abs(m.x)) + " km " + (m.x > 0 ? "east" : "west");
    if (std::abs(m.y) >= 0.5)
        s += std::string(std::abs(m.x) >= 0.5 ? " and" : "") + " " + fmt(std::abs(m.y)) + " km " +
             (m.y > 0 ? "north" : "south");
    return s;
}

std::string percent(double share) { return fmt(100.0 * share) + " %"; }

/// Fig. 4's transect: the straight line through the centroid of the surface-layer voxels
/// above `threshold` at step t, along their principal axis (the largest eigenvector of
/// their positions' covariance), from the first to the last water along it, west end
/// first. Without such voxels: west to east through the middle of the grid.
std::vector<glm::dvec2> plumeTransect(const Dataset &d, const Volume &volume, int t,
                                      double threshold) {
    const GridGeometry &g = d.grid();
    const std::vector<float> v = d.readStep(t);
    glm::dvec2 sum(0.0);
    double n = 0.0;
    for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
            const float x = v[g.voxelIndex(i, j, 0)];
            if (!(std::isfinite(x) && x > threshold)) continue;
            sum += glm::dvec2(g.x0 + i * double(g.dx), g.y0 + j * double(g.dy));
            n += 1.0;
        }
    const Bounds3 box = volume.renderBounds();
    glm::dvec2 centre(0.5 * (box.lo.x + box.hi.x), 0.5 * (box.lo.y + box.hi.y)), dir(1.0, 0.0);
    if (n >= 3.0) {
        centre = sum / n;
        double cxx = 0, cyy = 0, cxy = 0;
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                const float x = v[g.voxelIndex(i, j, 0)];
                if (!(std::isfinite(x) && x > threshold)) continue;
                const glm::dvec2 p =
                    glm::dvec2(g.x0 + i * double(g.dx), g.y0 + j * double(g.dy)) - centre;
                cxx += p.x * p.x, cyy += p.y * p.y, cxy += p.x * p.y;
            }
        const double angle = 0.5 * std::atan2(2.0 * cxy, cxx - cyy);
        dir = glm::dvec2(std::cos(angle), std::sin(angle));
        if (dir.x < 0.0) dir = -dir;
    }
    // Walk the whole line across the box; keep the first and last water
    const double reach = std::hypot(box.hi.x - box.lo.x, box.hi.y - box.lo.y);
    const int steps = 4000;
    double first = 1.0, last = -1.0;
    for (int k = 0; k <= steps; ++k) {
        const double s = -reach + 2.0 * reach * k / steps;
        const glm::dvec2 p = centre + s * dir;
        if (volume.depthAt(float(p.x), float(p.y)) > 0.f) {
            if (first > last) first = s;
            last = s;
        }
    }
    if (first >= last) return {centre - 0.5 * reach * dir, centre + 0.5 * reach * dir};
    const double pad = 2.0 * reach / steps;
    return {centre + (first - pad) * dir, centre + (last + pad) * dir};
}

// ---------------------------------------------------------------------------------
// The figure table

/// What the figures share: the pipeline, the base scene, the font, the metrics, and the
/// renders that appear both alone and in a montage (made once, on first use).
/// The level floor of the demo's --min-levels figure.
constexpr int kDemoMinLevels = 8;

struct DemoContext {
    ScenePipeline &pipeline;
    const SceneConfig &base;
    const Font &font;
    std::vector<ColourMetrics> metrics;

    struct Render {
        SceneConfig scene;
        Framebuffer image;
        ImageMetadata metadata;
    };
    std::map<std::string, Render> renders;

    /// Fig. 3 (plan view, value opacity only) of TF k at the base time step.
    SceneConfig fig3Scene(int k) const {
        SceneConfig s = base;
        s.tf = kTfNames[k];
        s.title = std::string(kTfTitles[k]);
        s.view = "top";
        s.depthK = 0.0;
        s.scaleBar = true;
        return s;
    }
    /// Fig. 4: the lake cut open along an east-west section at mid-lake (the southern half
    /// removed), from the south-south-west, so the cut face shows the layers at depth.
    /// (a), (b) map the value linearly to opacity; (c) adds exp(-k_d d), k_d = ln 4 / H_max.
    SceneConfig fig4Scene(int k) const {
        SceneConfig s = fig3Scene(k);
        sectionCamera(pipeline.volume().renderBounds(), s);
        s.depthK = k == 2 ? -1.0 : 0.0;
        return s;
    }
    const Render &render(const std::string &key, const SceneConfig &s) {
        auto it = renders.find(key);
        if (it != renders.end()) return it->second;
        if (pipeline.timeStep() != base.timeStep) pipeline.setTimeStep(base.timeStep);
        RenderStats stats;
        Render r{s, pipeline.render(s, &stats), {}};
        r.metadata = pipeline.metadata(s, &stats);
        return renders.emplace(key, std::move(r)).first->second;
    }
    const Render &fig3(int k) { return render(std::string("fig3_") + kTfNames[k], fig3Scene(k)); }
    /// A montage panel: the scene without its colour bar (the montage has one for all
    /// panels), title and time stamp (the caption and the montage's title give them).
    static SceneConfig panelScene(SceneConfig s) {
        s.colourBar = false;
        s.title.clear();
        s.timestamp = false;
        return s;
    }
    const Render &fig3Panel(int k) {
        return render(std::string("fig3_panel_") + kTfNames[k], panelScene(fig3Scene(k)));
    }
    const Render &fig4Panel(int k) {
        return render(std::string("fig4_panel_") + kTfNames[k], panelScene(fig4Scene(k)));
    }
    /// The shared bar of the Fig. 3 / Fig. 4 montages: the three TFs over the same values
    /// (they share the pipeline's histogram: one range, scale and bins), a strip each.
    MontageBar comparisonBar() const {
        MontageBar b;
        for (int k = 0; k < 3; ++k) {
            SceneConfig sc = base;
            sc.tf = kTfNames[k];
            b.tfs.push_back(pipeline.transferFunction(sc));
        }
        b.stripLabels = {"a", "b", "c"};
        b.title = colourBarLabel(pipeline.tfSetup().variable, base.barLabel, base.units);
        return b;
    }
    /// The frequency TF's layers apart (render.exploded), from the oblique view.
    SceneConfig explodedScene() const {
        SceneConfig s = fig3Scene(2);
        s.view = "oblique";
        s.exploded = 0.12;
        s.title = "(c) Frequency TF: the layers apart";
        return s;
    }
    /// The Fig. 4 transect (grid CRS) as a curtain in the oblique 3-D view, the volume made
    /// translucent enough to see it through.
    SceneConfig curtainScene(const std::vector<glm::dvec2> &line) const {
        SceneConfig s = fig3Scene(2);
        s.view = "oblique";
        s.alphaMax = 0.12;
        s.layerLines = true;
        s.title = "(c) Frequency TF: the Fig. 4 section inside the volume";
        const GridGeometry &g = pipeline.volume().grid();
        for (const glm::dvec2 &p : line) {
            char v[96];
            std::snprintf(v, sizeof v, "%s%.3f,%.3f", s.curtain.empty() ? "" : ";", p.x + g.originX,
                          p.y + g.originY);
            s.curtain += v;
        }
        return s;
    }

    /// Fig. 4: the section through the plume (plumeTransect at the base step) coloured by
    /// TF k, one value per layer, interfaces drawn. Made once, on first use.
    std::vector<glm::dvec2> transect;
    std::map<int, SectionPlot> sections;
    /// Without `colourBar`: the montage's panel (its bar is the montage's).
    const SectionPlot &fig4Section(int k, bool colourBar = true) {
        const int key = 2 * k + (colourBar ? 1 : 0);
        auto it = sections.find(key);
        if (it != sections.end()) return it->second;
        if (pipeline.timeStep() != base.timeStep) pipeline.setTimeStep(base.timeStep);
        if (transect.empty()) {
            const Histogram &h = pipeline.tfSetup().histogram;
            transect = plumeTransect(pipeline.dataset(), pipeline.volume(), base.timeStep,
                                     0.5 * (h.lo + h.hi));
        }
        SceneConfig sc = base;
        sc.tf = kTfNames[k];
        SectionPlotOptions o;
        o.width = std::max(base.width, 640);  // a plot needs room for its axes
        o.height = std::max(base.height, 360);
        o.title = std::string(kTfTitles[k]) + ": section through the plume, " +
                  pipeline.timeLabel(base.timeStep);
        o.colourBarTitle = pipeline.overlayContent(sc).colourBarTitle;
        o.logValues = pipeline.tfSetup().histogram.scale == ValueScale::Log;
        o.layers = LayerSampling::Cells;
        o.colourBar = colourBar;
        const TransferFunction tf = pipeline.transferFunction(sc);
        SectionPlot plot = plotSection(pipeline.volume(), transect, tf, font, o);
        return sections.emplace(key, std::move(plot)).first->second;
    }
    /// mean_delta_e76_layers of TF k on its Fig. 4 section.
    /// With lo < hi: only the layer pairs whose values both lie in [lo, hi).
    double fig4LayerDeltaE(int k, double lo = 0.0, double hi = 0.0, std::size_t *pairs = nullptr) {
        const SectionPlot &p = fig4Section(k);
        if (pipeline.timeStep() != base.timeStep) pipeline.setTimeStep(base.timeStep);
        SceneConfig sc = base;
        sc.tf = kTfNames[k];
        return meanLayerDeltaE76(pipeline.volume(), p.section, pipeline.transferFunction(sc),
                                 pipeline.tfSetup().histogram.scale == ValueScale::Log, pairs, lo,
                                 hi);
    }
    /// The metrics with mean_delta_e76_layers (metrics.json only).
    std::vector<ColourMetrics> metricsWithLayers() {
        std::vector<ColourMetrics> out = metrics;
        for (int k = 0; k < int(out.size()) && k < 3; ++k)
            out[k].meanDeltaELayers = fig4LayerDeltaE(k);
        return out;
    }
};

std::vector<DemoSection> demoSections(DemoContext &c) {
    ScenePipeline &pipeline = c.pipeline;
    const TfSetup &setup = pipeline.tfSetup();
    const Dataset &data = pipeline.dataset();
    const GridGeometry &grid = data.grid();
    const Font &font = c.font;
    const std::string varTitle = variableTitle(setup.variable);
    const std::string varName = setup.variable.name;
    const std::string units = setup.variable.units == "1" ? "" : " " + setup.variable.units;
    const std::string baseTime = pipeline.timeLabel(c.base.timeStep);
    const auto &m = c.metrics;
    std::vector<DemoSection> sections;

    // Fig. 2: the histogram
    {
        const Histogram &h = setup.histogram;
        const int top = m[2].topBin;
        const double total = double(setup.stats.valid);
        const double w = (h.hi - h.lo) / h.bins();
        const TransferFunction freq = setup.makeTf(TfKind::Frequency);
        const int levelsTop = int(std::lround(
            freq.levels() * (freq.boundaryPosition(top + 1) - freq.boundaryPosition(top))));
        DemoSection s;
        s.title = "Fig. 2 - frequency distribution";
        s.text = "Histogram of the " + std::to_string(setup.stats.valid) + " valid " + varName +
                 " voxels over " + setup.scopeLabel + ". The most populated bin, " +
                 formatTickValue(h.lo + top * w, w) + " - " +
                 formatTickValue(h.lo + (top + 1) * w, w) + units + ", holds " +
                 percent(double(m[2].topBinCount) / total) +
                 " of them, so the frequency TF gives that range " + std::to_string(levelsTop) +
                 " of its " + std::to_string(freq.levels()) + " colour levels.";
        s.figures.push_back(
            {"fig2_histogram.png",
             "Voxel counts per value range (" + std::to_string(h.bins()) + " bins)", true,
             [&c, &setup, varTitle](const std::string &path) {
                 HistogramChartOptions ho;
                 ho.title = variableTitle(setup.variable, true) + ": frequency distribution";
                 ho.subtitle = setup.scopeLabel + ", " + std::to_string(setup.stats.valid) +
                               " valid voxels, " + std::to_string(setup.histogram.bins()) + " bins";
                 ho.xLabel = varTitle;
                 writeImage(path, drawHistogramChart(setup.histogram, c.font, ho));
             }});
        sections.push_back(std::move(s));
    }

    // Colour bands and the exported LUTs of the three TFs
    {
        DemoSection s;
        s.title = "Colour bands";
        s.text =
            "The P-level colour band of each TF with the bin boundaries marked; for the "
            "frequency TF a bin's share of the band equals its share of the voxels. Each TF's "
            "lookup table is exported as JSON with its colour-discrimination metrics.";
        const char *bandCaptions[] = {
            "Segment TF: one colour per range",
            "Linear TF: the palette stretched evenly over the range",
            "Frequency TF: bins get pixels in proportion to their voxels"};
        for (int k = 0; k < 3; ++k) {
            auto tfOf = [&c, k] {
                SceneConfig sc = c.base;
                sc.tf = kTfNames[k];
                return c.pipeline.transferFunction(sc);
            };
            s.figures.push_back({std::string("band_") + kTfNames[k] + ".png", bandCaptions[k], true,
                                 [&c, tfOf, varTitle](const std::string &path) {
                                     BandImageOptions bo;
                                     bo.xLabel = varTitle;
                                     writeImage(path, drawTfBandImage(tfOf(), c.font, bo));
                                 }});
        }
        for (int k = 0; k < 3; ++k)
            s.figures.push_back({std::string("tf_") + kTfNames[k] + ".json",
                                 std::string(kTfCaptions[k]) + ": LUT and metrics (JSON)", false,
                                 [&c, &setup, k](const std::string &path) {
                                     SceneConfig sc = c.base;
                                     sc.tf = kTfNames[k];
                                     writeTextFileAtomic(
                                         path, tfJsonWithContext(c.pipeline.transferFunction(sc),
                                                                 setup, &c.metrics[k]));
                                 }});
        s.figures.push_back({"metrics.json", "The metrics of the three TFs (JSON, shown below)",
                             false, [&setup, &c](const std::string &path) {
                                 writeMetricsJson(path, setup, c.metricsWithLayers());
                             }});
        sections.push_back(std::move(s));
    }

    // Fig. 3: plan view, colour expression
    {
        DemoSection s;
        s.title = "Fig. 3 - colour expression";
        s.text = "Plan view (orthographic, north up) at " + baseTime +
                 ", opacity from the value only. Distinct colours given to the voxels of the "
                 "most populated bin: segment " +
                 std::to_string(m[0].distinctColoursTopBin) + ", linear " +
                 std::to_string(m[1].distinctColoursTopBin) + ", frequency " +
                 std::to_string(m[2].distinctColoursTopBin) + ".";
        s.figures.push_back(
            {"montage_fig3.png",
             "(a) segment, (b) linear, (c) frequency; one colour bar for the three: one value "
             "axis, a strip per TF showing its colour of each value",
             true, [&c, &font, baseTime](const std::string &path) {
                 const std::vector<std::string> captions(std::begin(kTfTitles),
                                                         std::end(kTfTitles));
                 writeImage(path, montage({&c.fig3Panel(0).image, &c.fig3Panel(1).image,
                                           &c.fig3Panel(2).image},
                                          captions, 3, font, "Colour expression, " + baseTime,
                                          c.comparisonBar()));
             }});
        for (int k = 0; k < 3; ++k)
            s.figures.push_back({std::string("fig3_") + kTfNames[k] + ".png", kTfCaptions[k], false,
                                 [&c, k](const std::string &path) {
                                     const auto &r = c.fig3(k);
                                     writeImage(path, r.image, r.metadata);
                                 }});
        // The opt-in extension (not the paper's TF): every non-empty bin gets at least
        // kDemoMinLevels colour levels, so the sparse bloom tail is not one solid colour.
        s.figures.push_back(
            {"fig3_frequency_min_levels.png",
             "(c) with --min-levels " + std::to_string(kDemoMinLevels) +
                 " (an extension, not the paper's TF): every non-empty bin keeps at least " +
                 std::to_string(kDemoMinLevels) +
                 " colour levels, so the plume core's high values show gradations instead of "
                 "one solid red; compare with (c) above",
             false, [&c](const std::string &path) {
                 SceneConfig sc = c.fig3Scene(2);
                 sc.minLevels = kDemoMinLevels;
                 sc.title = "(c) Frequency TF, --min-levels " + std::to_string(kDemoMinLevels);
                 const auto &r = c.render("fig3_frequency_min_levels", sc);
                 writeImage(path, r.image, r.metadata);
             }});
        sections.push_back(std::move(s));
    }

    // Fig. 4: the three TFs on one section through the plume (and the 3-D cut view)
    {
        const double hMax = pipeline.volume().maxDepth();
        const SectionPlot &sec = c.fig4Section(2);
        const glm::dvec2 a = c.transect.front() + glm::dvec2(grid.originX, grid.originY);
        const glm::dvec2 b = c.transect.back() + glm::dvec2(grid.originX, grid.originY);
        // The layer contrast over the whole section, and over the pairs inside the most
        // populated bin (where the frequency TF spends its colour levels)
        const Histogram &hist = setup.histogram;
        const int top = m[2].topBin;
        const double topLo = hist.binLo(top), topHi = hist.binHi(top);
        double de[3], deTop[3];
        std::size_t pairsAll = 0, pairsTop = 0;
        for (int k = 0; k < 3; ++k) {
            de[k] = c.fig4LayerDeltaE(k, 0.0, 0.0, &pairsAll);
            deTop[k] = c.fig4LayerDeltaE(k, topLo, topHi + (top == hist.bins() - 1 ? 1e-9 : 0.0),
                                         &pairsTop);
        }
        const double w = (hist.hi - hist.lo) / hist.bins();
        const std::string topRange =
            formatTickValue(topLo, w) + " - " + formatTickValue(topHi, w) + units;
        const bool freqWinsAll = de[2] > de[0] && de[2] > de[1];
        const bool freqWinsTop = deTop[2] > deTop[0] && deTop[2] > deTop[1];
        DemoSection s;
        s.title = "Fig. 4 - perspective expression: the layers on a section";
        s.text =
            "A vertical section through the plume at " + baseTime +
            ": the straight line along "
            "the plume's long axis (the principal axis of the surface voxels above " +
            fmt(0.5 * (setup.histogram.lo + setup.histogram.hi)) + units + "), " +
            fmt(sec.section.length / 1000.0) + " km from A (" + fmt(a.x, 7) + ", " + fmt(a.y, 7) +
            ") to B (" + fmt(b.x, 7) + ", " + fmt(b.y, 7) +
            ") in the grid's CRS; true depth down, "
            "each of the " +
            layersPhrase(grid) +
            " drawn with its own value between its "
            "interfaces (faint lines). Same section, same data, three TFs. Mean CIE76 colour "
            "difference between vertically adjacent layers over the whole section (metrics.json, "
            "mean_delta_e76_layers): segment " +
            fmt(de[0]) + ", linear " + fmt(de[1]) + ", frequency " + fmt(de[2]) +
            (freqWinsAll ? " (the frequency TF separates the layers most)."
                         : ". Here the layer pairs in the plume's high values dominate, and the "
                           "frequency TF gives those sparse upper bins few colour levels: its "
                           "plume core shows the layers in close shades of red, where (a) and (b) "
                           "give them distinct hues.") +
            " Now look at the layers where the values are low and crowded (" + topRange +
            ", the most populated bin; " + percent(pairsAll ? double(pairsTop) / pairsAll : 0.0) +
            " of the layer pairs, at the ends of the section around the plume): there the mean "
            "difference is segment " +
            fmt(deTop[0]) + ", linear " + fmt(deTop[1]) + ", frequency " + fmt(deTop[2]) +
            (freqWinsTop
                 ? std::string(" -- (a) paints those layers ") +
                       (deTop[0] < 1.0 ? "one colour" : "in few colours") + ", (b) " +
                       (deTop[1] < 2.3 ? "nearly one (a difference of about 2.3 is just "
                                         "noticeable)"
                                       : "in close shades") +
                       ", while (c) gives each its own colour: the paper's claim holds in the "
                       "range the frequency TF is built for"
                 : std::string()) +
            ". Below: the same section as a curtain inside the 3-D volume, the layers drawn apart "
            "(--exploded), and the earlier 3-D view of the lake cut open at mid-lake (--clip " +
            c.fig4Scene(0).clip +
            "; the cut face is drawn solid in the TF's colours with the layer interfaces as "
            "lines, so it reads as a section, not a blend through the volume behind), where (c) "
            "also applies the depth attenuation exp(-k_d d), k_d = ln 4 / H_max = " +
            fmt(defaultDepthK(hMax)) + " per m (H_max = " + fmt(hMax) + " m).";
        s.figures.push_back(
            {"montage_fig4.png",
             "(a) segment, (b) linear, (c) frequency on the same section; one colour bar, a "
             "strip per TF",
             true, [&c, &font, baseTime](const std::string &path) {
                 const std::vector<std::string> captions(std::begin(kTfTitles),
                                                         std::end(kTfTitles));
                 writeImage(path,
                            montage({&c.fig4Section(0, false).image, &c.fig4Section(1, false).image,
                                     &c.fig4Section(2, false).image},
                                    captions, 1, font,
                                    "The layers on a section through the plume, " + baseTime,
                                    c.comparisonBar()));
             }});
        for (int k = 0; k < 3; ++k)
            s.figures.push_back({std::string("fig4_") + kTfNames[k] + ".png",
                                 std::string(kTfCaptions[k]) + ": section", false,
                                 [&c, k](const std::string &path) {
                                     SceneConfig sc = c.base;
                                     sc.tf = kTfNames[k];
                                     ImageMetadata md = c.pipeline.metadata(sc);
                                     std::string line;
                                     for (const auto &p : c.transect)
                                         line += (line.empty() ? "" : ";") + fmt(p.x, 9) + "," +
                                                 fmt(p.y, 9);
                                     md.emplace_back("lakecast:transect_local", line);
                                     writeImage(path, c.fig4Section(k).image, md);
                                 }});
        s.figures.push_back({"fig4_curtain3d.png",
                             "3-D: the same section as an opaque curtain inside the translucent "
                             "volume (frequency TF, lower opacity; faint lines: layer interfaces)",
                             false, [&c](const std::string &path) {
                                 c.fig4Section(2);  // finds the transect
                                 const DemoContext::Render &r =
                                     c.render("fig4_curtain3d", c.curtainScene(c.transect));
                                 writeImage(path, r.image, r.metadata);
                             }});
        s.figures.push_back({"fig4_exploded.png",
                             "3-D: the five sigma layers drawn apart, each a slab coloured by its "
                             "own values and labelled by its depth (frequency TF)",
                             false, [&c](const std::string &path) {
                                 const DemoContext::Render &r =
                                     c.render("fig4_exploded", c.explodedScene());
                                 writeImage(path, r.image, r.metadata);
                             }});
        s.figures.push_back(
            {"montage_fig4_clip.png",
             "3-D: (a) segment, (b) linear, (c) frequency with depth-based opacity, cut open at "
             "mid-lake; one colour bar, a strip per TF",
             true, [&c, &font, baseTime](const std::string &path) {
                 const std::vector<std::string> captions(std::begin(kTfTitles),
                                                         std::end(kTfTitles));
                 writeImage(path, montage({&c.fig4Panel(0).image, &c.fig4Panel(1).image,
                                           &c.fig4Panel(2).image},
                                          captions, 3, font,
                                          "Perspective expression with depth-based "
                                          "opacity, " +
                                              baseTime,
                                          c.comparisonBar()));
             }});
        sections.push_back(std::move(s));
    }

    // Fig. 5: the time series, one montage per TF (panels labelled by date, one colour
    // bar), and demo.mp4: the steps interpolated in time (when ffmpeg is installed)
    {
        const PlumeTrack plume = trackPlume(data, setup.histogram);
        std::string motion;
        if (plume.first && plume.last)
            motion = " The voxels above " + fmt(plume.threshold) + units + " (" +
                     percent(plume.shareFirst) + " of the valid voxels at t = 0, " +
                     percent(plume.shareLast) + " at t = " + std::to_string(data.timeCount() - 1) +
                     "): their centroid " + motionPhrase(*plume.first, *plume.last) + ".";
        DemoSection s;
        s.title = "Fig. 5 - time series";
        s.text = "All " + timeStepsPhrase(data) + ", " + data.timeLabel(0) + " to " +
                 data.timeLabel(data.timeCount() - 1) +
                 ", from the oblique view, one colour scale for the whole series." + motion;
        for (int k = 0; k < 3; ++k)
            s.figures.push_back({std::string("fig5_") + kTfNames[k] + ".png",
                                 std::string(kTfCaptions[k]) +
                                     ": every step, each panel labelled by its date, one colour "
                                     "bar (one scale for the series)",
                                 true, [&c, &font, k](const std::string &path) {
                                     SceneConfig sc = c.base;
                                     sc.width = std::max(64, c.base.width / 2);
                                     sc.height = std::max(64, c.base.height / 2);
                                     sc.view = "oblique";
                                     sc.colourBar = false;
                                     sc.scaleBar = false;
                                     sc.timestamp = false;  // the caption gives the date
                                     sc.tf = kTfNames[k];
                                     sc.depthK = k == 2 ? -1.0 : 0.0;
                                     std::vector<Framebuffer> frames;
                                     std::vector<std::string> labels;
                                     const int n = c.pipeline.timeCount();
                                     for (int t = 0; t < n; ++t) {
                                         c.pipeline.setTimeStep(t);
                                         frames.push_back(c.pipeline.render(sc));
                                         labels.push_back(panelDate(c.pipeline.timeLabel(t)));
                                     }
                                     c.pipeline.setTimeStep(c.base.timeStep);
                                     std::vector<const Framebuffer *> ptrs;
                                     for (const auto &f : frames) ptrs.push_back(&f);
                                     // TF scope series: one table for every step, so one bar for
                                     // all panels
                                     MontageBar bar;
                                     bar.tfs = {c.pipeline.transferFunction(sc)};
                                     bar.title = colourBarLabel(c.pipeline.tfSetup().variable,
                                                                sc.barLabel, sc.units);
                                     writeImage(path, montage(ptrs, labels, 4, font,
                                                              std::string(kTfTitles[k]) + ": " +
                                                                  std::to_string(n) + " time steps",
                                                              bar));
                                 }});
        if (data.timeCount() < 2) {
            s.text += " (No movie: the data has a single time step.)";
        } else if (!programOnPath("ffmpeg")) {
            s.text +=
                " (demo.mp4 was not made: the ffmpeg program is not installed or not on "
                "PATH.)";
            std::fprintf(stderr,
                         "lakecast: note: demo.mp4 skipped: the ffmpeg program is not on PATH "
                         "(Debian: apt-get install ffmpeg); every other file is made\n");
        } else {
            MovieSettings ms;
            ms.fps = 24.0;  // half a second per step interval (resolveFrameCount's default)
            const int frames = resolveFrameCount(ms, data.timeCount());
            s.figures.push_back(
                {"demo.mp4",
                 "Frequency TF, oblique view: the " + std::to_string(data.timeCount()) +
                     " steps linearly interpolated in time, " + std::to_string(frames) +
                     " frames at " + fmt(ms.fps) + " fps (H.264)",
                 true, [&c, ms](const std::string &path) {
                     SceneConfig sc = c.base;
                     sc.view = "oblique";
                     sc.tf = "frequency";
                     sc.depthK = -1.0;
                     sc.title = "Frequency TF";
                     sc = movieScene(sc, ms, false);
                     const MoviePlan plan = planMovie(c.pipeline, sc, ms);
                     EncoderOptions eo;
                     eo.width = sc.width;
                     eo.height = sc.height;
                     eo.fps = ms.fps;
                     FfmpegEncoder enc(path, eo);
                     {
                         MovieFrameRenderer renderer(c.pipeline, plan, true);
                         std::vector<std::uint8_t> rgb;
                         for (int f = 0; f < plan.frames; ++f) {
                             framebufferToRgb8(renderer.render(f), rgb);
                             enc.writeFrame(rgb.data());
                         }
                     }
                     enc.finish();
                     c.pipeline.setTimeStep(c.base.timeStep);
                 }});
        }
        sections.push_back(std::move(s));
    }

    // Metrics
    {
        std::ostringstream text;
        text << "Distinct 8-bit colours given to the voxels of the most populated bin: segment "
             << m[0].distinctColoursTopBin << ", linear " << m[1].distinctColoursTopBin
             << ", frequency " << m[2].distinctColoursTopBin
             << ". Mean CIE76 colour difference between adjacent voxel percentiles: "
             << "segment " << m[0].meanDeltaE << ", linear " << m[1].meanDeltaE << ", frequency "
             << m[2].meanDeltaE << ".";
        DemoSection s;
        s.title = "Metrics";
        s.text = text.str();
        s.inlineFile = "metrics.json";
        sections.push_back(std::move(s));
    }
    return sections;
}

/// The demo's output folder, staged: every file is written into a fresh hidden folder
/// (mkdtemp) and moved into place only when all of them are complete, so a failure (disk
/// full, a file-size limit, an error half-way) leaves neither an empty nor a half-filled
/// folder, and the files of an earlier demo in an existing folder stay as they were.
///   -o DIR that does not exist: staged as .DIR.XXXXXX beside it (in the nearest folder
///   that exists), renamed to DIR at the end (missing parents created then);
///   -o DIR that exists: staged as DIR/.lakecast-demo.XXXXXX, each file renamed into DIR.
class StagedFolder {
  public:
    explicit StagedFolder(const std::string &target) : m_target(target) {
        namespace fs = std::filesystem;
        std::error_code ec;
        const fs::path t = fs::path(target).lexically_normal();
        if (fs::exists(t, ec) && !fs::is_directory(t, ec))
            throw Error("-o " + target +
                        ": is a file, not a folder (expected a folder for the "
                        "demo's files)");
        m_exists = fs::is_directory(t, ec);
        fs::path base;
        std::string name;
        if (m_exists) {
            base = t;
            name = ".lakecast-demo";
        } else {
            base = t.parent_path();
            while (!base.empty() && !fs::exists(base, ec)) base = base.parent_path();
            if (base.empty()) base = ".";
            if (!fs::is_directory(base, ec))
                throw Error("-o " + target + ": '" + base.string() +
                            "' is not a folder (expected a folder to create the output in)");
            name = "." + t.filename().string();
        }
        std::string tmpl = (base / (name + ".XXXXXX")).string();
        std::vector<char> buf(tmpl.begin(), tmpl.end());
        buf.push_back(0);
        if (!::mkdtemp(buf.data()))
            throw Error("-o " + target + ": cannot create the output folder in '" + base.string() +
                        "': " + std::strerror(errno));
        m_stage = buf.data();
        m_cleanup.addFolder(m_stage);  // Ctrl-C / kill: the staging folder goes too
    }
    ~StagedFolder() {
        if (m_committed) return;
        std::error_code ec;
        std::filesystem::remove_all(m_stage, ec);
    }
    StagedFolder(const StagedFolder &) = delete;
    StagedFolder &operator=(const StagedFolder &) = delete;

    /// Where a file is written now.
    std::string stagePath(const std::string &name) {
        const std::string p = (std::filesystem::path(m_stage) / name).string();
        if (m_registered.insert(name).second) m_cleanup.addFile(p);
        return p;
    }
    /// Where it ends up.
    std::string finalPath(const std::string &name) const {
        return (std::filesystem::path(m_target) / name).string();
    }

    /// Moves everything into place. Throws lakecast::Error (and the destructor removes
    /// what was staged) if that fails.
    void commit() {
        namespace fs = std::filesystem;
        std::error_code ec;
        if (!m_exists) {
            const fs::path t = fs::path(m_target).lexically_normal();
            if (t.has_parent_path()) fs::create_directories(t.parent_path(), ec);
            if (!ec) fs::rename(m_stage, t, ec);
            if (ec)
                throw Error("-o " + m_target +
                            ": cannot move the finished folder into place: " + ec.message());
        } else {
            for (const auto &e : fs::directory_iterator(m_stage)) {
                fs::rename(e.path(), fs::path(m_target) / e.path().filename(), ec);
                if (ec)
                    throw Error("-o " + m_target + ": cannot move " + e.path().filename().string() +
                                " into place: " + ec.message());
            }
            fs::remove(m_stage, ec);
        }
        m_committed = true;
        m_cleanup.release();
    }

  private:
    std::string m_target, m_stage;
    bool m_exists = false, m_committed = false;
    std::set<std::string> m_registered;
    SignalCleanup m_cleanup;  // files before the folder: declared last, released first
};

void runDemo(const DemoOptions &o) {
    namespace fs = std::filesystem;
    const auto t0 = std::chrono::steady_clock::now();
    std::ostream *log = o.quiet ? nullptr : &std::cerr;

    SceneConfig base;
    {
        int w = 0, h = 0;
        char x = 0;
        std::istringstream is(o.size);
        if (!(is >> w >> x >> h) || (x != 'x' && x != 'X') || w < 64 || h < 64)
            throw Error("--size: expected WxH of at least 64x64, e.g. 1280x720, found '" + o.size +
                        "'");
        base.width = w;
        base.height = h;
    }
    base.spp = o.spp;
    base.timeStep = o.timeStep;
    StagedFolder out(o.outDir);
    auto path = [&](const std::string &name) { return out.stagePath(name); };
    ScenePipeline pipeline(base, log);
    const Font font(fontPath());
    DemoContext context{pipeline, base, font, computeAllTfMetrics(pipeline.tfSetup()), {}, {}, {}};

    // Make every file of the table, in order, then the report that links the same files.
    const std::vector<DemoSection> table = demoSections(context);
    std::size_t files = 1;  // index.html
    for (const DemoSection &section : table) files += section.figures.size();
    Progress progress("demo", "files", files, progressStyle(o.quiet), std::cerr);
    progress.setLineInterval(5.0);  // the "made" lines already say what is done
    std::vector<ReportSection> report;
    for (const DemoSection &section : table) {
        ReportSection rs{section.title, section.text, {}, {}};
        for (const DemoFigure &f : section.figures) {
            try {
                f.make(path(f.file));
            } catch (const Error &e) {
                throw Error("demo -o " + o.outDir + ": " + f.file +
                            " could not be made, so no output was kept: " + e.what());
            }
            if (log) progress.note("made      " + out.finalPath(f.file));
            progress.add();
            rs.figures.push_back({f.file, f.caption, f.wide});
        }
        if (!section.inlineFile.empty()) {
            std::ifstream in(path(section.inlineFile));
            std::ostringstream text;
            text << in.rdbuf();
            rs.preformatted = text.str();
        }
        report.push_back(std::move(rs));
    }

    const Dataset &data = pipeline.dataset();
    std::string fileTitle;
    for (const AttributeSummary &a : data.globalAttributes())
        if (a.name == "title") fileTitle = a.value;
    const std::string dataName = fs::path(data.path()).filename().string();
    writeHtmlReport(
        path("index.html"),
        "lakecast demo: " +
            (pipeline.tfSetup().variable.longName.empty() ? pipeline.tfSetup().variable.name
                                                          : pipeline.tfSetup().variable.longName) +
            ", " + dataName,
        dataName + (fileTitle.empty() ? "" : " (\"" + fileTitle + "\")") + ": " +
            variableTitle(pipeline.tfSetup().variable, true) + " on a " + gridPhrase(data.grid()) +
            " with " + timeStepsPhrase(data) +
            ", rendered with the segment, linear and frequency transfer functions of 'Transfer "
            "functions in volume rendering of lake water quality considering frequency "
            "distribution'. Images are " +
            std::to_string(base.width) + " x " + std::to_string(base.height) + ", " +
            std::to_string(base.spp) +
            " samples per pixel, inside the certified lake shell (vertical exaggeration " +
            std::to_string(int(pipeline.exaggeration() + 0.5f)) + ").",
        report);
    out.commit();
    progress.add();
    progress.finish();
    if (log) *log << "wrote     " << o.outDir << "/ (every file above and index.html)\n";
    if (log)
        *log << "demo      done in "
             << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
             << " s; open " << out.finalPath("index.html") << "\n";
}

}  // namespace

void addDemoCommand(CLI::App &app) {
    auto *cmd =
        app.add_subcommand("demo", "Render the paper's figure set from the embedded demo lake");
    auto o = std::make_shared<DemoOptions>();
    cmd->add_option("-o,--output", o->outDir, "output folder (created)")->capture_default_str();
    cmd->add_option("--size", o->size, "image size WxH of the single figures")
        ->capture_default_str();
    cmd->add_option("--spp", o->spp, "samples per pixel")
        ->capture_default_str()
        ->check(CLI::Range(1, 64));
    cmd->add_option("--time", o->timeStep, "time step of Fig. 3 and Fig. 4")->capture_default_str();
    cmd->add_flag("-q,--quiet", o->quiet, "print nothing but errors");
    cmd->callback([o] { runDemo(*o); });
}

}  // namespace lakecast
