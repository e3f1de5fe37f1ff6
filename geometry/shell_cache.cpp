// shell_cache.cpp -- SHA-256, the shell cache key, the entry format and the cached build.
#include "geometry/shell_cache.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

#include "geometry/atomic_file.h"
#include "geometry/error.h"
#include "geometry/sha256.h"

namespace lakecast {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------
// Key

namespace {

template <typename T>
void put(Sha256 &h, const T &v) {
    h.update(&v, sizeof v);
}

void putRing(Sha256 &h, const Ring &r) {
    put(h, std::uint64_t(r.points.size()));
    if (!r.points.empty()) h.update(r.points.data(), r.points.size() * sizeof(r.points[0]));
}

}  // namespace

std::string shellCacheKey(const Shoreline &shoreline, const Bathymetry &b, const ShellOptions &o) {
    Sha256 h;
    const std::string head = "lakecast shell cache entry v1\n" + shellBuilderIdentity() + "\n";
    h.update(head.data(), head.size());
    put(h, o.exaggeration);
    put(h, o.maxEdge);
    put(h, o.shapeBound);
    put(h, o.minDepth);
    put(h, std::uint64_t(o.maxTriangles));
    put(h, std::uint8_t(o.certify));
    put(h, std::uint64_t(shoreline.polygons.size()));
    for (const LakePolygon &p : shoreline.polygons) {
        putRing(h, p.outer);
        put(h, std::uint64_t(p.holes.size()));
        for (const Ring &r : p.holes) putRing(h, r);
    }
    put(h, std::int64_t(b.nx));
    put(h, std::int64_t(b.ny));
    put(h, b.x0);
    put(h, b.y0);
    put(h, b.dx);
    put(h, b.dy);
    put(h, std::uint64_t(b.depth.size()));
    if (!b.depth.empty()) h.update(b.depth.data(), b.depth.size() * sizeof(float));
    return Sha256::hex(h.finish());
}

// ---------------------------------------------------------------------------------
// Entry format: magic, byte-order mark, format version, key (64 hex digits), counts,
// the report, the mesh arrays, then the SHA-256 of every byte before it.

namespace {

constexpr char kMagic[8] = {'L', 'K', 'S', 'H', 'E', 'L', 'L', '\n'};
constexpr std::uint32_t kByteOrder = 0x01020304u;
constexpr std::uint32_t kFormat = 1;

class Writer {
  public:
    template <typename T>
    void put(const T &v) {
        bytes.append(reinterpret_cast<const char *>(&v), sizeof v);
    }
    void raw(const void *p, std::size_t n) {
        if (n) bytes.append(static_cast<const char *>(p), n);
    }
    std::string bytes;
};

class Reader {
  public:
    explicit Reader(const std::string &b) : m_b(b) {}
    template <typename T>
    bool get(T &v) {
        if (m_b.size() - m_at < sizeof v) return false;
        std::memcpy(&v, m_b.data() + m_at, sizeof v);
        m_at += sizeof v;
        return true;
    }
    bool raw(void *p, std::size_t n) {
        if (m_b.size() - m_at < n) return false;
        if (n) std::memcpy(p, m_b.data() + m_at, n);
        m_at += n;
        return true;
    }
    std::size_t left() const { return m_b.size() - m_at; }
    void skip(std::size_t n) { m_at += std::min(n, left()); }

  private:
    const std::string &m_b;
    std::size_t m_at = 0;
};

/// The head every entry starts with: magic, byte-order mark, format, key.
void putHead(Writer &w, const char (&magic)[8], std::uint32_t format, const std::string &key) {
    w.raw(magic, sizeof magic);
    w.put(kByteOrder);
    w.put(format);
    w.raw(key.data(), key.size());
}

/// The entry's bytes: what `w` holds, then the SHA-256 of it.
std::string sealed(Writer &w) {
    Sha256 h;
    h.update(w.bytes.data(), w.bytes.size());
    const auto digest = h.finish();
    w.raw(digest.data(), digest.size());
    return std::move(w.bytes);
}

/// Checks the checksum and the head of an entry; on success `body` holds the bytes
/// between them (read on after skipping the head) and the result is null, else it is
/// the reason. `minBody` is the least a body after the head can hold.
const char *openEntry(const std::string &bytes, const char (&magic)[8], std::uint32_t format,
                      const std::string &key, std::size_t minBody, const char *notOne,
                      std::string &body) {
    const std::size_t head = sizeof magic + 8 + key.size();
    if (bytes.size() < head + minBody + 32) return "truncated";
    // The checksum first: a flipped bit anywhere fails here
    Sha256 h;
    h.update(bytes.data(), bytes.size() - 32);
    const auto digest = h.finish();
    if (std::memcmp(digest.data(), bytes.data() + bytes.size() - 32, 32) != 0)
        return "checksum mismatch (truncated or damaged)";
    body = bytes.substr(0, bytes.size() - 32);
    Reader rd(body);
    char m[sizeof magic];
    std::uint32_t order = 0, f = 0;
    if (!rd.raw(m, sizeof m) || std::memcmp(m, magic, sizeof m) != 0) return notOne;
    if (!rd.get(order) || order != kByteOrder) return "written with another byte order";
    if (!rd.get(f) || f != format) return "another entry format";
    std::string storedKey(key.size(), '\0');
    if (!rd.raw(storedKey.data(), storedKey.size()) || storedKey != key)
        return "the entry holds another key";
    return nullptr;
}

void putReport(Writer &w, const ShellReport &r) {
    w.put(std::uint8_t(r.closed));
    w.put(std::uint8_t(r.boundsVolume));
    w.put(std::uint8_t(r.outward));
    w.put(std::uint8_t(r.selfIntersects));
    w.put(std::uint8_t(r.certified));
    for (std::size_t v :
         {r.triangles, r.vertices, r.bedTriangles, r.wallTriangles, r.surfaceTriangles})
        w.put(std::uint64_t(v));
    for (double v :
         {r.surfaceArea, r.shellArea, r.volume, r.maxDepth, r.buildMs, r.certifyMs, r.maxEdge})
        w.put(v);
    w.put(r.exaggeration);
}

bool getReport(Reader &rd, ShellReport &r) {
    std::uint8_t f[5];
    if (!rd.raw(f, 5)) return false;
    for (std::uint8_t x : f)
        if (x > 1) return false;
    r.closed = f[0];
    r.boundsVolume = f[1];
    r.outward = f[2];
    r.selfIntersects = f[3];
    r.certified = f[4];
    std::uint64_t s[5];
    for (auto &v : s)
        if (!rd.get(v)) return false;
    r.triangles = s[0];
    r.vertices = s[1];
    r.bedTriangles = s[2];
    r.wallTriangles = s[3];
    r.surfaceTriangles = s[4];
    double d[7];
    for (auto &v : d)
        if (!rd.get(v)) return false;
    r.surfaceArea = d[0];
    r.shellArea = d[1];
    r.volume = d[2];
    r.maxDepth = d[3];
    r.buildMs = d[4];
    r.certifyMs = d[5];
    r.maxEdge = d[6];
    return rd.get(r.exaggeration);
}

}  // namespace

std::string encodeShellCacheEntry(const std::string &key, const ShellMesh &mesh,
                                  const ShellReport &report) {
    Writer w;
    putHead(w, kMagic, kFormat, key);
    w.put(std::uint64_t(mesh.vertices.size()));
    w.put(std::uint64_t(mesh.indices.size()));
    w.put(std::uint64_t(mesh.surface.size()));
    w.put(mesh.exaggeration);
    putReport(w, report);
    w.raw(mesh.vertices.data(), mesh.vertices.size() * sizeof(glm::vec3));
    w.raw(mesh.indices.data(), mesh.indices.size() * sizeof(std::uint32_t));
    w.raw(mesh.surface.data(), mesh.surface.size() * sizeof(Surface));
    return sealed(w);
}

std::optional<std::pair<ShellMesh, ShellReport>> decodeShellCacheEntry(const std::string &bytes,
                                                                       const std::string &key,
                                                                       std::string *why) {
    auto fail = [&](const char *reason) {
        if (why) *why = reason;
        return std::nullopt;
    };
    std::string body;
    if (const char *reason =
            openEntry(bytes, kMagic, kFormat, key, 0, "not a lakecast shell cache entry", body))
        return fail(reason);
    Reader rd(body);
    rd.skip(sizeof kMagic + 8 + key.size());
    std::uint64_t nv = 0, ni = 0, ns = 0;
    ShellMesh mesh;
    ShellReport report;
    if (!rd.get(nv) || !rd.get(ni) || !rd.get(ns) || !rd.get(mesh.exaggeration) ||
        !getReport(rd, report))
        return fail("truncated header");
    if (ni != 3 * ns || nv == 0 || ns == 0) return fail("inconsistent counts");
    if (rd.left() != nv * sizeof(glm::vec3) + ni * sizeof(std::uint32_t) + ns * sizeof(Surface))
        return fail("size does not match the counts");
    mesh.vertices.resize(nv);
    mesh.indices.resize(ni);
    mesh.surface.resize(ns);
    rd.raw(mesh.vertices.data(), nv * sizeof(glm::vec3));
    rd.raw(mesh.indices.data(), ni * sizeof(std::uint32_t));
    rd.raw(mesh.surface.data(), ns * sizeof(Surface));
    for (const glm::vec3 &v : mesh.vertices)
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
            return fail("a vertex is not finite");
    for (std::uint32_t i : mesh.indices)
        if (i >= nv) return fail("a triangle index is out of range");
    for (Surface s : mesh.surface)
        if (s != Surface::Bed && s != Surface::Wall && s != Surface::WaterSurface)
            return fail("a surface tag is invalid");
    if (!report.certified || report.triangles != ns || report.vertices != nv ||
        !(mesh.exaggeration > 0.f) || mesh.exaggeration != report.exaggeration)
        return fail("the report does not match the mesh");
    return std::make_pair(std::move(mesh), report);
}

// ---------------------------------------------------------------------------------
// Folder and the cached build

std::string shellCacheDir() {
    if (const char *off = std::getenv("LAKECAST_NO_CACHE"); off && *off && std::string(off) != "0")
        return "";
    if (const char *d = std::getenv("LAKECAST_CACHE_DIR"); d && *d) return d;
    if (const char *x = std::getenv("XDG_CACHE_HOME"); x && *x && x[0] == '/')
        return (fs::path(x) / "lakecast").string();
    if (const char *home = std::getenv("HOME"); home && *home)
        return (fs::path(home) / ".cache" / "lakecast").string();
    return "";
}

const char *toString(ShellCacheResult r) {
    switch (r) {
        case ShellCacheResult::Off:
            return "off";
        case ShellCacheResult::Hit:
            return "hit";
        case ShellCacheResult::Stored:
            return "stored";
        case ShellCacheResult::Rebuilt:
            return "rebuilt (corrupt entry replaced)";
        case ShellCacheResult::StoreFailed:
            return "miss (not stored)";
    }
    return "?";
}

namespace {

constexpr std::size_t kMaxEntries = 64;  // the oldest entries beyond this are removed

bool readWhole(const fs::path &p, std::string &out) {
    std::ifstream in(p, std::ios::binary);
    if (!in) return false;
    out.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    return !in.bad();
}

void pruneOldEntries(const fs::path &dir) {
    std::error_code ec;
    std::vector<std::pair<fs::file_time_type, fs::path>> entries;
    for (const auto &e : fs::directory_iterator(dir, ec)) {
        const std::string name = e.path().filename().string();
        if (name.rfind("shell-", 0) != 0 || e.path().extension() != ".bin") continue;
        entries.emplace_back(fs::last_write_time(e.path(), ec), e.path());
    }
    if (entries.size() <= kMaxEntries) return;
    std::sort(entries.begin(), entries.end());
    for (std::size_t i = 0; i + kMaxEntries < entries.size(); ++i)
        fs::remove(entries[i].second, ec);
}

}  // namespace

ShellMesh buildLakeShellCached(const Shoreline &shoreline, const Bathymetry &bathymetry,
                               const ShellOptions &options, ShellReport *report,
                               ShellCacheResult *result, const std::string &dirArg) {
    const std::string dir = dirArg.empty() ? shellCacheDir() : dirArg;
    auto setResult = [&](ShellCacheResult r) {
        if (result) *result = r;
    };
    if (dir.empty()) {
        setResult(ShellCacheResult::Off);
        return buildLakeShell(shoreline, bathymetry, options, report);
    }
    const std::string key = shellCacheKey(shoreline, bathymetry, options);
    const fs::path entry = fs::path(dir) / ("shell-" + key + ".bin");
    bool corrupt = false;
    std::error_code ec;
    if (fs::is_regular_file(entry, ec)) {
        std::string bytes, why;
        if (readWhole(entry, bytes)) {
            if (auto hit = decodeShellCacheEntry(bytes, key, &why)) {
                if (report) *report = hit->second;
                fs::last_write_time(entry, fs::file_time_type::clock::now(), ec);  // LRU
                setResult(ShellCacheResult::Hit);
                return std::move(hit->first);
            }
            corrupt = true;
            std::fprintf(stderr, "lakecast: shell cache: %s: %s; rebuilding it\n",
                         entry.string().c_str(), why.c_str());
        }
    }
    ShellReport built;
    ShellMesh mesh = buildLakeShell(shoreline, bathymetry, options, &built);
    if (report) *report = built;
    if (!built.certified) {  // only certified shells are kept
        setResult(ShellCacheResult::StoreFailed);
        return mesh;
    }
    try {
        fs::create_directories(dir);
        writeFileAtomically(entry.string(), encodeShellCacheEntry(key, mesh, built));
        pruneOldEntries(dir);
        setResult(corrupt ? ShellCacheResult::Rebuilt : ShellCacheResult::Stored);
    } catch (const std::exception &) {
        // A read-only or full cache folder is not the render's failure
        setResult(ShellCacheResult::StoreFailed);
    }
    return mesh;
}

// ---------------------------------------------------------------------------------
// Small entries beside the shells: any file, and shoreline rings

std::optional<std::string> readCacheFile(const std::string &name, const std::string &dirArg) {
    const std::string dir = dirArg.empty() ? shellCacheDir() : dirArg;
    std::string bytes;
    if (dir.empty() || !readWhole(fs::path(dir) / name, bytes)) return std::nullopt;
    return bytes;
}

bool storeCacheFile(const std::string &name, std::string_view bytes, const std::string &dirArg) {
    const std::string dir = dirArg.empty() ? shellCacheDir() : dirArg;
    if (dir.empty()) return false;
    try {
        std::error_code ec;
        fs::create_directories(dir, ec);
        writeFileAtomically((fs::path(dir) / name).string(), bytes);
        return true;
    } catch (const std::exception &) {
        return false;
    }
}

namespace {

constexpr char kRingsMagic[8] = {'L', 'K', 'R', 'I', 'N', 'G', 'S', '\n'};
constexpr std::uint32_t kRingsFormat = 1;

void putRingPoints(Writer &w, const Ring &r) {
    w.put(std::uint64_t(r.points.size()));
    w.raw(r.points.data(), r.points.size() * sizeof(glm::dvec2));
}

bool getRingPoints(Reader &rd, Ring &r) {
    std::uint64_t n = 0;
    if (!rd.get(n) || n > rd.left() / sizeof(glm::dvec2)) return false;
    r.points.resize(n);
    return rd.raw(r.points.data(), n * sizeof(glm::dvec2));
}

bool sameRings(const Shoreline &a, const Shoreline &b) {
    if (a.polygons.size() != b.polygons.size()) return false;
    for (std::size_t p = 0; p < a.polygons.size(); ++p) {
        const LakePolygon &x = a.polygons[p], &y = b.polygons[p];
        if (x.outer.points != y.outer.points || x.holes.size() != y.holes.size()) return false;
        for (std::size_t h = 0; h < x.holes.size(); ++h)
            if (x.holes[h].points != y.holes[h].points) return false;
    }
    return true;
}

}  // namespace

std::string encodeShorelineCacheEntry(const std::string &key, const Shoreline &s) {
    Writer w;
    putHead(w, kRingsMagic, kRingsFormat, key);
    w.put(std::uint64_t(s.polygons.size()));
    for (const LakePolygon &p : s.polygons) {
        putRingPoints(w, p.outer);
        w.put(std::uint64_t(p.holes.size()));
        for (const Ring &r : p.holes) putRingPoints(w, r);
    }
    return sealed(w);
}

std::optional<Shoreline> decodeShorelineCacheEntry(const std::string &bytes, const std::string &key,
                                                   std::string *why) {
    auto fail = [&](const char *reason) {
        if (why) *why = reason;
        return std::nullopt;
    };
    std::string body;
    if (const char *reason = openEntry(bytes, kRingsMagic, kRingsFormat, key, 8,
                                       "not a lakecast shoreline cache entry", body))
        return fail(reason);
    Reader rd(body);
    rd.skip(sizeof kRingsMagic + 8 + key.size());
    Shoreline s;
    std::uint64_t np = 0;
    // every polygon takes at least 16 bytes (its outer ring's and its holes' counts)
    if (!rd.get(np) || np == 0 || np > rd.left() / 16) return fail("inconsistent counts");
    s.polygons.resize(np);
    for (LakePolygon &p : s.polygons) {
        std::uint64_t nh = 0;
        if (!getRingPoints(rd, p.outer) || !rd.get(nh) || nh > rd.left() / 8)
            return fail("inconsistent counts");
        p.holes.resize(nh);
        for (Ring &r : p.holes)
            if (!getRingPoints(rd, r)) return fail("inconsistent counts");
    }
    if (rd.left() != 0) return fail("size does not match the counts");
    // Stored after validateShoreline: valid rings come back from it as they are
    Shoreline checked = s;
    try {
        validateShoreline(checked, "shoreline cache entry");
    } catch (const std::exception &) {
        return fail("the rings are not a valid shoreline");
    }
    if (!sameRings(checked, s)) return fail("the rings are not in validated form");
    return s;
}

// ---------------------------------------------------------------------------------
// Cached file digests

namespace {

/// What identifies one version of a file: its absolute path and its stat fields.
bool fileIdentity(const std::string &path, std::string &identity, std::uint64_t &size) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return false;
    std::error_code ec;
    const fs::path abs = fs::absolute(path, ec);
    std::ostringstream os;
    os << "lakecast file digest v1\n"
       << (ec ? path : abs.lexically_normal().string()) << '\n'
       << st.st_dev << ' ' << st.st_ino << ' ' << st.st_size << ' ' << st.st_mtim.tv_sec << '.'
       << st.st_mtim.tv_nsec << ' ' << st.st_ctim.tv_sec << '.' << st.st_ctim.tv_nsec;
    identity = os.str();
    size = std::uint64_t(st.st_size);
    return true;
}

bool isHexDigest(const std::string &s) {
    return s.size() == 64 && std::all_of(s.begin(), s.end(), [](char c) {
               return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
           });
}

}  // namespace

std::string sha256FileCached(const std::string &path, std::uint64_t *size,
                             const std::string &dirArg) {
    const std::string dir = dirArg.empty() ? shellCacheDir() : dirArg;
    std::string identity;
    std::uint64_t bytes = 0;
    if (dir.empty() || !fileIdentity(path, identity, bytes)) return sha256File(path, size);
    const fs::path entry = fs::path(dir) / ("digest-" + sha256Hex(identity) + ".txt");
    std::string stored;
    if (readWhole(entry, stored)) {
        const std::string hex = stored.substr(0, stored.find('\n'));
        if (isHexDigest(hex)) {
            if (size) *size = bytes;
            return hex;
        }
    }
    std::uint64_t hashed = 0;
    const std::string hex = sha256File(path, &hashed);
    if (size) *size = hashed;
    // Store only when the file did not change while it was read.
    std::string after;
    std::uint64_t afterSize = 0;
    if (fileIdentity(path, after, afterSize) && after == identity && afterSize == hashed) {
        std::error_code ec;
        fs::create_directories(dir, ec);
        try {
            writeFileAtomically(entry.string(), hex + "\n" + identity + "\n");
        } catch (const std::exception &) {
            // A cache that cannot be written is not an error: the digest is still right.
        }
    }
    return hex;
}

}  // namespace lakecast
