// lake_shell.h -- app glue: the certified lake shell for a dataset's grid.
#pragma once

#include <string>

#include "geometry/bathymetry.h"
#include "geometry/shell_builder.h"
#include "geometry/shell_mesh.h"
#include "geometry/shoreline.h"
#include "render/volume_grid.h"

namespace lakecast {

struct LakeShellOptions {
    std::string shorelinePath;   // empty: outline of the grid's water mask
    std::string feature;         // "key=value" attribute filter for the shoreline file
    std::string bathymetryPath;  // empty: the grid's depth (GridGeometry::depth)
    float exaggeration = 0.f;    // 0 = automaticExaggeration(grid)
    double maxEdge = 0.0;        // metres; 0 = one cell's size, sqrt(dx * dy)
    int smoothing = 3;           // Chaikin rounds for the water-mask outline
};

struct LakeShell {
    Shoreline shoreline;    // lake-local metres
    Bathymetry bathymetry;  // what the bed was sampled from
    ShellMesh mesh;         // render space (z scaled by report.exaggeration)
    ShellReport report;
    std::string shorelineSource;  // the file, or "water mask of the grid"
    std::string bathymetrySource;
};

/// The grid's depth as a Bathymetry raster (same cell centres, NaN on land).
Bathymetry bathymetryFromGrid(const GridGeometry &grid);
/// The outline of the grid's water columns (finite depth), smoothed; islands as holes.
Shoreline shorelineFromGrid(const GridGeometry &grid, int smoothing = 3);

/// Reads / derives the shoreline and bathymetry, builds and certifies the shell with the
/// edge length tied to the grid spacing. Throws lakecast::Error for bad input (a shoreline
/// outside the grid, a CRS that cannot be transformed, ...).
LakeShell buildLakeShellForGrid(const GridGeometry &grid, const LakeShellOptions &options);

}  // namespace lakecast
