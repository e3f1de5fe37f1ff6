#include "src/scene_cli.h"

#include <CLI/CLI.hpp>
#include <sstream>

#include "geometry/error.h"

namespace lakecast {

struct SceneFlags::Impl {
    std::string scenePath;
    SceneConfig values;  // flag storage
    std::string position, target, up, size;
    bool noBed = false, noBedTint = false, noWalls = false, noColourBar = false,
         noTimestamp = false, noScaleBar = false;
    struct Bound {
        CLI::Option *option;
        std::function<void(SceneConfig &, const Impl &)> apply;
    };
    std::vector<Bound> bound;
};

SceneFlags::SceneFlags() : m_impl(std::make_unique<Impl>()) {}
SceneFlags::~SceneFlags() = default;

namespace {

std::vector<double> parseVec3(const std::string &flag, const std::string &text) {
    std::vector<double> out;
    std::stringstream ss(text);
    std::string item;
    while (std::getline(ss, item, ',')) {
        try {
            std::size_t used = 0;
            out.push_back(std::stod(item, &used));
            if (used != item.size()) throw std::invalid_argument(item);
        } catch (const std::exception &) {
            throw Error("--" + flag + ": expected X,Y,Z numbers, found '" + text + "'");
        }
    }
    if (out.size() != 3)
        throw Error("--" + flag + ": expected X,Y,Z (3 numbers), found '" + text + "'");
    return out;
}

}  // namespace

void SceneFlags::addTo(CLI::App &cmd, bool withSceneFile) {
    Impl &s = *m_impl;
    auto bind = [&](CLI::Option *opt, std::function<void(SceneConfig &, const Impl &)> apply) {
        s.bound.push_back({opt, std::move(apply)});
    };
#define LAKECAST_FLAG(name, member, help)             \
    bind(cmd.add_option(name, s.values.member, help), \
         [](SceneConfig &c, const Impl &i) { c.member = i.values.member; })
#define LAKECAST_SWITCH(name, member, help)         \
    bind(cmd.add_flag(name, s.values.member, help), \
         [](SceneConfig &c, const Impl &i) { c.member = i.values.member; })
    if (withSceneFile)
        cmd.add_option("scene", s.scenePath, "TOML scene file (see --help-scene)")
            ->check(CLI::ExistingFile);
    LAKECAST_FLAG("--data", dataPath, "CF NetCDF model output (default: the demo lake)");
    LAKECAST_FLAG("--var", variable, "variable name or standard_name");
    LAKECAST_FLAG("--time", timeStep, "time step index");
    LAKECAST_FLAG("--shoreline", shorelinePath, "shoreline (GeoJSON / shapefile / GeoPackage)");
    LAKECAST_FLAG("--feature", feature, "shoreline feature filter KEY=VALUE");
    LAKECAST_FLAG("--bathymetry", bathymetryPath, "bathymetry raster (GeoTIFF / ESRI ASCII)");
    LAKECAST_FLAG("--bathymetry-sign", bathymetrySign, "raster values: depth | elevation | auto");
    LAKECAST_FLAG("--land-value", landValue, "raster value that marks land (e.g. 0)");
    LAKECAST_FLAG("--datum-offset", datumOffset, "water surface above the raster's datum, m");
    LAKECAST_FLAG("--georef", georef, "raster georeference [CRS,]XMIN,YMIN,CELL");
    LAKECAST_FLAG("--tf", tf, "transfer function: segment | linear | frequency");
    LAKECAST_FLAG("--bins", bins, "histogram bins N");
    LAKECAST_FLAG("--levels", levels, "colour levels P");
    LAKECAST_FLAG("--palette", palette, "palette name or file");
    LAKECAST_FLAG("--range", range, "minmax | LO:HI | pA:pB");
    LAKECAST_FLAG("--scope", scope, "histogram/range scope: series | frame");
    LAKECAST_FLAG("--alpha-min", alphaMin, "opacity at the lowest value");
    LAKECAST_FLAG("--alpha-max", alphaMax, "opacity at the highest value");
    LAKECAST_FLAG("--gamma", gamma, "opacity exponent");
    LAKECAST_FLAG("--kd", depthK, "depth attenuation per metre (default ln4/Hmax)");
    LAKECAST_FLAG("--scale", scale, "value scale: linear | log");
    LAKECAST_FLAG("--min-levels", minLevels, "frequency TF: at least K levels per non-empty bin");
    LAKECAST_FLAG("--view", view, "named view: oblique, top, north, south, east, west, reference");
    bind(cmd.add_option("--position", s.position, "camera position X,Y,Z (render space)"),
         [](SceneConfig &c, const Impl &i) { c.position = parseVec3("position", i.position); });
    bind(cmd.add_option("--target", s.target, "camera target X,Y,Z (render space)"),
         [](SceneConfig &c, const Impl &i) { c.target = parseVec3("target", i.target); });
    bind(cmd.add_option("--up", s.up, "camera up vector X,Y,Z"),
         [](SceneConfig &c, const Impl &i) { c.up = parseVec3("up", i.up); });
    LAKECAST_FLAG("--fov", fovDegrees, "vertical field of view, degrees");
    LAKECAST_FLAG("--projection", projection, "perspective | orthographic");
    LAKECAST_FLAG("--width", width, "image width, px");
    LAKECAST_FLAG("--height", height, "image height, px");
    bind(cmd.add_option("--size", s.size, "image size WxH, e.g. 1920x1080"),
         [](SceneConfig &c, const Impl &i) {
             int w = 0, h = 0;
             char x = 0, extra = 0;
             std::istringstream is(i.size);
             if (!(is >> w >> x >> h) || (x != 'x' && x != 'X') || (is >> extra))
                 throw Error("--size: expected WxH, e.g. 1920x1080, found '" + i.size + "'");
             c.width = w;
             c.height = h;
         });
    LAKECAST_FLAG("--spp", spp, "samples per pixel (stratified jitter)");
    LAKECAST_FLAG("--seed", seed, "jitter seed");
    LAKECAST_FLAG("--step", step, "step, fraction of the smallest exaggerated voxel spacing");
    LAKECAST_FLAG("--exaggeration", exaggeration, "vertical exaggeration (0 = automatic)");
    LAKECAST_SWITCH("--shading", shading, "gradient (Blinn-Phong) shading of the volume");
    LAKECAST_FLAG("--early-exit", earlyExit, "stop a ray at this opacity");
    LAKECAST_FLAG("--marcher", marcher, "simd | scalar");
    LAKECAST_FLAG("--clip", clip,
                  "section: keep x<F, x>F, y<F or y>F of the grid box (e.g. y>0.5)");
    bind(cmd.add_flag("--no-bed", s.noBed, "do not draw the lakebed"),
         [](SceneConfig &c, const Impl &) { c.bed = false; });
    bind(cmd.add_flag("--no-bed-tint", s.noBedTint, "plain (untinted) lakebed"),
         [](SceneConfig &c, const Impl &) { c.bedTint = false; });
    LAKECAST_FLAG("--contours", contours, "bed contour interval in m (0 = none)");
    bind(cmd.add_flag("--no-walls", s.noWalls, "do not draw the shore walls"),
         [](SceneConfig &c, const Impl &) { c.walls = false; });
    LAKECAST_SWITCH("--water-surface", waterSurface, "draw a translucent water surface");
    LAKECAST_FLAG("--background", background, "gradient | transparent | #rrggbb");
    bind(cmd.add_flag("--no-colour-bar", s.noColourBar, "no colour bar"),
         [](SceneConfig &c, const Impl &) { c.colourBar = false; });
    LAKECAST_FLAG("--title", title, "title text");
    LAKECAST_FLAG("--bar-label", barLabel, "colour bar label (default: the variable's name)");
    LAKECAST_FLAG("--units", units, "colour bar units (default: the file's, pretty-printed)");
    LAKECAST_FLAG("--bar-orientation", barOrientation, "colour bar: vertical | horizontal");
    bind(cmd.add_flag("--no-timestamp", s.noTimestamp, "no time stamp"),
         [](SceneConfig &c, const Impl &) { c.timestamp = false; });
    bind(cmd.add_flag("--no-scale-bar", s.noScaleBar, "no scale bar"),
         [](SceneConfig &c, const Impl &) { c.scaleBar = false; });
    LAKECAST_FLAG("-o,--output", output, "output image: .png | .exr | .tif");
#undef LAKECAST_FLAG
#undef LAKECAST_SWITCH
}

bool SceneFlags::given(const std::string &name) const {
    for (const auto &b : m_impl->bound)
        if (b.option->check_lname(name) && b.option->count() > 0) return true;
    return false;
}

SceneConfig SceneFlags::resolve(SceneConfig defaults) const {
    SceneConfig scene =
        m_impl->scenePath.empty() ? defaults : loadSceneFile(m_impl->scenePath, defaults);
    for (const auto &b : m_impl->bound)
        if (b.option->count() > 0) b.apply(scene, *m_impl);
    // Flags that set the camera explicitly replace a named view from the file, and vice versa.
    if (given("view") && !given("position")) {
        scene.position.reset();
        scene.target.reset();
    }
    validateScene(scene);
    return scene;
}

}  // namespace lakecast
