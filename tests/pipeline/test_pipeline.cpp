// test_pipeline.cpp -- a tiny NetCDF lake through ScenePipeline and through the real
// `lakecast render` / `lakecast demo`: what the image stores about itself and what a few
// pixels must be (background outside the lake, not background over the plume).
#include <OpenImageIO/imageio.h>

#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "geometry/error.h"
#include "render/camera.h"
#include "render/image_io.h"
#include "render/palette.h"
#include "src/io/dataset.h"
#include "src/pipeline.h"
#include "src/version.h"
#include "tests/io/nc_fixture.h"
#include "tests/support/cli.h"

using namespace lakecast;
using lakecast::test::NcOut;
using lakecast::test::TempDir;

namespace {

// A 24 x 16 grid of 100 m cells, 3 sigma layers, 2 daily steps. Water inside an ellipse
// (4 m deep in the middle, 1 m at the shore), land (fill) outside. chla is 10 ug/L
// everywhere except a plume of 40 ug/L around the plume centre in the west half.
constexpr int kX = 24, kY = 16, kK = 3, kT = 2;
constexpr double kDx = 100.0, kX0 = 500000.0, kY0 = 3000000.0;
constexpr int kPlumeI = 7, kPlumeJ = 8;  // plume centre (cell)

bool isWater(int i, int j) {
    const double u = (i - 11.5) / 11.0, v = (j - 7.5) / 7.0;
    return u * u + v * v < 1.0;
}
double depthOf(int i, int j) {
    const double u = (i - 11.5) / 11.0, v = (j - 7.5) / 7.0;
    return 1.0 + 3.0 * (1.0 - (u * u + v * v));
}
double valueOf(int t, int i, int j) {
    const double r = std::hypot(i - kPlumeI, j - kPlumeJ);
    return r <= 2.5 + t ? 40.0 : 10.0;
}

void writeLake(const std::string &path) {
    NcOut f(path);
    const int dt = f.dim("time", kT), dk = f.dim("sigma", kK), dy = f.dim("y", kY),
              dx = f.dim("x", kX);
    const int vt = f.timeVar(dt, "days since 2021-06-01 00:00:00");
    f.text(vt, "calendar", "standard");
    const int vk = f.sigmaVar("sigma", dk);
    const auto [vy, vx] = f.projectedXY(dy, dx);
    const int vcrs = f.var("crs", NC_INT, {});
    f.text(vcrs, "grid_mapping_name", "transverse_mercator");
    f.text(vcrs, "epsg_code", "EPSG:32650");
    const int vh = f.var("h", NC_FLOAT, {dy, dx});
    f.att(vh, "_FillValue", NC_FLOAT, {-999.0});
    f.text(vh, "units", "m");
    f.text(vh, "standard_name", "sea_floor_depth_below_sea_surface");
    const int vc = f.var("chla", NC_FLOAT, {dt, dk, dy, dx});
    f.att(vc, "_FillValue", NC_FLOAT, {-999.0});
    f.text(vc, "units", "ug/L");
    f.text(vc, "long_name", "chlorophyll-a");
    f.text(vc, "grid_mapping", "crs");
    f.endDef();
    f.put(vt, {0.0, 1.0});
    f.put(vk, {-1.0 / 6, -0.5, -5.0 / 6});
    std::vector<double> ys(kY), xs(kX), h(kY * kX), c(std::size_t(kT) * kK * kY * kX);
    for (int j = 0; j < kY; ++j) ys[j] = kY0 + kDx * j;
    for (int i = 0; i < kX; ++i) xs[i] = kX0 + kDx * i;
    for (int j = 0; j < kY; ++j)
        for (int i = 0; i < kX; ++i) h[j * kX + i] = isWater(i, j) ? depthOf(i, j) : -999.0;
    for (int t = 0; t < kT; ++t)
        for (int k = 0; k < kK; ++k)
            for (int j = 0; j < kY; ++j)
                for (int i = 0; i < kX; ++i)
                    c[((std::size_t(t) * kK + k) * kY + j) * kX + i] =
                        isWater(i, j) ? valueOf(t, i, j) : -999.0;
    f.put(vy, ys);
    f.put(vx, xs);
    f.put(vh, h);
    f.put(vc, c);
    f.close();
}

/// The test scene: plan view, 120 x 80, a flat background, no overlays.
SceneConfig testScene(const std::string &data) {
    SceneConfig s;
    s.dataPath = data;
    s.variable = "chla";
    s.timeStep = 1;
    s.view = "top";
    s.width = 120;
    s.height = 80;
    s.spp = 1;
    s.background = "#204060";
    s.colourBar = false;
    s.timestamp = false;
    s.scaleBar = false;
    return s;
}

/// Lake-local render-space position of cell (i, j) at the water surface.
glm::vec3 cellCentre(const ScenePipeline &p, int i, int j) {
    const GridGeometry &g = p.volume().grid();
    return {g.x0 + i * g.dx, g.y0 + j * g.dy, 0.f};
}

/// Pixel (x, y) where render-space point q appears in the scene's image.
std::pair<int, int> pixelOf(const ScenePipeline &p, const SceneConfig &s, glm::vec3 q) {
    float px = 0, py = 0;
    REQUIRE(CameraRays(p.camera(s), s.width, s.height).project(q, px, py));
    return {int(px), int(py)};
}

struct Png {
    int width = 0, height = 0, channels = 0;
    std::vector<unsigned char> pixels;
    std::map<std::string, std::string> attributes;
    std::array<int, 3> rgb(int x, int y) const {
        const std::size_t o = (std::size_t(y) * width + x) * channels;
        return {pixels[o], pixels[o + 1], pixels[o + 2]};
    }
};

Png readPng(const std::string &path) {
    auto in = OIIO::ImageInput::open(path);
    REQUIRE(in);
    const OIIO::ImageSpec &spec = in->spec();
    Png png;
    png.width = spec.width;
    png.height = spec.height;
    png.channels = spec.nchannels;
    png.pixels.resize(std::size_t(png.width) * png.height * png.channels);
    REQUIRE(in->read_image(0, 0, 0, png.channels, OIIO::TypeDesc::UINT8, png.pixels.data()));
    for (const auto &a : spec.extra_attribs) png.attributes[a.name().string()] = a.get_string();
    in->close();
    return png;
}

}  // namespace

TEST_CASE("pipeline: a tiny NetCDF lake through ScenePipeline", "[pipeline]") {
    const TempDir dir("pipeline_lake");
    const std::string nc = dir.file("lake.nc");
    writeLake(nc);
    const SceneConfig s = testScene(nc);
    ScenePipeline p(s);
    CHECK(p.timeCount() == kT);
    CHECK(p.timeStep() == 1);
    CHECK(p.volume().grid().nx == kX);
    CHECK(p.volume().maxDepth() == Approx(depthOf(11, 7)).epsilon(0.02));
    CHECK_THAT(p.shellSummary(), Catch::Contains("\"certified\": true"));

    const Framebuffer fb = p.render(s);
    REQUIRE(fb.width == s.width);
    REQUIRE(fb.height == s.height);
    // The flat background, linear premultiplied
    const glm::vec4 bg(srgbToLinear(0x20 / 255.f), srgbToLinear(0x40 / 255.f),
                       srgbToLinear(0x60 / 255.f), 1.f);
    auto isBackground = [&](int x, int y) {
        const glm::vec4 d = fb.at(x, y) - bg;
        return std::abs(d.r) + std::abs(d.g) + std::abs(d.b) + std::abs(d.a) < 1e-5f;
    };
    CHECK(isBackground(0, 0));
    CHECK(isBackground(fb.width - 1, fb.height - 1));
    // A land cell of the grid (inside the grid box, outside the ellipse) shows the background
    const auto [lx, ly] = pixelOf(p, s, cellCentre(p, 2, 1));
    CHECK(isBackground(lx, ly));
    // Over the plume: not the background, and not the colour of plume-free water
    const auto [px, py] = pixelOf(p, s, cellCentre(p, kPlumeI, kPlumeJ));
    const auto [wx, wy] = pixelOf(p, s, cellCentre(p, 17, 8));
    CAPTURE(px, py, wx, wy);
    CHECK_FALSE(isBackground(px, py));
    CHECK_FALSE(isBackground(wx, wy));
    const glm::vec4 plume = fb.at(px, py), water = fb.at(wx, wy);
    CHECK(std::abs(plume.r - water.r) + std::abs(plume.g - water.g) + std::abs(plume.b - water.b) >
          0.05f);

    // The image says how it was made
    const ImageMetadata md = p.metadata(s);
    std::map<std::string, std::string> m(md.begin(), md.end());
    CHECK(m["Software"] == std::string("lakecast ") + kVersion);
    CHECK(m["lakecast:data"] == nc);
    CHECK(m["lakecast:variable"] == "chla");
    CHECK(m["lakecast:time"] == p.timeLabel(1));
    CHECK_THAT(m["lakecast:scene"], Catch::Contains("variable = \"chla\""));

    // Another time step: the plume has grown (radius 2.5 -> 3.5 cells); 3 cells east of its
    // centre is plume at t = 1 and plain water at t = 0
    const auto [ex, ey] = pixelOf(p, s, cellCentre(p, kPlumeI + 3, kPlumeJ));
    auto distance = [](glm::vec4 a, glm::vec4 b) { return glm::length(glm::vec3(a - b)); };
    const glm::vec4 edge1 = fb.at(ex, ey);
    p.setTimeStep(0);
    const Framebuffer fb0 = p.render(s);
    const glm::vec4 edge0 = fb0.at(ex, ey);
    CHECK(distance(edge1, plume) < distance(edge1, water));
    CHECK(distance(edge0, water) < distance(edge0, plume));
    CHECK_THROWS_AS(p.setTimeStep(kT), Error);
}

TEST_CASE("pipeline: `lakecast render` writes the PNG ScenePipeline renders, with metadata",
          "[pipeline][cli]") {
    const TempDir dir("pipeline_cli");
    const std::string nc = dir.file("lake.nc");
    writeLake(nc);
    const std::string out = dir.file("lake.png");
    const auto r = lakecast::test::runLakecast(
        "render --data \"" + nc +
        "\" --var chla --time 1 --view top --size 120x80 --spp 1 --background '#204060' "
        "--no-colour-bar --no-timestamp --no-scale-bar -q -o \"" +
        out + "\"");
    INFO(r.out);
    REQUIRE(r.status == 0);
    if (const char *look = std::getenv("LAKECAST_TEST_OUT"); look && *look)
        std::filesystem::copy_file(out, std::filesystem::path(look) / "pipeline_lake.png",
                                   std::filesystem::copy_options::overwrite_existing);
    const Png png = readPng(out);
    REQUIRE(png.width == 120);
    REQUIRE(png.height == 80);
    REQUIRE(png.channels >= 3);

    // Metadata (lakecast:* attributes, read back through OIIO)
    auto attr = [&](const std::string &name) {
        const auto it = png.attributes.find(name);
        return it == png.attributes.end() ? std::string("(absent)") : it->second;
    };
    CHECK(attr("Software") == std::string("lakecast ") + kVersion);
    CHECK(attr("lakecast:data") == nc);
    CHECK(attr("lakecast:variable") == "chla");
    CHECK(attr("lakecast:time") == "2021-06-02T00:00:00Z");
    CHECK_THAT(attr("lakecast:scene"), Catch::Contains("view = \"top\""));
    CHECK_THAT(attr("lakecast:shell"), Catch::Contains("\"certified\": true"));
    CHECK_THAT(attr("lakecast:stats"), Catch::Contains("samples"));

    // Pixels: background outside the lake, something else over the plume
    const SceneConfig s = testScene(nc);
    const ScenePipeline p(s);
    const std::array<int, 3> bg{0x20, 0x40, 0x60};
    CHECK(png.rgb(0, 0) == bg);
    CHECK(png.rgb(119, 79) == bg);
    const auto [px, py] = pixelOf(p, s, cellCentre(p, kPlumeI, kPlumeJ));
    CHECK(png.rgb(px, py) != bg);

    // ... and every pixel is what ScenePipeline renders for the same scene
    const std::string again = dir.file("again.png");
    writeImage(again, p.render(s));
    const Png ref = readPng(again);
    CHECK(ref.pixels == png.pixels);
}

TEST_CASE("demo: every file index.html links is written, every written file is linked",
          "[pipeline][cli][demo]") {
    const TempDir dir("pipeline_demo");
    const std::string out = dir.file("demo");
    const auto r = lakecast::test::runLakecast("demo -q --size 96x64 --spp 1 -o \"" + out + "\"");
    INFO(r.out);
    REQUIRE(r.status == 0);
    std::ifstream in(out + "/index.html");
    REQUIRE(in);
    std::stringstream html;
    html << in.rdbuf();
    const std::string text = html.str();
    std::set<std::string> linked;
    const std::regex href("(?:href|src)=\"([^\"]+)\"");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), href);
         it != std::sregex_iterator(); ++it)
        linked.insert((*it)[1]);
    std::set<std::string> written;
    for (const auto &e : std::filesystem::directory_iterator(out))
        if (e.path().filename() != "index.html") written.insert(e.path().filename().string());
    CHECK(linked == written);
    CHECK(written.count("metrics.json") == 1);
    {
        // Fig. 4's layer contrast per TF (docs/method.md §8), next to the other metrics
        std::ifstream mj(out + "/metrics.json");
        std::stringstream metrics;
        metrics << mj.rdbuf();
        const std::string m = metrics.str();
        std::size_t n = 0;
        for (auto p = m.find("\"mean_delta_e76_layers\": "); p != std::string::npos;
             p = m.find("\"mean_delta_e76_layers\": ", p + 1))
            ++n;
        CHECK(n == 4);  // its definition and one per TF
        CHECK(written.count("montage_fig4_clip.png") == 1);
    }
    CHECK(written.count("fig5_frequency.png") == 1);
    // Captions come from the data: the demo lake's grid and time steps
    CHECK_THAT(text, Catch::Contains("330 x 66 x 5 sigma grid"));
    CHECK_THAT(text, Catch::Contains("8 daily time steps"));
    CHECK_THAT(text, Catch::Contains("5 sigma layers"));
}
