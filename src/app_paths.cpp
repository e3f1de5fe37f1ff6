#include "src/app_paths.h"

#include <cstdlib>
#include <filesystem>

#include "geometry/error.h"

namespace lakecast {

namespace fs = std::filesystem;

namespace {

fs::path executablePath() {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return ec ? fs::path() : exe;
}

/// True if `p` lies inside folder `dir` (both made canonical as far as they exist).
bool isInside(const fs::path &p, const fs::path &dir) {
    std::error_code ec;
    const fs::path a = fs::weakly_canonical(p, ec);
    if (ec) return false;
    const fs::path b = fs::weakly_canonical(dir, ec);
    if (ec || b.empty()) return false;
    const fs::path rel = a.lexically_relative(b);
    return !rel.empty() && *rel.begin() != "..";
}

}  // namespace

std::vector<DataDirCandidate> dataDirCandidates() {
    std::vector<DataDirCandidate> c;
    const fs::path exe = executablePath();
    c.push_back({exe.empty()
                     ? std::string()
                     : (exe.parent_path() / LAKECAST_DATA_FROM_BIN).lexically_normal().string(),
                 "next to the executable"});
    const char *env = std::getenv("LAKECAST_DATA");
    c.push_back({env && *env ? env : "", "$LAKECAST_DATA"});
    c.push_back(
        {!exe.empty() && isInside(exe, LAKECAST_BUILD_TREE) ? LAKECAST_BUILD_TREE_DATA_DIR : "",
         "the source tree (build-tree executables only)"});
    return c;
}

std::string dataDir() {
    const std::vector<DataDirCandidate> candidates = dataDirCandidates();
    std::string looked;
    for (const DataDirCandidate &c : candidates) {
        std::error_code ec;
        if (!c.path.empty() && fs::is_directory(c.path, ec)) return c.path;
        looked += (looked.empty() ? "" : "; ") + c.what + ": " +
                  (c.path.empty() ? std::string("(unset / not applicable)") : c.path + " (absent)");
    }
    throw Error("lakecast's data folder (demo lake) not found; looked in " + looked +
                ". Reinstall lakecast or set LAKECAST_DATA to the folder that holds demo/");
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
