// cmd_render.cpp -- 'lakecast render [SCENE.toml|DATA.nc] [flags] -o out.png|.exr|.tif',
// and the hidden 'lakecast scene-keys' (the scene-key table for the README).
#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "geometry/error.h"
#include "geometry/sha256.h"
#include "geometry/shell_cache.h"
#include "render/image_io.h"
#include "src/commands.h"
#include "src/geotiff_out.h"
#include "src/io/dataset.h"
#include "src/pipeline.h"
#include "src/progress.h"
#include "src/render_section.h"
#include "src/scene.h"
#include "src/scene_cli.h"

namespace lakecast {

namespace {

/// The metadata entry that marks an image as a `render --geotiff` map (its value "geotiff"),
/// so --from-image renders a GeoTIFF again.
const char *const kMapKind = "lakecast:map";

/// The scene an image embeds (lakecast:scene), with the flags given over it. Refuses an
/// image without one, a data file whose SHA-256 is not the one the image was made from,
/// and an output that would overwrite the image itself.
SceneConfig sceneFromImage(const std::string &image, const SceneFlags &flags,
                           bool *geoTiff = nullptr) {
    namespace fs = std::filesystem;
    if (!fs::is_regular_file(image)) throw UsageError("--from-image " + image + ": file not found");
    if (!flags.sceneFile().empty())
        throw UsageError("--from-image " + image + " and the scene file " + flags.sceneFile() +
                         ": give one scene");
    std::string text, sha;
    for (const auto &kv : readImageMetadata(image)) {
        if (kv.first == "lakecast:scene") text = kv.second;
        if (kv.first == "lakecast:data_sha256") sha = kv.second;
        if (geoTiff && kv.first == kMapKind) *geoTiff = kv.second == "geotiff";
    }
    if (text.empty())
        throw UsageError("--from-image " + image +
                         ": expected an image written by lakecast render (PNG or EXR with "
                         "lakecast:scene metadata), found no lakecast:scene in it");
    const SceneConfig embedded = parseSceneText(text, image + " (lakecast:scene)");
    const SceneConfig scene = flags.resolve(embedded);
    if (!sha.empty() && scene.dataPath == embedded.dataPath) {
        if (!fs::is_regular_file(scene.dataPath))
            throw UsageError("--from-image " + image + ": the data file it was made from, " +
                             scene.dataPath + ", is not there");
        const std::string now = sha256FileCached(scene.dataPath);
        if (now != sha)
            throw UsageError("--from-image " + image + ": " + scene.dataPath +
                             " is not the file the image was made from (SHA-256 expected " + sha +
                             ", found " + now + ")");
    }
    std::error_code ec;
    if (fs::exists(scene.output) && fs::equivalent(scene.output, image, ec))
        throw UsageError("--from-image " + image + ": -o " + scene.output +
                         " would overwrite the image it reads; give -o NEW.png");
    return scene;
}

/// Whether the scene's variable is a 2-D field (time?, y, x): bathymetry, surface elevation,
/// a surface layer. Those render as a map (the one-layer slice plot), not as a volume.
bool isMapField(const SceneConfig &scene) {
    if (scene.variable.empty() || scene.dataPath.empty()) return false;
    const Dataset data =
        Dataset::open(scene.dataPath, {scene.variable, {}, scene.depthVariable, scene.assumeDepth});
    return data.layout().layerDim.empty();
}

/// `render --geotiff`: the top view of the grid, orthographic, north up, square pixels
/// over the grid's extent (the width given, the height from the grid's aspect), without
/// overlays and with transparent land, written as a GeoTIFF with the grid's CRS.
/// plainImage: the same map as a plain image of any format, without the georeferencing
/// (`--from-image map.tif -o map.png`).
void renderGeoTiff(SceneConfig scene, bool quiet, bool plainImage = false) {
    if (!plainImage && !isTiffPath(scene.output))
        throw UsageError("--geotiff: -o " + scene.output +
                         ": expected a .tif or .tiff file (the GeoTIFF to write)");
    if (scene.position || scene.target)
        throw UsageError(
            "--geotiff: the map is the top view of the grid; found an explicit camera "
            "(camera.position / camera.target): leave it out");
    checkImagePath(scene.output);
    scene.view = "top";
    scene.projection = "orthographic";
    scene.colourBar = false;
    scene.title.clear();
    scene.timestamp = false;
    scene.scaleBar = false;
    if (scene.background == "gradient") scene.background = "transparent";
    ScenePipeline pipeline(scene, quiet ? nullptr : &std::cerr);
    const GridGeometry &grid = pipeline.dataset().grid();
    const GeoMapFrame frame = geoMapFrame(grid, pipeline.volume().renderBounds(), scene.width);
    SceneConfig s = pipeline.scene();
    s.width = frame.width;
    s.height = frame.height;
    if (frame.crsWkt.empty() && !plainImage)
        std::fprintf(stderr,
                     "lakecast: warning: --geotiff: %s has no known CRS; the GeoTIFF gets the "
                     "geotransform in the file's x/y metres but no CRS\n",
                     pipeline.dataset().path().c_str());
    RenderStats stats;
    Progress progress("render", "tiles", 0, progressStyle(quiet), std::cerr);
    pipeline.setProgress(progress.callback());
    const Framebuffer fb =
        pipeline.renderVolume(s, pipeline.transferFunction(s), frame.camera, &stats);
    pipeline.setProgress({});
    progress.finish();
    ImageMetadata md = pipeline.metadata(s, &stats);
    if (plainImage) {
        writeImage(s.output, fb, md);
        if (!quiet)
            std::fprintf(stderr, "map       %d x %d pixels, without georeferencing\nwrote     %s\n",
                         frame.width, frame.height, s.output.c_str());
        return;
    }
    md.emplace_back(kMapKind, "geotiff");
    writeGeoTiff(s.output, fb, frame, md);
    if (!quiet) {
        const auto &gt = frame.geoTransform;
        std::fprintf(stderr,
                     "geotiff   %d x %d pixels of %.6g m, west %.3f, north %.3f, east %.3f, "
                     "south %.3f%s\nwrote     %s\n",
                     frame.width, frame.height, gt[1], gt[0], gt[3], gt[0] + frame.width * gt[1],
                     gt[3] + frame.height * gt[5],
                     frame.crsWkt.empty()
                         ? " (no CRS)"
                         : (", CRS " + pipeline.dataset().layout().crsName).c_str(),
                     s.output.c_str());
    }
}

}  // namespace

void addRenderCommand(CLI::App &app) {
    auto *cmd = app.add_subcommand(
        "render", "Render one still image (a bare 'lakecast render' renders the demo lake)");
    auto flags = std::make_shared<SceneFlags>();
    flags->addTo(*cmd);
    auto dump = std::make_shared<bool>(false);
    auto quiet = std::make_shared<bool>(false);
    auto trace = std::make_shared<std::string>();
    cmd->add_option("--trace-pixel", *trace,
                    "re-render pixel X,Y alone and print its ray, intervals, samples and colour "
                    "(no image is written)");
    cmd->add_flag("--dump-scene", *dump,
                  "print the resolved scene (what the image would embed) as TOML and exit");
    cmd->add_flag_callback(
        "--help-scene",
        [] {
            std::cout << sceneFileHelp();
            throw CLI::Success();
        },
        "print every scene key (type, default, allowed values, flag) and exit");
    cmd->add_flag("-q,--quiet", *quiet, "print nothing but errors");
    auto fromImage = std::make_shared<std::string>();
    cmd->add_option("--from-image", *fromImage,
                    "render again the scene embedded in an image lakecast wrote (PNG, EXR or "
                    "TIFF: its lakecast:scene metadata); other flags override it; give -o");
    auto geotiff = std::make_shared<bool>(false);
    cmd->add_flag("--geotiff,--georeferenced", *geotiff,
                  "write -o MAP.tif as a GeoTIFF: the top view (orthographic, north up, square "
                  "pixels over the grid's extent, the height from its aspect), no overlays, "
                  "transparent land, with the grid's CRS and geotransform (lies on a basemap)");
    auto section = std::make_shared<SectionRequest>();
    addSectionOptions(*cmd, *section);
    cmd->footer(
        "\nA scene file (TOML) can hold every flag's value; flags override it. 'lakecast render "
        "--help-scene' lists the keys.");
    cmd->callback([flags, dump, quiet, trace, section, fromImage, geotiff] {
        bool fromGeoTiff = false;
        const SceneConfig scene = fromImage->empty()
                                      ? flags->resolve()
                                      : sceneFromImage(*fromImage, *flags, &fromGeoTiff);
        if (*dump) {
            // Resolved: the data read, the shell built, every automatic choice made
            const ScenePipeline pipeline(scene, nullptr);
            std::cout << pipeline.resolvedSceneToml(pipeline.scene());
            return;
        }
        // A GeoTIFF made by --geotiff renders again as one (to a .tif; to another format,
        // the same map without the georeferencing)
        if (*geotiff || fromGeoTiff) {
            if (section->active() || !trace->empty())
                throw UsageError(
                    "--geotiff: not available with --transect / --slice-* / "
                    "--trace-pixel");
            renderGeoTiff(scene, *quiet, !*geotiff && !isTiffPath(scene.output));
            return;
        }
        const bool mapField = !section->active() && isMapField(scene);
        if (scene.drape && !section->active() && !mapField)
            throw UsageError(
                "--drape: expected a 2-D variable (time?, y, x) such as h or zeta "
                "(give --var), found " +
                (scene.variable.empty() ? std::string("the file's main field") : scene.variable) +
                ", which has layers (a volume)");
        if (mapField && !scene.drape) {
            // A 2-D field: a north-up map with the TF's colours and colour bar
            if (!trace->empty())
                throw UsageError("--trace-pixel: not available for a 2-D field (a map), " +
                                 scene.variable + " has no layer dimension");
            SectionRequest map;
            map.sliceLayer = 0;
            map.map2d = true;
            if (!*quiet)
                std::cerr << "map       " << scene.variable
                          << " is a 2-D field (no layer dimension): drawn as a map\n";
            runSectionRequest(scene, map, *quiet);
            return;
        }
        if (section->active()) {
            if (!trace->empty())
                throw Error("--trace-pixel: not available with --transect / --slice-*");
            runSectionRequest(scene, *section, *quiet);
            return;
        }
        if (trace->empty()) checkImagePath(scene.output);  // before the work, not after
        const auto t0 = std::chrono::steady_clock::now();
        ScenePipeline pipeline(scene, *quiet ? nullptr : &std::cerr);
        const SceneConfig &resolved = pipeline.scene();
        if (!trace->empty()) {
            int x = -1, y = -1;
            char comma = 0, extra = 0;
            std::istringstream is(*trace);
            if (!(is >> x >> comma >> y) || comma != ',' || (is >> extra))
                throw UsageError("--trace-pixel: expected X,Y (pixel column and row), found '" +
                                 *trace + "'");
            std::cout << pipeline.tracePixel(resolved, x, y);
            return;
        }
        RenderStats stats;
        Progress progress("render", "tiles", 0, progressStyle(*quiet), std::cerr);
        pipeline.setProgress(progress.callback());
        const Framebuffer fb = pipeline.render(resolved, &stats);
        pipeline.setProgress({});
        progress.finish();
        writeImage(resolved.output, fb, pipeline.metadata(resolved, &stats));
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count();
        if (!*quiet)
            std::cerr << "render    " << resolved.width << " x " << resolved.height << ", "
                      << resolved.tf << " TF, " << stats.totalMs << " ms (" << stats.samples
                      << " samples, " << stats.simdTarget << ")\nwrote     " << resolved.output
                      << " (" << ms << " ms in all)\n";
    });
}

void addSceneKeysCommand(CLI::App &app) {
    auto *cmd = app.add_subcommand("scene-keys", "print the scene-key table");
    cmd->group("");  // hidden: for the README and its test
    auto markdown = std::make_shared<bool>(false);
    cmd->add_flag("--markdown", *markdown, "as the README's Markdown table");
    cmd->callback([markdown] { std::cout << (*markdown ? sceneKeysMarkdown() : sceneFileHelp()); });
}

}  // namespace lakecast
