// gis.h -- GDAL/OGR readers: shoreline polygons and bathymetry rasters into the lake frame.
#pragma once

#include <string>

#include "geometry/bathymetry.h"
#include "geometry/shoreline.h"

namespace lakecast {

/// Where read coordinates go: the grid's projected CRS and its lake-local origin.
struct LakeFrame {
    std::string crsWkt;  // WKT or "EPSG:n" (anything OGRSpatialReference::SetFromUserInput
                         // takes); empty = unknown: input must then carry no CRS or the
                         // same one is assumed
    double originX = 0.0, originY = 0.0;
};

/// Reads the shoreline from any OGR vector source (GeoJSON, shapefile, GeoPackage, ...).
/// `feature` is "" (the only polygon feature, else the largest by area) or "key=value"
/// (attribute filter, value compared case-insensitively, quotes optional: name="Chao Hu").
/// Polygons and multipolygons; exterior rings become outer rings, interior rings holes.
/// Reprojected with OGRCoordinateTransformation (OAMS_TRADITIONAL_GIS_ORDER: x = lon /
/// easting) to frame.crsWkt, then shifted by -origin in double. Validated
/// (validateShoreline). Throws lakecast::Error naming the file, feature, ring and vertex.
Shoreline readShoreline(const std::string &path, const std::string &feature,
                        const LakeFrame &frame);

/// Reads a depth raster (GeoTIFF, ESRI ASCII grid, anything GDAL reads), band 1, nodata
/// honoured (NaN). Positive down; a raster whose valid values are all <= 0 is taken as
/// elevation below the water surface and negated. North-up rasters only; its CRS must
/// match frame.crsWkt (if both are known). Cell centres are moved to the lake frame.
Bathymetry readBathymetry(const std::string &path, const LakeFrame &frame);

struct GridGeometry;

/// The fraction of the grid's water columns (finite depth > 0; every column when the grid
/// has no depth) whose centre falls on a valid (non-nodata) cell of the raster.
double rasterOverlapFraction(const Bathymetry &raster, const GridGeometry &grid);

/// A raster must cover at least this fraction of the water columns (else edge values
/// would be clamped across the lake and a wrong bed "certified").
constexpr double kMinRasterOverlap = 0.5;

/// Throws lakecast::Error naming the raster, both extents and the overlap found when
/// rasterOverlapFraction(raster, grid) < minFraction.
void checkRasterOverlap(const Bathymetry &raster, const GridGeometry &grid, const std::string &path,
                        double minFraction = kMinRasterOverlap);

}  // namespace lakecast
