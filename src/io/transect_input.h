// transect_input.h -- a transect given on the command line ("x0,y0;x1,y1[;...]") or as a
// GeoJSON (any OGR vector) LineString file, moved into the lake-local frame
// (docs/method.md §8). GDAL/OGR stay inside transect_input.cpp.
#pragma once

#include <glm/vec2.hpp>
#include <string>
#include <vector>

#include "render/volume_grid.h"

namespace lakecast {

/// How the vertices of a typed transect are read.
enum class TransectCrs {
    Auto,    // the rule of docs/method.md §8 (see resolveTransect)
    Grid,    // coordinates of the grid's CRS (its x/y as the file stores them)
    LonLat,  // longitude, latitude in degrees (EPSG:4326), projected to the grid's CRS
};
/// "auto" | "grid" | "lonlat"; throws lakecast::Error naming --transect-crs.
TransectCrs parseTransectCrs(const std::string &text);

struct Transect {
    std::vector<glm::dvec2> given;  // the vertices as given (file: in the file's CRS)
    std::vector<glm::dvec2> local;  // lake-local metres
    std::string how;                // how they were read, for the log and the metadata
};

/// Parses "x0,y0;x1,y1[;...]" (numbers; spaces allowed). Throws lakecast::Error naming
/// --transect with what was expected and found: fewer than 2 vertices, a vertex that is not
/// two finite numbers, two consecutive equal vertices.
std::vector<glm::dvec2> parseTransectText(const std::string &text);

/// True when `spec` names a LineString file rather than a vertex list: it holds no ';' and
/// names an existing file or ends in .geojson, .json, .gpkg, .shp or .kml.
bool isTransectFile(const std::string &spec);

/// The transect in lake-local metres. `spec` is a vertex list or the path of a vector file
/// holding a LineString (the first LineString feature; a MultiLineString of one part is
/// accepted); a file is reprojected from its own CRS (GeoJSON: WGS 84 lon/lat) to the
/// grid's. For a vertex list, with mode Auto:
///  - a geographic grid (lon/lat coordinates, including curvilinear ones): lon/lat;
///  - a grid with a projected CRS: lon/lat when every vertex is a valid lon/lat
///    (|x| <= 180, |y| <= 90) and none falls inside the grid's extent in its CRS;
///    otherwise the grid's CRS coordinates;
///  - a grid without a CRS: the grid's coordinates.
/// `geographicGrid` says whether the grid's coordinates are lon/lat (Dataset layout).
/// Throws lakecast::Error for a bad spec, lon/lat on a grid without a CRS, or a file
/// without a usable LineString.
Transect resolveTransect(const std::string &spec, const GridGeometry &grid, bool geographicGrid,
                         TransectCrs mode = TransectCrs::Auto);

/// The lon/lat box of the grid's water columns ("lon 117.3 .. 117.9, lat 31.4 .. 31.7"), for
/// messages; "" when the grid has no CRS or the box cannot be transformed.
std::string waterLonLatExtent(const GridGeometry &grid);

}  // namespace lakecast
