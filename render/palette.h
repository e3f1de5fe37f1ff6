// palette.h -- colour stops for the transfer functions: the paper's 11 colours, the
// embedded cmocean / matplotlib tables, and user palette files.
#pragma once

#include <glm/vec3.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace lakecast {

/// An ordered list of M+1 >= 2 colour stops C_0..C_M, sRGB values in [0, 1] (for the
/// paper's palette these are 8-bit values / 255). The Ramp (docs/method.md §3) interpolates
/// them linearly on these sRGB values: u*M = k + f, Ramp = (1-f) C_k + f C_{k+1}.
///
/// docs/method.md §3 writes the Ramp with N+1 stops for N bins; with the paper's palette (11
/// stops) and the default N = 10 that is exactly this. The Ramp only needs the stops,
/// not the bin count, so a palette keeps its own M: a 256-entry table (cmocean,
/// viridis, ...) is used whole (M = 255), i.e. the Ramp is the published colour map
/// itself, instead of a coarse N+1-stop approximation of it.
struct Palette {
    std::string name;               // "paper", "algae", ... or the file path
    std::vector<glm::dvec3> stops;  // sRGB in [0, 1] (double: 8-bit / 255 exactly)

    /// Ramp(u) of docs/method.md §3 (u clamped to [0, 1]), sRGB in [0, 1].
    glm::dvec3 ramp(double u) const;
};

std::ostream &operator<<(std::ostream &os, const Palette &p);

/// The paper's palette: #8B00FF #0000FF #00FFFF #008800 #00FF00 #FFFF00 #FF7F00
/// #FF5500 #FF8888 #FF0000 #880000.
Palette paperPalette();

/// Names accepted by builtinPalette(): "paper", then the embedded tables.
std::vector<std::string> builtinPaletteNames();

/// A built-in palette by name, case-insensitive; a "_r" suffix reverses it (stops in the
/// opposite order, name "<name>_r"). Throws lakecast::Error listing the names.
Palette builtinPalette(const std::string &name);

/// The same palette with its stops in the opposite order and "_r" appended to its name.
Palette reversedPalette(Palette p);

/// Parses a palette file: one colour per line, either "r g b" with values in [0, 1]
/// (separated by spaces, tabs or commas) or "#rrggbb". Blank lines are skipped.
/// Comments: a '#' followed by a space/tab or ending the line starts a comment (also
/// after a colour, e.g. "0 0.5 1  # teal"). A '#' followed directly by anything other
/// than exactly six hex digits ("#abc", "#comment") is ambiguous and is an error.
/// At least 2 colours. Errors are lakecast::Error naming the file and line number.
Palette parsePalette(const std::string &text, const std::string &sourceName);
Palette loadPaletteFile(const std::string &path);

/// A built-in name (case-insensitive, optional "_r"), else an existing file, else
/// "FILE_r" for an existing FILE (reversed); else lakecast::Error listing the names.
Palette resolvePalette(const std::string &nameOrPath);

/// "#rrggbb" -> sRGB in [0, 1]; throws lakecast::Error (naming `what`) if malformed.
glm::dvec3 parseHexColour(const std::string &hex, const std::string &what);

}  // namespace lakecast
