// sha256.h -- SHA-256 (FIPS 180-4) of a byte string or a file, as 64 lowercase hex digits:
// the data file's fingerprint in the resolved scene that images embed.
#pragma once

#include <cstdint>
#include <string>

namespace lakecast {

std::string sha256Hex(const std::string &bytes);
/// Streams the file. Throws lakecast::Error naming the file if it cannot be read.
std::string sha256File(const std::string &path, std::uint64_t *size = nullptr);

}  // namespace lakecast
