// test_movie_cli.cpp -- 'lakecast movie' through the real binary on a small synthetic series:
// shards and the FrameCache change no byte, a killed run resumes to the same frames, the MP4
// is what ffprobe should see, a missing or failing ffmpeg leaves nothing behind, and the
// peak memory does not grow with the length of the series.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/movie/movie_fixture.h"
#include "tests/support/cli.h"

namespace fs = std::filesystem;
using lakecast::test::CliRun;
using lakecast::test::runLakecast;
using lakecast::test::TempDir;
using lakecast::test::writeMovieSeries;

namespace {

std::string slurp(const fs::path &p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

/// Runs a shell command line, stdout and stderr merged.
CliRun runShell(const std::string &cmd) {
    CliRun r;
    FILE *p = popen((cmd + " 2>&1").c_str(), "r");
    REQUIRE(p != nullptr);
    char buf[4096];
    while (std::fgets(buf, sizeof buf, p)) r.out += buf;
    const int st = pclose(p);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return r;
}

bool haveProgram(const std::string &name) {
    return std::system(("command -v " + name + " >/dev/null 2>&1").c_str()) == 0;
}

/// The complete frames, "frame_NNNNNN.png" (not the hidden temporaries a killed run leaves).
std::vector<std::string> frameNames(const fs::path &dir) {
    static const std::regex kFrame(R"(frame_[0-9]{6}\.png)");
    std::vector<std::string> out;
    for (const auto &e : fs::directory_iterator(dir))
        if (std::regex_match(e.path().filename().string(), kFrame))
            out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
}

/// Every frame of `a` exists in `b` with the same bytes (and the same set of frames).
void requireSameFrames(const fs::path &a, const fs::path &b, int expected) {
    const auto na = frameNames(a), nb = frameNames(b);
    REQUIRE(int(na.size()) == expected);
    REQUIRE(na == nb);
    for (const auto &n : na) {
        INFO(n);
        REQUIRE(slurp(a / n) == slurp(b / n));
    }
}

/// A small series shared by the tests (written once per process).
const std::string &series() {
    static TempDir dir("movie_series");
    static const std::string path = writeMovieSeries(dir.file("series.nc"), 24, 16, 3, 4);
    return path;
}

const std::string kMovie = " --size 64x40 --spp 2 --fps 12 ";

}  // namespace

TEST_CASE("movie: shards and the FrameCache change no byte of any frame", "[movie][cli]") {
    TempDir dir("movie_shards");
    const std::string base = "movie -q --data " + series() + kMovie + "--frames 10 ";
    const CliRun full = runLakecast(base + "-o " + dir.file("full/"));
    INFO(full.out);
    REQUIRE(full.status == 0);
    for (int i = 0; i < 3; ++i) {
        const CliRun s =
            runLakecast(base + "--shard " + std::to_string(i) + "/3 -o " + dir.file("shards/"));
        INFO(s.out);
        REQUIRE(s.status == 0);
    }
    requireSameFrames(dir.file("full"), dir.file("shards"), 10);
    // Re-tracing every frame (no FrameCache) gives the same bytes as the cached frames
    const CliRun nc = runLakecast(base + "--no-cache -o " + dir.file("nocache/"));
    REQUIRE(nc.status == 0);
    requireSameFrames(dir.file("full"), dir.file("nocache"), 10);
    // The frames differ over time (the field moves) and carry the interpolated time stamp
    CHECK(slurp(dir.file("full/frame_000000.png")) != slurp(dir.file("full/frame_000009.png")));
    const CliRun dump = runLakecast(base + "--dump-scene");
    INFO(dump.out);
    CHECK(dump.out.find("camera path: fixed") != std::string::npos);
    // 4 steps 6 h apart in 10 frames: frame 1 at 2 h
    CHECK(dump.out.find("2020-07-01T02:00:00Z") != std::string::npos);
}

TEST_CASE("movie: a run killed mid-way resumes to the frames of an uninterrupted run",
          "[movie][cli]") {
    TempDir dir("movie_resume");
    const int frames = 48;
    const std::string args =
        "movie -q --data " + series() + kMovie + "--frames " + std::to_string(frames) + " ";
    const CliRun whole = runLakecast(args + "-o " + dir.file("whole/"));
    REQUIRE(whole.status == 0);

    // Start a run, SIGKILL it once a few frames are complete
    const fs::path killed = dir.file("killed");
    const std::string cmd = std::string("exec \"") + LAKECAST_BINARY_PATH + "\" " + args + "-o " +
                            killed.string() + "/ >/dev/null 2>&1";
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char *>(nullptr));
        _exit(127);
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (!fs::exists(killed / "frame_000003.png") && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::microseconds(500));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    REQUIRE(WIFSIGNALED(status));
    const int before = int(frameNames(killed).size());
    INFO("complete frames when killed: " << before);
    REQUIRE(before >= 4);
    REQUIRE(before < frames);  // it was killed mid-way
    // Every frame under its final name is complete: it equals the uninterrupted run's
    for (const auto &n : frameNames(killed))
        REQUIRE(slurp(killed / n) == slurp(dir.file("whole/" + n)));

    // A temporary the SIGKILL may have left, made certain: one for the first missing frame
    int missing = 0;
    while (fs::exists(killed / ("frame_" + std::string(6 - std::to_string(missing).size(), '0') +
                                std::to_string(missing) + ".png")))
        ++missing;
    {
        char stale[64];
        std::snprintf(stale, sizeof stale, ".frame_%06d.Ab12Cd.png", missing);
        std::ofstream(killed / stale) << "half a PNG";
    }
    const CliRun resumed = runLakecast(args + "--resume -o " + killed.string() + "/");
    INFO(resumed.out);
    REQUIRE(resumed.status == 0);
    requireSameFrames(dir.file("whole"), killed, frames);
    // ...and no partial frame (a temporary the SIGKILL left) remains in the folder
    for (const auto &e : fs::directory_iterator(killed))
        CHECK(e.path().filename().string().rfind(".frame_", 0) != 0);

    // A second --resume has nothing left to do; a different movie cannot resume here
    const CliRun again =
        runLakecast("movie --data " + series() + kMovie + "--frames " + std::to_string(frames) +
                    " --resume -o " + killed.string() + "/");
    CHECK(again.status == 0);
    CHECK(again.out.find("0 frames to render (" + std::to_string(frames) + " already complete)") !=
          std::string::npos);
    const CliRun other = runLakecast("movie -q --data " + series() + kMovie +
                                     "--frames 5 --resume -o " + killed.string() + "/");
    CHECK(other.status == 2);
    CHECK(other.out.find("different movie") != std::string::npos);
}

TEST_CASE("movie: the MP4 is H.264 yuv420p with the frames and rate asked for", "[movie][cli]") {
    if (!haveProgram("ffmpeg") || !haveProgram("ffprobe")) {
        WARN("skipped: ffmpeg / ffprobe not installed");
        return;
    }
    TempDir dir("movie_mp4");
    const std::string mp4 = dir.file("m.mp4");
    const CliRun r = runLakecast("movie -q --data " + series() +
                                 " --size 65x41 --frames 10 --fps 8 --steps 1:3 -o " + mp4);
    INFO(r.out);
    REQUIRE(r.status == 0);
    const CliRun probe = runShell(
        "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
        "stream=codec_name,pix_fmt,width,height,r_frame_rate,nb_read_frames,color_space,"
        "color_primaries,color_transfer -of default=nw=1 " +
        mp4);
    INFO(probe.out);
    REQUIRE(probe.status == 0);
    CHECK(probe.out.find("codec_name=h264") != std::string::npos);
    CHECK(probe.out.find("pix_fmt=yuv420p") != std::string::npos);
    CHECK(probe.out.find("width=64") != std::string::npos);  // even: 65x41 -> 64x40
    CHECK(probe.out.find("height=40") != std::string::npos);
    CHECK(probe.out.find("r_frame_rate=8/1") != std::string::npos);
    CHECK(probe.out.find("nb_read_frames=10") != std::string::npos);
    CHECK(probe.out.find("color_space=bt709") != std::string::npos);
    CHECK(probe.out.find("color_primaries=bt709") != std::string::npos);
    // Only the movie is left in the folder (no temporary files)
    int entries = 0;
    for (const auto &e : fs::directory_iterator(dir.path)) {
        (void)e;
        ++entries;
    }
    CHECK(entries == 1);

    // --encode of a frame folder gives the same movie as encoding directly
    const CliRun frames =
        runLakecast("movie -q --data " + series() +
                    " --size 65x41 --frames 10 --fps 8 --steps 1:3 -o " + dir.file("frames/"));
    REQUIRE(frames.status == 0);
    const CliRun enc =
        runLakecast("movie -q --encode " + dir.file("frames/") + " -o " + dir.file("e.mp4"));
    INFO(enc.out);
    REQUIRE(enc.status == 0);
    const CliRun a = runShell("ffmpeg -v error -i " + mp4 + " -f framemd5 -");
    const CliRun b = runShell("ffmpeg -v error -i " + dir.file("e.mp4") + " -f framemd5 -");
    REQUIRE(a.status == 0);
    CHECK(a.out == b.out);
}

TEST_CASE("movie: no ffmpeg, a failing ffmpeg and bad flags: exit 2 and no output file",
          "[movie][cli]") {
    TempDir dir("movie_errors");
    const std::string mp4 = dir.file("out.mp4");
    auto nothingLeft = [&] {
        for (const auto &e : fs::directory_iterator(dir.path)) {
            const std::string n = e.path().filename().string();
            if (n != "fakeff" && n != "frames") FAIL("left behind: " << n);
        }
    };
    SECTION("ffmpeg not on PATH") {
        const CliRun r =
            runShell("PATH=/nonexistent \"" + std::string(LAKECAST_BINARY_PATH) +
                     "\" movie -q --data " + series() + " --size 32x20 --frames 3 -o " + mp4);
        INFO(r.out);
        CHECK(r.status == 2);
        CHECK(r.out.find("lakecast: error: movie: cannot run 'ffmpeg'") != std::string::npos);
        CHECK(r.out.find("apt-get install ffmpeg") != std::string::npos);
        CHECK_FALSE(fs::exists(mp4));
        nothingLeft();
    }
    SECTION("ffmpeg fails: its stderr is in the message") {
        const std::string fake = dir.file("fakeff");
        std::ofstream(fake) << "#!/bin/sh\necho 'Unknown encoder libx264' >&2\nexit 1\n";
        fs::permissions(fake, fs::perms::owner_all);
        const CliRun r = runLakecast("movie -q --data " + series() +
                                     " --size 32x20 --frames 3 --ffmpeg " + fake + " -o " + mp4);
        INFO(r.out);
        CHECK(r.status == 2);
        CHECK(r.out.find("ffmpeg failed (exit status 1)") != std::string::npos);
        CHECK(r.out.find("Unknown encoder libx264") != std::string::npos);
        CHECK_FALSE(fs::exists(mp4));
        nothingLeft();
    }
    SECTION("bad flags") {
        const std::string d = "movie -q --data " + series() + " --size 32x20 ";
        auto bad = [&](const std::string &args, const std::string &needle) {
            const CliRun r = runLakecast(d + args);
            INFO(args << "\n" << r.out);
            CHECK(r.status == 2);
            CHECK(r.out.find(needle) != std::string::npos);
        };
        bad("-o " + dir.file("x.png"), "a movie is written as .mp4 or into a frame folder");
        bad("--shard 3/3 -o " + dir.file("frames/"), "--shard: expected I/N");
        bad("--shard 0/2 -o " + mp4, "renders into a frame folder");
        bad("--resume -o " + mp4, "renders into a frame folder");
        bad("--steps 2:9 -o " + mp4, "--steps: expected A:B");
        CHECK_FALSE(fs::exists(mp4));
        // --encode of an incomplete folder names the missing frames
        const CliRun part = runLakecast(d + "--frames 4 --shard 0/2 -o " + dir.file("frames/"));
        REQUIRE(part.status == 0);
        const CliRun enc = runLakecast("movie -q --encode " + dir.file("frames/") + " -o " + mp4);
        INFO(enc.out);
        CHECK(enc.status == 2);
        CHECK(enc.out.find("2 of 4 frames missing (1, 3)") != std::string::npos);
        CHECK_FALSE(fs::exists(mp4));
    }
}

TEST_CASE("movie: keyframes and orbits in the resolved scene", "[movie][cli]") {
    TempDir dir("movie_path");
    const std::string scene = dir.file("scene.toml");
    std::ofstream(scene) << "[data]\nfile = \"" << series()
                         << "\"\n[movie]\nframes = 9\nfps = 4\n"
                            "[[camera.keyframe]]\nframe = 0\nposition = [0, -3000, 1500]\n"
                            "target = [0, 0, 0]\n"
                            "[[camera.keyframe]]\ntime = 2\nposition = [3000, 0, 1500]\n"
                            "target = [0, 0, 0]\nfov = 50\n";
    const CliRun r = runLakecast("movie " + scene + " --dump-scene");
    INFO(r.out);
    REQUIRE(r.status == 0);
    CHECK(r.out.find("camera path: keyframes") != std::string::npos);
    CHECK(r.out.find("[[camera.keyframe]]") != std::string::npos);
    // frame 0 and frame 8 (time 2 s at 4 fps) sit on the keyframes
    CHECK(std::regex_search(r.out, std::regex(R"(#\s+0\s.*\[0, -3000, 1500\].*35\.00)")));
    CHECK(std::regex_search(r.out, std::regex(R"(#\s+8\s.*\[3000, 0, 1500\].*50\.00)")));
    const CliRun orbit = runLakecast("movie " + scene + " --orbit 90 --dump-scene");
    CHECK(orbit.status == 2);  // keyframes and an orbit exclude each other
    const CliRun o2 =
        runLakecast("movie --data " + series() + " --orbit 180 --frames 3 --dump-scene");
    INFO(o2.out);
    CHECK(o2.status == 0);
    CHECK(o2.out.find("camera path: orbit, 180 degrees") != std::string::npos);
}

TEST_CASE("movie: peak memory does not grow with the length of the series", "[movie][cli]") {
    // 64 x 48 x 4 voxels = 48 KiB per step: holding the 500-step series would take 24 MiB,
    // holding 450 more steps than the 50-step run 21 MiB. The bound below is 6 MiB.
    TempDir dir("movie_memory");
    auto peakMiB = [&](int steps) {
        const std::string nc =
            writeMovieSeries(dir.file("s" + std::to_string(steps) + ".nc"), 64, 48, 4, steps, 1.0);
        const CliRun r =
            runLakecast("movie --data " + nc + " --size 16x12 --frames " + std::to_string(steps) +
                            " --no-colour-bar --no-timestamp --no-scale-bar -o " +
                            dir.file("f" + std::to_string(steps) + "/"),
                        true);
        INFO(r.out);
        REQUIRE(r.status == 0);
        std::smatch m;
        REQUIRE(std::regex_search(r.out, m, std::regex(R"(memory    peak ([0-9.]+) MiB)")));
        CHECK(r.out.find(std::to_string(steps) + " time steps read") != std::string::npos);
        return std::stod(m[1]);
    };
    const double p50 = peakMiB(50), p500 = peakMiB(500);
    INFO("peak RSS: 50 steps " << p50 << " MiB, 500 steps " << p500 << " MiB");
    CHECK(p500 - p50 < 6.0);
}
