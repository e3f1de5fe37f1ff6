// scene.cpp -- the TOML scene file.
//
// A scene file holds everything a `lakecast render` flag can say; flags override it.
// Sections and keys (all optional; the defaults render the embedded demo lake):
//
// | key                   | type      | default       | meaning |
// |-----------------------|-----------|---------------|---------|
// | data.file             | string    | (demo lake)   | CF NetCDF model output |
// | data.variable         | string    | (main field)  | variable name or standard_name |
// | data.time             | int       | 0             | time step index |
// | data.shoreline        | string    | (demo / mask) | GeoJSON / shapefile / GeoPackage shoreline
// | | data.feature          | string    | ""            | KEY=VALUE attribute filter, e.g.
// name=Chao Hu | | data.bathymetry       | string    | (depth var)   | GeoTIFF / ESRI ASCII grid,
// depth positive down | | tf.kind               | string    | frequency     | segment, linear or
// frequency | | tf.bins               | int       | 10            | histogram bins N | | tf.levels
// | int       | 256           | colour levels P | | tf.palette            | string    | paper |
// palette name or palette file | | tf.range              | string    | minmax        | minmax,
// LO:HI or pA:pB (percentiles) | | tf.scope              | string    | series        | series (all
// time steps) or frame | | tf.alpha_min          | float     | 0.02          | opacity at the
// lowest value | | tf.alpha_max          | float     | 0.6           | opacity at the highest value
// | | tf.gamma              | float     | 1             | opacity exponent | | tf.kd | float     |
// ln4/Hmax      | depth attenuation per metre (negative = default) | | camera.view           |
// string    | oblique       | named view: oblique, top, north, south, east, west, reference | |
// camera.position       | [x,y,z]   | (from view)   | render space: lake-local m, z exaggerated |
// | camera.target         | [x,y,z]   | (from view)   | look-at point |
// | camera.up             | [x,y,z]   | [0,0,1]       | up vector |
// | camera.fov            | float     | 35            | vertical field of view, degrees |
// | camera.projection     | string    | perspective   | perspective or orthographic |
// | render.width          | int       | 1280          | image width, px |
// | render.height         | int       | 720           | image height, px |
// | render.spp            | int       | 1             | samples per pixel (stratified jitter) |
// | render.seed           | int       | 1             | jitter seed |
// | render.step           | float     | 0.5           | step, fraction of the smallest exaggerated
// voxel spacing | | render.exaggeration   | float     | 0 (auto)      | vertical exaggeration; 0 =
// deepest point at 4 % of extent | | render.shading        | bool      | false         | gradient
// Blinn-Phong shading of the volume | | render.early_exit     | float     | 0.995         | stop a
// ray at this opacity | | render.marcher        | string    | simd          | simd or scalar | |
// render.clip           | string    | ""            | section: keep x<F, x>F, y<F or y>F (F a
// fraction of the grid box) | | surfaces.bed          | bool      | true          | draw the
// lakebed as a shaded surface | | surfaces.bed_tint     | bool      | true          | tint the bed
// by depth (cmocean deep) | | surfaces.contours     | float     | 0             | bed contour
// interval in m, 0 = none | | surfaces.walls        | bool      | true          | draw the shore
// walls | | surfaces.water_surface| bool      | false         | draw a translucent water surface |
// | surfaces.background   | string    | gradient      | gradient, transparent or #rrggbb |
// | overlays.colour_bar   | bool      | true          | colour bar with the variable's name and
// units | | overlays.title        | string    | ""            | title text | | overlays.timestamp
// | bool      | true          | the time step's date | | overlays.scale_bar    | bool      | true
// | horizontal scale bar (km) | | output.file           | string    | lakecast.png  | .png (8-bit
// sRGB), .exr (linear float), .tif (16-bit) |
#include "src/scene.h"

#include <cmath>
#include <functional>
#include <iomanip>
#include <map>
#include <sstream>
#include <toml.hpp>

#include "geometry/error.h"

namespace lakecast {
namespace {

struct Field {
    std::string section, key, type, help;
    std::function<void(SceneConfig &, const toml::value &, const std::string &where)> set;
    std::function<std::string(const SceneConfig &)> get;
};

std::string quote(const std::string &s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        out += c;
    }
    return out + "\"";
}

std::string fmt(double v) {
    std::ostringstream os;
    os << std::setprecision(10) << v;
    std::string s = os.str();
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
    return s;
}

[[noreturn]] void typeError(const std::string &where, const char *expected, const toml::value &v) {
    std::ostringstream os;
    os << where << ": expected " << expected << ", found " << toml::format(v);
    throw Error(os.str());
}

template <typename T>
Field makeField(const char *section, const char *key, T SceneConfig::*member, const char *help);

template <>
Field makeField<std::string>(const char *section, const char *key, std::string SceneConfig::*m,
                             const char *help) {
    return {section,
            key,
            "string",
            help,
            [m](SceneConfig &s, const toml::value &v, const std::string &where) {
                if (!v.is_string()) typeError(where, "a string", v);
                s.*m = v.as_string().str;
            },
            [m](const SceneConfig &s) { return quote(s.*m); }};
}

template <>
Field makeField<int>(const char *section, const char *key, int SceneConfig::*m, const char *help) {
    return {section,
            key,
            "int",
            help,
            [m](SceneConfig &s, const toml::value &v, const std::string &where) {
                if (!v.is_integer()) typeError(where, "an integer", v);
                s.*m = int(v.as_integer());
            },
            [m](const SceneConfig &s) { return std::to_string(s.*m); }};
}

template <>
Field makeField<unsigned>(const char *section, const char *key, unsigned SceneConfig::*m,
                          const char *help) {
    return {section,
            key,
            "int",
            help,
            [m](SceneConfig &s, const toml::value &v, const std::string &where) {
                if (!v.is_integer() || v.as_integer() < 0)
                    typeError(where, "a non-negative integer", v);
                s.*m = unsigned(v.as_integer());
            },
            [m](const SceneConfig &s) { return std::to_string(s.*m); }};
}

template <>
Field makeField<double>(const char *section, const char *key, double SceneConfig::*m,
                        const char *help) {
    return {section,
            key,
            "float",
            help,
            [m](SceneConfig &s, const toml::value &v, const std::string &where) {
                if (v.is_floating())
                    s.*m = v.as_floating();
                else if (v.is_integer())
                    s.*m = double(v.as_integer());
                else
                    typeError(where, "a number", v);
            },
            [m](const SceneConfig &s) { return fmt(s.*m); }};
}

template <>
Field makeField<bool>(const char *section, const char *key, bool SceneConfig::*m,
                      const char *help) {
    return {section,
            key,
            "bool",
            help,
            [m](SceneConfig &s, const toml::value &v, const std::string &where) {
                if (!v.is_boolean()) typeError(where, "true or false", v);
                s.*m = v.as_boolean();
            },
            [m](const SceneConfig &s) { return std::string(s.*m ? "true" : "false"); }};
}

using Vec = std::optional<std::vector<double>>;
template <>
Field makeField<Vec>(const char *section, const char *key, Vec SceneConfig::*m, const char *help) {
    return {section,
            key,
            "[x, y, z]",
            help,
            [m](SceneConfig &s, const toml::value &v, const std::string &where) {
                if (!v.is_array() || v.as_array().size() != 3)
                    typeError(where, "an array of 3 numbers", v);
                std::vector<double> out;
                for (const auto &e : v.as_array()) {
                    if (e.is_floating())
                        out.push_back(e.as_floating());
                    else if (e.is_integer())
                        out.push_back(double(e.as_integer()));
                    else
                        typeError(where, "an array of 3 numbers", v);
                }
                s.*m = out;
            },
            [m](const SceneConfig &s) {
                if (!(s.*m)) return std::string();
                const auto &a = *(s.*m);
                return "[" + fmt(a[0]) + ", " + fmt(a[1]) + ", " + fmt(a[2]) + "]";
            }};
}

const std::vector<Field> &fields() {
    static const std::vector<Field> table = {
        makeField("data", "file", &SceneConfig::dataPath,
                  "CF NetCDF model output (empty = demo lake)"),
        makeField("data", "variable", &SceneConfig::variable, "variable name or standard_name"),
        makeField("data", "time", &SceneConfig::timeStep, "time step index"),
        makeField("data", "shoreline", &SceneConfig::shorelinePath,
                  "shoreline file (GeoJSON/shp/gpkg)"),
        makeField("data", "feature", &SceneConfig::feature, "KEY=VALUE shoreline feature filter"),
        makeField("data", "bathymetry", &SceneConfig::bathymetryPath,
                  "bathymetry raster (GeoTIFF/ASC)"),
        makeField("data", "bathymetry_sign", &SceneConfig::bathymetrySign,
                  "depth, elevation or auto"),
        makeField("data", "land_value", &SceneConfig::landValue, "raster value marking land"),
        makeField("data", "datum_offset", &SceneConfig::datumOffset,
                  "water surface above the raster's datum, m"),
        makeField("data", "georef", &SceneConfig::georef, "[CRS,]XMIN,YMIN,CELL of the raster"),
        makeField("tf", "kind", &SceneConfig::tf, "segment, linear or frequency"),
        makeField("tf", "bins", &SceneConfig::bins, "histogram bins N"),
        makeField("tf", "levels", &SceneConfig::levels, "colour levels P"),
        makeField("tf", "palette", &SceneConfig::palette, "palette name or file"),
        makeField("tf", "range", &SceneConfig::range, "minmax, LO:HI or pA:pB"),
        makeField("tf", "scope", &SceneConfig::scope, "series or frame"),
        makeField("tf", "alpha_min", &SceneConfig::alphaMin, "opacity at the lowest value"),
        makeField("tf", "alpha_max", &SceneConfig::alphaMax, "opacity at the highest value"),
        makeField("tf", "gamma", &SceneConfig::gamma, "opacity exponent"),
        makeField("tf", "kd", &SceneConfig::depthK, "depth attenuation per metre (<0 = ln4/Hmax)"),
        makeField("tf", "scale", &SceneConfig::scale, "value scale: linear or log"),
        makeField("tf", "min_levels", &SceneConfig::minLevels,
                  "frequency TF: at least K levels per non-empty bin (0 = the paper's)"),
        makeField("camera", "view", &SceneConfig::view,
                  "oblique, top, north, south, east, west, reference"),
        makeField("camera", "position", &SceneConfig::position, "camera position (render space)"),
        makeField("camera", "target", &SceneConfig::target, "look-at point (render space)"),
        makeField("camera", "up", &SceneConfig::up, "up vector"),
        makeField("camera", "fov", &SceneConfig::fovDegrees, "vertical field of view, degrees"),
        makeField("camera", "projection", &SceneConfig::projection, "perspective or orthographic"),
        makeField("render", "width", &SceneConfig::width, "image width, px"),
        makeField("render", "height", &SceneConfig::height, "image height, px"),
        makeField("render", "spp", &SceneConfig::spp, "samples per pixel"),
        makeField("render", "seed", &SceneConfig::seed, "jitter seed"),
        makeField("render", "step", &SceneConfig::step, "step / smallest exaggerated spacing"),
        makeField("render", "exaggeration", &SceneConfig::exaggeration,
                  "vertical exaggeration (0 = auto)"),
        makeField("render", "shading", &SceneConfig::shading, "gradient shading of the volume"),
        makeField("render", "early_exit", &SceneConfig::earlyExit, "stop a ray at this opacity"),
        makeField("render", "marcher", &SceneConfig::marcher, "simd or scalar"),
        makeField("render", "clip", &SceneConfig::clip, "section: x<F, x>F, y<F or y>F"),
        makeField("surfaces", "bed", &SceneConfig::bed, "draw the lakebed"),
        makeField("surfaces", "bed_tint", &SceneConfig::bedTint, "tint the bed by depth"),
        makeField("surfaces", "contours", &SceneConfig::contours,
                  "bed contour interval m (0 = none)"),
        makeField("surfaces", "walls", &SceneConfig::walls, "draw the shore walls"),
        makeField("surfaces", "water_surface", &SceneConfig::waterSurface,
                  "translucent water surface"),
        makeField("surfaces", "background", &SceneConfig::background,
                  "gradient, transparent or #rrggbb"),
        makeField("overlays", "colour_bar", &SceneConfig::colourBar, "colour bar"),
        makeField("overlays", "bar_label", &SceneConfig::barLabel,
                  "colour bar label (empty = the variable's name)"),
        makeField("overlays", "units", &SceneConfig::units,
                  "colour bar units (empty = the file's, pretty-printed)"),
        makeField("overlays", "bar_orientation", &SceneConfig::barOrientation,
                  "colour bar: vertical or horizontal"),
        makeField("overlays", "title", &SceneConfig::title, "title text"),
        makeField("overlays", "timestamp", &SceneConfig::timestamp, "time stamp"),
        makeField("overlays", "scale_bar", &SceneConfig::scaleBar, "scale bar"),
        makeField("output", "file", &SceneConfig::output, ".png, .exr or .tif"),
    };
    return table;
}

std::string validKeys(const std::string &section) {
    std::string out;
    for (const auto &f : fields())
        if (f.section == section) out += (out.empty() ? "" : ", ") + f.key;
    return out;
}

std::string validSections() {
    std::string out;
    std::string last;
    for (const auto &f : fields())
        if (f.section != last) {
            out += (out.empty() ? "" : ", ") + f.section;
            last = f.section;
        }
    return out;
}

bool isHexColour(const std::string &s) {
    if (s.size() != 7 || s[0] != '#') return false;
    for (std::size_t i = 1; i < 7; ++i)
        if (!std::isxdigit(static_cast<unsigned char>(s[i]))) return false;
    return true;
}

}  // namespace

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

SceneConfig loadSceneFile(const std::string &path, SceneConfig base) {
    toml::value root;
    try {
        root = toml::parse(path);
    } catch (const toml::syntax_error &e) {
        throw Error(path + ": not a valid TOML scene file:\n" + e.what());
    } catch (const std::exception &e) {
        throw Error(path + ": cannot read scene file: " + e.what());
    }
    if (!root.is_table()) throw Error(path + ": expected a TOML table at the top level");
    for (const auto &[section, table] : root.as_table()) {
        if (section == "movie") continue;  // read by 'lakecast movie' (src/movie/movie_settings.h)
        if (!table.is_table())
            throw Error(path + ": '" + section +
                        "' must be a [section]; valid sections: " + validSections());
        const std::string keys = validKeys(section);
        if (keys.empty())
            throw Error(path + ": unknown section [" + section +
                        "]; valid sections: " + validSections());
        for (const auto &[key, value] : table.as_table()) {
            if (section == "camera" && key == "keyframe") continue;  // movie camera path
            const Field *field = nullptr;
            for (const auto &f : fields())
                if (f.section == section && f.key == key) field = &f;
            if (!field)
                throw Error(path + ": unknown key '" + section + "." + key + "'; valid keys in [" +
                            section + "]: " + keys);
            field->set(base, value, path + ": " + section + "." + key);
        }
    }
    validateScene(base);
    return base;
}

void validateScene(const SceneConfig &s) {
    auto need = [](bool ok, const std::string &key, const std::string &expected,
                   const std::string &found) {
        if (!ok) throw Error("scene: " + key + ": expected " + expected + ", found " + found);
    };
    need(s.tf == "segment" || s.tf == "linear" || s.tf == "frequency", "tf.kind",
         "segment, linear or frequency", "'" + s.tf + "'");
    need(s.bins >= 1 && s.bins <= 1000, "tf.bins", "1..1000", std::to_string(s.bins));
    need(s.levels >= s.bins && s.levels <= 65536, "tf.levels", "bins..65536",
         std::to_string(s.levels));
    need(s.scope == "series" || s.scope == "frame", "tf.scope", "series or frame",
         "'" + s.scope + "'");
    need(s.alphaMin >= 0 && s.alphaMin <= 1, "tf.alpha_min", "a value in [0, 1]", fmt(s.alphaMin));
    need(s.alphaMax >= 0 && s.alphaMax <= 1, "tf.alpha_max", "a value in [0, 1]", fmt(s.alphaMax));
    need(s.gamma > 0, "tf.gamma", "a positive number", fmt(s.gamma));
    need(s.scale == "linear" || s.scale == "log", "tf.scale", "linear or log", "'" + s.scale + "'");
    need(s.minLevels >= 0, "tf.min_levels", "an integer K >= 0", std::to_string(s.minLevels));
    need(s.barOrientation == "vertical" || s.barOrientation == "horizontal",
         "overlays.bar_orientation", "vertical or horizontal", "'" + s.barOrientation + "'");
    need(s.timeStep >= 0, "data.time", "a non-negative step index", std::to_string(s.timeStep));
    need(s.projection == "perspective" || s.projection == "orthographic", "camera.projection",
         "perspective or orthographic", "'" + s.projection + "'");
    need(s.fovDegrees > 0 && s.fovDegrees < 180, "camera.fov", "degrees in (0, 180)",
         fmt(s.fovDegrees));
    need(s.position.has_value() == s.target.has_value(), "camera.position/target",
         "both or neither", s.position ? "only position" : "only target");
    need(s.width >= 1 && s.width <= 16384, "render.width", "1..16384", std::to_string(s.width));
    need(s.height >= 1 && s.height <= 16384, "render.height", "1..16384", std::to_string(s.height));
    need(s.spp >= 1 && s.spp <= 1024, "render.spp", "1..1024", std::to_string(s.spp));
    need(s.step > 0 && s.step <= 10, "render.step", "a fraction in (0, 10]", fmt(s.step));
    need(s.exaggeration >= 0, "render.exaggeration", "0 (auto) or a positive factor",
         fmt(s.exaggeration));
    need(s.earlyExit > 0 && s.earlyExit <= 1, "render.early_exit", "a value in (0, 1]",
         fmt(s.earlyExit));
    need(s.marcher == "simd" || s.marcher == "scalar", "render.marcher", "simd or scalar",
         "'" + s.marcher + "'");
    need(s.clip.empty() || parseClip(s.clip).has_value(), "render.clip",
         "x<F, x>F, y<F or y>F with F in [0, 1] (e.g. y>0.5 keeps the northern half)",
         "'" + s.clip + "'");
    need(s.contours >= 0, "surfaces.contours", "a non-negative interval in m", fmt(s.contours));
    need(s.background == "gradient" || s.background == "transparent" || isHexColour(s.background),
         "surfaces.background", "gradient, transparent or #rrggbb", "'" + s.background + "'");
}

std::string sceneToToml(const SceneConfig &s) {
    std::ostringstream os;
    std::string last;
    for (const auto &f : fields()) {
        const std::string v = f.get(s);
        if (v.empty()) continue;
        if (f.section != last) {
            os << (last.empty() ? "" : "\n") << "[" << f.section << "]\n";
            last = f.section;
        }
        os << f.key << " = " << v << "\n";
    }
    return os.str();
}

std::string sceneFileHelp() {
    const SceneConfig defaults;
    std::ostringstream os;
    os << "Scene file (TOML) keys; command-line flags override them:\n";
    for (const auto &f : fields()) {
        std::string def = f.get(defaults);
        if (def.empty()) def = "(from view)";
        os << "  " << std::left << std::setw(24) << (f.section + "." + f.key) << std::setw(10)
           << f.type << std::setw(16) << def << f.help << "\n";
    }
    return os.str();
}

}  // namespace lakecast
