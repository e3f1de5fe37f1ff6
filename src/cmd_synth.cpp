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
    auto si3d = std::make_shared<Si3dLakeOptions>();
    cmd->add_option("--si3d", si3d->si3dPath,
                    "instead of the demo: a Si3D ASCII bathymetry (dm, -99 = land) becomes a "
                    "lake -- OUT/si3d_lake.nc with its depth, mask and a synthetic temperature");
    cmd->add_option("--georef", si3d->georef,
                    "with --si3d: [CRS,]XMIN,YMIN,CELL, the grid's south-west corner and cell "
                    "size (e.g. EPSG:32610,745750,4314940,100); without it local metres, no CRS");
    cmd->add_option("--margin", si3d->margin,
                    "with --si3d: land cells added on every side, so that a shoreline file "
                    "reaching a little past the Si3D grid still fits")
        ->capture_default_str();
    cmd->callback([opts, refine, si3d] {
        if (!si3d->si3dPath.empty()) {
            si3d->outDir = opts->outDir.empty() ? "." : opts->outDir;
            const Si3dLakeReport r = writeSi3dLake(*si3d);
            std::printf("wrote     %s\n", r.datasetPath.c_str());
            std::printf(
                "grid      %d x %d cells of %.1f m, %d z-levels, %d steps, CRS %s\n", r.nx, r.ny,
                r.cell, r.nk, si3d->nt,
                r.crsName.empty() ? "none (local metres; give --georef)" : r.crsName.c_str());
            std::printf("water     %zu columns, depth up to %.2f m\n", r.waterColumns, r.maxDepth);
            std::printf("temp      %.3f .. %.3f degC (synthetic)\n", r.minValue, r.maxValue);
            return;
        }
        if (!si3d->georef.empty()) throw Error("synth: --georef is for --si3d FILE");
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
