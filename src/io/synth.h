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

/// `lakecast synth --si3d FILE`: a Si3D bathymetry grid (no model output) as a lake.
struct Si3dLakeOptions {
    std::string si3dPath;  // the Si3D ASCII bathymetry (dm, -99 = land)
    std::string outDir;    // where si3d_lake.nc goes (created if missing)
    /// "[CRS,]XMIN,YMIN,CELL" (south-west corner, cell size): the grid's georeference;
    /// "" = local metres from the south-west corner, no CRS (no shoreline file can be paired).
    std::string georef;
    int margin = 10;  // land cells added on every side (outlines that reach past the grid)
    int nt = 4;       // daily steps of the synthetic upwelling event
    double stepHours = 24.0;
};

struct Si3dLakeReport {
    std::string datasetPath, crsName;  // crsName "" = no CRS
    int nx = 0, ny = 0, nk = 0;
    double cell = 0, maxDepth = 0, minValue = 0, maxValue = 0;
    std::size_t waterColumns = 0;
};

/// Writes OUT/si3d_lake.nc: the Si3D grid's cells as columns (land = -99 masked), its depth
/// as the bathymetry `h`, z-levels to the deepest cell and a synthetic temperature series
/// (a summer thermocline tilted by a west-shore upwelling; docs/method.md §6). Throws
/// lakecast::Error on bad input.
Si3dLakeReport writeSi3dLake(const Si3dLakeOptions &options);

}  // namespace lakecast
