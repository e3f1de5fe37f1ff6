#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "geometry/embree_device.h"
#include "geometry/error.h"
#include "geometry/shell_builder.h"
#include "geometry/shell_scene.h"
#include "render/image_io.h"
#include "render/render_frame.h"
#include "render/volume.h"
#include "tests/geometry/shell_fixtures.h"
#include "tests/support/render_fixtures.h"

using namespace lakecast;
namespace fs = std::filesystem;

namespace {

/// The golden-image lake: a bowl with an island and a plume-like field.
struct GoldenScene {
    GridGeometry grid = test::islandLake(40, 28, 5, 40.f, 5.f);
    Volume volume{grid, 40.f};
    TfTable tf;
    GoldenScene() {
        volume.setValues(test::fillValues(grid, [](int i, int j, int k) {
            const float u = float(i) / 40.f, v = float(j) / 28.f;
            return std::exp(-8.f * ((u - 0.3f) * (u - 0.3f) + (v - 0.5f) * (v - 0.5f))) *
                       (1.f - 0.15f * k) +
                   0.1f * std::sin(9.f * u);
        }));
        tf = test::rampTf(-0.1f, 1.1f, volume.smallestSpacing(), std::log(4.f) / 5.f);
    }
};

/// The golden scene's volume with other values: another time step of the same grid.
Volume otherTimeStep(const GoldenScene &scene) {
    Volume next = scene.volume;
    next.setValues(test::fillValues(scene.grid, [](int i, int j, int k) {
        return 0.5f + 0.4f * std::sin(0.3f * float(i + j + k));
    }));
    return next;
}

/// The volume's grid box as a shell: bed below, water surface on top, walls around.
ShellMesh boxShell(const Volume &volume) {
    ShellMesh mesh = test::unitCube();
    const Bounds3 b = volume.renderBounds();
    for (glm::vec3 &v : mesh.vertices) v = b.lo + v * (b.hi - b.lo);
    mesh.surface[0] = mesh.surface[1] = Surface::Bed;
    mesh.surface[2] = mesh.surface[3] = Surface::WaterSurface;
    return mesh;
}

/// Renders, writes the PNG, compares it with data/test/golden/<name>.png: at most 1 % of the
/// pixels may differ by more than 3/255 in any channel. LAKECAST_UPDATE_GOLDEN=1 rewrites the
/// reference instead; a failure writes <name>.diff.png (|difference| x 8) next to the render.
void checkGolden(const std::string &name, const Framebuffer &fb) {
    const fs::path golden = fs::path(LAKECAST_SOURCE_DIR) / "data/test/golden" / (name + ".png");
    const fs::path outDir = fs::temp_directory_path() / "lakecast_golden";
    fs::create_directories(outDir);
    const fs::path rendered = outDir / (name + ".png");
    writeImage(rendered.string(), fb);
    const char *update = std::getenv("LAKECAST_UPDATE_GOLDEN");
    if (update && std::string(update) == "1") {
        fs::create_directories(golden.parent_path());
        fs::copy_file(rendered, golden, fs::copy_options::overwrite_existing);
        WARN("updated golden image " << golden);
        return;
    }
    REQUIRE(fs::exists(golden));
    OIIO::ImageBuf a(rendered.string()), b(golden.string());
    REQUIRE(a.read(0, 0, true, OIIO::TypeDesc::FLOAT));
    REQUIRE(b.read(0, 0, true, OIIO::TypeDesc::FLOAT));
    REQUIRE(a.spec().width == b.spec().width);
    REQUIRE(a.spec().height == b.spec().height);
    const float failThreshold = 3.f / 255.f;
    const auto cmp = OIIO::ImageBufAlgo::compare(a, b, failThreshold, failThreshold);
    const double badFraction =
        double(cmp.nfail) / double(std::size_t(a.spec().width) * a.spec().height);
    INFO(name << ": " << cmp.nfail << " pixels over " << failThreshold << ", max error "
              << cmp.maxerror << " at (" << cmp.maxx << ", " << cmp.maxy << ")");
    if (badFraction > 0.01) {
        OIIO::ImageBuf diff = OIIO::ImageBufAlgo::absdiff(a, b);
        diff = OIIO::ImageBufAlgo::mul(diff, 8.f);
        const fs::path diffPath = outDir / (name + ".diff.png");
        diff.write(diffPath.string());
        INFO("diff image: " << diffPath);
        CHECK(badFraction <= 0.01);
    } else {
        SUCCEED();
    }
}

}  // namespace

TEST_CASE("golden: oblique island lake with bed, contours and depth tint", "[render][golden]") {
    GoldenScene scene;
    RenderSettings s;
    s.width = 64;
    s.height = 48;
    s.spp = 4;
    s.contourInterval = 1.f;
    s.bedTintLinear = {{0.6f, 0.55f, 0.4f}, {0.35f, 0.4f, 0.35f}, {0.15f, 0.2f, 0.3f}};
    const Camera cam = namedView("oblique", scene.volume.renderBounds(), 64.f / 48.f);
    checkGolden("island_oblique", renderFrame(scene.volume, scene.tf, nullptr, cam, s));
}

TEST_CASE("golden: top view with shading and the water surface", "[render][golden]") {
    GoldenScene scene;
    RenderSettings s;
    s.width = 64;
    s.height = 48;
    s.shading = true;
    s.drawWaterSurface = true;
    s.waterSurfaceAlpha = 0.15f;
    s.waterSurfaceMaxDeltaE = 0.f;  // the plain blend (test_water_surface.cpp: the bound)
    s.transparentBackground = true;
    const Camera cam = namedView("top", scene.volume.renderBounds(), 64.f / 48.f);
    checkGolden("island_top", renderFrame(scene.volume, scene.tf, nullptr, cam, s));
}

TEST_CASE("renderFrame is deterministic for a seed and the marchers agree", "[render]") {
    GoldenScene scene;
    RenderSettings s;
    s.width = 48;
    s.height = 32;
    s.spp = 3;
    s.seed = 42;
    const Camera cam = namedView("south", scene.volume.renderBounds(), 1.5f);
    RenderStats st;
    const Framebuffer a = renderFrame(scene.volume, scene.tf, nullptr, cam, s, &st);
    const Framebuffer b = renderFrame(scene.volume, scene.tf, nullptr, cam, s);
    CHECK(a.rgba == b.rgba);
    CHECK(st.rays <= std::uint64_t(48 * 32 * 3));  // the pixels that can see the box
    CHECK(st.rays >= st.raysInWater);
    CHECK(st.raysInWater > 0u);
    CHECK(st.samples > st.raysInWater);
    s.seed = 43;
    const Framebuffer c = renderFrame(scene.volume, scene.tf, nullptr, cam, s);
    CHECK(a.rgba != c.rgba);
    s.seed = 42;
    s.marcher = RenderSettings::Marcher::Scalar;
    const Framebuffer d = renderFrame(scene.volume, scene.tf, nullptr, cam, s);
    float maxDiff = 0.f;
    for (std::size_t i = 0; i < a.rgba.size(); ++i)
        for (int ch = 0; ch < 4; ++ch)
            maxDiff = std::max(maxDiff, std::abs(a.rgba[i][ch] - d.rgba[i][ch]));
    CHECK(maxDiff <= detail::kSimdTolerance);
}

TEST_CASE("renderFrame refuses bad settings", "[render]") {
    GoldenScene scene;
    const Camera cam = namedView("top", scene.volume.renderBounds(), 1.f);
    RenderSettings s;
    s.width = 0;
    CHECK_THROWS_AS(renderFrame(scene.volume, scene.tf, nullptr, cam, s), Error);
    s = RenderSettings{};
    s.spp = 0;
    CHECK_THROWS_AS(renderFrame(scene.volume, scene.tf, nullptr, cam, s), Error);
    s = RenderSettings{};
    s.stepFactor = -1.f;
    CHECK_THROWS_AS(renderFrame(scene.volume, scene.tf, nullptr, cam, s), Error);
    Volume empty(scene.grid, 10.f);
    CHECK_THROWS_AS(renderFrame(empty, scene.tf, nullptr, cam, RenderSettings{}), Error);
}

TEST_CASE("a FrameCache reuses the rays across time steps and notices a new camera", "[render]") {
    GoldenScene scene;
    RenderSettings s;
    s.width = 40;
    s.height = 30;
    s.spp = 2;
    const Camera cam = namedView("oblique", scene.volume.renderBounds(), 4.f / 3.f);
    FrameCache cache;
    CHECK(!cache.valid());
    RenderStats st;
    const Framebuffer first = renderFrame(scene.volume, scene.tf, nullptr, cam, s, &st, &cache);
    CHECK(cache.valid());
    CHECK(!st.cachedRays);
    CHECK(cache.memoryBytes() > 0u);
    // Another time step through the cache equals a render without it
    const Volume next = otherTimeStep(scene);
    const Framebuffer viaCache = renderFrame(next, scene.tf, nullptr, cam, s, &st, &cache);
    CHECK(st.cachedRays);
    CHECK(st.intervalMs == 0.0);
    const Framebuffer direct = renderFrame(next, scene.tf, nullptr, cam, s);
    CHECK(viaCache.rgba == direct.rgba);
    CHECK(viaCache.rgba != first.rgba);
    // A moved camera rebuilds the cache
    Camera moved = cam;
    moved.position.z *= 1.1f;
    const Framebuffer m1 = renderFrame(next, scene.tf, nullptr, moved, s, &st, &cache);
    CHECK(!st.cachedRays);
    CHECK(m1.rgba == renderFrame(next, scene.tf, nullptr, moved, s).rgba);
}

TEST_CASE("with a shell, nothing outside it contributes and the medium is exact inside",
          "[render][embree]") {
    // Grid box [0, 400]^2 x [-60, 0]; the shell is a smaller box inside it.
    const GridGeometry g = test::boxLake(8, 8, 4, 50.f, 6.f);
    Volume vol(g, 10.f);
    vol.setValues(test::fillValues(g, [](int, int, int) { return 0.5f; }));
    const float alpha = 0.25f;
    const TfTable tf = test::constantTf(alpha, glm::vec3(0.3f, 0.5f, 0.7f), vol.smallestSpacing());
    ShellMesh mesh = test::unitCube();
    const glm::vec3 lo(110.f, 90.f, -60.f), hi(290.f, 330.f, 0.f);
    for (glm::vec3 &v : mesh.vertices) v = lo + v * (hi - lo);
    mesh.surface[0] = mesh.surface[1] = Surface::Bed;           // z = 0 face of the cube
    mesh.surface[2] = mesh.surface[3] = Surface::WaterSurface;  // z = 1 face
    mesh.exaggeration = 10.f;
    const EmbreeDevice device;
    const ShellScene shell(device, mesh);
    const Camera top = namedView("top", vol.renderBounds(), 1.f);
    RenderSettings s;
    s.width = s.height = 48;
    s.transparentBackground = true;
    s.drawBed = s.drawWalls = false;
    s.earlyExit = 1.f;
    const float expected = 1.f - std::pow(1.f - alpha, 60.f / vol.smallestSpacing());
    for (auto marcher : {RenderSettings::Marcher::Scalar, RenderSettings::Marcher::Simd}) {
        s.marcher = marcher;
        RenderStats st;
        const Framebuffer fb = renderFrame(vol, tf, &shell, top, s, &st);
        CHECK(st.raysInWater > 0u);
        const CameraRays rays(top, s.width, s.height);
        int inside = 0, outside = 0;
        for (int y = 0; y < s.height; ++y)
            for (int x = 0; x < s.width; ++x) {
                glm::vec3 o, d;
                rays.ray(x + 0.5f, y + 0.5f, o, d);
                const glm::vec4 c = fb.at(x, y);
                const bool in =
                    o.x > lo.x + 1.f && o.x < hi.x - 1.f && o.y > lo.y + 1.f && o.y < hi.y - 1.f;
                const bool out =
                    o.x < lo.x - 1.f || o.x > hi.x + 1.f || o.y < lo.y - 1.f || o.y > hi.y + 1.f;
                CAPTURE(x, y, o.x, o.y);
                if (out) {
                    ++outside;
                    CHECK(c == glm::vec4(0.f));
                } else if (in) {
                    ++inside;
                    CHECK(c.a == Approx(expected).margin(1e-4));
                    CHECK(c.b == Approx(expected * 0.7f).margin(1e-4));
                }
            }
        CHECK(inside > 300);
        CHECK(outside > 300);
    }
}

TEST_CASE("tracePixel reports the intervals, samples and the same alpha as the render",
          "[render]") {
    GoldenScene scene;
    RenderSettings s;
    s.width = 32;
    s.height = 24;
    s.transparentBackground = true;
    s.drawBed = false;
    s.drawWalls = false;
    s.marcher = RenderSettings::Marcher::Scalar;
    const Camera cam = namedView("top", scene.volume.renderBounds(), 32.f / 24.f);
    const Framebuffer fb = renderFrame(scene.volume, scene.tf, nullptr, cam, s);
    const std::string trace = tracePixel(scene.volume, scene.tf, nullptr, cam, s, 10, 12);
    CHECK(trace.find("intervals (grid)") != std::string::npos);
    CHECK(trace.find("value=") != std::string::npos);
    const auto pos = trace.rfind("alpha = ");
    REQUIRE(pos != std::string::npos);
    CHECK(std::stof(trace.substr(pos + 8)) == Approx(fb.at(10, 12).a).margin(1e-4));
    CHECK_THROWS_AS(tracePixel(scene.volume, scene.tf, nullptr, cam, s, 32, 0), Error);
}

TEST_CASE("a section (clip box) removes everything outside it and keeps the rest", "[render]") {
    GoldenScene scene;
    RenderSettings s;
    s.width = 64;
    s.height = 48;
    s.jitter = false;
    const Bounds3 b = scene.volume.renderBounds();
    const Camera cam = namedView("top", b, 64.f / 48.f);
    const Framebuffer full = renderFrame(scene.volume, scene.tf, nullptr, cam, s);
    // Keep the western half of the box (x < centre), bed and surface included.
    const float cut = b.centre().x;
    s.clip = true;
    s.clipBox = b;
    s.clipBox.lo -= glm::vec3(1e6f);
    s.clipBox.hi = glm::vec3(cut, 1e6f, 1e6f);
    const Framebuffer half = renderFrame(scene.volume, scene.tf, nullptr, cam, s);
    const CameraRays rays(cam, s.width, s.height);
    int east = 0, west = 0, westChanged = 0;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            glm::vec3 o, d;
            rays.ray(x + 0.5f, y + 0.5f, o, d);  // vertical rays: o.x is the pixel's x
            const float u = s.height > 1 ? float(y) / float(s.height - 1) : 0.f;
            const glm::vec4 background((1.f - u) * s.backgroundTop + u * s.backgroundBottom, 1.f);
            if (o.x > cut + 1e-3f * (b.hi.x - b.lo.x)) {
                ++east;
                for (int c = 0; c < 4; ++c)
                    CHECK(half.at(x, y)[c] == Approx(background[c]).margin(1e-6));
            } else if (o.x < cut - 1e-3f * (b.hi.x - b.lo.x)) {
                ++west;
                bool same = true;
                for (int c = 0; c < 4; ++c)
                    same = same && std::abs(half.at(x, y)[c] - full.at(x, y)[c]) <= 1e-6f;
                if (!same) ++westChanged;
            }
        }
    CHECK(east > 100);
    CHECK(west > 100);
    CHECK(westChanged == 0);  // vertical rays west of the cut never cross it
    // A cached frame notices the section.
    FrameCache cache;
    const Framebuffer c1 = renderFrame(scene.volume, scene.tf, nullptr, cam, s, nullptr, &cache);
    s.clip = false;
    const Framebuffer c2 = renderFrame(scene.volume, scene.tf, nullptr, cam, s, nullptr, &cache);
    CHECK(c1.rgba == half.rgba);
    CHECK(c2.rgba == full.rgba);
}

TEST_CASE("tile culling changes no pixel", "[render]") {
    GoldenScene scene;
    RenderSettings s;
    s.width = 96;
    s.height = 64;
    s.spp = 2;
    s.tileSize = 8;  // many tiles, most of them outside the lake
    const Bounds3 b = scene.volume.renderBounds();
    std::vector<Camera> cameras;
    for (const char *view : {"oblique", "top", "reference", "north", "west"})
        cameras.push_back(namedView(view, b, 1.5f));
    Camera inside;  // inside the box: corners behind the camera, culling must switch off
    inside.position = b.centre();
    inside.target = b.centre() + glm::vec3(1.f, 0.3f, -0.05f);
    cameras.push_back(inside);
    Camera far = cameras[0];  // far away: the lake is a few tiles
    far.position = far.target + 6.f * (far.position - far.target);
    cameras.push_back(far);
    for (const Camera &cam : cameras) {
        INFO(cam);
        s.cullTiles = true;
        RenderStats culled, all;
        const Framebuffer a = renderFrame(scene.volume, scene.tf, nullptr, cam, s, &culled);
        s.cullTiles = false;
        const Framebuffer c = renderFrame(scene.volume, scene.tf, nullptr, cam, s, &all);
        CHECK(a.rgba == c.rgba);
        CHECK(culled.raysInWater == all.raysInWater);
        CHECK(culled.rays <= all.rays);
    }
}

TEST_CASE("pixel culling by the shell's coverage changes no pixel and skips most rays",
          "[render][embree]") {
    // A real lake shell (CGAL): a bowl 1 km across, with the grid box larger than the lake
    const test::Bowl bowl;
    ShellOptions opt;
    opt.exaggeration = 20.f;
    opt.maxEdge = 60.0;
    const ShellMesh mesh = buildLakeShell(
        bowl.shoreline(128), [&](double x, double y) { return bowl.depth(x, y); }, opt);
    const GridGeometry g = test::makeGrid(30, 30, 4, 80.f, 80.f, [&](int i, int j) {
        const float x = -1200.f + 80.f * (float(i) + 0.5f), y = -1200.f + 80.f * (float(j) + 0.5f);
        const float h = bowl.depth(x, y);
        return h > 0.f ? h : test::nan();
    });
    GridGeometry grid = g;
    grid.x0 = -1200.f + 40.f;
    grid.y0 = -1200.f + 40.f;
    Volume vol(grid, 20.f);
    vol.setValues(test::fillValues(grid, [](int i, int j, int k) {
        return 0.5f + 0.4f * std::sin(0.3f * float(i)) * std::cos(0.2f * float(j)) - 0.05f * k;
    }));
    const TfTable tf = test::rampTf(0.f, 1.f, vol.smallestSpacing(), 0.1f);
    const EmbreeDevice device;
    ShellSceneOptions so;
    so.stopAtOpaque = true;
    const ShellScene shell(device, mesh, so);
    RenderSettings s;
    s.width = 120;
    s.height = 80;
    s.spp = 2;
    const Bounds3 b = vol.renderBounds();
    std::vector<Camera> cameras;
    for (const char *view : {"oblique", "top", "reference", "south", "east"})
        cameras.push_back(namedView(view, b, 1.5f));
    Camera far = cameras[0];  // far away: the lake covers a small part of the frame
    far.position = far.target + 5.f * (far.position - far.target);
    cameras.push_back(far);
    Camera low = cameras[0];  // grazing: walls and the far shore on edge
    low.position.z = 15.f;
    cameras.push_back(low);
    for (const Camera &cam : cameras) {
        INFO(cam);
        s.cullTiles = true;
        RenderStats culled, all;
        const Framebuffer a = renderFrame(vol, tf, &shell, cam, s, &culled);
        s.cullTiles = false;
        const Framebuffer c = renderFrame(vol, tf, &shell, cam, s, &all);
        CHECK(a.rgba == c.rgba);
        CHECK(culled.raysInWater == all.raysInWater);
        CHECK(all.raysInWater > 50u);
        CHECK(culled.rays < all.rays);
    }
    // The far view: far fewer rays than pixels
    RenderStats st;
    s.cullTiles = true;
    renderFrame(vol, tf, &shell, far, s, &st);
    CHECK(st.rays < std::uint64_t(s.width * s.height * s.spp) / 4);
}

TEST_CASE("tracePixel's final colour is renderFrame's pixel (shading, bed, surface)", "[render]") {
    GoldenScene scene;
    RenderSettings s;
    s.width = 24;
    s.height = 18;
    s.shading = true;
    s.drawWaterSurface = true;
    s.contourInterval = 1.f;
    s.bedTintLinear = {{0.6f, 0.55f, 0.4f}, {0.15f, 0.2f, 0.3f}};
    s.marcher = RenderSettings::Marcher::Scalar;
    for (const char *view : {"oblique", "top"}) {
        const Camera cam = namedView(view, scene.volume.renderBounds(), 24.f / 18.f);
        const Framebuffer scalar = renderFrame(scene.volume, scene.tf, nullptr, cam, s);
        RenderSettings simdSettings = s;
        simdSettings.marcher = RenderSettings::Marcher::Simd;
        const Framebuffer simd = renderFrame(scene.volume, scene.tf, nullptr, cam, simdSettings);
        int wet = 0, shaded = 0;
        for (int y = 0; y < s.height; ++y)
            for (int x = 0; x < s.width; ++x) {
                const PixelTrace tr =
                    tracePixelDetailed(scene.volume, scene.tf, nullptr, cam, s, x, y);
                CAPTURE(view, x, y);
                wet += tr.samples > 0;
                shaded += tr.samples > 0 && tr.text.find("colour=") != std::string::npos;
                for (int c = 0; c < 4; ++c) {
                    CHECK(tr.pixel[c] == Approx(scalar.at(x, y)[c]).margin(1e-6));
                    CHECK(tr.pixel[c] == Approx(simd.at(x, y)[c]).margin(detail::kSimdTolerance));
                }
            }
        CHECK(wet > 50);
        CHECK(shaded > 50);
    }
    // The trace reports the shaded colour the marcher composited: without shading it differs
    const Camera cam = namedView("oblique", scene.volume.renderBounds(), 24.f / 18.f);
    RenderSettings flat = s;
    flat.shading = false;
    const PixelTrace a = tracePixelDetailed(scene.volume, scene.tf, nullptr, cam, s, 12, 9);
    const PixelTrace b = tracePixelDetailed(scene.volume, scene.tf, nullptr, cam, flat, 12, 9);
    REQUIRE(a.samples > 0);
    CHECK(a.volumeColour != b.volumeColour);
    CHECK(a.volumeAlpha == Approx(b.volumeAlpha).margin(1e-6));
}

TEST_CASE("tracePixel through a shell equals renderFrame's pixel", "[render][embree]") {
    const GridGeometry g = test::boxLake(8, 8, 4, 50.f, 6.f);
    Volume vol(g, 10.f);
    vol.setValues(test::fillValues(g, [](int i, int j, int k) { return 0.1f * float(i + j + k); }));
    const TfTable tf = test::rampTf(0.f, 2.f, vol.smallestSpacing(), 0.1f);
    ShellMesh mesh = test::unitCube();
    const glm::vec3 lo(110.f, 90.f, -60.f), hi(290.f, 330.f, 0.f);
    for (glm::vec3 &v : mesh.vertices) v = lo + v * (hi - lo);
    mesh.surface[0] = mesh.surface[1] = Surface::Bed;
    mesh.surface[2] = mesh.surface[3] = Surface::WaterSurface;
    mesh.exaggeration = 10.f;
    const EmbreeDevice device;
    const ShellScene shell(device, mesh);
    const Camera cam = namedView("oblique", vol.renderBounds(), 1.f);
    RenderSettings s;
    s.width = s.height = 20;
    s.marcher = RenderSettings::Marcher::Scalar;
    const Framebuffer fb = renderFrame(vol, tf, &shell, cam, s);
    int wet = 0;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            const PixelTrace tr = tracePixelDetailed(vol, tf, &shell, cam, s, x, y);
            wet += tr.samples > 0;
            CAPTURE(x, y);
            for (int c = 0; c < 4; ++c) CHECK(tr.pixel[c] == Approx(fb.at(x, y)[c]).margin(1e-6));
        }
    CHECK(wet > 30);
}

TEST_CASE("a FrameCache keeps the edge anti-aliasing's rays: cached frames equal uncached ones",
          "[render]") {
    GoldenScene scene;
    RenderSettings s;
    s.width = 48;
    s.height = 36;
    s.spp = 2;
    s.edgeSamples = 6;
    s.drawWaterSurface = true;
    const Camera cam = namedView("oblique", scene.volume.renderBounds(), 4.f / 3.f);
    FrameCache cache;
    RenderStats st;
    const Framebuffer first = renderFrame(scene.volume, scene.tf, nullptr, cam, s, &st, &cache);
    REQUIRE(!st.cachedRays);
    const std::uint64_t edgePixels = st.edgePixels;
    CHECK(edgePixels > 0u);
    // The fill frame traces the first samples and the edge pixels' extra ones
    CHECK(st.rays > std::uint64_t(s.width) * std::uint64_t(s.height) / 4u);
    const std::uint64_t inWater = st.raysInWater, samples = st.samples;
    // The same values through the cache: nothing traced, the same pixels and counts
    const Framebuffer again = renderFrame(scene.volume, scene.tf, nullptr, cam, s, &st, &cache);
    CHECK(st.cachedRays);
    CHECK(st.rays == 0u);
    CHECK(st.intervalMs == 0.0);
    CHECK(st.edgePixels == edgePixels);
    CHECK(st.raysInWater == inWater);
    CHECK(st.samples == samples);
    CHECK(again.rgba == first.rgba);
    // Other values (another time step): equal to a render without the cache, bit for bit
    const Volume next = otherTimeStep(scene);
    const Framebuffer viaCache = renderFrame(next, scene.tf, nullptr, cam, s, &st, &cache);
    CHECK(st.cachedRays);
    RenderStats direct;
    const Framebuffer fresh = renderFrame(next, scene.tf, nullptr, cam, s, &direct);
    CHECK(viaCache.rgba == fresh.rgba);
    CHECK(viaCache.rgba != first.rgba);
    CHECK(st.edgePixels == direct.edgePixels);
    CHECK(st.samples == direct.samples);
    // The edge pixels are resampled: without edge AA the picture differs exactly there
    RenderSettings plain = s;
    plain.edgeSamples = 0;
    const Framebuffer noAa = renderFrame(next, scene.tf, nullptr, cam, plain);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < noAa.rgba.size(); ++i) differ += noAa.rgba[i] != fresh.rgba[i];
    CHECK(differ > 0u);
    CHECK(differ <= edgePixels);
    // Another edge sample count rebuilds the cache (its extra rays are part of it)
    RenderSettings more = s;
    more.edgeSamples = 9;
    const Framebuffer m1 = renderFrame(next, scene.tf, nullptr, cam, more, &st, &cache);
    CHECK(!st.cachedRays);
    CHECK(m1.rgba == renderFrame(next, scene.tf, nullptr, cam, more).rgba);
    const Framebuffer m2 = renderFrame(next, scene.tf, nullptr, cam, more, &st, &cache);
    CHECK(st.cachedRays);
    CHECK(m2.rgba == m1.rgba);
}

TEST_CASE("a FrameCache keeps the edge rays' shell intervals: cached equals uncached",
          "[render][embree]") {
    GoldenScene scene;
    RenderSettings s;
    s.width = 40;
    s.height = 30;
    s.edgeSamples = 4;
    const EmbreeDevice device;
    const ShellScene shell(device, boxShell(scene.volume));
    FrameCache cache;
    RenderStats st;
    const Camera cam = namedView("oblique", scene.volume.renderBounds(), 4.f / 3.f);
    renderFrame(scene.volume, scene.tf, &shell, cam, s, &st, &cache);
    REQUIRE(!st.cachedRays);
    CHECK(st.edgePixels > 0u);
    const Volume next = otherTimeStep(scene);
    RenderStats direct;
    CHECK(renderFrame(next, scene.tf, &shell, cam, s, &st, &cache).rgba ==
          renderFrame(next, scene.tf, &shell, cam, s, &direct).rgba);
    CHECK((st.cachedRays && st.rays == 0u && direct.rays > 0u));
    CHECK((st.edgePixels == direct.edgePixels && st.samples == direct.samples));
}

TEST_CASE("a FrameCache is keyed on the volume's geometry and the shell, not its values",
          "[render][embree]") {
    GoldenScene scene;
    RenderSettings s;
    s.width = 32;
    s.height = 24;
    const Camera cam = namedView("oblique", scene.volume.renderBounds(), 4.f / 3.f);
    FrameCache cache;
    RenderStats st;
    renderFrame(scene.volume, scene.tf, nullptr, cam, s, &st, &cache);
    CHECK(!st.cachedRays);
    // A copy of the volume (same geometry) with other values reuses the rays
    Volume other = scene.volume;
    other.setValues(test::fillValues(scene.grid, [](int i, int, int) { return 0.02f * i; }));
    renderFrame(other, scene.tf, nullptr, cam, s, &st, &cache);
    CHECK(st.cachedRays);
    // The shaded bed is cached with the rays: new contours rebuild, and match a direct render
    RenderSettings contours = s;
    contours.contourInterval = 0.5f;
    const Framebuffer withContours =
        renderFrame(other, scene.tf, nullptr, cam, contours, &st, &cache);
    CHECK(!st.cachedRays);
    CHECK(withContours.rgba == renderFrame(other, scene.tf, nullptr, cam, contours).rgba);
    renderFrame(other, scene.tf, nullptr, cam, s, &st, &cache);
    CHECK(!st.cachedRays);
    // Same box, different bathymetry: the grid intervals change, so the cache must rebuild
    GridGeometry shallower = scene.grid;
    const float hMax = scene.grid.maxDepth();
    for (float &h : shallower.depth)  // keep the deepest point, so the box stays the same
        if (h == h && h < hMax) h = std::max(0.3f, 0.7f * h);
    Volume reshaped(shallower, 40.f);
    REQUIRE(reshaped.renderBounds().lo == scene.volume.renderBounds().lo);
    reshaped.setValues(test::fillValues(shallower, [](int, int, int) { return 0.5f; }));
    CHECK(reshaped.geometryId() != scene.volume.geometryId());
    const Framebuffer viaCache = renderFrame(reshaped, scene.tf, nullptr, cam, s, &st, &cache);
    CHECK(!st.cachedRays);
    CHECK(viaCache.rgba == renderFrame(reshaped, scene.tf, nullptr, cam, s).rgba);
    // A new shell scene (even at the same address) rebuilds it
    const ShellMesh mesh = boxShell(scene.volume);
    const EmbreeDevice device;
    auto shell = std::make_unique<ShellScene>(device, mesh);
    renderFrame(scene.volume, scene.tf, shell.get(), cam, s, &st, &cache);
    CHECK(!st.cachedRays);
    renderFrame(scene.volume, scene.tf, shell.get(), cam, s, &st, &cache);
    CHECK(st.cachedRays);
    const std::uint64_t firstId = shell->id();
    shell = std::make_unique<ShellScene>(device, mesh);
    CHECK(shell->id() != firstId);
    renderFrame(scene.volume, scene.tf, shell.get(), cam, s, &st, &cache);
    CHECK(!st.cachedRays);
}

TEST_CASE("rays through more water stretches than an interval list holds are counted and named",
          "[render]") {
    RenderSettings s;
    s.width = 48;
    s.height = 32;
    s.spp = 1;
    // A comb: water in every even row, land in every odd one. Seen from the south, 30 deg
    // down through 5 m x 4 exaggeration, a ray crosses about 17 strips: more than
    // kMaxIntervals.
    const GridGeometry comb =
        test::makeGrid(6, 40, 3, 1.f, 1.f, [](int, int j) { return j % 2 ? test::nan() : 5.f; });
    Volume combVolume(comb, 4.f);
    combVolume.setValues(test::fillValues(comb, [](int, int, int) { return 0.5f; }));
    const TfTable tf = test::rampTf(0.f, 1.f, combVolume.smallestSpacing());
    RenderStats st;
    renderFrame(combVolume, tf, nullptr, namedView("south", combVolume.renderBounds(), 1.5f), s,
                &st);
    INFO(st);
    CHECK(st.raysOverflowed > 0u);
    CHECK(st.raysOverflowed <= st.rays);
    const std::string w = overflowWarning(st);
    CHECK_THAT(w, Catch::Contains(std::to_string(st.raysOverflowed) + " of " +
                                  std::to_string(st.rays) + " rays"));
    CHECK_THAT(w, Catch::Contains(std::to_string(RayIntervals::kMaxIntervals)));

    // The same box without the land rows: every ray has one stretch, nothing to report
    const GridGeometry box = test::boxLake(6, 40, 3, 1.f, 5.f);
    Volume boxVolume(box, 4.f);
    boxVolume.setValues(test::fillValues(box, [](int, int, int) { return 0.5f; }));
    RenderStats sb;
    renderFrame(boxVolume, tf, nullptr, namedView("south", boxVolume.renderBounds(), 1.5f), s, &sb);
    INFO(sb);
    CHECK(sb.raysInWater > 0u);
    CHECK(sb.raysOverflowed == 0u);
    CHECK(overflowWarning(sb).empty());
}
