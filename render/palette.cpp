// palette.cpp -- built-in palettes and the palette-file parser.
//
// Palette file format (lakecast tf --palette FILE):
//
//   | line                     | meaning                                        |
//   |--------------------------|------------------------------------------------|
//   | `r g b`                  | one stop, sRGB values in [0, 1]; separators:   |
//   |                          | spaces, tabs or commas                         |
//   | `#rrggbb`                | one stop, 8-bit sRGB in hex                    |
//   | `# text`, `#`            | comment ('#' then a blank or the line's end)   |
//   | `<colour>  # text`       | a colour followed by a comment                 |
//   | blank                    | ignored                                        |
//
// Stops are listed from low to high values; at least two. Anything else is an error
// that names the file and the line.
#include "render/palette.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "geometry/error.h"
#include "render/palette_data.h"

namespace lakecast {

glm::dvec3 Palette::ramp(double u) const {
    const int m = int(stops.size()) - 1;
    if (m <= 0) return stops.empty() ? glm::dvec3(0.0) : stops[0];
    u = std::clamp(u, 0.0, 1.0);
    const double s = u * double(m);
    const int k = std::min(int(std::floor(s)), m - 1);
    const double f = s - double(k);
    return (1.0 - f) * stops[k] + f * stops[k + 1];
}

std::ostream &operator<<(std::ostream &os, const Palette &p) {
    os << "Palette{" << p.name << ", " << p.stops.size() << " stops";
    for (std::size_t i = 0; i < p.stops.size() && i < 12; ++i)
        os << (i ? " " : ": ") << "(" << p.stops[i].r << "," << p.stops[i].g << "," << p.stops[i].b
           << ")";
    if (p.stops.size() > 12) os << " ...";
    return os << "}";
}

namespace {

int hexDigit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

bool isSixHex(const std::string &s, std::size_t pos) {
    if (s.size() < pos + 7) return false;
    for (int i = 1; i <= 6; ++i)
        if (hexDigit(s[pos + i]) < 0) return false;
    return true;
}

std::string trim(const std::string &s) {
    std::size_t a = 0, b = s.size();
    while (a < b && std::isspace((unsigned char)s[a])) ++a;
    while (b > a && std::isspace((unsigned char)s[b - 1])) --b;
    return s.substr(a, b - a);
}

}  // namespace

glm::dvec3 parseHexColour(const std::string &hex, const std::string &what) {
    if (hex.size() != 7 || hex[0] != '#' || !isSixHex(hex, 0))
        throw Error(what + ": expected a colour '#rrggbb', found '" + hex + "'");
    glm::dvec3 c;
    for (int k = 0; k < 3; ++k)
        c[k] = double(hexDigit(hex[1 + 2 * k]) * 16 + hexDigit(hex[2 + 2 * k])) / 255.0;
    return c;
}

Palette paperPalette() {
    static const char *kPaper[] = {"#8B00FF", "#0000FF", "#00FFFF", "#008800", "#00FF00", "#FFFF00",
                                   "#FF7F00", "#FF5500", "#FF8888", "#FF0000", "#880000"};
    Palette p;
    p.name = "paper";
    for (const char *h : kPaper) p.stops.push_back(parseHexColour(h, "paper palette"));
    return p;
}

std::vector<std::string> builtinPaletteNames() {
    std::vector<std::string> names{"paper"};
    for (int i = 0; i < detail::kEmbeddedTableCount; ++i)
        names.push_back(detail::kEmbeddedTables[i].name);
    return names;
}

Palette reversedPalette(Palette p) {
    std::reverse(p.stops.begin(), p.stops.end());
    p.name += "_r";
    return p;
}

namespace {

std::string lowerAscii(std::string s) {
    for (char &c : s) c = char(std::tolower((unsigned char)c));
    return s;
}

/// The built-in palette called `lower` (already lower case, no "_r"), if there is one.
bool findBuiltin(const std::string &lower, Palette &out) {
    if (lower == "paper") {
        out = paperPalette();
        return true;
    }
    for (int i = 0; i < detail::kEmbeddedTableCount; ++i) {
        const auto &t = detail::kEmbeddedTables[i];
        if (lower != t.name) continue;
        out.name = t.name;
        out.stops.clear();
        out.stops.reserve(256);
        for (int k = 0; k < 256; ++k) out.stops.emplace_back(t.rgb[k][0], t.rgb[k][1], t.rgb[k][2]);
        return true;
    }
    return false;
}

bool endsWithR(const std::string &s) {
    return s.size() > 2 &&
           (s.compare(s.size() - 2, 2, "_r") == 0 || s.compare(s.size() - 2, 2, "_R") == 0);
}

/// Case-insensitive built-in lookup with the "_r" suffix; false if not a built-in name.
bool lookupBuiltin(const std::string &name, Palette &out) {
    const std::string lower = lowerAscii(name);
    if (findBuiltin(lower, out)) return true;
    if (endsWithR(lower) && findBuiltin(lower.substr(0, lower.size() - 2), out)) {
        out = reversedPalette(std::move(out));
        return true;
    }
    return false;
}

}  // namespace

Palette builtinPalette(const std::string &name) {
    Palette p;
    if (lookupBuiltin(name, p)) return p;
    std::string list;
    for (const auto &n : builtinPaletteNames()) list += (list.empty() ? "" : ", ") + n;
    throw Error("palette '" + name + "': unknown palette; available: " + list +
                " (names are case-insensitive; append _r to reverse any palette, e.g. "
                "thermal_r), or the path of a palette file");
}

Palette parsePalette(const std::string &text, const std::string &sourceName) {
    Palette p;
    p.name = sourceName;
    std::istringstream in(text);
    std::string raw;
    int lineNo = 0;
    while (std::getline(in, raw)) {
        ++lineNo;
        const std::string where = sourceName + ":" + std::to_string(lineNo);
        // Strip the comment, if any, refusing ambiguous '#' uses
        std::string line;
        bool colourFromHex = false;
        glm::dvec3 hexColour(0.0);
        for (std::size_t pos = 0; pos < raw.size(); ++pos) {
            if (raw[pos] != '#') continue;
            const bool commentMark = pos + 1 == raw.size() || raw[pos + 1] == ' ' ||
                                     raw[pos + 1] == '\t' || raw[pos + 1] == '\r';
            if (commentMark) {
                raw.resize(pos);
                break;
            }
            const bool hexEnd = pos + 7 == raw.size() ||
                                (pos + 7 < raw.size() && std::isspace((unsigned char)raw[pos + 7]));
            if (isSixHex(raw, pos) && hexEnd && !colourFromHex &&
                trim(raw.substr(0, pos)).empty()) {
                hexColour = parseHexColour(raw.substr(pos, 7), where);
                colourFromHex = true;
                raw.erase(pos, 7);
                raw.insert(pos, 7, ' ');
                pos += 6;
                continue;
            }
            throw Error(where + ": ambiguous or malformed '#' in '" + trim(raw) +
                        "': expected a colour '#rrggbb' at the start of the line, or a "
                        "comment written as '# text'");
        }
        line = trim(raw);
        if (colourFromHex) {
            if (!line.empty())
                throw Error(where + ": unexpected text '" + line + "' after the colour");
            p.stops.push_back(hexColour);
            continue;
        }
        if (line.empty()) continue;
        std::replace(line.begin(), line.end(), ',', ' ');
        std::istringstream fields(line);
        std::vector<std::string> tok;
        for (std::string s; fields >> s;) tok.push_back(s);
        if (tok.size() != 3)
            throw Error(where +
                        ": expected 'r g b' (three numbers in [0, 1]) or '#rrggbb', found '" +
                        line + "'");
        glm::dvec3 c;
        for (int k = 0; k < 3; ++k) {
            const char *b = tok[k].c_str();
            char *e = nullptr;
            errno = 0;
            const double x = std::strtod(b, &e);
            if (e == b || *e != '\0' || errno != 0 || !std::isfinite(x))
                throw Error(where + ": '" + tok[k] +
                            "' is not a number (expected 'r g b' in [0, 1])");
            if (x < 0.0 || x > 1.0)
                throw Error(
                    where + ": value " + tok[k] + " is outside [0, 1]" +
                    (x > 1.0 && x <= 255.0 ? " (8-bit values? divide by 255 or use #rrggbb)" : ""));
            c[k] = x;
        }
        p.stops.push_back(c);
    }
    if (p.stops.size() < 2)
        throw Error(sourceName + ": a palette needs at least 2 colours, found " +
                    std::to_string(p.stops.size()));
    return p;
}

Palette loadPaletteFile(const std::string &path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw Error(path + ": cannot open palette file");
    std::ostringstream ss;
    ss << f.rdbuf();
    return parsePalette(ss.str(), path);
}

Palette resolvePalette(const std::string &nameOrPath) {
    Palette p;
    if (lookupBuiltin(nameOrPath, p)) return p;
    if (std::ifstream(nameOrPath).good()) return loadPaletteFile(nameOrPath);
    // FILE_r: the palette file FILE, reversed
    if (endsWithR(nameOrPath)) {
        const std::string file = nameOrPath.substr(0, nameOrPath.size() - 2);
        if (std::ifstream(file).good()) return reversedPalette(loadPaletteFile(file));
    }
    return builtinPalette(nameOrPath);  // throws, listing the names
}

}  // namespace lakecast
