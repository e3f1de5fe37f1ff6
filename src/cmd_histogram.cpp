// cmd_histogram.cpp -- 'lakecast histogram': the frequency distribution F_i (the paper's
// Fig. 2) as a chart, a CSV and a table on stdout.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "geometry/atomic_file.h"
#include "geometry/error.h"
#include "render/chart.h"
#include "render/image_io.h"
#include "src/app_paths.h"
#include "src/commands.h"
#include "src/progress.h"
#include "src/scene_cli.h"
#include "src/tf_setup.h"

namespace lakecast {

namespace {

struct HistogramArgs {
    std::string output, csv;
    bool quiet = false;
    SceneFlags flags;
};

void runHistogram(const HistogramArgs &a) {
    // Every output is checked before the work and written together at the end, so a bad
    // --csv never leaves -o replaced.
    checkImagePath(a.output);
    if (!a.csv.empty()) checkOutputPath(a.csv);
    if (!a.csv.empty() && a.csv == a.output)
        throw Error("--csv " + a.csv + ": the same file as -o; choose two names");
    const TfCommandInput in = openTfCommand(a.flags, a.quiet ? nullptr : &std::cerr);
    const std::string &path = in.path;
    Progress progress("histogram", "time steps", 0, progressStyle(a.quiet), std::cerr);
    const TfSetup setup = buildTfSetup(in.data, in.tf, progress.callback());
    progress.finish();
    for (const auto &w : setup.warnings) std::fprintf(stderr, "lakecast: warning: %s\n", w.c_str());
    const Histogram &h = setup.histogram;
    const VariableSummary &v = setup.variable;

    // Chart
    const Font font(fontPath());
    HistogramChartOptions o;
    const std::string what = v.longName.empty() ? v.name : v.longName;
    o.title = "Frequency distribution of " + what + (v.units.empty() ? "" : " (" + v.units + ")");
    std::ostringstream sub;
    sub << formatCount(h.total()) << " valid voxels, " << setup.scopeLabel << ", " << h.bins()
        << " bins over [" << formatTickValue(h.lo, (h.hi - h.lo) / h.bins()) << ", "
        << formatTickValue(h.hi, (h.hi - h.lo) / h.bins()) << "]"
        << (v.units.empty() ? "" : " " + v.units);
    o.subtitle = sub.str();
    o.xLabel = variableTitle(v);
    o.yLabel = "Voxels (frequency F_i)";
    const Palette pal = setup.palette;
    o.barPalette = &pal;
    const std::vector<unsigned char> png = encodeImage(a.output, drawHistogramChart(h, font, o),
                                                       {{"lakecast:command", "histogram"},
                                                        {"lakecast:data", path},
                                                        {"lakecast:variable", v.name}});

    // CSV and table
    std::ostringstream csv;
    csv << "bin,lo,hi,count,fraction\n";
    std::printf("%s: %s, %s\n", path.c_str(), variableTitle(v).c_str(), setup.scopeLabel.c_str());
    std::printf("range [%s, %s], %d bins, %llu valid voxels, %llu blank\n",
                jsonNumber(h.lo).c_str(), jsonNumber(h.hi).c_str(), h.bins(),
                (unsigned long long)h.total(), (unsigned long long)setup.stats.blank);
    std::printf("%4s %14s %14s %12s %8s\n", "bin", "lo", "hi", "count", "%");
    for (int i = 0; i < h.bins(); ++i) {
        const double frac = double(h.counts[i]) / double(h.total());
        csv << i << "," << jsonNumber(h.binLo(i)) << "," << jsonNumber(h.binHi(i)) << ","
            << h.counts[i] << "," << jsonNumber(frac) << "\n";
        std::printf("%4d %14.6g %14.6g %12llu %7.2f%%\n", i, h.binLo(i), h.binHi(i),
                    (unsigned long long)h.counts[i], 100.0 * frac);
    }
    std::vector<std::pair<std::string, std::string>> files{
        {a.output, std::string(png.begin(), png.end())}};
    if (!a.csv.empty()) files.emplace_back(a.csv, csv.str());
    writeFilesAtomically(files);
    std::printf("wrote %s%s%s\n", a.output.c_str(), a.csv.empty() ? "" : " and ", a.csv.c_str());
}

}  // namespace

void addHistogramCommand(CLI::App &app) {
    auto args = std::make_shared<HistogramArgs>();
    auto *cmd = app.add_subcommand(
        "histogram", "frequency distribution of a variable (chart, CSV): the paper's Fig. 2");
    cmd->add_option("-o,--output", args->output, "chart image (.png, .tif, .exr)")->required();
    cmd->add_option("--csv", args->csv, "also write the bins as CSV");
    cmd->add_flag("-q,--quiet", args->quiet,
                  "print no progress or log lines on stderr (errors and warnings still)");
    addTfFlags(*cmd, args->flags, false);
    cmd->callback([args] { runHistogram(*args); });
}

}  // namespace lakecast
