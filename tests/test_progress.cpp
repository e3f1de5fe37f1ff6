// test_progress.cpp -- progress on stderr: the Progress class (bar, lines, off) and the
// commands through the real binary (a log gets plain lines, --quiet silences them).
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "src/movie/progress.h"
#include "src/progress.h"
#include "tests/io/nc_fixture.h"
#include "tests/support/cli.h"

namespace {

using lakecast::Progress;
using lakecast::ProgressStyle;
using lakecast::test::runLakecast;
using lakecast::test::TempDir;

const std::string kDemo = LAKECAST_SOURCE_DIR "/data/demo/chaohu_chla.nc";

std::size_t count(const std::string &s, const std::string &needle) {
    std::size_t n = 0;
    for (std::size_t p = s.find(needle); p != std::string::npos; p = s.find(needle, p + 1)) ++n;
    return n;
}

}  // namespace

TEST_CASE("Progress: a quick task in a log prints one final line", "[progress]") {
    std::ostringstream os;
    {
        Progress p("render", "tiles", 40, ProgressStyle::Lines, os);
        for (int i = 0; i < 40; ++i) p.add();
        p.finish();
        p.finish();  // once
    }
    const std::string s = os.str();
    INFO(s);
    CHECK(count(s, "\n") == 1);
    CHECK(s.rfind("progress  render 100% (40/40 tiles) in ", 0) == 0);
    CHECK(s.find('\r') == std::string::npos);
    CHECK(s.find('\033') == std::string::npos);
}

TEST_CASE("Progress: from many threads through the callback, the count is exact", "[progress]") {
    std::ostringstream os;
    Progress p("render", "tiles", 0, ProgressStyle::Lines, os);
    auto cb = p.callback();
    std::vector<std::thread> threads;
    std::atomic<std::uint64_t> done{0};
    for (int k = 0; k < 4; ++k)
        threads.emplace_back([&] {
            for (int i = 0; i < 250; ++i) cb(++done, 1000);
        });
    for (auto &t : threads) t.join();
    p.finish();
    CHECK(p.done() == 1000);
    CHECK(os.str().find("100% (1000/1000 tiles)") != std::string::npos);
}

TEST_CASE("Progress: the bar redraws one line and ends it; notes go above it", "[progress]") {
    std::ostringstream os;
    {
        Progress p("demo", "files", 4, ProgressStyle::Bar, os);
        p.add(2);
        p.note("made      a.png");
        p.add(2);
        p.finish();
    }
    const std::string s = os.str();
    INFO(s);
    CHECK(s.find("made      a.png\n") != std::string::npos);
    CHECK(s.find("\r\033[Kdemo      [##############################] 100% (4/4 files)") !=
          std::string::npos);
    CHECK(s.back() == '\n');
    CHECK(count(s, "\n") == 2);  // the note and the end of the bar
}

TEST_CASE("Progress: off prints nothing; an unfinished log prints no final line", "[progress]") {
    std::ostringstream off, failed;
    {
        Progress p("render", "tiles", 10, ProgressStyle::Off, off);
        p.add(10);
        p.finish();
    }
    {
        Progress p("render", "tiles", 10, ProgressStyle::Lines, failed);
        p.add(3);  // then an error: no finish()
    }
    CHECK(off.str().empty());
    CHECK(failed.str().empty());
}

TEST_CASE("render, histogram and demo: progress lines in a log, none with --quiet",
          "[progress][cli]") {
    REQUIRE(std::filesystem::exists(kDemo));
    TempDir dir("progress_cli");
    // stderr is a pipe here: plain lines, no bar
    const auto r = runLakecast("render " + kDemo + " --size 160x96 --spp 2 -o " + dir.file("a.png"),
                               /*stderrOnly=*/true);
    INFO(r.out);
    REQUIRE(r.status == 0);
    // 160 x 96 in 16-pixel tiles: 10 x 6
    CHECK(r.out.find("progress  render 100% (60/60 tiles) in ") != std::string::npos);
    CHECK(r.out.find('\r') == std::string::npos);
    CHECK(r.out.find('\033') == std::string::npos);

    const auto q =
        runLakecast("render " + kDemo + " --size 160x96 --spp 2 -q -o " + dir.file("b.png"), true);
    INFO(q.out);
    REQUIRE(q.status == 0);
    CHECK(q.out.find("progress") == std::string::npos);
    CHECK(q.out.find("render ") == std::string::npos);

    // The bar, asked for without a terminal
    ::setenv("LAKECAST_PROGRESS", "bar", 1);
    const auto b = runLakecast("render " + kDemo + " --size 160x96 -o " + dir.file("c.png"), true);
    ::unsetenv("LAKECAST_PROGRESS");
    INFO(b.out);
    REQUIRE(b.status == 0);
    CHECK(b.out.find("\r\033[Krender    [##############################] 100% (60/60 tiles)") !=
          std::string::npos);

    // histogram over the series: one unit per time step
    const auto h = runLakecast("histogram " + kDemo + " -o " + dir.file("h.png"), true);
    INFO(h.out);
    REQUIRE(h.status == 0);
    CHECK(h.out.find("progress  histogram 100% (") != std::string::npos);
    CHECK(h.out.find(" time steps) in ") != std::string::npos);
    const auto hq = runLakecast("histogram " + kDemo + " -q -o " + dir.file("h2.png"), true);
    INFO(hq.out);
    REQUIRE(hq.status == 0);
    CHECK(hq.out.empty());

    // An error on the way: no final progress line before the message
    const auto e = runLakecast("histogram " + kDemo + " --var nosuch -o " + dir.file("e.png"));
    CHECK(e.status == 2);
    CHECK(e.out.find("progress") == std::string::npos);
}

TEST_CASE("Progress: a movie's frames as a bar or log lines, nothing when silenced",
          "[progress][movie]") {
    // A log: the last frame always gets its line, then the summary
    std::ostringstream log;
    {
        lakecast::MovieProgress p(3, &log, /*tty=*/false);
        for (int f = 0; f < 3; ++f) p.frameDone(f, 10.0, 8.0, f > 0);
        p.finish(0);
        CHECK(p.done() == 3);
    }
    INFO(log.str());
    CHECK(log.str().find("movie     frame 3/3 ") != std::string::npos);
    CHECK(log.str().find("(last: frame 2)") != std::string::npos);
    CHECK(log.str().find("summary   3 frames in ") != std::string::npos);
    CHECK(log.str().find('\r') == std::string::npos);
    // A terminal: one redrawn bar, full at the end, the line ended before the summary
    std::ostringstream tty;
    {
        lakecast::MovieProgress p(2, &tty, /*tty=*/true);
        p.frameDone(0, 5.0, 4.0, false);
        p.frameDone(1, 5.0, 4.0, true);
        p.finish(1);
    }
    INFO(tty.str());
    CHECK(tty.str().find("\r\033[K[##############################] frame 2/2") !=
          std::string::npos);
    CHECK(tty.str().find("\nsummary   2 frames") != std::string::npos);
    CHECK(tty.str().find("(1 already complete, skipped)") != std::string::npos);
    // Silenced (--quiet): no output stream, nothing printed, the counts still kept
    lakecast::MovieProgress quiet(2, nullptr, false);
    quiet.frameDone(0, 1.0, 1.0, false);
    quiet.finish(0);
    CHECK(quiet.done() == 1);
}
