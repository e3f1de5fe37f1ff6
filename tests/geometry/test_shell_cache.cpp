// test_shell_cache.cpp -- SHA-256 vectors, the cache key, entry round trip, and that a
// damaged entry is detected, never used, and rebuilt.
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "geometry/error.h"
#include "geometry/shell_cache.h"
#include "tests/geometry/shell_fixtures.h"

using namespace lakecast;
namespace fs = std::filesystem;

namespace {

std::string sha(const std::string &s) {
    Sha256 h;
    h.update(s.data(), s.size());
    return Sha256::hex(h.finish());
}

Bathymetry bowlRaster(const test::Bowl &bowl) {
    Bathymetry b;
    b.nx = b.ny = 24;
    b.dx = b.dy = 2.0 * bowl.R / 20.0;
    b.x0 = b.y0 = -1.2 * bowl.R;
    b.depth.resize(std::size_t(b.nx) * b.ny);
    for (int j = 0; j < b.ny; ++j)
        for (int i = 0; i < b.nx; ++i)
            b.depth[std::size_t(j) * b.nx + i] = bowl.depth(b.x0 + i * b.dx, b.y0 + j * b.dy);
    return b;
}

std::string readAll(const fs::path &p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void writeAll(const fs::path &p, const std::string &s) {
    std::ofstream(p, std::ios::binary | std::ios::trunc) << s;
}

void checkSameMesh(const ShellMesh &a, const ShellMesh &b) {
    REQUIRE(a.vertices.size() == b.vertices.size());
    CHECK(a.vertices == b.vertices);
    CHECK(a.indices == b.indices);
    CHECK(a.surface == b.surface);
    CHECK(a.exaggeration == b.exaggeration);
}

}  // namespace

TEST_CASE("SHA-256 matches the FIPS 180-4 examples", "[geometry]") {
    CHECK(sha("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    CHECK(sha("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    CHECK(sha("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
          "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    // Fed in pieces of odd sizes: the same digest
    const std::string million(1000000, 'a');
    Sha256 h;
    for (std::size_t at = 0; at < million.size(); at += 777)
        h.update(million.data() + at, std::min<std::size_t>(777, million.size() - at));
    CHECK(Sha256::hex(h.finish()) ==
          "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST_CASE("shell cache: key, round trip, hit, and damaged entries rebuilt", "[geometry]") {
    const fs::path dir = fs::temp_directory_path() / "lakecast_test_shell_cache";
    fs::remove_all(dir);
    const test::Bowl bowl;
    const Shoreline shore = bowl.shoreline();
    const Bathymetry raster = bowlRaster(bowl);
    ShellOptions opt;
    opt.exaggeration = 20.f;
    opt.maxEdge = 60.0;

    // The key follows every input
    const std::string key = shellCacheKey(shore, raster, opt);
    CHECK(key.size() == 64);
    CHECK(shellCacheKey(shore, raster, opt) == key);
    ShellOptions opt2 = opt;
    opt2.exaggeration = 21.f;
    CHECK(shellCacheKey(shore, raster, opt2) != key);
    Bathymetry raster2 = raster;
    raster2.depth[100] += 0.001f;
    CHECK(shellCacheKey(shore, raster2, opt) != key);
    Shoreline shore2 = shore;
    shore2.polygons[0].outer.points[3].x += 1e-9;
    CHECK(shellCacheKey(shore2, raster, opt) != key);

    ShellReport direct;
    const ShellMesh built = buildLakeShell(shore, raster, opt, &direct);
    REQUIRE(direct.certified);

    SECTION("entry encode / decode round trip; any damage is refused") {
        const std::string bytes = encodeShellCacheEntry(key, built, direct);
        std::string why;
        const auto back = decodeShellCacheEntry(bytes, key, &why);
        REQUIRE(back);
        checkSameMesh(back->first, built);
        CHECK(back->second.volume == direct.volume);
        CHECK(back->second.certified);
        CHECK_FALSE(decodeShellCacheEntry(bytes, shellCacheKey(shore, raster, opt2), &why));
        CHECK_FALSE(decodeShellCacheEntry(bytes.substr(0, bytes.size() - 1), key, &why));
        CHECK_FALSE(decodeShellCacheEntry("", key, &why));
        for (std::size_t at : {std::size_t(0), std::size_t(9), std::size_t(100), bytes.size() / 2,
                               bytes.size() - 40, bytes.size() - 1}) {
            CAPTURE(at);
            std::string bad = bytes;
            bad[at] = char(bad[at] ^ 0x10);
            CHECK_FALSE(decodeShellCacheEntry(bad, key, &why));
            CHECK_FALSE(why.empty());
        }
    }

    SECTION("stored, then hit with the same mesh; a damaged file is rebuilt and replaced") {
        ShellCacheResult result;
        ShellReport r1, r2, r3;
        const ShellMesh m1 = buildLakeShellCached(shore, raster, opt, &r1, &result, dir.string());
        CHECK(result == ShellCacheResult::Stored);
        checkSameMesh(m1, built);
        const fs::path entry = dir / ("shell-" + key + ".bin");
        REQUIRE(fs::is_regular_file(entry));
        const std::string good = readAll(entry);
        REQUIRE(good.size() > 1000);

        const ShellMesh m2 = buildLakeShellCached(shore, raster, opt, &r2, &result, dir.string());
        CHECK(result == ShellCacheResult::Hit);
        checkSameMesh(m2, built);
        CHECK(r2.certified);
        CHECK(r2.volume == r1.volume);
        CHECK(r2.triangles == r1.triangles);

        // Bit flip in the vertex data, truncation, garbage, an empty file: each is
        // detected, the shell rebuilt, and the entry rewritten
        std::string flipped = good;
        flipped[good.size() / 2] = char(flipped[good.size() / 2] ^ 1);
        for (const std::string &bad :
             {flipped, good.substr(0, good.size() / 3), std::string(5000, 'x'), std::string()}) {
            writeAll(entry, bad);
            const ShellMesh m3 =
                buildLakeShellCached(shore, raster, opt, &r3, &result, dir.string());
            CHECK(result == ShellCacheResult::Rebuilt);
            checkSameMesh(m3, built);
            CHECK(r3.certified);
            // Rewritten: a valid entry again (its build times are the new build's)
            std::string why;
            const auto again = decodeShellCacheEntry(readAll(entry), key, &why);
            REQUIRE(again);
            checkSameMesh(again->first, built);
        }
        // Another key's valid entry under this key's name is refused too
        const ShellMesh other = buildLakeShell(shore, raster, opt2, nullptr);
        ShellReport otherReport;
        buildLakeShell(shore, raster, opt2, &otherReport);
        writeAll(entry,
                 encodeShellCacheEntry(shellCacheKey(shore, raster, opt2), other, otherReport));
        checkSameMesh(buildLakeShellCached(shore, raster, opt, &r3, &result, dir.string()), built);
        CHECK(result == ShellCacheResult::Rebuilt);
    }

    SECTION("LAKECAST_NO_CACHE turns it off; the folder is not touched") {
        const fs::path off = dir / "off";
        const char *was = std::getenv("LAKECAST_CACHE_DIR");
        const std::string before = was ? was : "";
        setenv("LAKECAST_CACHE_DIR", off.c_str(), 1);
        setenv("LAKECAST_NO_CACHE", "1", 1);
        CHECK(shellCacheDir().empty());
        ShellCacheResult result;
        checkSameMesh(buildLakeShellCached(shore, raster, opt, nullptr, &result), built);
        CHECK(result == ShellCacheResult::Off);
        CHECK_FALSE(fs::exists(off));
        setenv("LAKECAST_NO_CACHE", "0", 1);
        CHECK(shellCacheDir() == off.string());
        unsetenv("LAKECAST_NO_CACHE");
        if (was)
            setenv("LAKECAST_CACHE_DIR", before.c_str(), 1);
        else
            unsetenv("LAKECAST_CACHE_DIR");
    }
    fs::remove_all(dir);
}

TEST_CASE("cached file digest: equals the full hash; read from the entry until the file changes",
          "[geometry]") {
    const fs::path dir = fs::temp_directory_path() / "lakecast_test_digest_cache";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path file = dir / "data.bin";
    {
        std::ofstream out(file, std::ios::binary);
        out << std::string(300000, 'q') << "tail";
    }
    const fs::path cache = dir / "cache";
    std::uint64_t size = 0, fullSize = 0;
    const std::string full = sha256File(file.string(), &fullSize);
    CHECK(sha256FileCached(file.string(), &size, cache.string()) == full);
    CHECK(size == fullSize);

    std::vector<fs::path> entries;
    for (const auto &e : fs::directory_iterator(cache))
        if (e.path().filename().string().rfind("digest-", 0) == 0) entries.push_back(e.path());
    REQUIRE(entries.size() == 1);

    // The second call reads the entry, not the file: a planted digest comes back.
    const std::string planted(64, 'a');
    {
        std::ofstream out(entries[0], std::ios::binary | std::ios::trunc);
        out << planted << "\n";
    }
    CHECK(sha256FileCached(file.string(), &size, cache.string()) == planted);

    // A damaged entry is not used.
    {
        std::ofstream out(entries[0], std::ios::binary | std::ios::trunc);
        out << "not a digest\n";
    }
    CHECK(sha256FileCached(file.string(), &size, cache.string()) == full);

    // Any change of the file (here: a new modification time and a new byte) changes the key.
    {
        std::ofstream out(entries[0], std::ios::binary | std::ios::trunc);
        out << planted << "\n";
    }
    {
        std::ofstream out(file, std::ios::binary | std::ios::app);
        out << "!";
    }
    fs::last_write_time(file, fs::last_write_time(file) + std::chrono::seconds(5));
    const std::string changed = sha256File(file.string());
    CHECK(changed != full);
    CHECK(sha256FileCached(file.string(), &size, cache.string()) == changed);
    CHECK(size == fullSize + 1);

    // A missing file is the error sha256File gives.
    CHECK_THROWS_AS(sha256FileCached((dir / "absent.nc").string(), &size, cache.string()), Error);
    fs::remove_all(dir);
}
