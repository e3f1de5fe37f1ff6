#include "src/movie/movie_settings.h"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <toml.hpp>

#include "geometry/error.h"
#include "src/scene.h"

namespace lakecast {
namespace {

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

double number(const toml::value &v, const std::string &where) {
    if (v.is_floating()) return v.as_floating();
    if (v.is_integer()) return double(v.as_integer());
    typeError(where, "a number", v);
}

glm::vec3 vec3(const toml::value &v, const std::string &where) {
    if (!v.is_array() || v.as_array().size() != 3) typeError(where, "an array of 3 numbers", v);
    glm::vec3 out;
    for (int d = 0; d < 3; ++d) {
        const toml::value &e = v.as_array()[d];
        if (!e.is_floating() && !e.is_integer()) typeError(where, "an array of 3 numbers", v);
        out[d] = float(number(e, where));
    }
    return out;
}

}  // namespace

MovieSettings loadMovieSettings(const std::string &path, MovieSettings m) {
    toml::value root;
    try {
        std::istringstream in(readTomlText(path));
        root = toml::parse(in, path);
    } catch (const Error &) {
        throw;
    } catch (const toml::syntax_error &e) {
        throw Error(path + ": not a valid TOML scene file:\n" + e.what());
    } catch (const std::exception &e) {
        throw Error(path + ": cannot read scene file: " + e.what());
    }
    if (!root.is_table()) return m;
    const auto &top = root.as_table();

    // [movie]
    if (const auto it = top.find("movie"); it != top.end()) {
        if (!it->second.is_table()) throw Error(path + ": 'movie' must be a [movie] section");
        for (const auto &[key, v] : it->second.as_table()) {
            const std::string where = path + ": movie." + key;
            if (key == "fps") {
                m.fps = number(v, where);
            } else if (key == "frames") {
                if (!v.is_integer()) typeError(where, "an integer", v);
                m.frames = int(v.as_integer());
            } else if (key == "duration") {
                m.duration = number(v, where);
            } else if (key == "steps") {
                if (!v.is_string()) typeError(where, "a string \"A:B\"", v);
                m.steps = v.as_string().str;
            } else if (key == "orbit") {
                m.orbitDegrees = number(v, where);
            } else if (key == "format") {
                if (!v.is_string()) typeError(where, "a string", v);
                m.format = v.as_string().str;
            } else {
                throw Error(
                    path + ": unknown key 'movie." + key +
                    "'; valid keys in [movie]: fps, frames, duration, steps, orbit, format");
            }
        }
    }

    // [[camera.keyframe]]
    const auto cam = top.find("camera");
    if (cam == top.end() || !cam->second.is_table()) return m;
    const auto &camTable = cam->second.as_table();
    const auto kf = camTable.find("keyframe");
    if (kf == camTable.end()) return m;
    if (!kf->second.is_array())
        throw Error(path + ": camera.keyframe must be an array of tables ([[camera.keyframe]])");
    m.keyframes.clear();
    int n = 0;
    for (const toml::value &t : kf->second.as_array()) {
        ++n;
        const std::string where = path + ": keyframe " + std::to_string(n);
        if (!t.is_table()) typeError(where, "a table ([[camera.keyframe]])", t);
        CameraKeyframe k;
        for (const auto &[key, v] : t.as_table()) {
            const std::string w = where + ": " + key;
            if (key == "frame")
                k.frame = number(v, w);
            else if (key == "time")
                k.time = number(v, w);
            else if (key == "position")
                k.position = vec3(v, w);
            else if (key == "target")
                k.target = vec3(v, w);
            else if (key == "fov")
                k.fovDegrees = number(v, w);
            else if (key == "view") {
                if (!v.is_string()) typeError(w, "a view name", v);
                k.view = v.as_string().str;
            } else
                throw Error(where + ": unknown key '" + key +
                            "'; valid keys in [[camera.keyframe]]: frame, time, position, target, "
                            "view, fov");
        }
        if (k.frame.has_value() == k.time.has_value())
            throw Error(where + ": give exactly one of 'frame' (frame index) or 'time' (seconds)");
        if (k.position.has_value() != k.target.has_value())
            throw Error(where + ": give 'position' and 'target' together");
        if (!k.position && k.view.empty())
            throw Error(where + ": give 'position' and 'target', or a named 'view'");
        if (k.position && !k.view.empty())
            throw Error(where + ": give 'position' and 'target' or 'view', not both");
        if (k.fovDegrees && !(*k.fovDegrees > 0 && *k.fovDegrees < 180))
            throw Error(where + ": fov: expected degrees in (0, 180), found " + fmt(*k.fovDegrees));
        m.keyframes.push_back(k);
    }
    return m;
}

void validateMovieSettings(const MovieSettings &m) {
    if (!(m.fps > 0 && m.fps <= 240))
        throw Error("movie.fps (--fps): expected frames per second in (0, 240], found " +
                    fmt(m.fps));
    if (m.frames && m.duration)
        throw Error(
            "movie: give the frame count (--frames) or the duration (--duration), not both");
    if (m.frames && (*m.frames < 1 || *m.frames > 1000000))
        throw Error("movie.frames (--frames): expected 1..1000000, found " +
                    std::to_string(*m.frames));
    if (m.duration && !(*m.duration > 0 && *m.duration * m.fps <= 1e6))
        throw Error("movie.duration (--duration): expected seconds > 0, found " + fmt(*m.duration));
    if (m.format != "png" && m.format != "exr")
        throw Error("movie.format (--format): expected png or exr, found '" + m.format + "'");
    if (!std::isfinite(m.orbitDegrees))
        throw Error("movie.orbit (--orbit): expected degrees, found " + fmt(m.orbitDegrees));
    if (m.orbitDegrees != 0.0 && !m.keyframes.empty())
        throw Error("movie: --orbit and [[camera.keyframe]] exclude each other (pick one path)");
}

void parseStepRange(const std::string &text, int count, int &first, int &last) {
    first = 0;
    last = count - 1;
    if (text.empty()) return;
    auto bad = [&] {
        return Error("--steps: expected A:B (time step indices, inclusive, 0.." +
                     std::to_string(count - 1) + "), found '" + text + "'");
    };
    auto parseInt = [&](const std::string &s, int &out) {
        if (s.empty()) return false;
        std::size_t used = 0;
        try {
            out = std::stoi(s, &used);
        } catch (const std::exception &) {
            return false;
        }
        return used == s.size();
    };
    const auto colon = text.find(':');
    if (colon == std::string::npos) {
        if (!parseInt(text, first)) throw bad();
        last = first;
    } else {
        const std::string a = text.substr(0, colon), b = text.substr(colon + 1);
        if (!a.empty() && !parseInt(a, first)) throw bad();
        if (!b.empty() && !parseInt(b, last)) throw bad();
    }
    if (first < 0 || last >= count || first > last) throw bad();
}

int resolveFrameCount(const MovieSettings &m, int steps) {
    if (m.frames) return *m.frames;
    if (m.duration) return std::max(1, int(std::lround(*m.duration * m.fps)));
    if (steps <= 1) return std::max(1, int(std::lround(4.0 * m.fps)));
    return int(std::lround((steps - 1) * m.fps / 2.0)) + 1;
}

std::string movieSettingsToToml(const MovieSettings &m, int frames, int first, int last) {
    std::ostringstream os;
    os << "\n[movie]\nfps = " << fmt(m.fps) << "\nframes = " << frames << "\nsteps = \"" << first
       << ":" << last << "\"\norbit = " << fmt(m.orbitDegrees) << "\nformat = \"" << m.format
       << "\"\n";
    for (const CameraKeyframe &k : m.keyframes) {
        os << "\n[[camera.keyframe]]\n";
        if (k.frame) os << "frame = " << fmt(*k.frame) << "\n";
        if (k.time) os << "time = " << fmt(*k.time) << "\n";
        auto v = [](glm::vec3 p) {
            return "[" + fmt(p.x) + ", " + fmt(p.y) + ", " + fmt(p.z) + "]";
        };
        if (k.position)
            os << "position = " << v(*k.position) << "\ntarget = " << v(*k.target) << "\n";
        if (!k.view.empty()) os << "view = \"" << k.view << "\"\n";
        if (k.fovDegrees) os << "fov = " << fmt(*k.fovDegrees) << "\n";
    }
    return os.str();
}

}  // namespace lakecast
