// geotiff_out.h -- an orthographic top view of the grid written as a GeoTIFF: the grid's
// CRS and a geotransform, so the image lies on a basemap in a GIS (GDAL in geotiff_out.cpp).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "render/bounds.h"
#include "render/camera.h"
#include "render/framebuffer.h"
#include "render/image_io.h"
#include "render/volume_grid.h"

namespace lakecast {

/// The camera and georeferencing of a map of the grid: north up, square pixels, the grid
/// box's west and east edges on the image's left and right edges, its north-south extent
/// rounded to whole pixels about its centre.
struct GeoMapFrame {
    Camera camera;  // orthographic, looking down, up = north (render space)
    int width = 0, height = 0;
    /// GDAL's affine geotransform in the grid's CRS: x = gt[0] + col * gt[1] + row * gt[2],
    /// y = gt[3] + col * gt[4] + row * gt[5] (col, row at pixel corners; gt[5] < 0).
    std::array<double, 6> geoTransform{};
    std::string crsWkt;  // the grid's CRS (WKT or "EPSG:n"); "" = unknown
};

/// The map frame of a grid whose render box is `renderBox` (Volume::renderBounds()) for an
/// image `width` pixels wide (the height follows from the grid's aspect). Throws
/// lakecast::Error for a width < 1 or a degenerate box.
GeoMapFrame geoMapFrame(const GridGeometry &grid, const Bounds3 &renderBox, int width);

/// True for a path ending in .tif / .tiff (any case).
bool isTiffPath(const std::string &path);

/// The GeoTIFF bytes of `fb` (16-bit sRGB RGBA as writeImage's TIFF, its metadata in
/// ImageDescription) with the frame's geotransform and CRS. Throws lakecast::Error.
std::vector<unsigned char> encodeGeoTiff(const Framebuffer &fb, const GeoMapFrame &frame,
                                         const ImageMetadata &metadata);

/// encodeGeoTiff written to `path` atomically (writeFileAtomically). Throws lakecast::Error
/// for a path that is not .tif / .tiff or a failed write.
void writeGeoTiff(const std::string &path, const Framebuffer &fb, const GeoMapFrame &frame,
                  const ImageMetadata &metadata);

}  // namespace lakecast
