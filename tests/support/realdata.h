// realdata.h -- tests that read real files from others (the realdata folder): present, or
// reported as *skipped* by ctest rather than passing silently.
#pragma once

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace lakecast::test {

/// The marker ctest's SKIP_REGULAR_EXPRESSION looks for (tests/CMakeLists.txt registers the
/// [realdata] tests separately with it).
inline constexpr const char *kSkipMarker = "lakecast-test-skipped:";

/// `relative` inside the realdata folder: $LAKECAST_REALDATA_DIR, else /work/shared/realdata.
inline std::string realDataPath(const std::string &relative) {
    const char *env = std::getenv("LAKECAST_REALDATA_DIR");
    const std::string root = env && *env ? env : "/work/shared/realdata";
    return root + "/" + relative;
}

/// True if `path` exists. If not: with LAKECAST_REALDATA set (data required) the test
/// fails; otherwise it prints the skip marker (ctest then reports the test as skipped) and
/// returns false, and the caller returns.
inline bool haveRealData(const std::string &path) {
    if (std::filesystem::exists(path)) return true;
    if (std::getenv("LAKECAST_REALDATA"))
        FAIL("LAKECAST_REALDATA is set but " << path << " is absent");
    WARN(kSkipMarker << " " << path << " not present");
    return false;
}

}  // namespace lakecast::test
