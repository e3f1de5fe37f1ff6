// app_paths.h -- where lakecast finds its embedded data (demo lake, fonts, palettes).
#pragma once

#include <string>
#include <vector>

namespace lakecast {

/// The data folder (demo/, colormaps/), the first that exists of:
///  1. next to the executable: <dir of /proc/self/exe>/../share/lakecast (an installed
///     tree, wherever it was moved);
///  2. $LAKECAST_DATA;
///  3. the source tree's data/, only for an executable inside the build tree it was
///     built in (so an installed or copied binary never reads the checkout).
/// Throws lakecast::Error naming the places looked in when none exists.
std::string dataDir();
/// The places dataDir() looks in, in order, with what each is ("next to the executable",
/// ...); an empty path where a place does not apply (e.g. $LAKECAST_DATA unset).
struct DataDirCandidate {
    std::string path;
    std::string what;
};
std::vector<DataDirCandidate> dataDirCandidates();
/// The embedded demo dataset: data/demo/chaohu_chla.nc.
std::string demoDatasetPath();
/// The embedded demo shoreline: data/demo/chaohu_shoreline.geojson.
std::string demoShorelinePath();
/// A TrueType font for overlays and charts (DejaVu Sans). Throws lakecast::Error if absent.
std::string fontPath();

}  // namespace lakecast
