// test_atomic_file.cpp -- the one output writer: unique temporaries, checked writes,
// failures (file-size limit, signals, exceptions) leave the earlier file and no temporary.
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "geometry/atomic_file.h"
#include "geometry/error.h"
#include "render/image_io.h"

namespace fs = std::filesystem;
using namespace lakecast;

namespace {

fs::path freshDir(const std::string &name) {
    const fs::path d =
        fs::temp_directory_path() / ("lakecast_atomic_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

std::string slurp(const fs::path &p) {
    std::ifstream f(p, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

/// Names in `dir` other than `keep` (temporaries start with '.').
std::vector<std::string> others(const fs::path &dir, const std::vector<std::string> &keep) {
    std::vector<std::string> out;
    for (const auto &e : fs::directory_iterator(dir)) {
        const std::string n = e.path().filename().string();
        if (std::find(keep.begin(), keep.end(), n) == keep.end()) out.push_back(n);
    }
    return out;
}

/// Runs `body` in a forked child with RLIMIT_FSIZE = limit bytes; returns its exit status
/// (or 128 + signal).
template <class F>
int inChildWithFileLimit(rlim_t limit, F body) {
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        ::signal(SIGXFSZ, SIG_DFL);  // as in a plain program: AtomicFile must ignore it
        struct rlimit rl {
            limit, limit
        };
        ::setrlimit(RLIMIT_FSIZE, &rl);
        int code = 0;
        try {
            body();
        } catch (const Error &) {
            code = 2;
        } catch (...) {
            code = 1;
        }
        ::_exit(code);
    }
    int st = 0;
    ::waitpid(pid, &st, 0);
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

}  // namespace

TEST_CASE("writeFileAtomically writes the bytes and leaves no temporary", "[reliability]") {
    const fs::path d = freshDir("basic");
    const std::string p = (d / "out.json").string();
    writeFileAtomically(p, std::string("{\"a\": 1}\n"));
    CHECK(slurp(p) == "{\"a\": 1}\n");
    writeFileAtomically(p, [](std::ostream &os) { os << "second " << 42 << "\n"; });
    CHECK(slurp(p) == "second 42\n");
    CHECK(others(d, {"out.json"}).empty());
    // Permissions follow the umask like an ordinary file (not mkstemp's 0600).
    const mode_t mask = ::umask(022);
    ::umask(mask);
    CHECK((fs::status(p).permissions() & fs::perms::all) ==
          (fs::perms(0666 & ~mask) & fs::perms::all));
}

TEST_CASE("AtomicFile: the temporary is unique, beside the target, keeps the extension",
          "[reliability]") {
    const fs::path d = freshDir("names");
    const std::string p = (d / "frame.png").string();
    AtomicFile a(p), b(p);
    CHECK(a.tempPath() != b.tempPath());
    for (const AtomicFile *f : {&a, &b}) {
        const fs::path t(f->tempPath());
        CHECK(t.parent_path() == d);
        CHECK(t.extension() == ".png");
        CHECK(t.filename().string().rfind(".frame.", 0) == 0);
        CHECK(fs::exists(t));
    }
}

TEST_CASE("a failure while writing keeps the earlier file and removes the temporary",
          "[reliability]") {
    const fs::path d = freshDir("fail");
    const std::string p = (d / "report.html").string();
    writeFileAtomically(p, std::string("good"));
    SECTION("an exception from the writer's callback") {
        CHECK_THROWS_AS(writeFileAtomically(p,
                                            [](std::ostream &os) {
                                                os << "half";
                                                throw std::runtime_error("boom");
                                            }),
                        std::runtime_error);
    }
    SECTION("a staged file that is never committed") {
        AtomicFile f(p);
        f.write("partial");
    }
    SECTION("a minimum size not reached") {
        AtomicFile f(p);
        CHECK_THROWS_WITH(f.commit(100), Catch::Contains("incomplete"));
    }
    CHECK(slurp(p) == "good");
    CHECK(others(d, {"report.html"}).empty());
}

TEST_CASE("a file-size limit (disk full) is reported, not fatal; the earlier file stays",
          "[reliability]") {
    const fs::path d = freshDir("fsize");
    const std::string p = (d / "big.bin").string();
    writeFileAtomically(p, std::string("earlier"));
    const std::string big(1 << 20, 'x');
    SECTION("raw bytes") {
        CHECK(inChildWithFileLimit(4096, [&] { writeFileAtomically(p, big); }) == 2);
    }
    SECTION("through the stream") {
        CHECK(inChildWithFileLimit(4096, [&] {
                  writeFileAtomically(p, [&](std::ostream &os) { os << big; });
              }) == 2);
    }
    SECTION("an image") {
        Framebuffer fb(256, 256);
        for (std::size_t i = 0; i < fb.rgba.size(); ++i)
            fb.rgba[i] = glm::vec4(float(i % 251) / 251.f, float(i % 13) / 13.f, 0.5f, 1.f);
        const std::string img = (d / "big.png").string();
        CHECK(inChildWithFileLimit(4096, [&] { writeImage(img, fb); }) == 2);
        CHECK_FALSE(fs::exists(img));
    }
    CHECK(slurp(p) == "earlier");
    CHECK(others(d, {"big.bin"}).empty());
}

TEST_CASE("SIGTERM / SIGINT while a temporary exists removes it", "[reliability]") {
    const fs::path d = freshDir("signal");
    const std::string p = (d / "movie_0001.png").string();
    writeFileAtomically(p, std::string("earlier"));
    for (int sig : {SIGTERM, SIGINT}) {
        const pid_t pid = ::fork();
        REQUIRE(pid >= 0);
        if (pid == 0) {
            // The test framework has its own handlers; a plain program has the defaults.
            for (int s : {SIGINT, SIGTERM}) ::signal(s, SIG_DFL);
            AtomicFile f(p);
            f.write("half a frame");
            ::raise(sig);
            ::_exit(0);  // not reached
        }
        int st = 0;
        ::waitpid(pid, &st, 0);
        CHECK(WIFSIGNALED(st));
        if (WIFSIGNALED(st)) CHECK(WTERMSIG(st) == sig);
    }
    CHECK(slurp(p) == "earlier");
    CHECK(others(d, {"movie_0001.png"}).empty());
}

TEST_CASE("concurrent writers to one path: the result is one complete file", "[reliability]") {
    const fs::path d = freshDir("concurrent");
    const std::string p = (d / "shared.csv").string();
    std::vector<std::string> bodies;
    for (int t = 0; t < 8; ++t) bodies.push_back(std::string(200000 + t * 1000, char('a' + t)));
    for (int round = 0; round < 5; ++round) {
        std::vector<std::thread> threads;
        for (int t = 0; t < 8; ++t)
            threads.emplace_back([&, t] { writeFileAtomically(p, bodies[std::size_t(t)]); });
        for (auto &th : threads) th.join();
        const std::string got = slurp(p);
        CHECK(std::find(bodies.begin(), bodies.end(), got) != bodies.end());
    }
    CHECK(others(d, {"shared.csv"}).empty());
}

TEST_CASE("writeFilesAtomically touches no target unless every file can be written",
          "[reliability]") {
    const fs::path d = freshDir("multi");
    const std::string a = (d / "chart.png").string(), b = (d / "bins.csv").string();
    writeFileAtomically(a, std::string("old chart"));
    CHECK_THROWS_WITH(
        writeFilesAtomically({{a, "new chart"}, {(d / "nope" / "bins.csv").string(), "x"}}),
        Catch::Contains("does not exist"));
    CHECK(slurp(a) == "old chart");
    CHECK(inChildWithFileLimit(64, [&] {
              writeFilesAtomically({{a, "new chart"}, {b, std::string(1000, 'y')}});
          }) == 2);
    CHECK(slurp(a) == "old chart");
    CHECK_FALSE(fs::exists(b));
    writeFilesAtomically({{a, "new chart"}, {b, "bins"}});
    CHECK(slurp(a) == "new chart");
    CHECK(slurp(b) == "bins");
    CHECK(others(d, {"chart.png", "bins.csv"}).empty());
}

TEST_CASE("checkOutputPath names the folder and the reason", "[reliability]") {
    const fs::path d = freshDir("check");
    writeFileAtomically((d / "afile").string(), std::string("x"));
    CHECK_NOTHROW(checkOutputPath((d / "ok.png").string()));
    CHECK_THROWS_WITH(checkOutputPath((d / "missing" / "x.png").string()),
                      Catch::Contains("does not exist") && Catch::Contains("missing"));
    CHECK_THROWS_WITH(checkOutputPath((d / "afile" / "x.png").string()),
                      Catch::Contains("is a file, not a folder"));
    CHECK_THROWS_WITH(checkOutputPath((d / "afile" / "sub" / "x.png").string()),
                      Catch::Contains("is not a folder"));
    CHECK_THROWS_WITH(checkOutputPath(d.string()), Catch::Contains("is a folder"));
    CHECK_THROWS_WITH(checkOutputPath(""), Catch::Contains("empty"));
}
