// crs.h -- the coordinate reference system a file's horizontal coordinates are in: from
// crs_wkt / spatial_ref, proj4 strings, epsg_code or CF grid-mapping parameters (GDAL/OSR
// in crs.cpp), or geographic for lon/lat grids.
#pragma once

#include <string>
#include <vector>

#include "src/io/netcdf_file.h"

namespace lakecast {

struct FileCrs {
    std::string wkt;     // "" = unknown
    std::string name;    // e.g. "WGS 84 / UTM zone 50N (EPSG:32650)"
    std::string source;  // e.g. "grid_mapping 'crs': crs_wkt"
    bool geographic = false;
    std::vector<std::string> notes;  // attributes that could not be used, defaults assumed
};

/// The CRS of the field's coordinates: its grid_mapping variable (crs_wkt, spatial_ref,
/// proj4 / proj4_string / proj4text, epsg_code, then the CF grid_mapping_name parameters),
/// else the same attributes as global attributes, else EPSG:4326 when lonLat (the grid's
/// coordinates are longitude/latitude degrees).
FileCrs fileCrs(const NcFile &file, const NcVar &field, bool lonLat);

/// The PROJ string for CF grid-mapping parameters (grid_mapping_name plus its
/// attributes, as numbers); "" with why set when the mapping is not supported.
std::string projFromCfGridMapping(const std::string &gridMappingName,
                                  const std::vector<std::pair<std::string, double>> &params,
                                  std::string &why);

}  // namespace lakecast
