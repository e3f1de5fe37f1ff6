// app_paths.h -- where lakecast finds its embedded data (demo lake, fonts, palettes).
#pragma once

#include <string>

namespace lakecast {

/// The data/ folder: $LAKECAST_DATA if set, else the source tree's data/ (compiled in).
std::string dataDir();
/// The embedded demo dataset: data/demo/chaohu_chla.nc.
std::string demoDatasetPath();
/// The embedded demo shoreline: data/demo/chaohu_shoreline.geojson.
std::string demoShorelinePath();
/// A TrueType font for overlays and charts (DejaVu Sans). Throws lakecast::Error if absent.
std::string fontPath();

}  // namespace lakecast
