// test_sha256.cpp -- SHA-256 against the FIPS 180-4 / NIST example vectors.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "geometry/error.h"
#include "src/sha256.h"

using namespace lakecast;

TEST_CASE("SHA-256 gives the NIST example digests", "[sha256]") {
    CHECK(sha256Hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    CHECK(sha256Hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    CHECK(sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
          "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    // One million 'a' through the file path (crosses the 64 KiB read blocks)
    const auto p = std::filesystem::temp_directory_path() / "lakecast_sha256_million_a.bin";
    { std::ofstream(p, std::ios::binary) << std::string(1000000, 'a'); }
    std::uint64_t size = 0;
    CHECK(sha256File(p.string(), &size) ==
          "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
    CHECK(size == 1000000u);
    std::filesystem::remove(p);
    CHECK_THROWS_AS(sha256File((p.string() + ".absent")), Error);
}
