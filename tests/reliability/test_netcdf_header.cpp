// test_netcdf_header.cpp -- corrupt classic (CDF-1/2/5) headers are refused before netCDF-C
// allocates from their counts: the two fuzz findings (a 1 KB header that made nc_open
// allocate 2.9 GB, another 17 GB) and headers spoilt here field by field, each through the
// real binary: exit 2, one message naming the file and the field, peak memory bounded.
#include <netcdf.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "geometry/error.h"
#include "src/io/netcdf_file.h"
#include "tests/io/nc_fixture.h"

namespace fs = std::filesystem;
using lakecast::test::NcOut;
using lakecast::test::TempDir;

namespace {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;  // sanitizers reserve terabytes of address space
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

struct Child {
    int status = -1;    // exit status, 128 + signal when killed
    long maxRssKb = 0;  // peak resident set size
    std::string out;    // stdout + stderr
};

/// Runs `lakecast info FILE` as a child with its peak RSS from wait4. Outside sanitized
/// builds the child's address space is also capped at 2 GiB (`info` peaks near 0.5 GiB), so
/// a regression fails here quickly instead of pushing the machine into swap.
Child runInfo(const std::string &file) {
    int fds[2];
    REQUIRE(::pipe(fds) == 0);
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        ::dup2(fds[1], 1);
        ::dup2(fds[1], 2);
        ::close(fds[0]);
        ::close(fds[1]);
        if (!kSanitized) {
            struct rlimit as {};
            as.rlim_cur = as.rlim_max = rlim_t(2) << 30;
            ::setrlimit(RLIMIT_AS, &as);
        }
        ::execl(LAKECAST_BINARY_PATH, LAKECAST_BINARY_PATH, "info", file.c_str(),
                static_cast<char *>(nullptr));
        ::_exit(127);
    }
    ::close(fds[1]);
    Child c;
    char buf[4096];
    for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) c.out.append(buf, std::size_t(n));
    ::close(fds[0]);
    int st = 0;
    struct rusage ru {};
    REQUIRE(::wait4(pid, &st, 0, &ru) == pid);
    c.status = WIFEXITED(st) ? WEXITSTATUS(st) : WIFSIGNALED(st) ? 128 + WTERMSIG(st) : -1;
    c.maxRssKb = ru.ru_maxrss;
    return c;
}

std::string slurp(const fs::path &p) {
    std::ifstream f(p, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

void spit(const fs::path &p, const std::string &bytes) {
    std::ofstream f(p, std::ios::binary);
    f << bytes;
    REQUIRE(f.good());
}

/// A small complete lake file in a classic format (NC_CLOBBER: CDF-1, | NC_64BIT_OFFSET:
/// CDF-2, | NC_64BIT_DATA: CDF-5), its record dimension time.
void writeClassic(const std::string &path, int mode) {
    NcOut f(path, mode);
    const int dt = f.dim("time", NC_UNLIMITED), dk = f.dim("sigma", 2);
    const int dy = f.dim("y", 4), dx = f.dim("x", 5);
    f.text(NC_GLOBAL, "title", "header test");
    const int vt = f.var("time", NC_DOUBLE, {dt});
    f.text(vt, "units", "days since 2000-01-01");
    const int vk = f.var("sigma", NC_DOUBLE, {dk});
    f.text(vk, "standard_name", "ocean_sigma_coordinate");
    f.text(vk, "positive", "up");
    const int vy = f.var("y", NC_DOUBLE, {dy});
    f.text(vy, "units", "m");
    const int vx = f.var("x", NC_DOUBLE, {dx});
    f.text(vx, "units", "m");
    const int vh = f.var("h", NC_FLOAT, {dy, dx});
    f.text(vh, "units", "m");
    const int vf = f.var("temp", NC_FLOAT, {dt, dk, dy, dx});
    f.text(vf, "units", "degC");
    f.att(vf, "_FillValue", NC_FLOAT, {-999.0});
    f.endDef();
    f.put(vk, {-0.25, -0.75});
    f.put(vy, {3000000, 3000010, 3000020, 3000030});
    f.put(vx, {500000, 500010, 500020, 500030, 500040});
    f.put(vh, std::vector<double>(20, 5.0));
    for (std::size_t t = 0; t < 2; ++t) {
        const std::size_t start[] = {t}, count[] = {1};
        const double day = double(t);
        lakecast::test::ncCheck(nc_put_vara_double(f.id, vt, start, count, &day));
        std::vector<double> v(40);
        for (std::size_t i = 0; i < v.size(); ++i) v[i] = 10.0 + double((i + t) % 7);
        const std::size_t s4[] = {t, 0, 0, 0}, c4[] = {1, 2, 4, 5};
        lakecast::test::ncCheck(nc_put_vara_double(f.id, vf, s4, c4, v.data()));
    }
    f.close();
}

/// Big-endian store of `width` (4 or 8) bytes at `at`.
void put(std::string &b, std::size_t at, std::uint64_t v, int width) {
    REQUIRE(at + std::size_t(width) <= b.size());
    for (int i = 0; i < width; ++i)
        b[at + std::size_t(i)] = char((v >> (8 * (width - 1 - i))) & 0xFF);
}

/// The offset of the n-th (0-based) occurrence of `name` in the header (names are unique
/// enough in this small file to find the fields next to them).
std::size_t find(const std::string &b, const std::string &name, int n = 0) {
    std::size_t p = 0;
    for (int i = 0; i <= n; ++i, ++p) {
        p = b.find(name, p);
        REQUIRE(p != std::string::npos);
    }
    return p - 1;
}

std::uint64_t pad4(std::uint64_t n) { return (n + 3) / 4 * 4; }

struct Spoil {
    const char *name;
    // edits the bytes; L is the size of a count (4, or 8 in CDF-5)
    void (*edit)(std::string &b, int L);
    std::vector<std::string> expected;
};

}  // namespace

TEST_CASE("the fuzz findings: corrupt CDF headers are refused before netCDF-C allocates",
          "[reliability][netcdf]") {
    const fs::path dir = fs::path(LAKECAST_SOURCE_DIR) / "fuzz" / "findings";
    struct Finding {
        const char *file;
        std::vector<std::string> expected;
    };
    // Before the header walk: a 2.9 GB calloc for a name, and a 17 GB malloc (peak RSS
    // 16.8 GB, two minutes) for the values of one attribute.
    const Finding findings[] = {
        {"netcdf_calloc_2_9GB.nc",
         {"corrupt classic NetCDF header (CDF-2)", "the name of variable 2",
          "2902458371 bytes long", "expected at most 256 bytes"}},
        {"netcdf_string_att_2GB.nc",  // netCDF-C read on past the bad type: a 1.9 GB calloc
         {"corrupt classic NetCDF header (CDF-1)", "variable 'crs': attribute 'epsg_code'",
          "has the type 12"}},
        {"netcdf_duplicate_dim_overflow.nc",  // heap-buffer-overflow in ColumnFrame::read
         {"corrupt header: two dimensions are named 'x'", "expected unique dimension names"}},
        {"netcdf_rss_16GB.nc",
         {"corrupt classic NetCDF header (CDF-1)", "variable 'h': attribute '_FillValue'",
          "declares 4278190081 float values", "but only 816 bytes follow in the 1528-byte file"}},
    };
    for (const Finding &f : findings) {
        const std::string path = (dir / f.file).string();
        const Child c = runInfo(path);
        INFO(f.file << ": " << c.out << "peak RSS " << c.maxRssKb << " kB");
        CHECK(c.status == 2);
        CHECK(c.out.rfind("lakecast: error: '" + path + "': ", 0) == 0);
        CHECK(std::count(c.out.begin(), c.out.end(), '\n') == 1);
        for (const auto &e : f.expected) CHECK_THAT(c.out, Catch::Contains(e));
        // `info` on a good file peaks near 140 MB (GDAL, PROJ, fonts); 1 GiB is far from both
        // that and the gigabytes netCDF-C allocated.
        CHECK(c.maxRssKb < 1024 * 1024);
    }
}

TEST_CASE("spoilt CDF-1/2/5 headers: each count and length is checked against the file",
          "[reliability][netcdf]") {
    TempDir dir("cdfheader");
    const Spoil spoils[] = {
        {"huge dimension count",
         [](std::string &b, int L) { put(b, 4 + std::size_t(L) + 4, 0x7FFFFFF0, L); },
         {"the dimension list declares 2147483632 entries", "bytes follow in the"}},
        {"huge name length of the first dimension",
         [](std::string &b, int L) { put(b, find(b, "time") - std::size_t(L), 0xFFFFFF00, L); },
         {"the name of dimension 0 is 4294967040 bytes long", "expected at most 256"}},
        {"a name longer than NC_MAX_NAME that fits in the file",
         [](std::string &b, int L) { put(b, find(b, "time") - std::size_t(L), 300, L); },
         {"is 300 bytes long", "expected at most 256 bytes"}},
        {"huge global attribute count",
         [](std::string &b, int L) {
             put(b, find(b, "title") - 2 * std::size_t(L), 0x10000000, L);
         },
         {"the global attribute list declares 268435456 entries"}},
        {"huge attribute length (the 17 GB finding's field)",
         [](std::string &b, int L) { put(b, find(b, "_FillValue") + pad4(10) + 4, 0xFF000001, L); },
         {"variable 'temp': attribute '_FillValue' declares 4278190081 float values",
          "expected counts and lengths that fit in the file"}},
        {"huge text attribute",
         [](std::string &b, int L) { put(b, find(b, "title") + pad4(5) + 4, 0x40000000, L); },
         {"global attribute 'title' declares 1073741824 char values"}},
        {"huge variable count",
         [](std::string &b, int L) {
             // the variable list: its count just before the length of the first name "time"
             put(b, find(b, "time", 1) - 2 * std::size_t(L), 0x0FFFFFFF, L);
         },
         {"the variable list declares 268435455 entries"}},
        {"huge dimension count of a variable",
         [](std::string &b, int L) { put(b, find(b, "temp") + 4, 0x7FFFFFFF, L); },
         {"variable 'temp' declares 2147483647 dimensions"}},
        {"a dimension id that does not exist",
         [](std::string &b, int L) { put(b, find(b, "temp") + 4 + std::size_t(L), 9, L); },
         {"variable 'temp' uses dimension id 9", "expected an id below 4"}},
        {"an attribute of type string (netCDF-4 only)",
         [](std::string &b, int) { put(b, find(b, "_FillValue") + pad4(10), 12, 4); },
         {"attribute '_FillValue' has the type 12", "12 = string is netCDF-4 only"}},
        {"a variable of an unknown type",
         [](std::string &b, int L) {
             // temp's type: after its name, ndims, 4 dim ids and its attribute list (units,
             // _FillValue); found from the end of _FillValue's single float value
             put(b, find(b, "_FillValue") + pad4(10) + 4 + std::size_t(L) + 4, 99, 4);
         },
         {"variable 'temp' has the type 99"}},
        {"a wrong list tag",
         [](std::string &b, int L) { put(b, 4 + std::size_t(L), 0x0B, 4); },
         {"the dimension list at byte", "starts with the tag 0xB (expected 0xA, or 0 for none)"}},
        {"header cut short (inside a name)",
         [](std::string &b, int) { b.resize(find(b, "_FillValue") + 3); },
         {"the header ends at byte", "expected"}},
        {"record count beyond the data",
         [](std::string &b, int L) { put(b, 4, 1000, L); },
         {"truncated classic NetCDF file", "up to the end of variable 'temp'"}},
    };
    const struct {
        const char *name;
        int mode, L;
    } formats[] = {{"CDF-1", NC_CLOBBER, 4},
                   {"CDF-2", NC_CLOBBER | NC_64BIT_OFFSET, 4},
                   {"CDF-5", NC_CLOBBER | NC_64BIT_DATA, 8}};
    for (const auto &fmt : formats) {
        const std::string good = dir.file(std::string(fmt.name) + ".nc");
        writeClassic(good, fmt.mode);
        const std::string bytes = slurp(good);
        REQUIRE(bytes.compare(0, 3, "CDF") == 0);
        {
            // The good file opens (the walk accepts what netCDF-C writes)
            const Child c = runInfo(good);
            INFO(fmt.name << ": " << c.out);
            CHECK(c.status == 0);
            CHECK_THAT(c.out, Catch::Contains("temp(time, sigma, y, x)"));
        }
        // CDF-1 through the real binary (exit status, one line, peak memory); CDF-2 and
        // CDF-5 in-process through NcFile, the same code (a process start costs about a
        // second here), and only once CDF-1 has shown that the walk stops every spoil
        // before netCDF-C could allocate from it.
        const bool binary = fmt.L == 4 && fmt.mode == NC_CLOBBER;
        for (const Spoil &s : spoils) {
            std::string b = bytes;
            s.edit(b, fmt.L);
            const std::string bad = dir.file(std::string(fmt.name) + "_bad.nc");
            spit(bad, b);
            std::string message;
            if (binary) {
                const Child c = runInfo(bad);
                INFO(fmt.name << ", " << s.name << ": " << c.out << "peak RSS " << c.maxRssKb
                              << " kB");
                REQUIRE(c.status == 2);
                REQUIRE(c.maxRssKb < 1024 * 1024);
                CHECK(std::count(c.out.begin(), c.out.end(), '\n') == 1);
                const std::string prefix = "lakecast: error: ";
                REQUIRE(c.out.rfind(prefix, 0) == 0);
                message = c.out.substr(prefix.size());
            } else {
                try {
                    lakecast::NcFile f(bad);
                    FAIL(fmt.name << ", " << s.name << ": opened without an error");
                } catch (const lakecast::Error &e) {
                    message = e.what();
                }
            }
            INFO(fmt.name << ", " << s.name << ": " << message);
            CHECK(message.rfind("'" + bad + "': ", 0) == 0);
            if (std::strncmp(s.name, "record count", 12) != 0)
                CHECK_THAT(message, Catch::Contains(std::string("corrupt classic NetCDF header (") +
                                                    fmt.name + ")"));
            for (const auto &e : s.expected) CHECK_THAT(message, Catch::Contains(e));
        }
    }
}
