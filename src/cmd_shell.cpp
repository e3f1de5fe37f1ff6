// cmd_shell.cpp -- 'lakecast shell [DATA] -o shell.ply|shell.obj': the certified lake shell.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "geometry/atomic_file.h"
#include "geometry/error.h"
#include "render/transfer_function.h"
#include "src/app_paths.h"
#include "src/commands.h"
#include "src/io/dataset.h"
#include "src/io/lake_shell.h"
#include "src/scene_cli.h"

namespace lakecast {
namespace {

struct ShellArgs {
    DataArgument dataArg;
    std::string data;
    std::string output;
    std::string depthVariable;
    LakeShellOptions shell;
    bool json = false;
};

}  // namespace

void addShellCommand(CLI::App &app) {
    auto a = std::make_shared<ShellArgs>();
    auto *cmd = app.add_subcommand(
        "shell", "Build the certified lake shell (CGAL) and write it as PLY or OBJ");
    a->dataArg.addTo(*cmd, "NetCDF model output (default: the embedded demo dataset)");
    cmd->add_option("-o,--output", a->output, "output mesh: *.ply or *.obj")->required();
    cmd->add_option("--shoreline", a->shell.shorelinePath,
                    "shoreline polygons (GeoJSON, shapefile, GeoPackage; any CRS). Default: "
                    "the demo shoreline for the demo dataset, else the outline of the grid's "
                    "water columns");
    cmd->add_option("--feature", a->shell.feature,
                    "pick the shoreline feature by attribute, KEY=VALUE (e.g. name=\"Chao Hu\"); "
                    "default: the only / largest polygon");
    cmd->add_option("--bathymetry", a->shell.bathymetryPath,
                    "depth raster (GeoTIFF, ESRI ASCII grid; positive down, nodata honoured). "
                    "Default: the dataset's depth variable");
    cmd->add_option("--depth", a->depthVariable, "bathymetry variable of DATA (default: auto)");
    cmd->add_option("--exaggeration", a->shell.exaggeration,
                    "vertical exaggeration (0 = automatic: deepest point at 4 % of the extent)");
    cmd->add_option("--max-edge", a->shell.maxEdge,
                    "largest triangle edge in metres (default: one grid cell, sqrt(dx*dy))");
    cmd->add_flag("--json", a->json, "print the report as JSON");
    cmd->callback([a] {
        a->data = a->dataArg.path();
        const bool demo = a->data.empty();
        const std::string path = demo ? demoDatasetPath() : a->data;
        LakeShellOptions opt = a->shell;
        if (demo && opt.shorelinePath.empty()) opt.shorelinePath = demoShorelinePath();
        std::string ext = a->output.size() >= 4 ? a->output.substr(a->output.size() - 4) : "";
        for (auto &c : ext) c = char(std::tolower((unsigned char)c));
        if (ext != ".ply" && ext != ".obj")
            throw Error("-o " + a->output + ": expected a .ply or .obj file name");
        checkOutputPath(a->output);  // before the work, not after
        const Dataset ds = Dataset::open(path, DatasetOptions{{}, {}, a->depthVariable});
        printDatasetWarnings(ds, std::cerr);
        const LakeShell shell = buildLakeShellForGrid(ds.grid(), opt);
        writeShellMesh(a->output, shell.mesh);
        if (a->json) {
            std::string j = toJson(shell.report);
            j.pop_back();
            std::cout << j << ", \"output\": " << jsonString(a->output)
                      << ", \"data\": " << jsonString(path)
                      << ", \"shoreline\": " << jsonString(shell.shorelineSource)
                      << ", \"bathymetry\": " << jsonString(shell.bathymetrySource)
                      << ", \"polygons\": " << shell.shoreline.polygons.size()
                      << ", \"rings\": " << shell.shoreline.ringCount() << "}\n";
        } else {
            std::cout << "data:        " << path << "\n"
                      << "shoreline:   " << shell.shorelineSource << " ("
                      << shell.shoreline.polygons.size() << " polygons, "
                      << shell.shoreline.ringCount() - shell.shoreline.polygons.size()
                      << " islands, " << shell.shoreline.vertexCount() << " vertices)\n"
                      << "bathymetry:  " << shell.bathymetrySource << "\n"
                      << shell.report << "wrote " << a->output << "\n";
        }
        std::cout.flush();
    });
}

}  // namespace lakecast
