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
#include "src/pipeline.h"
#include "src/scene_cli.h"

namespace lakecast {
namespace {

struct ShellArgs {
    DataArgument dataArg;
    std::string data;
    std::string output;
    std::string depthVariable;
    double assumeDepth = 0.0;
    LakeShellOptions shell;
    bool json = false;
    std::string bathymetrySign = "auto", landValue, georef;
    double datumOffset = 0.0;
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
                    "the shoreline the dataset names (its lakecast_shoreline attribute; the "
                    "demo's GeoJSON), else the outline of the grid's water columns");
    cmd->add_option("--feature", a->shell.feature,
                    "pick the shoreline feature by attribute, KEY=VALUE (e.g. name=\"Chao Hu\"); "
                    "default: the polygon feature overlapping the grid most (ties: the largest)");
    cmd->add_option("--bathymetry", a->shell.bathymetryPath,
                    "depth raster (GeoTIFF, ESRI ASCII grid, any GDAL raster in any CRS -- "
                    "reprojected to the grid's --, or a Si3D bathymetry file). Default: the "
                    "dataset's depth variable");
    cmd->add_option("--bathymetry-sign", a->bathymetrySign,
                    "raster values: depth (positive down), elevation (negative below the "
                    "datum) or auto (the sign of most values inside the lake)")
        ->capture_default_str();
    cmd->add_option("--land-value", a->landValue,
                    "raster value that marks land besides nodata (e.g. 0)");
    cmd->add_option("--datum-offset", a->datumOffset,
                    "height of the water surface above the raster's datum, m (added to depths)");
    cmd->add_option("--georef", a->georef,
                    "georeference for a raster without one: [CRS,]XMIN,YMIN,CELL (south-west "
                    "corner and cell size; CRS default: the grid's)");
    cmd->add_option("--depth", a->depthVariable, "bathymetry variable of DATA (default: auto)");
    cmd->add_option("--assume-depth", a->assumeDepth,
                    "for a file without bathymetry: draw every water column this many metres "
                    "deep (a flat bed; sigma layers are refused without a depth)")
        ->check(CLI::PositiveNumber);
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
        opt.conventions =
            makeBathymetryConventions(a->bathymetrySign, a->landValue, a->datumOffset, a->georef);
        if (demo && opt.shorelinePath.empty()) opt.shorelinePath = demoShorelinePath();
        std::string ext = a->output.size() >= 4 ? a->output.substr(a->output.size() - 4) : "";
        for (auto &c : ext) c = char(std::tolower((unsigned char)c));
        if (ext != ".ply" && ext != ".obj")
            throw Error("-o " + a->output + ": expected a .ply or .obj file name");
        checkOutputPath(a->output);  // before the work, not after
        const Dataset ds =
            Dataset::open(path, DatasetOptions{{}, {}, a->depthVariable, a->assumeDepth});
        if (opt.bathymetryPath.empty())
            requireWaterDepth(ds, "--depth VAR", "--assume-depth METRES");
        printDatasetWarnings(ds, std::cerr);
        opt.meshShoreline = ds.meshShoreline();
        // The shoreline the file names, as render takes it: the same shell however the
        // data is given
        if (opt.shorelinePath.empty()) opt.shorelinePath = datasetShoreline(ds, path);
        const LakeShell shell = buildLakeShellForGrid(ds.grid(), opt);
        writeShellMesh(a->output, shell.mesh);
        for (const auto &note : shell.bathymetryNotes)
            std::cerr << "lakecast: bathymetry " << shell.bathymetrySource << ": " << note << "\n";
        if (a->json) {
            std::string notes = "[";
            for (const auto &note : shell.bathymetryNotes)
                notes += (notes.size() > 1 ? ", " : "") + jsonString(note);
            notes += "]";
            std::string j = toJson(shell.report);
            j.pop_back();
            std::cout << j << ", \"output\": " << jsonString(a->output)
                      << ", \"data\": " << jsonString(path)
                      << ", \"shoreline\": " << jsonString(shell.shorelineSource)
                      << ", \"bathymetry\": " << jsonString(shell.bathymetrySource)
                      << ", \"bathymetry_conventions\": " << notes
                      << ", \"polygons\": " << shell.shoreline.polygons.size()
                      << ", \"rings\": " << shell.shoreline.ringCount() << "}\n";
        } else {
            std::cout << "data:        " << path << "\n"
                      << "shoreline:   " << shell.shorelineSource << " ("
                      << shell.shoreline.polygons.size() << " polygons, "
                      << shell.shoreline.ringCount() - shell.shoreline.polygons.size()
                      << " islands, " << shell.shoreline.vertexCount() << " vertices)\n"
                      << "bathymetry:  " << shell.bathymetrySource << "\n";
            for (const auto &note : shell.bathymetryNotes) std::cout << "  " << note << "\n";
            std::cout << shell.report << "wrote " << a->output << "\n";
        }
        std::cout.flush();
    });
}

}  // namespace lakecast
