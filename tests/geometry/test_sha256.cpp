// test_sha256.cpp -- the string and file helpers over Sha256 (whose FIPS 180-4 vectors are
// checked in test_shell_cache.cpp).
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "geometry/error.h"
#include "geometry/sha256.h"

using namespace lakecast;

TEST_CASE("sha256Hex and sha256File give the FIPS 180-4 digests", "[geometry]") {
    CHECK(sha256Hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    // One million 'a' through the file path (crosses its 64 KiB read blocks)
    const auto p = std::filesystem::temp_directory_path() / "lakecast_sha256_million_a.bin";
    { std::ofstream(p, std::ios::binary) << std::string(1000000, 'a'); }
    std::uint64_t size = 0;
    CHECK(sha256File(p.string(), &size) ==
          "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
    CHECK(size == 1000000u);
    std::filesystem::remove(p);
    CHECK_THROWS_AS(sha256File(p.string() + ".absent"), Error);
}
