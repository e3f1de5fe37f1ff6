// test_shoreline_cache.cpp -- readShorelineCached: the same rings as readShoreline, an entry
// per input (file bytes, feature, frame), and a damaged entry never used but replaced.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "geometry/shell_cache.h"
#include "src/io/gis.h"

using namespace lakecast;
namespace fs = std::filesystem;

namespace {

/// LAKECAST_CACHE_DIR pointed at a fresh folder for the scope (restored after).
class CacheFolder {
  public:
    explicit CacheFolder(const std::string &name)
        : m_dir(fs::temp_directory_path() / ("lakecast_test_" + name)) {
        fs::remove_all(m_dir);
        if (const char *was = std::getenv("LAKECAST_CACHE_DIR")) m_before = was, m_had = true;
        setenv("LAKECAST_CACHE_DIR", m_dir.c_str(), 1);
        unsetenv("LAKECAST_NO_CACHE");
    }
    ~CacheFolder() {
        if (m_had)
            setenv("LAKECAST_CACHE_DIR", m_before.c_str(), 1);
        else
            unsetenv("LAKECAST_CACHE_DIR");
        std::error_code ec;
        fs::remove_all(m_dir, ec);
    }
    const fs::path &dir() const { return m_dir; }
    std::vector<fs::path> entries() const {
        std::vector<fs::path> out;
        std::error_code ec;
        for (const auto &e : fs::directory_iterator(m_dir, ec))
            if (e.path().filename().string().rfind("rings-", 0) == 0) out.push_back(e.path());
        return out;
    }

  private:
    fs::path m_dir;
    std::string m_before;
    bool m_had = false;
};

std::string readAll(const fs::path &p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void writeAll(const fs::path &p, const std::string &s) {
    std::ofstream(p, std::ios::binary | std::ios::trunc) << s;
}

std::string squareGeoJson(double lon0, double lat0, double side) {
    auto pt = [](double x, double y) {
        return "[" + std::to_string(x) + "," + std::to_string(y) + "]";
    };
    return "{\"type\":\"FeatureCollection\",\"features\":[{\"type\":\"Feature\",\"properties\":"
           "{\"name\":\"Square\"},\"geometry\":{\"type\":\"Polygon\",\"coordinates\":[[" +
           pt(lon0, lat0) + "," + pt(lon0 + side, lat0) + "," + pt(lon0 + side, lat0 + side) + "," +
           pt(lon0, lat0 + side) + "," + pt(lon0, lat0) + "]]}}]}";
}

void checkSame(const Shoreline &a, const Shoreline &b) {
    REQUIRE(a.polygons.size() == b.polygons.size());
    for (std::size_t p = 0; p < a.polygons.size(); ++p) {
        CHECK(a.polygons[p].outer.points == b.polygons[p].outer.points);
        REQUIRE(a.polygons[p].holes.size() == b.polygons[p].holes.size());
        for (std::size_t h = 0; h < a.polygons[p].holes.size(); ++h)
            CHECK(a.polygons[p].holes[h].points == b.polygons[p].holes[h].points);
    }
}

}  // namespace

TEST_CASE("shoreline cache: the rings readShoreline gives, one entry per input", "[io][cache]") {
    CacheFolder cache("shoreline_cache");
    fs::create_directories(cache.dir());
    const fs::path file = cache.dir() / "lake.geojson";  // not a cache entry: no rings- prefix
    writeAll(file, squareGeoJson(117.0, 31.45, 0.01));
    const LakeFrame frame{"EPSG:32650", 500000.0, 3480000.0};
    const Shoreline direct = readShoreline(file.string(), "", frame);

    const Shoreline first = readShorelineCached(file.string(), "", frame);
    checkSame(first, direct);
    REQUIRE(cache.entries().size() == 1);
    const fs::path entry = cache.entries()[0];
    const std::string good = readAll(entry);
    checkSame(readShorelineCached(file.string(), "", frame), direct);  // from the entry
    CHECK(cache.entries().size() == 1);

    SECTION("the entry holds the rings: what it holds is what is returned") {
        // Rewritten with other (valid) rings under the same key: the cache is believed
        const std::string key = entry.filename().string().substr(6, 64);
        Shoreline other = direct;
        for (auto &q : other.polygons[0].outer.points) q.x += 1.0;
        writeAll(entry, encodeShorelineCacheEntry(key, other));
        checkSame(readShorelineCached(file.string(), "", frame), other);
        // ... and another key's entry is not
        std::string why;
        CHECK_FALSE(decodeShorelineCacheEntry(
            encodeShorelineCacheEntry(std::string(64, 'a'), other), key, &why));
        CHECK(why == "the entry holds another key");
    }
    SECTION("other file bytes, feature or frame: another entry, the new rings") {
        writeAll(file, squareGeoJson(117.0, 31.45, 0.02));
        const Shoreline bigger = readShorelineCached(file.string(), "", frame);
        CHECK(cache.entries().size() == 2);
        CHECK(bigger.polygons[0].outer.points != direct.polygons[0].outer.points);
        checkSame(bigger, readShoreline(file.string(), "", frame));
        (void)readShorelineCached(file.string(), "name=Square", frame);
        CHECK(cache.entries().size() == 3);
        LakeFrame moved = frame;
        moved.originX += 100.0;
        const Shoreline shifted = readShorelineCached(file.string(), "", moved);
        CHECK(cache.entries().size() == 4);
        CHECK(shifted.polygons[0].outer.points[0].x ==
              Approx(bigger.polygons[0].outer.points[0].x - 100.0));
    }
    SECTION("a damaged entry is not used; it is replaced by the good one") {
        for (const std::string &bad :
             {std::string("garbage"), good.substr(0, good.size() / 2),
              std::string(good).replace(good.size() / 2, 1, 1, char(good[good.size() / 2] ^ 1)),
              std::string()}) {
            writeAll(entry, bad);
            checkSame(readShorelineCached(file.string(), "", frame), direct);
            CHECK(readAll(entry) == good);
        }
    }
    SECTION("errors are readShoreline's and are not stored") {
        writeAll(file, "{\"type\":\"FeatureCollection\",\"features\":[]}");
        CHECK_THROWS_WITH(readShorelineCached(file.string(), "", frame),
                          Catch::Contains("no polygon"));
        CHECK(cache.entries().size() == 1);
        CHECK_THROWS_WITH(
            readShorelineCached((cache.dir() / "missing.geojson").string(), "", frame),
            Catch::Contains("not found"));
    }
    SECTION("LAKECAST_NO_CACHE: no entry") {
        fs::remove(entry);
        setenv("LAKECAST_NO_CACHE", "1", 1);
        checkSame(readShorelineCached(file.string(), "", frame), direct);
        unsetenv("LAKECAST_NO_CACHE");
        CHECK(cache.entries().empty());
    }
}

TEST_CASE("shoreline cache entry: round trip; invalid rings are rejected", "[io][cache]") {
    Shoreline s;
    LakePolygon p;
    p.outer.points = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
    p.holes.push_back(Ring{{{2, 2}, {2, 4}, {4, 4}, {4, 2}}});
    s.polygons.push_back(p);
    validateShoreline(s);
    const std::string key(64, 'b');
    const std::string bytes = encodeShorelineCacheEntry(key, s);
    std::string why;
    const auto back = decodeShorelineCacheEntry(bytes, key, &why);
    REQUIRE(back);
    checkSame(*back, s);
    // Checksummed but not a valid shoreline (a two-point ring), or not in validated form
    Shoreline two;
    two.polygons.push_back(LakePolygon{Ring{{{0, 0}, {1, 0}}}, {}});
    CHECK_FALSE(decodeShorelineCacheEntry(encodeShorelineCacheEntry(key, two), key, &why));
    CHECK(why == "the rings are not a valid shoreline");
    Shoreline clockwise = s;
    std::reverse(clockwise.polygons[0].outer.points.begin(),
                 clockwise.polygons[0].outer.points.end());
    CHECK_FALSE(decodeShorelineCacheEntry(encodeShorelineCacheEntry(key, clockwise), key, &why));
    CHECK(why == "the rings are not in validated form");
    CHECK_FALSE(decodeShorelineCacheEntry(bytes.substr(0, bytes.size() - 1), key, &why));
}
