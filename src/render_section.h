// render_section.h -- `lakecast render --transect ... | --slice-depth D | --slice-layer K`:
// 2-D section and slice plots instead of the 3-D image (docs/method.md §8).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "src/scene.h"

namespace CLI {
class App;
}

namespace lakecast {

/// The section / slice options of `lakecast render` (not scene keys).
struct SectionRequest {
    std::string transect;              // "x0,y0;x1,y1[;...]" or a LineString file
    std::string transectCrs = "auto";  // auto | grid | lonlat
    std::optional<double> sliceDepth;  // metres
    std::optional<int> sliceLayer;     // layer index, 0 = surface
    bool layerCells = false;           // one value per layer instead of interpolated
    bool noInterfaces = false;
    bool map2d = false;  // the field is 2-D (time?, y, x): sliceLayer 0 is the map itself
    bool active() const { return !transect.empty() || sliceDepth || sliceLayer; }
};

/// Registers --transect, --transect-crs, --slice-depth, --slice-layer, --layer-cells and
/// --no-interfaces on the render command.
void addSectionOptions(CLI::App &cmd, SectionRequest &request);

/// Renders the requested plot of `scene` (its data, TF, size and output file) and writes
/// it. Throws lakecast::Error (exit 2, nothing written) for bad options, a transect that
/// misses the water, a slice without water.
void runSectionRequest(const SceneConfig &scene, const SectionRequest &request, bool quiet);

}  // namespace lakecast
