// scene.h -- everything that makes one lakecast image: data, TF, camera, render
// settings, surfaces, overlays. Read from a TOML scene file; command-line flags override.
#pragma once

#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "geometry/error.h"

namespace lakecast {

struct GridGeometry;
class Dataset;

/// One scene. Defaults render the embedded demo lake. Field names mirror the TOML keys
/// (section.key) documented in src/scene.cpp and in README.md.
struct SceneConfig {
    // [data]
    std::string dataPath;        // empty = the embedded demo dataset
    std::string variable;        // name or standard_name; empty = the file's main field
    int timeStep = 0;            // index into the time axis (what timeSpec resolved to)
    std::string timeSpec;        // "" = timeStep; else "-1" (from the end), "last", "2020-07-04"
    bool timeNearest = false;    // a date picks the nearest step instead of an exact match
    std::string shorelinePath;   // empty = demo shoreline for the demo data, else the grid mask
    std::string feature;         // KEY=VALUE attribute filter for the shoreline layer
    std::string bathymetryPath;  // empty = the dataset's depth variable
    std::string bathymetrySign = "auto";  // depth | elevation | auto (raster values' sign)
    std::string landValue;                // "" = none; a number marks land in the raster
    double datumOffset = 0.0;             // water surface above the raster's datum, m
    std::string georef;                   // [CRS,]XMIN,YMIN,CELL for an ungeoreferenced raster
    std::string depthVariable;            // the file's bathymetry variable; "" = found by name
    double assumeDepth = 0.0;             // > 0: every column this deep when the file has none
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
    int edgeSamples = 16;  // extra samples on pixels at shores and surface edges; 0 = off
    unsigned seed = 1;
    double step = 0.5;          // fraction of the smallest exaggerated voxel spacing
    double exaggeration = 0.0;  // 0 = automatic (deepest point at 4 % of the extent)
    bool shading = false;
    double earlyExit = 0.995;
    std::string marcher = "simd";   // simd | scalar
    std::string clip;               // cuts: "" | "x<F" | "x+y<1; z>0.5" ... (see parseClipList)
    std::string cutFace = "solid";  // solid | volume: how a cut face is drawn
    std::string curtain;            // 3-D curtain along "x0,y0;x1,y1[;...]" or a LineString file
    double curtainFront = 0.1;      // opacity of the volume in front of the curtain (fraction)
    std::string slice;              // 3-D horizontal slice: "" | "depth:D" (metres) | "layer:K"
    bool layerLines = false;        // layer interfaces as faint lines on cut faces and curtains
    double exploded = 0.0;  // > 0: exploded view, slab gap as a fraction of the lake's extent
    bool drape = false;     // a 2-D field coloured on the bed in 3-D instead of a map
    // [surfaces]
    bool bed = true;
    bool bedTint = true;
    double bedRelief = 4.0;  // hillshade z-factor of the bed's lighting
    double bedAo = 2.0;      // ambient occlusion strength of the bed (exponent); 0 = off
    double minWall = 0.0;    // walls at least this fraction of the deepest bed tall; 0 = as data
    double contours = 0.0;   // contour interval in m, 0 = none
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
    bool northArrow = false;  // a north arrow at the top right
    // [output]
    std::string output = "lakecast.png";
};

/// A bad option or scene key (a usage error): main() adds "Run 'lakecast CMD --help'".
class UsageError : public Error {
  public:
    using Error::Error;
};

/// One scene key as documented: `render --help-scene`, `scene-keys --markdown` and the
/// README table are generated from the table in scene.cpp, as are the TOML parser, the
/// command-line flags and the validation.
struct SceneKeyInfo {
    std::string section, key;  // "render", "width"
    std::string flag;          // "--width"; "" = no flag
    std::string type;          // int, float, string, bool, "[x, y, z]", "int or string"
    std::string defaultText;   // "1280", "(demo lake)"
    std::string expected;      // "an integer in 1..16384", "one of: simd, scalar"
    std::string help;          // what it means
    std::string name() const { return section + "." + key; }
};
const std::vector<SceneKeyInfo> &sceneKeys();

/// Where keys got their values: "section.key" -> the scene file that set it (flags and
/// defaults are absent). Validation messages start with the file for those keys.
using SceneOrigins = std::map<std::string, std::string>;

/// A section through the grid box: keep the part where coordinate `axis` (0 = x east,
/// 1 = y north) is below (keepBelow) or above `fraction` of the box's extent.
struct ClipSpec {
    int axis = 0;
    bool keepBelow = true;
    double fraction = 0.5;
};
/// "x<0.4" -> {0, true, 0.4}; nullopt if malformed (or not one x/y cut).
std::optional<ClipSpec> parseClip(const std::string &text);

/// One cut of render.clip: keep the points whose box fractions u = (x, y, z) (0 at the grid
/// box's west / south / bottom face, 1 at the east / north / top one) satisfy
/// dot(coef, u) < bound.
struct ClipHalfSpace {
    double coef[3] = {0.0, 0.0, 0.0};
    double bound = 0.0;
};
/// render.clip as a list of cuts separated by ';': each `LINEAR < NUMBER` or `LINEAR >
/// NUMBER`, LINEAR a sum of terms like x, -y, 0.5z, 2*x ("x<0.5", "x+y<1; z>0.4"). nullopt
/// if malformed (a term that is not [number][*]x|y|z, no variable, a missing comparison).
std::optional<std::vector<ClipHalfSpace>> parseClipList(const std::string &text);

/// render.slice: "depth:D" (true metres >= 0) or "layer:K" (K >= 0). nullopt if malformed.
struct SliceSpec {
    bool byLayer = false;
    double depth = 0.0;
    int layer = 0;
};
std::optional<SliceSpec> parseSliceSpec(const std::string &text);

/// The bytes of a TOML file read whole, checked to be UTF-8 (TOML is UTF-8 text: the TOML
/// library misreads some invalid byte sequences, so they never reach it). Throws
/// lakecast::Error "NAME: line L, column C: byte 0xNN is not UTF-8 ..." or, when the file
/// cannot be read, the reason.
std::string readTomlText(const std::string &path);
/// The same check on text already in memory (`name` for the message).
void checkUtf8Text(const std::string &text, const std::string &name);

/// Parses a TOML scene file into `base` (keys absent from the file keep base's values).
/// Unknown sections/keys, wrong types and values out of range throw UsageError naming
/// the file, the key and (for syntax errors) the line. Cross-key checks are left to
/// validateScene. `origins` (may be null) records the keys the file set.
SceneConfig parseSceneFile(const std::string &path, SceneConfig base = {},
                           SceneOrigins *origins = nullptr);
/// The same for TOML text (an image's embedded scene); `name` stands for the file in messages.
SceneConfig parseSceneText(const std::string &text, const std::string &name, SceneConfig base = {},
                           SceneOrigins *origins = nullptr);
/// parseSceneFile + validateScene.
SceneConfig loadSceneFile(const std::string &path, SceneConfig base = {});

/// Sets one key from its command-line text (as a flag gives it), checked like a file value.
/// Throws UsageError naming the flag and the key.
void setSceneKeyFromText(SceneConfig &scene, const std::string &name, const std::string &text);

/// Checks every key's range / choices and the cross-key rules (levels >= bins, position
/// and target together, a camera that can look: finite, position != target, up not along
/// the view). Cheap: no data is read. Throws UsageError naming the key and its flag.
/// `imageOutput` false: output.file is not checked as an image name (the movie's -o).
void validateScene(const SceneConfig &scene, const SceneOrigins *origins = nullptr,
                   bool imageOutput = true);

/// The checks that need the grid (read from the dataset header, before anything is built):
/// the step gives at most kMaxSamplesPerRay samples along the grid box's diagonal.
void validateSceneForGrid(const SceneConfig &scene, const GridGeometry &grid,
                          const std::string &dataPath);

/// Resolves a time spec against the dataset's time axis: an index (negative counts from
/// the end, -1 = the last step), "first", "last", or an ISO date / date-time
/// ("2020-07-04", "2020-07-04T06:00", "2020-07-04T06:00:00Z") matched exactly (to the
/// second) or, with `nearest`, the nearest step. `what` names the option in messages.
int resolveTimeSpec(const std::string &spec, bool nearest, const Dataset &data,
                    const std::string &what = "data.time (--time)");
/// Syntax check of a time spec without data; "" if fine, else what is wrong.
std::string checkTimeSpec(const std::string &spec);
/// The scene with timeSpec resolved into timeStep (timeSpec cleared) and the grid checks
/// done; logs "time step 3 = 2020-07-04T00:00:00Z" to `log` (may be null).
SceneConfig resolveSceneForDataset(SceneConfig scene, const Dataset &data,
                                   std::ostream *log = nullptr);

/// The scene as TOML text (what an image's metadata stores, and what --dump-scene prints).
/// `withOutput` false leaves output.file out (an image's embedded scene must not name the
/// image it came from, or rendering it again would overwrite it).
std::string sceneToToml(const SceneConfig &scene, bool withOutput = true);

/// The key table as aligned text (`lakecast render --help-scene`).
std::string sceneFileHelp();
/// The key table as a Markdown table (the README's scene-key table).
std::string sceneKeysMarkdown();

}  // namespace lakecast
