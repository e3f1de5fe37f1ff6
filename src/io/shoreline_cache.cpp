// shoreline_cache.cpp -- readShorelineCached: the shoreline rings, read and reprojected into
// the grid's CRS once, kept beside the shell cache ("rings-KEY.bin"), so that a repeated
// render neither loads GDAL (~100 libraries, ~0.1 s CPU) nor reads the file with OGR.
#include <gdal_version.h>
#if __has_include(<proj.h>)
#include <proj.h>  // its version macros only: PROJ's transformations may change with it
#endif

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <system_error>
#include <vector>

#include "geometry/sha256.h"
#include "geometry/shell_cache.h"
#include "src/io/gis.h"
#include "src/io/shoreline_reader_source.h"
#include "src/version.h"

namespace lakecast {
namespace {

namespace fs = std::filesystem;

/// The files the shoreline is read from: the file, and for a shapefile every file beside it
/// named after it (lake.shp: lake.dbf, lake.shx, lake.prj, lake.cpg, ...). Empty when the
/// path is not a regular file (a folder, a GDAL /vsi path): such a source is not cached.
std::vector<fs::path> sourceFiles(const std::string &path) {
    std::error_code ec;
    const fs::path p(path);
    if (!fs::is_regular_file(p, ec)) return {};
    std::vector<fs::path> files{p};
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    if (ext != ".shp") return files;
    const std::string stem = p.stem().string() + ".";
    const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
    for (const auto &e : fs::directory_iterator(dir, ec)) {
        const std::string name = e.path().filename().string();
        if (name.compare(0, stem.size(), stem) == 0 && e.path().filename() != p.filename() &&
            e.is_regular_file(ec))
            files.push_back(e.path());
    }
    std::sort(files.begin() + 1, files.end());
    return files;
}

template <typename T>
void put(Sha256 &h, const T &v) {
    h.update(&v, sizeof v);
}

void putText(Sha256 &h, const std::string &s) {
    put(h, std::uint64_t(s.size()));
    h.update(s.data(), s.size());
}

std::string projVersion() {
#ifdef PROJ_VERSION_MAJOR
    return std::to_string(PROJ_VERSION_MAJOR) + "." + std::to_string(PROJ_VERSION_MINOR) + "." +
           std::to_string(PROJ_VERSION_PATCH);
#else
    return "(unknown)";
#endif
}

/// Everything readShoreline's result depends on: the reader's code and libraries, the
/// source files' bytes, the feature filter and the frame. "" = not cacheable.
std::string shorelineCacheKey(const std::string &path, const std::string &feature,
                              const LakeFrame &frame) {
    const std::vector<fs::path> files = sourceFiles(path);
    if (files.empty()) return "";
    Sha256 h;
    putText(h, "lakecast shoreline rings v1");
    putText(h, std::string(kVersion) +
                   " reader " LAKECAST_SHORELINE_READER_SOURCE_SHA " GDAL " GDAL_RELEASE_NAME
                   " PROJ " +
                   projVersion());
    putText(h, feature);
    putText(h, frame.crsWkt);
    put(h, frame.originX);
    put(h, frame.originY);
    put(h, std::uint8_t(frame.hasBox));
    for (double v : {frame.boxX0, frame.boxY0, frame.boxX1, frame.boxY1}) put(h, v);
    put(h, std::uint64_t(files.size()));
    for (std::size_t i = 0; i < files.size(); ++i) {
        std::uint64_t size = 0;
        // The bytes themselves (shorelines are small; a digest keyed by the file's stat
        // fields could miss two writes within one tick of the file system's clock), and
        // a sidecar's name
        const std::string digest = sha256File(files[i].string(), &size);
        putText(h, i == 0 ? std::string() : files[i].filename().string());
        put(h, size);
        putText(h, digest);
    }
    return Sha256::hex(h.finish());
}

}  // namespace

Shoreline readShorelineCached(const std::string &path, const std::string &feature,
                              const LakeFrame &frame) {
    if (shellCacheDir().empty()) return readShoreline(path, feature, frame);
    std::string key;
    try {
        key = shorelineCacheKey(path, feature, frame);
    } catch (const std::exception &) {
        key.clear();  // unreadable: readShoreline says why
    }
    if (key.empty()) return readShoreline(path, feature, frame);
    const std::string name = "rings-" + key + ".bin";
    if (const std::optional<std::string> bytes = readCacheFile(name)) {
        std::string why;
        if (auto hit = decodeShorelineCacheEntry(*bytes, key, &why)) return std::move(*hit);
        std::fprintf(stderr, "lakecast: shoreline cache: %s: %s; reading %s again\n",
                     (fs::path(shellCacheDir()) / name).string().c_str(), why.c_str(),
                     path.c_str());
    }
    Shoreline s = readShoreline(path, feature, frame);
    storeCacheFile(name, encodeShorelineCacheEntry(key, s));  // not stored: read again next run
    return s;
}

}  // namespace lakecast
