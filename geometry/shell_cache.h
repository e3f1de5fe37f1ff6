// shell_cache.h -- a disk cache of certified lake shells, keyed by a SHA-256 of exactly
// what buildLakeShell reads (shoreline rings, bathymetry raster, ShellOptions) and of the
// builder itself (its source and CGAL's version), so a cached shell is the shell the
// builder would make now.
//
// Building and certifying the demo's shell with CGAL is most of a `lakecast render`'s
// CPU time; the shell depends only on those inputs, so it is built once per input set.
// Entries are written atomically (geometry/atomic_file.h) and carry their key, sizes and
// a SHA-256 of their content: an entry that does not verify (truncated, bit-flipped,
// another key, an index out of range, ...) is never used; it is rebuilt and replaced.
//
// Location: $LAKECAST_CACHE_DIR, else $XDG_CACHE_HOME/lakecast, else ~/.cache/lakecast.
// LAKECAST_NO_CACHE=1 (any value but empty or 0) turns the cache off.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "geometry/bathymetry.h"
#include "geometry/sha256.h"
#include "geometry/shell_builder.h"
#include "geometry/shell_mesh.h"
#include "geometry/shoreline.h"

namespace lakecast {

/// The cache key (64 hex digits) of a shell built by buildLakeShell(shoreline, bathymetry,
/// options): every input byte, the builder's identity and the entry format.
std::string shellCacheKey(const Shoreline &shoreline, const Bathymetry &bathymetry,
                          const ShellOptions &options);

/// The cache folder in use ("" when the cache is off: LAKECAST_NO_CACHE, or no location).
std::string shellCacheDir();

/// What happened to one lookup (for logs and tests).
enum class ShellCacheResult { Off, Hit, Stored, Rebuilt, StoreFailed };
const char *toString(ShellCacheResult r);

/// An entry's file contents for (key, mesh, report), and the reverse. decode returns
/// nothing (and a reason) unless the bytes are a complete, self-consistent entry of `key`.
std::string encodeShellCacheEntry(const std::string &key, const ShellMesh &mesh,
                                  const ShellReport &report);
std::optional<std::pair<ShellMesh, ShellReport>> decodeShellCacheEntry(const std::string &bytes,
                                                                       const std::string &key,
                                                                       std::string *why);

/// buildLakeShell(shoreline, bathymetry, options, report) through the cache in `dir`
/// ("" = shellCacheDir()): a verified entry is returned as is; otherwise the shell is
/// built (lakecast::Error as buildLakeShell) and, when certified, stored (a failure to
/// store is not an error). A corrupt entry is reported on stderr once and replaced.
ShellMesh buildLakeShellCached(const Shoreline &shoreline, const Bathymetry &bathymetry,
                               const ShellOptions &options, ShellReport *report,
                               ShellCacheResult *result = nullptr, const std::string &dir = "");

/// The bytes of the file `name` in the cache folder `dir` ("" = shellCacheDir()), or
/// nothing (cache off, no such entry, unreadable). For the small entries kept beside the
/// shells (CRS facts, shoreline rings); the caller validates what it reads.
std::optional<std::string> readCacheFile(const std::string &name, const std::string &dir = "");
/// Writes `bytes` as the file `name` in the cache folder atomically (the folder is created);
/// false when the cache is off or the write fails (a cache that cannot be written is not
/// an error: the value is computed again next time).
bool storeCacheFile(const std::string &name, std::string_view bytes, const std::string &dir = "");

/// Shoreline rings as a cache entry of `key`: magic, byte-order mark, format, key, the
/// counts, the points (double), then the SHA-256 of every byte before it. decode returns
/// nothing (and a reason) unless the bytes are a complete entry of `key` whose rings pass
/// validateShoreline unchanged.
std::string encodeShorelineCacheEntry(const std::string &key, const Shoreline &shoreline);
std::optional<Shoreline> decodeShorelineCacheEntry(const std::string &bytes, const std::string &key,
                                                   std::string *why);

/// sha256File(path, size) through the cache in `dir` ("" = shellCacheDir()): the digest of a
/// file whose path, size, inode, modification and status-change times are those of a
/// stored entry is read from that entry ("digest-KEY.txt") instead of hashing the whole
/// file again (a model run can be many GB). Any change of the file (a write, a touch, a
/// replacement) changes the key, so the file is hashed anew. Cache off: plain sha256File.
std::string sha256FileCached(const std::string &path, std::uint64_t *size = nullptr,
                             const std::string &dir = "");

}  // namespace lakecast
