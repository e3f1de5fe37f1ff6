// cmd_tf.cpp -- 'lakecast tf': the P-pixel colour band of a transfer function (the
// paper's "global colour band") and its JSON (docs/method.md §3) with colour metrics.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <memory>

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

struct TfArgs {
    std::string output, json, metrics;
    bool noMetrics = false;
    bool quiet = false;
    SceneFlags flags;
};

void runTf(const TfArgs &a) {
    // Every output is checked before the work and written together at the end.
    checkImagePath(a.output);
    for (const std::string *o : {&a.json, &a.metrics})
        if (!o->empty()) checkOutputPath(*o);
    if ((!a.json.empty() && a.json == a.output) || (!a.metrics.empty() && a.metrics == a.output) ||
        (!a.json.empty() && a.json == a.metrics))
        throw Error("tf: -o, --json and --metrics name the same file; choose distinct names");
    const TfCommandInput in = openTfCommand(a.flags, a.quiet ? nullptr : &std::cerr);
    const std::string &path = in.path;
    Progress progress("tf", "time steps", 0, progressStyle(a.quiet), std::cerr);
    const TfSetup setup = buildTfSetup(in.data, in.tf, progress.callback());
    progress.finish();
    for (const auto &w : setup.warnings) std::fprintf(stderr, "lakecast: warning: %s\n", w.c_str());
    const TransferFunction t = setup.makeTf();

    const Font font(fontPath());
    BandImageOptions o;
    o.xLabel = variableTitle(setup.variable);
    if (t.kind() == TfKind::Frequency) o.xLabel += "   (marks: bin boundaries at S_i)";
    const std::vector<unsigned char> band = encodeImage(
        a.output, drawTfBandImage(t, font, o),
        {{"lakecast:command", "tf"}, {"lakecast:tf", toString(t.kind())}, {"lakecast:data", path}});
    std::vector<std::pair<std::string, std::string>> files{
        {a.output, std::string(band.begin(), band.end())}};

    std::printf("%s TF on %s, %s: range [%s, %s], N = %d, P = %d, palette %s\n",
                toString(t.kind()).c_str(), variableTitle(setup.variable).c_str(),
                setup.scopeLabel.c_str(), jsonNumber(t.lo()).c_str(), jsonNumber(t.hi()).c_str(),
                t.bins(), t.levels(), t.palette().name.c_str());
    std::printf("pixels per bin:");
    for (int m : t.pixels()) std::printf(" %d", m);
    std::printf("\n");

    std::vector<ColourMetrics> all;
    const ColourMetrics *mine = nullptr;
    if (!a.noMetrics) {
        all = computeAllTfMetrics(setup);
        for (const auto &m : all) {
            std::printf(
                "metrics %-9s: top bin %d (%llu voxels) gets %d distinct colours; mean dE76 of "
                "adjacent percentiles %.3f\n",
                m.tf.c_str(), m.topBin, (unsigned long long)m.topBinCount, m.distinctColoursTopBin,
                m.meanDeltaE);
            if (m.tf == toString(t.kind())) mine = &m;
        }
        if (!a.metrics.empty()) files.emplace_back(a.metrics, metricsJson(setup, all));
    }
    if (!a.json.empty()) files.emplace_back(a.json, tfJsonWithContext(t, setup, mine));
    writeFilesAtomically(files);
    std::printf("wrote %s%s%s\n", a.output.c_str(), a.json.empty() ? "" : " and ", a.json.c_str());
}

}  // namespace

void addTfCommand(CLI::App &app) {
    auto args = std::make_shared<TfArgs>();
    auto *cmd =
        app.add_subcommand("tf", "a transfer function's colour band (image) and LUT (JSON)");
    cmd->add_option("-o,--output", args->output, "colour band image (.png, .tif, .exr)")
        ->required();
    cmd->add_option("--json", args->json, "write the TF as JSON (range, bins, LUT, metrics)");
    cmd->add_option("--metrics", args->metrics, "write the metrics of all three TFs as JSON");
    cmd->add_flag("--no-metrics", args->noMetrics,
                  "skip the colour metrics (3 more passes over the data)");
    cmd->add_flag("-q,--quiet", args->quiet,
                  "print no progress or log lines on stderr (errors and warnings still)");
    addTfFlags(*cmd, args->flags, true);
    cmd->callback([args] { runTf(*args); });
}

}  // namespace lakecast
