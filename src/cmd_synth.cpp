// cmd_synth.cpp -- 'lakecast synth [-o DIR] [--seed N]': regenerate the embedded demo lake.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "geometry/error.h"
#include "src/app_paths.h"
#include "src/commands.h"
#include "src/io/synth.h"

namespace lakecast {

void addSynthCommand(CLI::App &app) {
    auto opts = std::make_shared<SynthOptions>();
    auto *cmd = app.add_subcommand(
        "synth",
        "Write the demo lake: the real Chao Hu outline and a synthetic chlorophyll-a series");
    cmd->add_option("-o,--output", opts->outDir, "output directory (default: data/demo)");
    cmd->add_option("--seed", opts->seed, "random seed; the same seed gives the same values")
        ->capture_default_str();
    cmd->add_option("--outline", opts->outlineSource,
                    "vector file with the lake outline (default: ../shared/realdata/natural-earth-"
                    "lakes/ne_10m_lakes.json if present, else data/demo/chaohu_shoreline.geojson)");
    auto refine = std::make_shared<int>(1);
    cmd->add_option("--refine", *refine,
                    "N: an N x N finer horizontal grid (N^2 times the columns; benchmarks)")
        ->check(CLI::Range(1, 16))
        ->capture_default_str();
    cmd->callback([opts, refine] {
        opts->nx *= *refine;
        opts->ny *= *refine;
        const auto t0 = std::chrono::steady_clock::now();
        const SynthReport r = writeDemoData(*opts);
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::error_code ec;
        const auto bytes = std::filesystem::file_size(r.datasetPath, ec);
        std::printf("outline   %s\n", r.outlineSource.c_str());
        std::printf("wrote     %s\n          %s (%.2f MB)\n", r.shorelinePath.c_str(),
                    r.datasetPath.c_str(), double(bytes) / 1e6);
        std::printf("grid      %d x %d x %d, %d steps, dx = %.1f m, dy = %.1f m (UTM 50N)\n",
                    opts->nx, opts->ny, opts->nk, opts->nt, r.dx, r.dy);
        std::printf("water     %zu columns, depth up to %.2f m\n", r.waterColumns, r.maxDepth);
        std::printf("chla      %.3f .. %.3f ug/L, seed %llu, %.2f s\n", r.minValue, r.maxValue,
                    (unsigned long long)opts->seed, s);
    });
}

}  // namespace lakecast
