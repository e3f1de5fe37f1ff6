// horizontal_grid.h -- the field's columns in lake-local metres: projected x/y, regular
// lon/lat or curvilinear 2D lon/lat (approximated by a regular grid), and the CRS.
#pragma once

#include <string>
#include <vector>

#include "src/io/netcdf_file.h"

namespace lakecast {

/// What horizontalGrid() found; GridGeometry's horizontal part plus how it was read.
struct HorizontalGrid {
    int nx = 0, ny = 0;
    float dx = 1.f, dy = 1.f, x0 = 0.f, y0 = 0.f;
    double originX = 0.0, originY = 0.0;
    std::string crsWkt;       // WKT (or "EPSG:n"); "" = unknown
    std::string crsName;      // short name for `info`
    std::string fileCrsName;  // the CRS the file's coordinates are in ("" = unknown)
    std::string crsSource;    // where fileCrsName came from
    std::string description;  // e.g. "projected x/y ('x', 'y', m)"
    bool curvilinear = false, geographic = false;
    bool flipX = false, flipY = false;  // file rows/columns run west / south-to-north reversed
    /// Curvilinear grids: the grid's x axis is this many degrees counter-clockwise from east,
    /// and the lake-local frame (crsWkt) is rotated with it (0 = north-up frame).
    double rotationDeg = 0.0;
    double fitError = 0.0;  // curvilinear: worst distance (m) of a cell centre from its lon/lat
    std::vector<std::string> notes;  // approximations, for the user
};

/// Mesh types lakecast does not read, named from their own conventions (MPAS Voronoi cells,
/// ICON triangles): e.g. "an MPAS unstructured Voronoi (hexagonal) mesh: 'nCells' = 12
/// cells"; "" for anything else.
std::string namedUnsupportedMesh(const NcFile &file);

/// The horizontal grid of a field whose (y, x) dimensions are yDim, xDim (sizes ny, nx).
/// Throws lakecast::Error for coordinates that are not finite or not strictly monotonic.
HorizontalGrid horizontalGrid(const NcFile &file, const NcVar &field, const std::string &yDim,
                              const std::string &xDim, int ny, int nx);

/// The WKT of a local equirectangular (plate carrée) frame in metres about (lon0, lat0),
/// true scale at lat0 (the PROJ string itself if OSR cannot convert it).
std::string localEquirectangularWkt(double lon0, double lat0);

}  // namespace lakecast
