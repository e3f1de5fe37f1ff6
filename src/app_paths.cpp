#include "src/app_paths.h"

#include <cstdlib>
#include <filesystem>

#include "geometry/error.h"

namespace lakecast {

std::string dataDir() {
    if (const char *env = std::getenv("LAKECAST_DATA"); env && *env) return env;
    return LAKECAST_DATA_DIR;
}

std::string demoDatasetPath() { return dataDir() + "/demo/chaohu_chla.nc"; }
std::string demoShorelinePath() { return dataDir() + "/demo/chaohu_shoreline.geojson"; }

std::string fontPath() {
    const char *candidates[] = {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
                                "/usr/share/fonts/dejavu/DejaVuSans.ttf"};
    if (const char *env = std::getenv("LAKECAST_FONT"); env && *env) return env;
    for (const char *c : candidates)
        if (std::filesystem::exists(c)) return c;
    throw Error("font DejaVuSans.ttf not found (install fonts-dejavu-core or set LAKECAST_FONT)");
}

}  // namespace lakecast
