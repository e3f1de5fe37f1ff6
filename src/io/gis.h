// gis.h -- GDAL/OGR readers: shoreline polygons and bathymetry rasters into the lake frame.
#pragma once

#include <string>
#include <vector>

#include "geometry/bathymetry.h"
#include "geometry/shoreline.h"

namespace lakecast {

/// Where read coordinates go: the grid's projected CRS and its lake-local origin.
struct LakeFrame {
    std::string crsWkt;  // WKT or "EPSG:n" (anything OGRSpatialReference::SetFromUserInput
                         // takes); empty = unknown: input must then carry no CRS or the
                         // same one is assumed
    double originX = 0.0, originY = 0.0;
    /// The grid box (lake-local metres, cell edges), when known: without --feature, the
    /// polygon feature that overlaps it most is the shoreline (ties: the largest).
    bool hasBox = false;
    double boxX0 = 0.0, boxY0 = 0.0, boxX1 = 0.0, boxY1 = 0.0;
};

/// Reads the shoreline from any OGR vector source (GeoJSON, shapefile, GeoPackage, ...).
/// `feature` is "" (the only polygon feature, else the one overlapping frame's grid box most,
/// else the largest by area) or "key=value"
/// (attribute filter, value compared case-insensitively, quotes optional: name="Chao Hu").
/// Polygons and multipolygons; exterior rings become outer rings, interior rings holes.
/// Reprojected with OGRCoordinateTransformation (OAMS_TRADITIONAL_GIS_ORDER: x = lon /
/// easting) to frame.crsWkt, then shifted by -origin in double. Validated
/// (validateShoreline). Throws lakecast::Error naming the file, feature, ring and vertex.
Shoreline readShoreline(const std::string &path, const std::string &feature,
                        const LakeFrame &frame);

/// readShoreline through the cache beside the shell cache (geometry/shell_cache.h, off with
/// LAKECAST_NO_CACHE): the rings are kept as read, reprojected and validated, keyed by the
/// source file's bytes (a shapefile's with its sidecar files), the feature filter, the frame
/// (CRS, origin, grid box) and the versions of the reader, GDAL and PROJ. A hit loads no
/// GDAL; an entry that does not verify is reported once, read anew and replaced. Errors
/// are readShoreline's (a failed read is never stored).
Shoreline readShorelineCached(const std::string &path, const std::string &feature,
                              const LakeFrame &frame);

/// The shoreline intersected with the box [x0, x1] x [y0, y1] (lake-local metres; GEOS
/// through OGR). Throws lakecast::Error (naming `what`) when nothing is left or OGR fails.
Shoreline clipShorelineToBox(const Shoreline &s, double x0, double y0, double x1, double y1,
                             const std::string &what);

/// How the values of a bathymetry raster are to be read (products differ).
enum class BathymetrySign {
    Auto,       // from the sign of the majority of valid values inside the lake
    Depth,      // positive down (depth below the datum)
    Elevation,  // positive up (negative below the datum): negated
};

struct BathymetryConventions {
    BathymetrySign sign = BathymetrySign::Auto;
    bool hasLandValue = false;  // landValue marks land (e.g. 0) besides any nodata tag
    double landValue = 0.0;
    /// Height of the water surface above the raster's vertical datum, metres: added to the
    /// depth below the datum (e.g. 1897 for a lake surface 1897 m above sea level and a
    /// raster of elevations above sea level).
    double datumOffset = 0.0;
    /// Georeference for a raster that has none (or overrides the one it has):
    /// "[CRS,]XMIN,YMIN,CELL" -- the south-west corner of the raster's extent and the
    /// (square) cell size in CRS units; without CRS the grid's CRS is assumed.
    std::string georef;
};

/// Parses --bathymetry-sign: "auto", "depth" or "elevation"; throws lakecast::Error.
BathymetrySign parseBathymetrySign(const std::string &text);
const char *bathymetrySignName(BathymetrySign sign);
/// Conventions from the option texts (--bathymetry-sign, --land-value "" = none,
/// --datum-offset, --georef); throws lakecast::Error naming the option.
BathymetryConventions makeBathymetryConventions(const std::string &sign,
                                                const std::string &landValue, double datumOffset,
                                                const std::string &georef);

/// A raster read into the lake frame, its values as stored (no sign or datum applied).
struct BathymetryRaster {
    Bathymetry values;               // land / nodata = NaN
    std::vector<std::string> notes;  // what was done: format, units, land value, reprojection
};

/// Reads band 1 of a depth raster (GeoTIFF, ESRI ASCII grid, anything GDAL reads, or a Si3D
/// ASCII bathymetry file, decimetres with -99 = land), nodata and conventions.landValue
/// honoured (NaN), and moves it to the lake frame: a raster in another CRS than the grid's
/// is reprojected in-process (GDAL warper, bilinear, about the source's resolution); a
/// raster without CRS is taken to be in the grid's. Rotated rasters are warped north-up.
BathymetryRaster readBathymetryRaster(const std::string &path, const LakeFrame &frame,
                                      const BathymetryConventions &conventions = {});

/// Turns stored values into depths below the water surface, positive down: sign (auto:
/// majority of the finite values inside `lake`, or of all values when lake is null), then
/// + datumOffset. Appends what was applied to notes.
void applyBathymetryConventions(Bathymetry &b, const BathymetryConventions &conventions,
                                const Shoreline *lake, std::vector<std::string> &notes,
                                const std::string &path);

/// readBathymetryRaster + applyBathymetryConventions over the whole raster.
Bathymetry readBathymetry(const std::string &path, const LakeFrame &frame,
                          const BathymetryConventions &conventions = {},
                          std::vector<std::string> *notes = nullptr);

/// A Si3D ASCII bathymetry file (title line with imx/jmx and "dx= 100m", an HV line,
/// column indices, then rows north first: decimetres, -99 = land).
struct Si3dGrid {
    int nx = 0, ny = 0;
    double cell = 0.0;         // metres, from the title's "dx="; 0 = not stated
    std::vector<float> depth;  // metres positive down, row 0 = north, NaN = land
};

/// --georef "[CRS,]XMIN,YMIN,CELL" parsed (crs "" = none given); throws lakecast::Error.
struct GeorefSpec {
    std::string crs;
    double xmin = 0.0, ymin = 0.0, cell = 0.0;
};
GeorefSpec parseGeorefSpec(const std::string &text);

/// True if the file starts like a Si3D bathymetry.
bool isSi3dBathymetry(const std::string &path);
/// Reads it; throws lakecast::Error naming the file and the line that does not fit.
Si3dGrid readSi3dGrid(const std::string &path);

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
