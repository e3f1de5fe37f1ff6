// scene.h -- everything that makes one lakecast image: data, TF, camera, render
// settings, surfaces, overlays. Read from a TOML scene file; command-line flags override.
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace lakecast {

/// One scene. Defaults render the embedded demo lake. Field names mirror the TOML keys
/// (section.key) documented in src/scene.cpp and in README.md.
struct SceneConfig {
    // [data]
    std::string dataPath;        // empty = the embedded demo dataset
    std::string variable;        // name or standard_name; empty = the file's main field
    int timeStep = 0;            // index into the time axis
    std::string shorelinePath;   // empty = demo shoreline for the demo data, else the grid mask
    std::string feature;         // KEY=VALUE attribute filter for the shoreline layer
    std::string bathymetryPath;  // empty = the dataset's depth variable
    std::string bathymetrySign = "auto";  // depth | elevation | auto (raster values' sign)
    std::string landValue;                // "" = none; a number marks land in the raster
    double datumOffset = 0.0;             // water surface above the raster's datum, m
    std::string georef;                   // [CRS,]XMIN,YMIN,CELL for an ungeoreferenced raster
    // [tf]
    std::string tf = "frequency";  // segment | linear | frequency
    int bins = 10;
    int levels = 256;
    std::string palette = "paper";  // a named palette or a palette file
    std::string range = "minmax";   // minmax | LO:HI | pA:pB
    std::string scope = "series";   // series | frame
    double alphaMin = 0.02, alphaMax = 0.6, gamma = 1.0;
    double depthK = -1.0;          // k_d per metre; < 0 = ln 4 / H_max
    std::string scale = "linear";  // linear | log (docs/method.md §3)
    int minLevels = 0;             // frequency TF level floor K (0 = the paper's)
    // [camera]
    std::string view = "oblique";  // named view; ignored when position is given
    std::optional<std::vector<double>> position, target,
        up;  // render space (lake-local m, z exaggerated)
    double fovDegrees = 35.0;
    std::string projection = "perspective";  // perspective | orthographic
    // [render]
    int width = 1280, height = 720;
    int spp = 1;
    unsigned seed = 1;
    double step = 0.5;          // fraction of the smallest exaggerated voxel spacing
    double exaggeration = 0.0;  // 0 = automatic (deepest point at 4 % of the extent)
    bool shading = false;
    double earlyExit = 0.995;
    std::string marcher = "simd";  // simd | scalar
    std::string clip;  // section: "" | x<F | x>F | y<F | y>F (F: fraction of the grid box)
    // [surfaces]
    bool bed = true;
    bool bedTint = true;
    double contours = 0.0;  // contour interval in m, 0 = none
    bool walls = true;
    bool waterSurface = false;
    std::string background = "gradient";  // gradient | transparent | #rrggbb
    // [overlays]
    bool colourBar = true;
    std::string barLabel;  // colour bar label; empty = the variable's name
    std::string units;     // colour bar units; empty = the file's (pretty-printed)
    std::string barOrientation = "vertical";  // vertical | horizontal
    std::string title;                        // empty = none
    bool timestamp = true;
    bool scaleBar = true;
    // [output]
    std::string output = "lakecast.png";
};

/// A section through the grid box: keep the part where coordinate `axis` (0 = x east,
/// 1 = y north) is below (keepBelow) or above `fraction` of the box's extent.
struct ClipSpec {
    int axis = 0;
    bool keepBelow = true;
    double fraction = 0.5;
};
/// "x<0.4" -> {0, true, 0.4}; nullopt if malformed.
std::optional<ClipSpec> parseClip(const std::string &text);

/// Parses a TOML scene file into `base` (keys absent from the file keep base's values).
/// Unknown sections/keys, wrong types and bad values throw lakecast::Error naming the
/// file, the key and (for syntax errors) the line.
SceneConfig loadSceneFile(const std::string &path, SceneConfig base = {});

/// Checks value ranges and choices; throws lakecast::Error naming the key.
void validateScene(const SceneConfig &scene);

/// The scene as TOML text (what an image's metadata stores, and what --dump-scene prints).
std::string sceneToToml(const SceneConfig &scene);

/// The parameter table (key, type, default, meaning) for --help and the README.
std::string sceneFileHelp();

}  // namespace lakecast
