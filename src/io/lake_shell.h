// lake_shell.h -- app glue: the certified lake shell for a dataset's grid.
#pragma once

#include <string>
#include <vector>

#include "geometry/bathymetry.h"
#include "geometry/shell_builder.h"
#include "geometry/shell_mesh.h"
#include "geometry/shoreline.h"
#include "render/volume_grid.h"
#include "src/io/gis.h"

namespace lakecast {

struct LakeShellOptions {
    std::string shorelinePath;          // empty: outline of the grid's water mask
    std::string feature;                // "key=value" attribute filter for the shoreline file
    std::string bathymetryPath;         // empty: the grid's depth (GridGeometry::depth)
    BathymetryConventions conventions;  // how the raster's values are read (sign, land, datum)
    float exaggeration = 0.f;           // 0 = automaticExaggeration(grid)
    double maxEdge = 0.0;               // metres; 0 = one cell's size, sqrt(dx * dy)
    int smoothing = 3;                  // Chaikin rounds for the water-mask outline
    float minDepth = 0.f;  // metres: every bed vertex at least this deep; 0 = the builder's own
    /// An unstructured mesh's boundary (Dataset::meshShoreline()): without a shoreline file
    /// it is the shoreline, exactly (no smoothing). nullptr for structured grids.
    const Shoreline *meshShoreline = nullptr;
};

struct LakeShell {
    Shoreline shoreline;    // lake-local metres
    Bathymetry bathymetry;  // what the bed was sampled from
    ShellMesh mesh;         // render space (z scaled by report.exaggeration)
    ShellReport report;
    std::string shorelineSource;  // the file, or "water mask of the grid"
    std::string bathymetrySource;
    /// What was applied to the raster (format, georeference, land value, reprojection,
    /// sign, datum offset) and where the shoreline came from, for the report.
    std::vector<std::string> bathymetryNotes;
    /// The shell cache's answer: "hit", "stored", "off", ... (geometry/shell_cache.h).
    std::string cache;
};

/// The grid's depth as a Bathymetry raster (same cell centres, NaN on land).
Bathymetry bathymetryFromGrid(const GridGeometry &grid);
/// The outline of the grid's water columns (finite depth), smoothed; islands as holes.
Shoreline shorelineFromGrid(const GridGeometry &grid, int smoothing = 3);

/// The outline of a raster's valid (finite) samples, smoothed; islands as holes.
Shoreline shorelineFromBathymetry(const Bathymetry &b, int smoothing = 3);

/// Reads / derives the shoreline and bathymetry (without a shoreline file, a grid whose
/// every column is water takes the outline of the raster's valid cells), applies the
/// raster's conventions (auto sign judged inside the shoreline), builds and certifies the shell
/// with the edge length tied to the grid spacing. Throws lakecast::Error for bad input (a shoreline
/// outside the grid, a CRS that cannot be transformed, ...).
LakeShell buildLakeShellForGrid(const GridGeometry &grid, const LakeShellOptions &options);

/// One lakebed: the grid with its column depths taken from the shell's raster, so the
/// volume (sigma depths, bed shading, contours, the box) and the shell share the bed. A
/// column whose centre lies inside the shoreline takes the raster's depth there (bilinear
/// over the valid samples) when it is positive; columns outside the shoreline become land
/// (NaN) when the grid had no land of its own (its mask then came from the raster), else
/// they keep the model's depth, as do columns where the raster has no valid sample.
/// `replaced` (may be null) receives how many columns took the raster's depth.
GridGeometry gridWithShellBed(const GridGeometry &grid, const LakeShell &shell,
                              std::size_t *replaced = nullptr);

}  // namespace lakecast
