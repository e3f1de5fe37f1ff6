// sha256.h -- SHA-256 (FIPS 180-4): the shell cache's keys and the data file's fingerprint
// in the resolved scene that images embed.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace lakecast {

/// SHA-256 (FIPS 180-4), incremental.
class Sha256 {
  public:
    Sha256();
    void update(const void *data, std::size_t bytes);
    std::array<std::uint8_t, 32> finish();
    /// The digest of `bytes` as 64 lower-case hex digits.
    static std::string hex(const std::array<std::uint8_t, 32> &digest);

  private:
    void block(const std::uint8_t *p);
    std::array<std::uint32_t, 8> m_h;
    std::array<std::uint8_t, 64> m_buf{};
    std::size_t m_fill = 0;
    std::uint64_t m_length = 0;
};

/// SHA-256 of a byte string as 64 lower-case hex digits.
std::string sha256Hex(const std::string &bytes);
/// Streams the file; `size` (may be null) receives its length. Throws lakecast::Error naming
/// the file if it cannot be read.
std::string sha256File(const std::string &path, std::uint64_t *size = nullptr);

}  // namespace lakecast
