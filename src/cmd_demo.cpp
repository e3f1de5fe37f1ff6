// cmd_demo.cpp -- 'lakecast demo [-o DIR]': the paper's figure set from the embedded
// demo lake, with metrics.json and an index.html that shows everything.
//
// Figures (after the paper's Fig. 2-5):
//   fig2_histogram.png        frequency distribution of the chlorophyll-a voxels (Fig. 2)
//   band_{tf}.png, tf_{tf}.json  the colour band and exported LUT of each TF
//   fig3_{tf}.png             colour expression: plan view, value opacity only (Fig. 3)
//   fig4_{tf}.png             perspective view of the lake cut open at mid-lake (the cut face
//                             shows the layers); segment / linear map the value linearly to
//                             opacity, the frequency TF adds the depth term exp(-k_d d) (Fig. 4)
//   fig5_{tf}.png             the 8 time steps, plume spreading west to east (Fig. 5)
//   montage_fig3.png, montage_fig4.png  (a) segment, (b) linear, (c) frequency side by side
//   metrics.json              colour-discrimination metrics of the three TFs
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "geometry/error.h"
#include "render/chart.h"
#include "render/image_io.h"
#include "render/text.h"
#include "render/volume.h"
#include "src/app_paths.h"
#include "src/commands.h"
#include "src/html_report.h"
#include "src/io/dataset.h"
#include "src/pipeline.h"
#include "src/scene.h"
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

/// Lays images side by side in `columns` columns, each with a caption below, on white.
Framebuffer montage(const std::vector<const Framebuffer *> &images,
                    const std::vector<std::string> &captions, int columns, const Font &font,
                    const std::string &title) {
    const int w = images.front()->width, h = images.front()->height;
    const int rows = int((images.size() + columns - 1) / columns);
    const float captionPx = std::max(14.f, h / 22.f);
    const int gap = int(captionPx * 0.8f), captionH = int(captionPx * 1.8f);
    const int titleH = title.empty() ? 0 : int(captionPx * 2.2f);
    Framebuffer m(columns * w + (columns + 1) * gap, titleH + rows * (h + captionH + gap) + gap,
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
    return m;
}

/// A perspective camera for a section at mid-lake (y > 0.5 of the box kept): from the
/// south, turned 20 degrees west, 22 degrees above the horizon, the box width filling
/// ~90 % of the image.
void sectionCamera(const Bounds3 &b, SceneConfig &s) {
    const double pi = 3.14159265358979323846;
    const double width = b.hi.x - b.lo.x, depthMid = 0.5 * (b.lo.z + b.hi.z);
    const double cutY = 0.5 * (b.lo.y + b.hi.y);
    const double elevation = 22.0 * pi / 180.0, azimuth = -20.0 * pi / 180.0;
    s.fovDegrees = 30.0;
    const double aspect = double(s.width) / double(s.height);
    const double halfH = std::atan(std::tan(s.fovDegrees * pi / 360.0) * aspect);
    const double dist = 0.5 * width / 0.9 / std::tan(halfH);
    const double tx = 0.5 * (b.lo.x + b.hi.x), ty = cutY + 0.12 * (b.hi.y - b.lo.y), tz = depthMid;
    s.target = std::vector<double>{tx, ty, tz};
    s.position = std::vector<double>{tx + dist * std::cos(elevation) * std::sin(azimuth),
                                     ty - dist * std::cos(elevation) * std::cos(azimuth),
                                     tz + dist * std::sin(elevation)};
    s.clip = "y>0.5";
}

const char *kTfNames[] = {"segment", "linear", "frequency"};
const char *kTfTitles[] = {"(a) Segment TF", "(b) Linear TF", "(c) Frequency TF (this method)"};

void runDemo(const DemoOptions &o) {
    namespace fs = std::filesystem;
    const auto t0 = std::chrono::steady_clock::now();
    std::error_code ec;
    fs::create_directories(o.outDir, ec);
    if (ec || !fs::is_directory(o.outDir))
        throw Error("-o " + o.outDir + ": cannot create the output folder" +
                    (ec ? ": " + ec.message() : ""));
    std::ostream *log = o.quiet ? nullptr : &std::cerr;
    auto path = [&](const std::string &name) { return (fs::path(o.outDir) / name).string(); };
    auto wrote = [&](const std::string &name) {
        if (log) *log << "wrote     " << path(name) << "\n";
    };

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
    ScenePipeline pipeline(base, log);
    const TfSetup &setup = pipeline.tfSetup();
    const Font font(fontPath());
    const std::string varTitle = variableTitle(setup.variable);

    // Fig. 2: the histogram
    {
        HistogramChartOptions ho;
        ho.title = variableTitle(setup.variable, true) + ": frequency distribution";
        ho.subtitle = setup.scopeLabel + ", " + std::to_string(setup.stats.valid) +
                      " valid voxels, " + std::to_string(setup.histogram.bins()) + " bins";
        ho.xLabel = varTitle;
        writeImage(path("fig2_histogram.png"), drawHistogramChart(setup.histogram, font, ho));
        wrote("fig2_histogram.png");
    }

    // Colour bands, LUT JSON and metrics of the three TFs
    const std::vector<ColourMetrics> metrics = computeAllTfMetrics(setup);
    for (int k = 0; k < 3; ++k) {
        SceneConfig s = base;
        s.tf = kTfNames[k];
        const TransferFunction tf = pipeline.transferFunction(s);
        BandImageOptions bo;
        bo.xLabel = varTitle;
        writeImage(path(std::string("band_") + kTfNames[k] + ".png"),
                   drawTfBandImage(tf, font, bo));
        writeTextFileAtomic(path(std::string("tf_") + kTfNames[k] + ".json"),
                            tfJsonWithContext(tf, setup, &metrics[k]));
        wrote(std::string("band_") + kTfNames[k] + ".png");
    }
    writeMetricsJson(path("metrics.json"), setup, metrics);
    wrote("metrics.json");

    // Fig. 3 (plan view, colour expression) and Fig. 4 (perspective, depth opacity)
    std::vector<Framebuffer> fig3(3), fig4(3);
    for (int k = 0; k < 3; ++k) {
        SceneConfig s = base;
        s.tf = kTfNames[k];
        s.title = std::string(kTfTitles[k]);
        s.view = "top";
        s.depthK = 0.0;
        s.scaleBar = true;
        RenderStats stats;
        fig3[k] = pipeline.render(s, &stats);
        const std::string f3 = std::string("fig3_") + kTfNames[k] + ".png";
        writeImage(path(f3), fig3[k], pipeline.metadata(s, &stats));
        wrote(f3);

        // Fig. 4: a perspective view of the lake cut open along an east-west section at
        // mid-lake (the southern half removed), from the south-south-west, so the cut face
        // shows the layers at depth. The paper's Fig. 4 (a), (b) map the value linearly to
        // opacity; (c) adds the depth attenuation exp(-k_d d) with k_d = ln 4 / H_max.
        sectionCamera(pipeline.volume().renderBounds(), s);
        s.depthK = k == 2 ? -1.0 : 0.0;
        fig4[k] = pipeline.render(s, &stats);
        const std::string f4 = std::string("fig4_") + kTfNames[k] + ".png";
        writeImage(path(f4), fig4[k], pipeline.metadata(s, &stats));
        wrote(f4);
    }
    const std::vector<std::string> captions(std::begin(kTfTitles), std::end(kTfTitles));
    writeImage(path("montage_fig3.png"),
               montage({&fig3[0], &fig3[1], &fig3[2]}, captions, 3, font,
                       "Colour expression, " + pipeline.timeLabel(pipeline.timeStep())));
    wrote("montage_fig3.png");
    writeImage(path("montage_fig4.png"),
               montage({&fig4[0], &fig4[1], &fig4[2]}, captions, 3, font,
                       "Perspective expression with depth-based opacity, " +
                           pipeline.timeLabel(pipeline.timeStep())));
    wrote("montage_fig4.png");

    // Fig. 5: the time series, one montage per TF
    {
        SceneConfig s = base;
        s.width = std::max(64, base.width / 2);
        s.height = std::max(64, base.height / 2);
        s.view = "oblique";
        s.colourBar = false;
        s.scaleBar = false;
        for (int k = 0; k < 3; ++k) {
            s.tf = kTfNames[k];
            s.depthK = k == 2 ? -1.0 : 0.0;
            std::vector<Framebuffer> frames;
            std::vector<std::string> labels;
            for (int t = 0; t < pipeline.timeCount(); ++t) {
                pipeline.setTimeStep(t);
                frames.push_back(pipeline.render(s));
                labels.push_back("t = " + std::to_string(t));
            }
            std::vector<const Framebuffer *> ptrs;
            for (const auto &f : frames) ptrs.push_back(&f);
            const std::string f5 = std::string("fig5_") + kTfNames[k] + ".png";
            writeImage(path(f5), montage(ptrs, labels, 4, font,
                                         std::string(kTfTitles[k]) + ": 8 time steps"));
            wrote(f5);
        }
        pipeline.setTimeStep(base.timeStep);
    }

    // index.html
    const auto &m = metrics;
    std::ostringstream metricsText;
    {
        std::ifstream in(path("metrics.json"));
        metricsText << in.rdbuf();
    }
    std::vector<ReportSection> sections;
    sections.push_back(
        {"Fig. 2 - frequency distribution",
         "Histogram of the valid chlorophyll-a voxels over " + setup.scopeLabel +
             ": most voxels fall in a narrow range, which is why the frequency TF gives that range "
             "most of the colour levels.",
         {{"fig2_histogram.png",
           "Voxel counts per value range (" + std::to_string(setup.histogram.bins()) + " bins)",
           true}},
         {}});
    sections.push_back(
        {"Colour bands",
         "The P-level colour band of each TF with the bin boundaries marked; for the frequency TF "
         "a bin's share of the band equals its share of the voxels.",
         {{"band_segment.png", "Segment TF: one colour per range", true},
          {"band_linear.png", "Linear TF: the palette stretched evenly over the range", true},
          {"band_frequency.png", "Frequency TF: bins get pixels in proportion to their voxels",
           true}},
         {}});
    sections.push_back(
        {"Fig. 3 - colour expression",
         "Plan view (orthographic, north up) at " + pipeline.timeLabel(pipeline.timeStep()) +
             ", opacity from the value only. The frequency TF grades the densely populated "
             "background range finely, where the segment and linear TFs show one or two colours.",
         {{"montage_fig3.png", "(a) segment, (b) linear, (c) frequency", true},
          {"fig3_segment.png", "Segment TF", false},
          {"fig3_linear.png", "Linear TF", false},
          {"fig3_frequency.png", "Frequency TF", false}},
         {}});
    sections.push_back(
        {"Fig. 4 - perspective expression",
         "Perspective view of the lake cut open along an east-west section at mid-lake (southern "
         "half removed, --clip y>0.5), so the cut face shows the five sigma layers. (a) and (b) "
         "map "
         "the value linearly to opacity; (c) uses the frequency TF's u(v) and the depth "
         "attenuation "
         "exp(-k_d d), k_d = ln 4 / H_max, so the layers below the surface show through.",
         {{"montage_fig4.png", "(a) segment, (b) linear, (c) frequency with depth-based opacity",
           true},
          {"fig4_segment.png", "Segment TF", false},
          {"fig4_linear.png", "Linear TF", false},
          {"fig4_frequency.png", "Frequency TF", false}},
         {}});
    sections.push_back(
        {"Fig. 5 - time series",
         "The 8 daily time steps: the plume enters at the west shore and spreads east.",
         {{"fig5_segment.png", "Segment TF", true},
          {"fig5_linear.png", "Linear TF", true},
          {"fig5_frequency.png", "Frequency TF", true}},
         {}});
    std::ostringstream mtext;
    mtext << "Distinct 8-bit colours given to the voxels of the most populated bin: segment "
          << m[0].distinctColoursTopBin << ", linear " << m[1].distinctColoursTopBin
          << ", frequency " << m[2].distinctColoursTopBin
          << ". Mean CIE76 colour difference between adjacent voxel percentiles: "
          << "segment " << m[0].meanDeltaE << ", linear " << m[1].meanDeltaE << ", frequency "
          << m[2].meanDeltaE << ".";
    sections.push_back({"Metrics", mtext.str(), {}, metricsText.str()});
    writeHtmlReport(
        path("index.html"), "lakecast demo: Chao Hu chlorophyll-a",
        "Synthetic chlorophyll-a on the real Chao Hu outline (330 x 66 x 5 sigma grid, 8 daily "
        "steps), "
        "rendered with the segment, linear and frequency transfer functions of 'Transfer functions "
        "in "
        "volume rendering of lake water quality considering frequency distribution'. Images are " +
            std::to_string(base.width) + " x " + std::to_string(base.height) + ", " +
            std::to_string(base.spp) +
            " samples per pixel, inside the certified lake shell (vertical "
            "exaggeration " +
            std::to_string(int(pipeline.exaggeration() + 0.5f)) + ").",
        sections);
    wrote("index.html");
    if (log)
        *log << "demo      done in "
             << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
             << " s; open " << path("index.html") << "\n";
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
