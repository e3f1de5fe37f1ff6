// synth.h -- the demo-lake generator behind `lakecast synth` (docs/method.md §6).
#pragma once

#include <cstdint>
#include <string>

namespace lakecast {

struct SynthOptions {
    std::string outDir;         // where the two files go (created if missing)
    std::uint64_t seed = 1;     // same seed => identical values
    std::string outlineSource;  // GeoJSON/shapefile holding feature "Chao Hu"; empty = default
    std::string featureName = "Chao Hu";
    int nx = 330, ny = 66, nk = 5, nt = 8;
    double stepHours = 24.0;
};

struct SynthReport {
    std::string datasetPath, shorelinePath, outlineSource;
    double dx = 0, dy = 0;            // metres
    double originX = 0, originY = 0;  // UTM 50N coordinates of the first cell centre
    std::size_t waterColumns = 0;
    double maxDepth = 0, minValue = 0, maxValue = 0;
};

/// The default outline source: ../shared/realdata/natural-earth-lakes/ne_10m_lakes.json if
/// present, else the shoreline already in data/demo (so a clone can regenerate the grid).
std::string defaultOutlineSource();

/// Writes chaohu_shoreline.geojson and chaohu_chla.nc into options.outDir (each to a
/// temporary name first, then renamed). Throws lakecast::Error on bad input.
SynthReport writeDemoData(const SynthOptions &options);

}  // namespace lakecast
