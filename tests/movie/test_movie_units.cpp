// test_movie_units.cpp -- the movie's pieces in-process: frame times, temporal interpolation
// and its blank policy, camera paths, movie settings, frame folders and the RGB conversion.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <limits>
#include <random>

#include "geometry/error.h"
#include "render/image_io.h"
#include "src/movie/camera_path.h"
#include "src/movie/encoder.h"
#include "src/movie/frame_store.h"
#include "src/movie/movie_settings.h"
#include "src/movie/time_interp.h"
#include "src/scene.h"
#include "tests/io/nc_fixture.h"

using namespace lakecast;
using lakecast::test::TempDir;

namespace {
const float kBlank = std::numeric_limits<float>::quiet_NaN();
}

TEST_CASE("temporal interpolation is exact at the steps and linear between", "[movie]") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> U(-50.f, 50.f);
    std::vector<float> a(257), b(257), out;
    for (std::size_t i = 0; i < a.size(); ++i) {
        a[i] = U(rng);
        b[i] = U(rng);
    }
    blendSteps(a, b, 0.0, out);
    CHECK(out == a);
    blendSteps(a, b, 1.0, out);
    CHECK(out == b);
    for (double w : {0.1, 0.25, 0.5, 0.9}) {
        blendSteps(a, b, w, out);
        for (std::size_t i = 0; i < a.size(); ++i) {
            CAPTURE(w, i);
            REQUIRE(out[i] == Approx((1 - w) * a[i] + w * b[i]).margin(1e-4));
        }
    }
    // Linear in w: the midpoint of w1, w2 is the mean of their fields
    std::vector<float> o1, o2, om;
    blendSteps(a, b, 0.2, o1);
    blendSteps(a, b, 0.6, o2);
    blendSteps(a, b, 0.4, om);
    for (std::size_t i = 0; i < a.size(); ++i)
        REQUIRE(om[i] == Approx(0.5 * (o1[i] + o2[i])).margin(1e-4));
}

TEST_CASE("temporal interpolation: a voxel blank in one step takes the nearer step", "[movie]") {
    const std::vector<float> a = {1.f, kBlank, 3.f, kBlank};
    const std::vector<float> b = {kBlank, 2.f, 5.f, kBlank};
    std::vector<float> out;
    blendSteps(a, b, 0.3, out);  // nearer to a
    CHECK(out[0] == 1.f);
    CHECK(std::isnan(out[1]));
    CHECK(out[2] == Approx(3.6f));
    CHECK(std::isnan(out[3]));
    blendSteps(a, b, 0.5, out);  // a tie goes to the later step
    CHECK(std::isnan(out[0]));
    CHECK(out[1] == 2.f);
    blendSteps(a, b, 0.7, out);
    CHECK(std::isnan(out[0]));
    CHECK(out[1] == 2.f);
    CHECK(out[2] == Approx(4.4f));
    // The steps themselves, blanks included
    blendSteps(a, b, 0.0, out);
    CHECK(out[0] == 1.f);
    CHECK(std::isnan(out[1]));
    blendSteps(a, b, 1.0, out);
    CHECK(std::isnan(out[0]));
    CHECK(out[1] == 2.f);
}

TEST_CASE("frame times: steps hit exactly, frames evenly spaced in model time", "[movie]") {
    SECTION("one frame per step lands on every step") {
        const std::vector<double> t = {0, 24, 48, 72};
        const auto f = frameTimes(t, 0, 3, 4);
        for (int i = 0; i < 4; ++i) {
            CAPTURE(i, f[i]);
            CHECK(f[i].exactStep());
            CHECK(f[i].exactIndex() == i);
            CHECK(f[i].timeValue == t[i]);
        }
    }
    SECTION("uneven steps: frames keep a steady pace in time") {
        const std::vector<double> t = {0, 10, 40};
        const auto f = frameTimes(t, 0, 2, 5);  // frame times 0, 10, 20, 30, 40
        CHECK(f[1].exactStep());
        CHECK(f[1].exactIndex() == 1);
        CHECK(f[2].a == 1);
        CHECK(f[2].b == 2);
        CHECK(f[2].w == Approx(1.0 / 3.0));
        CHECK(f[2].timeValue == Approx(20.0));
        CHECK(f[3].w == Approx(2.0 / 3.0));
        CHECK(f[4].exactIndex() == 2);
    }
    SECTION("a sub-range and more frames than steps") {
        const std::vector<double> t = {0, 6, 12, 18, 24};
        const auto f = frameTimes(t, 1, 3, 9);  // 6 .. 18 in 1.5 h
        CHECK(f.front().exactIndex() == 1);
        CHECK(f.back().exactIndex() == 3);
        CHECK(f[4].exactIndex() == 2);
        CHECK(f[1].a == 1);
        CHECK(f[1].w == Approx(0.25));
        CHECK(f[1].timeValue == Approx(7.5));
    }
    SECTION("a time axis that does not increase falls back to the step index") {
        const std::vector<double> t = {0, 0, 0};
        const auto f = frameTimes(t, 0, 2, 5);
        CHECK(f[1].a == 0);
        CHECK(f[1].w == Approx(0.5));
        CHECK(f[2].exactIndex() == 1);
    }
    SECTION("one frame, one step, bad ranges") {
        const std::vector<double> t = {0, 1, 2};
        CHECK(frameTimes(t, 1, 1, 3)[2].exactIndex() == 1);
        CHECK(frameTimes(t, 0, 2, 1)[0].exactIndex() == 0);
        CHECK_THROWS_AS(frameTimes(t, 2, 1, 3), Error);
        CHECK_THROWS_AS(frameTimes(t, 0, 3, 3), Error);
        CHECK_THROWS_AS(frameTimes(t, 0, 2, 0), Error);
    }
}

TEST_CASE("Hermite spline through keyframes: exact at keys, linear motion exact, C1", "[movie]") {
    const std::vector<double> x = {0, 10, 25, 40};
    const std::vector<double> y = {1, 5, -2, 3};
    for (std::size_t i = 0; i < x.size(); ++i) CHECK(hermiteSpline(x, y, x[i]) == Approx(y[i]));
    CHECK(hermiteSpline(x, y, -5) == 1);  // holds before the first
    CHECK(hermiteSpline(x, y, 99) == 3);  // and after the last
    // Velocity is continuous at the interior knots
    for (double k : {10.0, 25.0}) {
        const double e = 1e-4;
        const double left = (hermiteSpline(x, y, k) - hermiteSpline(x, y, k - e)) / e;
        const double right = (hermiteSpline(x, y, k + e) - hermiteSpline(x, y, k)) / e;
        CAPTURE(k);
        CHECK(left == Approx(right).margin(1e-2));
    }
    // A linear motion on uneven knots is reproduced exactly
    std::vector<double> lin;
    for (double v : x) lin.push_back(3.0 - 0.5 * v);
    for (double at = 0; at <= 40; at += 1.7)
        CHECK(hermiteSpline(x, lin, at) == Approx(3.0 - 0.5 * at));
}

TEST_CASE("camera paths: fixed, orbit about the lake, keyframes", "[movie]") {
    Camera base;
    base.position = {100.f, -500.f, 300.f};
    base.target = {20.f, 10.f, -5.f};
    const glm::vec3 pivot(0.f, 0.f, -5.f);
    SECTION("fixed") {
        const CameraPath p = CameraPath::fixed(base);
        CHECK(p.isFixed());
        CHECK(p.at(17).position == base.position);
    }
    SECTION("orbit keeps height and distance to the axis, ends at the angle") {
        const CameraPath p = CameraPath::orbit(base, pivot, 90.0, 11);
        CHECK_FALSE(p.isFixed());
        const Camera c0 = p.at(0), c10 = p.at(10);
        CHECK(c0.position.x == Approx(base.position.x));
        CHECK(c0.position.y == Approx(base.position.y));
        const float r0 = glm::length(glm::vec2(base.position.x, base.position.y));
        for (int f = 0; f <= 10; ++f) {
            const Camera c = p.at(f);
            CHECK(c.position.z == base.position.z);
            CHECK(glm::length(glm::vec2(c.position.x, c.position.y)) == Approx(r0));
        }
        // 90 degrees counter-clockwise: (x, y) -> (-y, x)
        CHECK(c10.position.x == Approx(-base.position.y));
        CHECK(c10.position.y == Approx(base.position.x));
        CHECK(c10.target.x == Approx(-base.target.y));
    }
    SECTION("a whole turn loops seamlessly") {
        const CameraPath p = CameraPath::orbit(base, pivot, 360.0, 8);
        const Camera c7 = p.at(7), c8 = p.at(8);
        CHECK(c8.position.x == Approx(base.position.x).margin(1e-3));  // frame N = frame 0
        CHECK(glm::length(c7.position - base.position) > 1.f);
    }
    SECTION("keyframes pass through every key and hold outside") {
        std::vector<ResolvedKeyframe> keys(3);
        keys[0] = {0.0, {0, -100, 50}, {0, 0, 0}, 30.f};
        keys[1] = {12.0, {100, 0, 50}, {10, 0, 0}, 40.f};
        keys[2] = {30.0, {0, 100, 80}, {0, 10, 0}, 35.f};
        const CameraPath p = CameraPath::keyframes(base, keys);
        for (const auto &k : keys) {
            const Camera c = p.at(int(k.frame));
            CHECK(glm::length(c.position - k.position) < 1e-3f);
            CHECK(glm::length(c.target - k.target) < 1e-3f);
            CHECK(c.fovDegrees == Approx(k.fovDegrees));
        }
        CHECK(glm::length(p.at(40).position - keys[2].position) < 1e-3f);
        keys[1].frame = 0.0;
        CHECK_THROWS_AS(CameraPath::keyframes(base, keys), Error);
    }
}

TEST_CASE("movie settings: [movie] and [[camera.keyframe]] in the scene file", "[movie]") {
    TempDir dir("movie_settings");
    const std::string p = dir.file("scene.toml");
    {
        std::ofstream f(p);
        f << "[render]\nwidth = 320\nheight = 180\n[movie]\nfps = 12\nduration = 3\nsteps = "
             "\"1:5\"\n"
             "[[camera.keyframe]]\nframe = 0\nposition = [0, -100, 50]\ntarget = [0, 0, 0]\n"
             "[[camera.keyframe]]\ntime = 2.5\nview = \"south\"\nfov = 40\n";
    }
    const MovieSettings m = loadMovieSettings(p);
    CHECK(m.fps == 12.0);
    REQUIRE(m.duration);
    CHECK(*m.duration == 3.0);
    CHECK(m.steps == "1:5");
    REQUIRE(m.keyframes.size() == 2);
    CHECK(*m.keyframes[0].frame == 0.0);
    CHECK(m.keyframes[0].position->y == -100.f);
    CHECK(*m.keyframes[1].time == 2.5);
    CHECK(m.keyframes[1].view == "south");
    CHECK(resolveFrameCount(m, 5) == 36);
    // The still-image scene loader accepts the file (movie keys are the movie's)
    const SceneConfig s = loadSceneFile(p);
    CHECK(s.width == 320);

    int a = -1, b = -1;
    parseStepRange("2:4", 8, a, b);
    CHECK((a == 2 && b == 4));
    parseStepRange("", 8, a, b);
    CHECK((a == 0 && b == 7));
    parseStepRange("3", 8, a, b);
    CHECK((a == 3 && b == 3));
    CHECK_THROWS_AS(parseStepRange("5:2", 8, a, b), Error);
    CHECK_THROWS_AS(parseStepRange("0:8", 8, a, b), Error);
    CHECK_THROWS_AS(parseStepRange("x", 8, a, b), Error);

    MovieSettings d;
    CHECK(resolveFrameCount(d, 8) == 85);  // half a second per step interval at 24 fps
    d.frames = 10;
    CHECK(resolveFrameCount(d, 8) == 10);
    d.duration = 2.0;
    CHECK_THROWS_AS(validateMovieSettings(d), Error);

    auto bad = [&](const std::string &text, const std::string &needle) {
        std::ofstream(p) << text;
        try {
            loadMovieSettings(p);
            FAIL("no error for: " << text);
        } catch (const Error &e) {
            CAPTURE(e.what());
            CHECK(std::string(e.what()).find(needle) != std::string::npos);
        }
    };
    bad("[movie]\nfsp = 3\n", "unknown key 'movie.fsp'");
    bad("[[camera.keyframe]]\nposition = [0, 0, 1]\ntarget = [0, 0, 0]\n", "exactly one of");
    bad("[[camera.keyframe]]\nframe = 1\nposition = [0, 0, 1]\n", "together");
    bad("[[camera.keyframe]]\nframe = 1\n", "named 'view'");
    bad("[movie]\nframes = \"ten\"\n", "expected an integer");
}

TEST_CASE("frame folders: manifest round trip, atomic frames, RGB as the encoder gets it",
          "[movie]") {
    TempDir dir("movie_frames");
    const FrameFolder folder(dir.file("frames/"));
    CHECK_FALSE(folder.hasManifest());
    CHECK_THROWS_AS(folder.readManifest(), Error);
    FrameManifest m;
    m.frames = 7;
    m.fps = 23.976;
    m.width = 5;
    m.height = 3;
    m.format = "png";
    m.key = hashText("scene");
    m.description = "a \"quoted\" movie";
    folder.writeManifest(m);
    const FrameManifest r = folder.readManifest();
    CHECK(r.frames == 7);
    CHECK(r.fps == 23.976);
    CHECK(r.key == m.key);
    CHECK(r.description == m.description);
    CHECK(hashText("scene") != hashText("scene2"));

    // A frame with opaque and translucent pixels: the PNG read back gives the bytes the
    // direct path gives ffmpeg
    Framebuffer fb(5, 3);
    for (int i = 0; i < 15; ++i) {
        const float a = i % 3 == 0 ? 1.f : 0.1f * float(i % 7);
        fb.rgba[i] = glm::vec4(0.07f * float(i % 5) * a, 0.5f * a, 0.9f * a * float(i % 2), a);
    }
    CHECK_FALSE(folder.hasFrame(2, "png"));
    folder.writeFrame(2, "png", fb, {});
    CHECK(folder.hasFrame(2, "png"));
    std::vector<std::uint8_t> direct, fromPng;
    framebufferToRgb8(fb, direct);
    folder.readFrameRgb8(2, "png", 5, 3, fromPng);
    CHECK(direct == fromPng);
    folder.writeFrame(3, "exr", fb, {});
    std::vector<std::uint8_t> fromExr;
    folder.readFrameRgb8(3, "exr", 5, 3, fromExr);
    CHECK(direct == fromExr);
    CHECK_THROWS_AS(folder.readFrameRgb8(2, "png", 6, 3, fromPng), Error);
    CHECK_THROWS_AS(folder.readFrameRgb8(4, "png", 5, 3, fromPng), Error);
    // No temporary files are left next to the frames
    for (const auto &e : std::filesystem::directory_iterator(folder.path()))
        CHECK(e.path().filename().string()[0] != '.');
}
