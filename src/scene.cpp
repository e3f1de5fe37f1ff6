// scene.cpp -- the scene keys: ONE table (keyTable() below) from which the TOML scene
// parser, the command-line flags (scene_cli.cpp), the validation, `render --help-scene`
// and the README's scene-key table are all produced. Adding a key is one entry here.
#include "src/scene.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iterator>
#include <limits>
#include <sstream>
#include <toml.hpp>

#include "render/camera.h"
#include "render/histogram.h"
#include "render/palette.h"
#include "render/render_limits.h"
#include "render/transfer_function.h"
#include "render/volume_grid.h"
#include "src/io/cf_time.h"
#include "src/io/dataset.h"

namespace lakecast {
namespace {

// ---------------------------------------------------------------------------------------
// Values and checks

enum class Kind { String, Int, Seed, Float, Bool, Vec3, Time };

using Vec = std::optional<std::vector<double>>;

/// A value as read from a file or a flag, before it is stored.
struct Value {
    std::string text;  // what the user wrote (for "found ...")
    std::string s;
    long long i = 0;
    double d = 0.0;
    bool b = false;
    std::vector<double> v;
};

/// A numeric check: ok(x) and the text saying what is expected.
struct NumCheck {
    std::function<bool(double)> ok;
    std::string expected;
};

/// The shortest text (from 10 significant digits up) that reads back as exactly `v`, so a
/// scene written out and read back renders bit-identically.
std::string fmt(double v) {
    std::string s;
    for (int digits = 10; digits <= 17; ++digits) {
        std::ostringstream os;
        os << std::setprecision(digits) << v;
        s = os.str();
        if (std::strtod(s.c_str(), nullptr) == v) break;
    }
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
    return s;
}

std::string plain(double v) {
    std::ostringstream os;
    os << std::setprecision(10) << v;
    return os.str();
}

NumCheck intRange(long long lo, long long hi) {
    return {[lo, hi](double x) { return x >= double(lo) && x <= double(hi); },
            "an integer in " + std::to_string(lo) + ".." + std::to_string(hi)};
}

NumCheck numRange(double lo, double hi, bool loOpen, bool hiOpen, const std::string &what = "") {
    return {[=](double x) {
                return std::isfinite(x) && (loOpen ? x > lo : x >= lo) &&
                       (hiOpen ? x < hi : x <= hi);
            },
            (what.empty() ? std::string("a number") : what) + " in " + (loOpen ? "(" : "[") +
                plain(lo) + ", " + plain(hi) + (hiOpen ? ")" : "]")};
}

/// A string check: "" if fine, else a reason (appended to the expected text).
using StringCheck = std::function<std::string(const std::string &)>;

struct KeyDef {
    const char *section = "", *key = "", *flag = "";
    Kind kind = Kind::String;
    // Exactly one of these members is set, matching kind.
    std::string SceneConfig::*str = nullptr;
    int SceneConfig::*integer = nullptr;
    unsigned SceneConfig::*seed = nullptr;
    double SceneConfig::*real = nullptr;
    bool SceneConfig::*flagMember = nullptr;
    Vec SceneConfig::*vec = nullptr;
    std::optional<NumCheck> num;                        // Int, Seed, Float
    std::function<std::vector<std::string>()> choices;  // String: exact choices
    StringCheck check;                                  // String: custom check
    std::string expected;                               // String with check / override
    const char *defaultText = nullptr;                  // nullptr: from SceneConfig{}
    const char *help = "";

    std::string name() const { return std::string(section) + "." + key; }
    std::string flagName() const {
        std::string f = flag;
        const auto comma = f.rfind(',');
        return comma == std::string::npos ? f : f.substr(comma + 1);
    }
    std::string label() const { return flag[0] ? name() + " (" + flagName() + ")" : name(); }
};

KeyDef makeKey(const char *section, const char *key, const char *flag, Kind kind) {
    KeyDef k;
    k.section = section;
    k.key = key;
    k.flag = flag;
    k.kind = kind;
    return k;
}

std::string joinList(const std::vector<std::string> &v) {
    std::string out;
    for (std::size_t n = 0; n < v.size(); ++n) out += (n ? ", " : "") + v[n];
    return out;
}

std::string expectedText(const KeyDef &k) {
    switch (k.kind) {
        case Kind::Bool:
            return "true or false";
        case Kind::Vec3:
            return "3 numbers X,Y,Z (finite, each within +-1e8)";
        case Kind::Int:
        case Kind::Seed:
        case Kind::Float:
            return k.num->expected;
        case Kind::Time:
        case Kind::String:
            if (!k.expected.empty()) return k.expected;
            if (k.choices) return "one of " + joinList(k.choices());
            return "";
    }
    return "";
}

[[noreturn]] void fail(const KeyDef &k, const std::string &found, const std::string &file = "",
                       const std::string &why = "") {
    throw UsageError((file.empty() ? "" : file + ": ") + k.label() + ": expected " +
                     expectedText(k) + ", found " + found + (why.empty() ? "" : " (" + why + ")"));
}

std::string quote(const std::string &s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        if (c == '\n')
            out += "\\n";
        else
            out += c;
    }
    return out + "\"";
}

bool isHexColour(const std::string &s) {
    if (s.size() != 7 || s[0] != '#') return false;
    for (std::size_t i = 1; i < 7; ++i)
        if (!std::isxdigit(static_cast<unsigned char>(s[i]))) return false;
    return true;
}

bool isIntegerText(const std::string &s, long long *out = nullptr) {
    if (s.empty()) return false;
    long long v = 0;
    const char *b = s.data(), *e = s.data() + s.size();
    if (*b == '+') ++b;
    const auto r = std::from_chars(b, e, v);
    if (r.ec != std::errc() || r.ptr != e) return false;
    if (out) *out = v;
    return true;
}

/// Digits (with an optional sign) that do not fit a 64-bit integer.
bool isHugeIntegerText(const std::string &s) {
    std::size_t n = (!s.empty() && (s[0] == '-' || s[0] == '+')) ? 1 : 0;
    if (n >= s.size()) return false;
    for (std::size_t i = n; i < s.size(); ++i)
        if (!std::isdigit(static_cast<unsigned char>(s[i])) && s[i] != '_') return false;
    return !isIntegerText(s);
}

/// A key's check through the parser that reads its value: "" when `parse` accepts it, else
/// the parser's message (with `dropQuotedText`, after the "'TEXT': " it begins with).
std::string parserCheck(const std::function<void()> &parse, bool dropQuotedText) {
    try {
        parse();
    } catch (const Error &e) {
        const std::string m = e.what();
        const auto colon = dropQuotedText ? m.find("': ") : std::string::npos;
        return colon == std::string::npos ? m : m.substr(colon + 3);
    }
    return "";
}

// The palette resolver itself: case-insensitive names, NAME_r, or a palette file
std::string checkPalette(const std::string &s) {
    return parserCheck([&] { (void)resolvePalette(s); }, false);
}
std::string checkRange(const std::string &s) {
    return parserCheck([&] { RangeSpec::parse(s, ""); }, true);
}

std::string checkOutput(const std::string &s) {
    std::string ext;
    const auto dot = s.rfind('.');
    if (dot != std::string::npos && s.find('/', dot) == std::string::npos) ext = s.substr(dot);
    for (auto &c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".png" || ext == ".exr" || ext == ".tif" || ext == ".tiff") return "";
    return "unsupported image extension '" + ext + "'";
}

// ---------------------------------------------------------------------------------------
// The table

KeyDef str(const char *section, const char *key, const char *flag, std::string SceneConfig::*m,
           const char *help, const char *def = nullptr) {
    KeyDef k = makeKey(section, key, flag, Kind::String);
    k.str = m;
    k.help = help;
    k.defaultText = def;
    return k;
}
KeyDef choice(const char *section, const char *key, const char *flag, std::string SceneConfig::*m,
              std::function<std::vector<std::string>()> choices, const char *help) {
    KeyDef k = str(section, key, flag, m, help);
    k.choices = std::move(choices);
    return k;
}
KeyDef checked(const char *section, const char *key, const char *flag, std::string SceneConfig::*m,
               StringCheck check, std::string expected, const char *help,
               const char *def = nullptr) {
    KeyDef k = str(section, key, flag, m, help, def);
    k.check = std::move(check);
    k.expected = std::move(expected);
    return k;
}
KeyDef integer(const char *section, const char *key, const char *flag, int SceneConfig::*m,
               NumCheck num, const char *help) {
    KeyDef k = makeKey(section, key, flag, Kind::Int);
    k.integer = m;
    k.num = std::move(num);
    k.help = help;
    return k;
}
KeyDef real(const char *section, const char *key, const char *flag, double SceneConfig::*m,
            NumCheck num, const char *help, const char *def = nullptr) {
    KeyDef k = makeKey(section, key, flag, Kind::Float);
    k.real = m;
    k.num = std::move(num);
    k.help = help;
    k.defaultText = def;
    return k;
}
KeyDef boolean(const char *section, const char *key, const char *flag, bool SceneConfig::*m,
               const char *help) {
    KeyDef k = makeKey(section, key, flag, Kind::Bool);
    k.flagMember = m;
    k.help = help;
    return k;
}
KeyDef vec(const char *section, const char *key, const char *flag, Vec SceneConfig::*m,
           const char *help, const char *def) {
    KeyDef k = makeKey(section, key, flag, Kind::Vec3);
    k.vec = m;
    k.help = help;
    k.defaultText = def;
    return k;
}

/// The choices of a key whose values are a fixed list.
std::function<std::vector<std::string>()> fixedChoices(std::initializer_list<const char *> v) {
    return [names = std::vector<std::string>(v.begin(), v.end())] { return names; };
}

const std::vector<KeyDef> &keyTable() {
    static const std::vector<KeyDef> table = [] {
        std::vector<KeyDef> t;
        using S = SceneConfig;
        // [data]
        t.push_back(
            str("data", "file", "--data", &S::dataPath, "CF NetCDF model output", "(demo lake)"));
        t.push_back(str("data", "variable", "--var", &S::variable, "variable name or standard_name",
                        "(main field)"));
        {
            KeyDef k = makeKey("data", "time", "--time", Kind::Time);
            k.check = checkTimeSpec;
            k.expected =
                "a step index (negative counts from the end: -1 = last), first, last, or an ISO "
                "date / date-time (2020-07-04, 2020-07-04T06:00)";
            k.help = "time step; a date must match a step unless data.time_nearest";
            t.push_back(k);
        }
        t.push_back(boolean("data", "time_nearest", "--time-nearest", &S::timeNearest,
                            "a date in data.time picks the nearest time step"));
        t.push_back(str("data", "shoreline", "--shoreline", &S::shorelinePath,
                        "GeoJSON / shapefile / GeoPackage, any CRS (reprojected with GDAL/PROJ)",
                        "demo / grid mask"));
        t.push_back(str("data", "feature", "--feature", &S::feature,
                        "`KEY=VALUE` shoreline feature filter, e.g. `name=Chao Hu`", ""));
        t.push_back(str("data", "bathymetry", "--bathymetry", &S::bathymetryPath,
                        "GeoTIFF / ESRI ASCII grid, positive down, nodata honoured",
                        "depth variable"));
        t.push_back(choice(
            "data", "bathymetry_sign", "--bathymetry-sign", &S::bathymetrySign,
            fixedChoices({"auto", "depth", "elevation"}),
            "raster values: depths positive down, elevations (negative below the datum), or auto "
            "(the sign of most values inside the lake)"));
        t.push_back(checked(
            "data", "land_value", "--land-value", &S::landValue,
            [](const std::string &v) {
                if (v.empty()) return std::string();
                char *end = nullptr;
                const double x = std::strtod(v.c_str(), &end);
                return (end && *end == 0 && std::isfinite(x)) ? std::string()
                                                              : std::string("not a number");
            },
            "a number (e.g. 0), or empty for none", "raster value that marks land", ""));
        t.push_back(real("data", "datum_offset", "--datum-offset", &S::datumOffset,
                         numRange(-1e4, 1e4, false, false, "metres"),
                         "water surface above the raster's datum, m (added to depths)"));
        t.push_back(str("data", "georef", "--georef", &S::georef,
                        "`[CRS,]XMIN,YMIN,CELL` georeference for a raster without one", ""));
        t.push_back(str("data", "depth", "--depth", &S::depthVariable,
                        "the file's bathymetry (water depth) variable, e.g. `h`", "(by name)"));
        t.push_back(real("data", "assume_depth", "--assume-depth", &S::assumeDepth,
                         numRange(0, 1e5, false, false, "metres"),
                         "for a file without bathymetry: every water column this deep, a flat "
                         "bed (0 = none; sigma layers are refused without a depth)"));
        // [tf]
        t.push_back(choice("tf", "kind", "--tf", &S::tf,
                           fixedChoices({"segment", "linear", "frequency"}), "transfer function"));
        t.push_back(
            integer("tf", "bins", "--bins", &S::bins, intRange(1, 1000), "histogram bins N"));
        t.push_back(integer("tf", "levels", "--levels", &S::levels, intRange(1, kMaxLevels),
                            "colour levels P (at least tf.bins)"));
        t.push_back(
            choice("tf", "scale", "--scale", &S::scale, fixedChoices({"linear", "log"}),
                   "value scale: log uses v = (ln x - ln lo)/(ln hi - ln lo) (docs/method.md §3)"));
        t.push_back(integer("tf", "min_levels", "--min-levels", &S::minLevels,
                            intRange(0, kMaxLevels),
                            "frequency TF: at least K colour levels per non-empty bin (0 = the "
                            "paper's allocation)"));
        t.push_back(checked("tf", "palette", "--palette", &S::palette, checkPalette,
                            "one of " + joinList(builtinPaletteNames()) +
                                ", or a palette file (`r g b` in [0,1] or `#rrggbb` per line)",
                            "colour palette"));
        t.push_back(checked("tf", "range", "--range", &S::range, checkRange,
                            "minmax, LO:HI, or percentiles pA:pB (e.g. p1:p99, min:p95)",
                            "value range mapped to the colours"));
        t.push_back(choice("tf", "scope", "--scope", &S::scope, fixedChoices({"series", "frame"}),
                           "histogram and range over all time steps (colours mean the same in "
                           "every frame) or one frame"));
        t.push_back(real("tf", "alpha_min", "--alpha-min", &S::alphaMin,
                         numRange(0, 1, false, false), "value opacity at w = 0"));
        t.push_back(real("tf", "alpha_max", "--alpha-max", &S::alphaMax,
                         numRange(0, 1, false, false), "value opacity at w = 1"));
        t.push_back(real("tf", "gamma", "--gamma", &S::gamma, numRange(0, 100, true, false),
                         "opacity exponent: α_v = α_min + (α_max − α_min)·w^γ"));
        t.push_back(real("tf", "kd", "--kd", &S::depthK,
                         {[](double x) { return std::isfinite(x) && x <= 1000; },
                          "a negative number (automatic) or a rate in [0, 1000] per metre"},
                         "depth attenuation exp(−k_d·d) per true metre", "ln 4 / H_max"));
        // [camera]
        t.push_back(choice("camera", "view", "--view", &S::view, namedViewNames,
                           "named view (ignored when camera.position is given)"));
        t.push_back(vec("camera", "position", "--position", &S::position,
                        "render space: lake-local metres, z exaggerated", "from the view"));
        t.push_back(vec("camera", "target", "--target", &S::target,
                        "the point looked at (with camera.position)", "from the view"));
        t.push_back(
            vec("camera", "up", "--up", &S::up, "up direction (not along the view)", "[0, 0, 1]"));
        t.push_back(real("camera", "fov", "--fov", &S::fovDegrees,
                         numRange(0, 180, true, true, "degrees"),
                         "vertical field of view (perspective)"));
        t.push_back(choice("camera", "projection", "--projection", &S::projection,
                           fixedChoices({"perspective", "orthographic"}), "projection"));
        // [render]
        t.push_back(integer("render", "width", "--width", &S::width, intRange(1, kMaxImageSide),
                            "image width in pixels (`--size WxH` sets both)"));
        t.push_back(integer("render", "height", "--height", &S::height, intRange(1, kMaxImageSide),
                            "image height in pixels"));
        t.push_back(integer("render", "spp", "--spp", &S::spp, intRange(1, kMaxSpp),
                            "samples per pixel (stratified jitter)"));
        t.push_back(integer("render", "edge_samples", "--edge-samples", &S::edgeSamples,
                            intRange(0, kMaxSpp),
                            "anti-aliasing: this many more samples on the pixels where the rays "
                            "meet different things (shores against the background, the bed "
                            "against a wall, section outlines); 0 = off"));
        {
            KeyDef k = makeKey("render", "seed", "--seed", Kind::Seed);
            k.seed = &S::seed;
            k.num = intRange(0, 4294967295LL);
            k.help = "jitter seed (the image is deterministic for a seed)";
            t.push_back(k);
        }
        t.push_back(real("render", "step", "--step", &S::step,
                         numRange(0.001, 10, false, false, "a fraction"),
                         "march step as a fraction of the smallest exaggerated voxel spacing"));
        t.push_back(
            real("render", "exaggeration", "--exaggeration", &S::exaggeration,
                 {[](double x) { return x == 0.0 || (x >= 1e-3 && x <= 1e5); },
                  "0 (automatic) or a factor in [0.001, 100000]"},
                 "vertical exaggeration; automatic draws the deepest point at 4 % of the longest "
                 "extent",
                 "0 (auto)"));
        t.push_back(boolean("render", "shading", "--shading", &S::shading,
                            "gradient Blinn-Phong shading of the volume"));
        t.push_back(real("render", "early_exit", "--early-exit", &S::earlyExit,
                         numRange(0, 1, true, false), "stop a ray at this opacity"));
        t.push_back(choice("render", "marcher", "--marcher", &S::marcher,
                           fixedChoices({"simd", "scalar"}),
                           "SIMD marcher or the scalar reference"));
        t.push_back(checked(
            "render", "clip", "--clip", &S::clip,
            [](const std::string &s) {
                return s.empty() || parseClipList(s) ? std::string() : std::string("malformed");
            },
            "cuts separated by ';', each LINEAR<F or LINEAR>F in the grid box's fractions x, y, "
            "z (0 west / south / bottom, 1 east / north / top), e.g. y>0.5, x+y<1, z>0.5",
            "cut the lake open: keep the part on the given side of every plane; the camera frames "
            "what remains",
            ""));
        t.push_back(choice(
            "render", "cut_face", "--cut-face", &S::cutFace, fixedChoices({"solid", "volume"}),
            "a cut face drawn as an opaque, outlined section coloured by value (solid) or as the "
            "volume seen through it"));
        t.push_back(checked(
            "render", "curtain", "--curtain", &S::curtain,
            [](const std::string &) { return std::string(); },
            "\"x0,y0;x1,y1[;...]\" (grid CRS or lon/lat, as --transect) or a LineString file",
            "an opaque wall coloured by value from the surface to the bed along a polyline, "
            "inside the translucent volume",
            "\"\""));
        t.push_back(real("render", "curtain_front", "--curtain-front", &S::curtainFront,
                         numRange(0, 1, false, false, "a fraction"),
                         "the volume between the camera and the curtain keeps this fraction of "
                         "its opacity, so the curtain shows through; 1 = as elsewhere",
                         "0.1"));
        t.push_back(checked(
            "render", "slice", "--slice", &S::slice,
            [](const std::string &s) {
                return s.empty() || parseSliceSpec(s) ? std::string() : std::string("malformed");
            },
            "depth:D (true metres) or layer:K (0 = the surface layer)",
            "an opaque horizontal slice coloured by value at a depth or through a layer, in 3-D",
            "\"\""));
        t.push_back(boolean("render", "layer_lines", "--layer-lines", &S::layerLines,
                            "layer interfaces as faint lines on cut faces and curtains"));
        t.push_back(real("render", "exploded", "--exploded", &S::exploded,
                         numRange(0, 10, false, false, "a fraction"),
                         "exploded view: every layer a thin slab coloured by its values, the slabs "
                         "this fraction of the lake's longest extent apart and labelled by depth; "
                         "0 = off",
                         "0"));
        t.push_back(boolean("render", "drape", "--drape", &S::drape,
                            "a 2-D field (e.g. --var h or zeta) drawn on the lakebed in the 3-D "
                            "view, coloured by the TF and lit as the bed, instead of as a map"));
        // [surfaces]
        t.push_back(
            boolean("surfaces", "bed", "--no-bed", &S::bed, "the lakebed as a shaded surface"));
        t.push_back(boolean("surfaces", "bed_tint", "--no-bed-tint", &S::bedTint,
                            "tint the bed by depth: light warm grey at the shore to dark "
                            "slate at the deepest bed, outside the data palettes' hues"));
        t.push_back(real("surfaces", "bed_relief", "--bed-relief", &S::bedRelief,
                         numRange(0, 100, false, false, "a factor"),
                         "hillshade of the bed: its lighting sees the slopes this many times "
                         "steeper than drawn (sun from the north-west, 53 degrees up); 1 = as "
                         "drawn, 0 = flat lighting"));
        t.push_back(real("surfaces", "bed_ao", "--bed-ao", &S::bedAo,
                         numRange(0, 16, false, false, "a strength"),
                         "ambient occlusion of the bed: the foot of slopes and trenches darker, "
                         "by the share of sky the bed's own relief hides there, to this power "
                         "(docs/method.md §4); 0 = off"));
        t.push_back(real("surfaces", "contours", "--contours", &S::contours,
                         numRange(0, 1e4, false, false, "metres"),
                         "bed depth contours every N m, drawn over the image at the water "
                         "surface (dark on a light halo) and labelled with their depth; 0 = none"));
        t.push_back(boolean("surfaces", "walls", "--no-walls", &S::walls, "the shore walls"));
        t.push_back(real("surfaces", "min_wall", "--min-wall", &S::minWall,
                         numRange(0, 1, false, false, "a fraction"),
                         "shore walls at least this fraction of the deepest bed tall: shallower "
                         "water columns (bed, volume and sections) are drawn this deep, so a "
                         "lake whose shore depth is about 0 shows its sides; 0 = the data's "
                         "depths"));
        t.push_back(boolean("surfaces", "water_surface", "--water-surface", &S::waterSurface,
                            "a translucent water surface, a faint sheen that shifts the colour "
                            "behind it by at most a CIE76 Delta-E of 3"));
        t.push_back(checked(
            "surfaces", "background", "--background", &S::background,
            [](const std::string &s) {
                return s == "gradient" || s == "transparent" || isHexColour(s) ? std::string()
                                                                               : "not a colour";
            },
            "gradient, transparent or #rrggbb", "background"));
        // [overlays]
        t.push_back(boolean("overlays", "colour_bar", "--no-colour-bar", &S::colourBar,
                            "colour bar with the variable's name and units"));
        t.push_back(
            str("overlays", "title", "--title", &S::title, "title text (empty: none)", "\"\""));
        t.push_back(str("overlays", "bar_label", "--bar-label", &S::barLabel, "colour bar label",
                        "the variable's name"));
        t.push_back(str("overlays", "units", "--units", &S::units,
                        "colour bar units (`none` hides them)", "the file's, pretty-printed"));
        t.push_back(choice("overlays", "bar_orientation", "--bar-orientation", &S::barOrientation,
                           fixedChoices({"vertical", "horizontal"}), "colour bar orientation"));
        t.push_back(boolean("overlays", "timestamp", "--no-timestamp", &S::timestamp,
                            "the time step's date"));
        t.push_back(boolean("overlays", "north_arrow", "--north-arrow", &S::northArrow,
                            "an arrow at the top right pointing north on the image"));
        t.push_back(boolean("overlays", "scale_bar", "--no-scale-bar", &S::scaleBar,
                            "scale bar (exact for orthographic views)"));
        // [output]
        t.push_back(checked("output", "file", "-o,--output", &S::output, checkOutput,
                            ".png (8-bit sRGB), .exr (linear float) or .tif (16-bit)",
                            "output image"));
        return t;
    }();
    return table;
}

const KeyDef *findKey(const std::string &section, const std::string &key) {
    for (const auto &k : keyTable())
        if (k.section == section && k.key == key) return &k;
    return nullptr;
}

const KeyDef &keyByName(const std::string &name) {
    const auto dot = name.find('.');
    const KeyDef *k =
        dot == std::string::npos ? nullptr : findKey(name.substr(0, dot), name.substr(dot + 1));
    if (!k) throw std::logic_error("scene: no key '" + name + "'");
    return *k;
}

// ---------------------------------------------------------------------------------------
// Checking and storing one value (the same for a file value and a flag)

void checkAndStore(const KeyDef &k, SceneConfig &s, const Value &v, const std::string &file) {
    switch (k.kind) {
        case Kind::String:
        case Kind::Time: {
            std::string why;
            if (k.choices) {
                const auto c = k.choices();
                if (std::find(c.begin(), c.end(), v.s) == c.end()) fail(k, "'" + v.s + "'", file);
            } else if (k.check) {
                try {
                    why = k.check(v.s);
                } catch (const Error &e) {
                    throw UsageError((file.empty() ? "" : file + ": ") + k.label() + ": " +
                                     e.what());
                }
                if (!why.empty()) fail(k, "'" + v.s + "'", file, why);
            }
            if (k.kind == Kind::String) {
                s.*k.str = v.s;
            } else {
                long long i = 0;
                if (isIntegerText(v.s, &i) && i >= 0) {
                    s.timeStep = int(i);
                    s.timeSpec.clear();
                } else {
                    s.timeSpec = v.s;
                }
            }
            return;
        }
        case Kind::Int:
        case Kind::Seed:
            if (!k.num->ok(double(v.i))) fail(k, v.text, file);
            if (k.kind == Kind::Int)
                s.*k.integer = int(v.i);
            else
                s.*k.seed = unsigned(v.i);
            return;
        case Kind::Float:
            if (!k.num->ok(v.d)) fail(k, v.text, file);
            s.*k.real = v.d;
            return;
        case Kind::Bool:
            s.*k.flagMember = v.b;
            return;
        case Kind::Vec3:
            for (double c : v.v)
                if (!std::isfinite(c) || std::abs(c) > 1e8) fail(k, v.text, file);
            s.*k.vec = v.v;
            return;
    }
}

/// The source text of a TOML value (for "found ..."), e.g. an integer too large for 64 bits
/// that toml11 has wrapped around.
std::string sourceText(const toml::value &v) {
    const auto loc = v.location();
    const std::string &line = loc.line_str();
    if (loc.column() >= 1 && loc.column() - 1 + loc.region() <= line.size() && loc.region() > 0)
        return line.substr(loc.column() - 1, loc.region());
    return toml::format(v);
}

Value fromToml(const KeyDef &k, const toml::value &t, const std::string &file) {
    Value v;
    v.text = sourceText(t);
    auto wrongType = [&] { fail(k, v.text, file); };
    switch (k.kind) {
        case Kind::String:
            if (!t.is_string()) wrongType();
            v.s = t.as_string().str;
            break;
        case Kind::Time:
            if (t.is_integer()) {
                if (isHugeIntegerText(v.text)) wrongType();
                v.s = std::to_string(t.as_integer());
            } else if (t.is_string()) {
                v.s = t.as_string().str;
            } else if (t.is_local_date()) {
                v.s = v.text;
            } else {
                wrongType();
            }
            break;
        case Kind::Int:
        case Kind::Seed:
            if (!t.is_integer() || isHugeIntegerText(v.text)) wrongType();
            v.i = t.as_integer();
            break;
        case Kind::Float:
            if (t.is_floating())
                v.d = t.as_floating();
            else if (t.is_integer() && !isHugeIntegerText(v.text))
                v.d = double(t.as_integer());
            else
                wrongType();
            break;
        case Kind::Bool:
            if (!t.is_boolean()) wrongType();
            v.b = t.as_boolean();
            break;
        case Kind::Vec3:
            if (!t.is_array() || t.as_array().size() != 3) wrongType();
            for (const auto &e : t.as_array()) {
                if (e.is_floating())
                    v.v.push_back(e.as_floating());
                else if (e.is_integer() && !isHugeIntegerText(sourceText(e)))
                    v.v.push_back(double(e.as_integer()));
                else
                    wrongType();
            }
            break;
    }
    return v;
}

bool parseDouble(const std::string &text, double &out) {
    if (text.empty() || std::isspace(static_cast<unsigned char>(text[0]))) return false;
    char *end = nullptr;
    out = std::strtod(text.c_str(), &end);
    return end == text.c_str() + text.size();
}

Value fromText(const KeyDef &k, const std::string &text) {
    Value v;
    v.text = text;
    v.s = text;
    auto bad = [&] { fail(k, "'" + text + "'"); };
    switch (k.kind) {
        case Kind::String:
        case Kind::Time:
            break;
        case Kind::Int:
        case Kind::Seed:
            if (!isIntegerText(text, &v.i)) {
                if (isHugeIntegerText(text)) fail(k, text);
                bad();
            }
            break;
        case Kind::Float:
            if (!parseDouble(text, v.d)) bad();
            break;
        case Kind::Bool:
            if (text == "true" || text == "1" || text == "yes")
                v.b = true;
            else if (text == "false" || text == "0" || text == "no")
                v.b = false;
            else
                bad();
            break;
        case Kind::Vec3: {
            std::stringstream ss(text);
            std::string item;
            while (std::getline(ss, item, ',')) {
                double d = 0;
                if (!parseDouble(item, d)) bad();
                v.v.push_back(d);
            }
            if (v.v.size() != 3 || text.back() == ',') bad();
            break;
        }
    }
    return v;
}

/// The current value of a key as TOML text ("" for an unset optional).
std::string tomlText(const KeyDef &k, const SceneConfig &s) {
    switch (k.kind) {
        case Kind::String:
            return quote(s.*k.str);
        case Kind::Time:
            if (s.timeSpec.empty()) return std::to_string(s.timeStep);
            return isIntegerText(s.timeSpec) ? s.timeSpec : quote(s.timeSpec);
        case Kind::Int:
            return std::to_string(s.*k.integer);
        case Kind::Seed:
            return std::to_string(s.*k.seed);
        case Kind::Float:
            return fmt(s.*k.real);
        case Kind::Bool:
            return s.*k.flagMember ? "true" : "false";
        case Kind::Vec3: {
            if (!(s.*k.vec)) return "";
            const auto &a = *(s.*k.vec);
            return "[" + fmt(a[0]) + ", " + fmt(a[1]) + ", " + fmt(a[2]) + "]";
        }
    }
    return "";
}

/// The current value as a checkable Value (validateScene on a built SceneConfig).
Value currentValue(const KeyDef &k, const SceneConfig &s) {
    Value v;
    switch (k.kind) {
        case Kind::String:
            v.s = s.*k.str;
            break;
        case Kind::Time:
            v.s = s.timeSpec.empty() ? std::to_string(s.timeStep) : s.timeSpec;
            break;
        case Kind::Int:
            v.i = s.*k.integer;
            break;
        case Kind::Seed:
            v.i = s.*k.seed;
            break;
        case Kind::Float:
            v.d = s.*k.real;
            break;
        case Kind::Bool:
            v.b = s.*k.flagMember;
            break;
        case Kind::Vec3:
            if (s.*k.vec) v.v = *(s.*k.vec);
            break;
    }
    v.text = k.kind == Kind::Float ? plain(v.d) : tomlText(k, s);
    return v;
}

std::string typeName(Kind kind) {
    switch (kind) {
        case Kind::String:
            return "string";
        case Kind::Int:
        case Kind::Seed:
            return "int";
        case Kind::Float:
            return "float";
        case Kind::Bool:
            return "bool";
        case Kind::Vec3:
            return "[x, y, z]";
        case Kind::Time:
            return "int or string";
    }
    return "";
}

/// The keys of `section` in table order, comma-separated ("" for no such section); with
/// section "" the sections themselves.
std::string validNames(const std::string &section) {
    std::string out, last;
    for (const auto &k : keyTable()) {
        const std::string name = section.empty() ? k.section : k.key;
        if (section.empty() ? name == last : k.section != section) continue;
        out += (out.empty() ? "" : ", ") + name;
        last = name;
    }
    return out;
}
std::string validKeys(const std::string &section) { return validNames(section); }
std::string validSections() { return validNames(""); }

// ---------------------------------------------------------------------------------------
// Time specs

struct TimeSpecParsed {
    enum class Kind { Index, First, Last, Date } kind = Kind::Index;
    long long index = 0;
    double seconds = 0.0;    // seconds since 1970-01-01T00:00:00Z (proleptic Gregorian)
    double precision = 1.0;  // the spec covers [seconds, seconds + precision)
};

bool digits(const std::string &s, std::size_t pos, std::size_t n, int &out) {
    if (pos + n > s.size()) return false;
    out = 0;
    for (std::size_t i = pos; i < pos + n; ++i) {
        if (!std::isdigit(static_cast<unsigned char>(s[i]))) return false;
        out = out * 10 + (s[i] - '0');
    }
    return true;
}

/// "" on success, else what is wrong.
std::string parseTimeSpec(const std::string &spec, TimeSpecParsed &p) {
    if (spec == "first") {
        p.kind = TimeSpecParsed::Kind::First;
        return "";
    }
    if (spec == "last") {
        p.kind = TimeSpecParsed::Kind::Last;
        return "";
    }
    if (isIntegerText(spec, &p.index)) {
        if (std::llabs(p.index) > 1000000000LL) return "index too large";
        p.kind = TimeSpecParsed::Kind::Index;
        return "";
    }
    // YYYY-MM-DD[(T| )HH[:MM[:SS]]][Z]
    int y = 0, mo = 0, d = 0, h = 0, mi = 0, se = 0;
    if (!digits(spec, 0, 4, y) || spec.size() < 10 || spec[4] != '-' || !digits(spec, 5, 2, mo) ||
        spec[7] != '-' || !digits(spec, 8, 2, d))
        return "not an index, first, last or a YYYY-MM-DD date";
    if (mo < 1 || mo > 12 || d < 1 || d > 31) return "no such date";
    double precision = 86400.0;
    std::size_t pos = 10;
    if (pos < spec.size() && (spec[pos] == 'T' || spec[pos] == ' ')) {
        if (!digits(spec, pos + 1, 2, h) || h > 23) return "bad hour";
        precision = 3600.0;
        pos += 3;
        if (pos < spec.size() && spec[pos] == ':') {
            if (!digits(spec, pos + 1, 2, mi) || mi > 59) return "bad minute";
            precision = 60.0;
            pos += 3;
            if (pos < spec.size() && spec[pos] == ':') {
                if (!digits(spec, pos + 1, 2, se) || se > 60) return "bad second";
                precision = 1.0;
                pos += 3;
            }
        }
    }
    if (pos < spec.size() && spec[pos] == 'Z') ++pos;
    if (pos != spec.size()) return "unexpected '" + spec.substr(pos) + "'";
    p.kind = TimeSpecParsed::Kind::Date;
    p.seconds = double(daysFromCivil(y, mo, d)) * 86400.0 + h * 3600.0 + mi * 60.0 + se;
    p.precision = precision;
    return "";
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Public API

const std::vector<SceneKeyInfo> &sceneKeys() {
    static const std::vector<SceneKeyInfo> keys = [] {
        std::vector<SceneKeyInfo> out;
        const SceneConfig defaults;
        for (const auto &k : keyTable()) {
            SceneKeyInfo i;
            i.section = k.section;
            i.key = k.key;
            i.flag = k.flag;
            i.type = typeName(k.kind);
            i.defaultText = k.defaultText ? k.defaultText : tomlText(k, defaults);
            if (k.kind == Kind::String && !k.defaultText) i.defaultText = defaults.*k.str;
            i.expected = k.kind == Kind::Bool ? "" : expectedText(k);
            i.help = k.help;
            out.push_back(i);
        }
        return out;
    }();
    return keys;
}

std::optional<ClipSpec> parseClip(const std::string &text) {
    if (text.size() < 3 || (text[0] != 'x' && text[0] != 'y') || (text[1] != '<' && text[1] != '>'))
        return std::nullopt;
    try {
        std::size_t used = 0;
        const double f = std::stod(text.substr(2), &used);
        if (used != text.size() - 2 || !(f >= 0.0 && f <= 1.0)) return std::nullopt;
        return ClipSpec{text[0] == 'x' ? 0 : 1, text[1] == '<', f};
    } catch (const std::exception &) {
        return std::nullopt;
    }
}

std::optional<std::vector<ClipHalfSpace>> parseClipList(const std::string &text) {
    std::vector<ClipHalfSpace> out;
    std::string item;
    std::vector<std::string> items;
    for (char c : text) {
        if (c == ';') {
            items.push_back(item);
            item.clear();
        } else if (c != ' ' && c != '\t') {
            item += c;
        }
    }
    items.push_back(item);
    for (const std::string &it : items) {
        const std::size_t op = it.find_first_of("<>");
        if (op == std::string::npos || op == 0 ||
            it.find_first_of("<>", op + 1) != std::string::npos)
            return std::nullopt;
        ClipHalfSpace h;
        try {
            std::size_t used = 0;
            const std::string rhs = it.substr(op + 1);
            if (rhs.empty()) return std::nullopt;
            h.bound = std::stod(rhs, &used);
            if (used != rhs.size() || !std::isfinite(h.bound)) return std::nullopt;
        } catch (const std::exception &) {
            return std::nullopt;
        }
        // The terms: [+|-][number][*](x|y|z)
        const std::string lhs = it.substr(0, op);
        std::size_t i = 0;
        bool any = false;
        while (i < lhs.size()) {
            double sign = 1.0;
            if (lhs[i] == '+' || lhs[i] == '-') {
                sign = lhs[i] == '-' ? -1.0 : 1.0;
                ++i;
            } else if (any) {
                return std::nullopt;  // terms are joined by + or -
            }
            double c = 1.0;
            const std::size_t var = lhs.find_first_of("xyz", i);
            if (var == std::string::npos) return std::nullopt;
            std::string num = lhs.substr(i, var - i);
            if (!num.empty() && num.back() == '*') num.pop_back();
            if (!num.empty()) {
                try {
                    std::size_t used = 0;
                    c = std::stod(num, &used);
                    if (used != num.size() || !std::isfinite(c)) return std::nullopt;
                } catch (const std::exception &) {
                    return std::nullopt;
                }
            }
            h.coef[lhs[var] - 'x'] += sign * c;
            any = true;
            i = var + 1;
        }
        if (!any || (h.coef[0] == 0.0 && h.coef[1] == 0.0 && h.coef[2] == 0.0)) return std::nullopt;
        if (it[op] == '>') {
            for (double &c : h.coef) c = -c;
            h.bound = -h.bound;
        }
        // The cut must keep some of the grid box (u in [0, 1]^3): its lowest corner
        double lowest = 0.0;
        for (double c : h.coef) lowest += std::min(c, 0.0);
        if (!(lowest <= h.bound)) return std::nullopt;
        out.push_back(h);
    }
    return out;
}

std::optional<SliceSpec> parseSliceSpec(const std::string &text) {
    SliceSpec s;
    std::string body;
    if (text.rfind("depth:", 0) == 0) {
        body = text.substr(6);
    } else if (text.rfind("layer:", 0) == 0) {
        s.byLayer = true;
        body = text.substr(6);
    } else {
        return std::nullopt;
    }
    try {
        std::size_t used = 0;
        if (body.empty()) return std::nullopt;
        const double v = std::stod(body, &used);
        if (used != body.size() || !std::isfinite(v) || v < 0.0) return std::nullopt;
        if (s.byLayer) {
            if (v != std::floor(v) || v > 100000) return std::nullopt;
            s.layer = int(v);
        } else {
            s.depth = v;
        }
    } catch (const std::exception &) {
        return std::nullopt;
    }
    return s;
}

namespace {

SceneConfig sceneFromToml(const toml::value &root, const std::string &path, SceneConfig base,
                          SceneOrigins *origins);

}  // namespace

void checkUtf8Text(const std::string &text, const std::string &name) {
    const auto *p = reinterpret_cast<const unsigned char *>(text.data());
    const std::size_t n = text.size();
    std::size_t line = 1, lineStart = 0;
    for (std::size_t i = 0; i < n;) {
        const unsigned c = p[i];
        std::size_t len = 0;
        unsigned cp = 0, min = 0;
        if (c < 0x80) {
            if (c == '\n') {
                ++line;
                lineStart = i + 1;
            }
            ++i;
            continue;
        } else if ((c & 0xE0) == 0xC0) {
            len = 2, cp = c & 0x1F, min = 0x80;
        } else if ((c & 0xF0) == 0xE0) {
            len = 3, cp = c & 0x0F, min = 0x800;
        } else if ((c & 0xF8) == 0xF0) {
            len = 4, cp = c & 0x07, min = 0x10000;
        }
        bool ok = len > 0 && i + len <= n;
        for (std::size_t k = 1; ok && k < len; ++k) {
            ok = (p[i + k] & 0xC0) == 0x80;
            cp = (cp << 6) | (p[i + k] & 0x3F);
        }
        ok = ok && cp >= min && cp <= 0x10FFFF && !(cp >= 0xD800 && cp <= 0xDFFF);
        if (!ok) {
            char hex[8];
            std::snprintf(hex, sizeof hex, "0x%02X", c);
            throw Error(name + ": line " + std::to_string(line) + ", column " +
                        std::to_string(i - lineStart + 1) + ": byte " + hex +
                        " is not UTF-8 (expected a UTF-8 text file, as TOML is; save the file as "
                        "UTF-8)");
        }
        i += len;
    }
}

std::string readTomlText(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open: " + std::strerror(errno));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) throw Error(path + ": cannot read: " + std::strerror(errno));
    checkUtf8Text(text, path);
    return text;
}

SceneConfig parseSceneFile(const std::string &path, SceneConfig base, SceneOrigins *origins) {
    toml::value root;
    try {
        std::istringstream in(readTomlText(path));
        root = toml::parse(in, path);
    } catch (const Error &e) {
        throw UsageError(e.what());
    } catch (const toml::syntax_error &e) {
        throw UsageError(path + ": not a valid TOML scene file:\n" + e.what());
    } catch (const std::exception &e) {
        throw UsageError(path + ": cannot read scene file: " + e.what());
    }
    return sceneFromToml(root, path, std::move(base), origins);
}

SceneConfig parseSceneText(const std::string &text, const std::string &name, SceneConfig base,
                           SceneOrigins *origins) {
    toml::value root;
    try {
        checkUtf8Text(text, name);
        std::istringstream in(text);
        root = toml::parse(in, name);
    } catch (const Error &e) {
        throw UsageError(e.what());
    } catch (const toml::syntax_error &e) {
        throw UsageError(name + ": not a valid TOML scene:\n" + e.what());
    } catch (const std::exception &e) {
        throw UsageError(name + ": cannot parse the scene: " + e.what());
    }
    return sceneFromToml(root, name, std::move(base), origins);
}

namespace {

SceneConfig sceneFromToml(const toml::value &root, const std::string &path, SceneConfig base,
                          SceneOrigins *origins) {
    if (!root.is_table()) throw UsageError(path + ": expected a TOML table at the top level");
    for (const auto &[section, table] : root.as_table()) {
        if (section == "movie") continue;  // read by 'lakecast movie' (src/movie/movie_settings.h)
        if (!table.is_table())
            throw UsageError(path + ": '" + section +
                             "' must be a [section]; valid sections: " + validSections());
        const std::string keys = validKeys(section);
        if (keys.empty())
            throw UsageError(path + ": unknown section [" + section +
                             "]; valid sections: " + validSections());
        for (const auto &[key, value] : table.as_table()) {
            if (section == "camera" && key == "keyframe") continue;  // movie camera path
            const KeyDef *k = findKey(section, key);
            if (!k)
                throw UsageError(path + ": unknown key '" + section + "." + key +
                                 "'; valid keys in [" + section + "]: " + keys);
            checkAndStore(*k, base, fromToml(*k, value, path), path);
            if (origins) (*origins)[k->name()] = path;
        }
    }
    return base;
}

}  // namespace

SceneConfig loadSceneFile(const std::string &path, SceneConfig base) {
    SceneOrigins origins;
    SceneConfig s = parseSceneFile(path, std::move(base), &origins);
    validateScene(s, &origins);
    return s;
}

void setSceneKeyFromText(SceneConfig &scene, const std::string &name, const std::string &text) {
    const KeyDef &k = keyByName(name);
    checkAndStore(k, scene, fromText(k, text), "");
}

void validateScene(const SceneConfig &s, const SceneOrigins *origins, bool imageOutput) {
    auto fileOf = [origins](const std::string &name) {
        if (!origins) return std::string();
        const auto it = origins->find(name);
        return it == origins->end() ? std::string() : it->second;
    };
    // Every key on its own
    for (const auto &k : keyTable()) {
        if (!imageOutput && k.name() == "output.file") continue;
        SceneConfig scratch;
        checkAndStore(k, scratch, currentValue(k, s), fileOf(k.name()));
    }
    // Rules between keys
    auto need = [&](bool ok, const std::string &name, const std::string &message) {
        if (ok) return;
        const KeyDef &k = keyByName(name);
        const std::string file = fileOf(name);
        throw UsageError((file.empty() ? "" : file + ": ") + k.label() + ": " + message);
    };
    need(s.levels >= s.bins, "tf.levels",
         "expected at least tf.bins (" + std::to_string(s.bins) + ") levels, found " +
             std::to_string(s.levels));
    need(s.position.has_value() == s.target.has_value(),
         s.position ? "camera.position" : "camera.target",
         "camera.position and camera.target go together; found only " +
             std::string(s.position ? "the position" : "the target"));
    if (s.position && s.target) {
        const auto &p = *s.position, &t = *s.target;
        const double d[3] = {t[0] - p[0], t[1] - p[1], t[2] - p[2]};
        const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        const double scale = std::max({1.0, std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
        need(len > 1e-6 * scale, "camera.target",
             "expected a point away from camera.position, found the same point [" + plain(t[0]) +
                 ", " + plain(t[1]) + ", " + plain(t[2]) + "]");
        const std::vector<double> up = s.up ? *s.up : std::vector<double>{0, 0, 1};
        const double ul = std::sqrt(up[0] * up[0] + up[1] * up[1] + up[2] * up[2]);
        need(ul > 0, "camera.up", "expected a non-zero up vector, found [0, 0, 0]");
        const double c[3] = {d[1] * up[2] - d[2] * up[1], d[2] * up[0] - d[0] * up[2],
                             d[0] * up[1] - d[1] * up[0]};
        const double sine = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) / (len * ul);
        need(sine > 1e-3, "camera.up",
             "expected an up vector not along the view direction (target - position); found [" +
                 plain(up[0]) + ", " + plain(up[1]) + ", " + plain(up[2]) +
                 "] (set camera.up / --up, e.g. 0,1,0 for a view straight down)");
    }
}

void validateSceneForGrid(const SceneConfig &s, const GridGeometry &g,
                          const std::string &dataPath) {
    // The same reference spacing and box as Volume, without building it
    const float e = s.exaggeration > 0 ? float(s.exaggeration) : automaticExaggeration(g);
    const double hMax = g.maxDepth();
    double minDl = 1.0;
    if (g.nk > 1) {
        minDl = g.levels[1] - g.levels[0];
        for (int k = 2; k < g.nk; ++k)
            minDl = std::min(minDl, double(g.levels[k] - g.levels[k - 1]));
    } else {
        minDl = g.vertical == VerticalKind::Sigma ? 1.0 : std::max(hMax, 1e-3);
    }
    const double dzTrue = g.vertical == VerticalKind::Sigma ? minDl * hMax : minDl;
    const double dz = dzTrue > 0 ? dzTrue * e : std::min(g.dx, g.dy);
    const double spacing = std::min({double(g.dx), double(g.dy), dz});
    const double ex = double(g.nx) * g.dx, ey = double(g.ny) * g.dy, ez = hMax * e;
    const double diagonal = std::sqrt(ex * ex + ey * ey + ez * ez);
    if (!(spacing > 0) || !std::isfinite(diagonal)) return;  // the Volume reports bad grids
    const double samples = diagonal / (s.step * spacing);
    if (samples > kMaxSamplesPerRay) {
        const double minStep = diagonal / (kMaxSamplesPerRay * spacing);
        std::ostringstream os;
        os << "render.step (--step): expected at least " << std::setprecision(3) << minStep
           << " for " << dataPath << " (at most " << plain(kMaxSamplesPerRay)
           << " samples along the grid box's diagonal), found " << plain(s.step) << " ("
           << std::setprecision(3) << samples << " samples per ray)";
        throw UsageError(os.str());
    }
}

std::string checkTimeSpec(const std::string &spec) {
    TimeSpecParsed p;
    return parseTimeSpec(spec, p);
}

int resolveTimeSpec(const std::string &spec, bool nearest, const Dataset &data,
                    const std::string &what) {
    TimeSpecParsed p;
    const std::string why = parseTimeSpec(spec, p);
    const int n = data.timeCount();
    const std::string range = std::to_string(n) + " time steps (0.." + std::to_string(n - 1) +
                              ", or -" + std::to_string(n) + "..-1 from the end)";
    if (!why.empty()) throw UsageError(what + ": '" + spec + "': " + why);
    switch (p.kind) {
        case TimeSpecParsed::Kind::First:
            return 0;
        case TimeSpecParsed::Kind::Last:
            return n - 1;
        case TimeSpecParsed::Kind::Index: {
            const long long t = p.index < 0 ? n + p.index : p.index;
            if (t < 0 || t >= n)
                throw UsageError(what + ": step " + spec + " is out of range: " + data.path() +
                                 " has " + range);
            return int(t);
        }
        case TimeSpecParsed::Kind::Date:
            break;
    }
    int best = 0;
    std::vector<int> inside;
    for (int t = 0; t < n; ++t) {
        const double ts = data.timeSeconds(t);
        if (ts >= p.seconds - 0.5 && ts < p.seconds + p.precision - 0.5) inside.push_back(t);
        if (std::abs(ts - p.seconds) < std::abs(data.timeSeconds(best) - p.seconds)) best = t;
    }
    if (inside.size() == 1) return inside[0];
    if (inside.size() > 1 && !nearest) {
        std::string l;
        for (int t : inside) l += (l.empty() ? "" : ", ") + data.timeLabel(t);
        throw UsageError(what + ": '" + spec + "' matches " + std::to_string(inside.size()) +
                         " time steps of " + data.path() + " (" + l +
                         "); give the time of day too");
    }
    if (nearest) return inside.empty() ? best : inside[0];
    throw UsageError(what + ": no time step of " + data.path() + " is at '" + spec +
                     "'; the file has " + std::to_string(n) + " from " + data.timeLabel(0) +
                     " to " + data.timeLabel(n - 1) + "; the nearest is step " +
                     std::to_string(best) + " = " + data.timeLabel(best) +
                     " (use --time-nearest / data.time_nearest = true to take it)");
}

SceneConfig resolveSceneForDataset(SceneConfig s, const Dataset &data, std::ostream *log) {
    const std::string spec = s.timeSpec.empty() ? std::to_string(s.timeStep) : s.timeSpec;
    s.timeStep = resolveTimeSpec(spec, s.timeNearest, data);
    s.timeSpec.clear();
    if (log) *log << "time step " << s.timeStep << " = " << data.timeLabel(s.timeStep) << "\n";
    validateSceneForGrid(s, data.grid(), data.path());
    return s;
}

std::string sceneToToml(const SceneConfig &s, bool withOutput) {
    std::ostringstream os;
    std::string last;
    for (const auto &k : keyTable()) {
        if (!withOutput && k.name() == "output.file") continue;
        const std::string v = tomlText(k, s);
        if (v.empty()) continue;
        if (k.section != last) {
            os << (last.empty() ? "" : "\n") << "[" << k.section << "]\n";
            last = k.section;
        }
        os << k.key << " = " << v << "\n";
    }
    return os.str();
}

std::string sceneFileHelp() {
    std::ostringstream os;
    os << "Scene file (TOML) keys and their flags; flags override the file:\n";
    for (const auto &k : sceneKeys()) {
        os << "  " << std::left << std::setw(24) << k.name() << std::setw(17) << k.flag
           << std::setw(14) << k.type << "default "
           << (k.defaultText.empty() ? "\"\"" : k.defaultText) << "\n      " << k.help
           << (k.expected.empty() ? "" : "; " + k.expected) << "\n";
    }
    return os.str();
}

std::string sceneKeysMarkdown() {
    auto cell = [](std::string s) {
        std::string out;
        for (char c : s) {
            if (c == '|')
                out += "\\|";
            else
                out += c;
        }
        return out;
    };
    std::ostringstream os;
    os << "| key | flag | type | default | meaning |\n|---|---|---|---|---|\n";
    for (const auto &k : sceneKeys()) {
        os << "| `" << k.name() << "` | " << (k.flag.empty() ? "" : "`" + k.flag + "`") << " | "
           << cell(k.type) << " | " << cell(k.defaultText) << " | " << cell(k.help)
           << (k.expected.empty() ? "" : "; " + cell(k.expected)) << " |\n";
    }
    return os.str();
}

}  // namespace lakecast
