#include "src/movie/frame_store.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <toml.hpp>

#include "geometry/atomic_file.h"
#include "geometry/error.h"
#include "src/movie/encoder.h"
#include "src/scene.h"

namespace lakecast {

namespace fs = std::filesystem;

std::string hashText(const std::string &text) {
    std::uint64_t h = 1469598103934665603ULL;
    for (unsigned char c : text) {
        h ^= c;
        h *= 1099511628211ULL;
    }
    std::ostringstream os;
    os << std::hex << std::setw(16) << std::setfill('0') << h;
    return os.str();
}

FrameFolder::FrameFolder(std::string path) : m_path(std::move(path)) {
    while (m_path.size() > 1 && m_path.back() == '/') m_path.pop_back();
    std::error_code ec;
    fs::create_directories(m_path, ec);
    if (!fs::is_directory(m_path))
        throw Error(m_path + "/: cannot create the frame folder" +
                    (ec ? ": " + ec.message() : std::string()));
}

std::string FrameFolder::framePath(int frame, const std::string &format) const {
    char name[64];
    std::snprintf(name, sizeof name, "frame_%06d.%s", frame, format.c_str());
    return (fs::path(m_path) / name).string();
}

bool FrameFolder::hasFrame(int frame, const std::string &format) const {
    std::error_code ec;
    return fs::is_regular_file(framePath(frame, format), ec) &&
           fs::file_size(framePath(frame, format), ec) > 0;
}

int FrameFolder::removeStaleTemporaries(const std::vector<int> &frames,
                                        const std::string &format) const {
    std::vector<char> mine;
    for (int f : frames)
        if (f >= 0) {
            if (std::size_t(f) >= mine.size()) mine.resize(std::size_t(f) + 1, 0);
            mine[std::size_t(f)] = 1;
        }
    const std::string ext = "." + format;
    int removed = 0;
    std::error_code ec;
    for (fs::directory_iterator it(m_path, ec), end; !ec && it != end; it.increment(ec)) {
        // ".frame_" + 6 digits + "." + 6 characters + ext
        const std::string n = it->path().filename().string();
        if (n.size() != 7 + 6 + 1 + 6 + ext.size() || n.compare(0, 7, ".frame_") != 0 ||
            n[13] != '.' || n.compare(20, std::string::npos, ext) != 0)
            continue;
        int frame = 0;
        bool digits = true;
        for (int i = 7; i < 13; ++i) {
            digits = digits && n[std::size_t(i)] >= '0' && n[std::size_t(i)] <= '9';
            frame = frame * 10 + (n[std::size_t(i)] - '0');
        }
        if (!digits || std::size_t(frame) >= mine.size() || !mine[std::size_t(frame)]) continue;
        std::error_code rm;
        if (fs::remove(it->path(), rm)) ++removed;
    }
    return removed;
}

void FrameFolder::writeFrame(int frame, const std::string &format, const Framebuffer &fb,
                             const ImageMetadata &metadata) const {
    // writeImage writes to a temporary name in the folder and renames it into place
    writeImage(framePath(frame, format), fb, metadata);
}

void FrameFolder::readFrameRgb8(int frame, const std::string &format, int width, int height,
                                std::vector<std::uint8_t> &rgb) const {
    const std::string path = framePath(frame, format);
    if (!hasFrame(frame, format))
        throw Error(path + ": frame " + std::to_string(frame) + " is missing");
    if (format == "exr") {
        const Framebuffer fb = readImage(path);
        if (fb.width != width || fb.height != height)
            throw Error(path + ": expected " + std::to_string(width) + "x" +
                        std::to_string(height) + ", found " + std::to_string(fb.width) + "x" +
                        std::to_string(fb.height));
        framebufferToRgb8(fb, rgb);
        return;
    }
    const Image8 img = readImage8(path);  // the straight colour, as stored
    if (img.width != width || img.height != height)
        throw Error(path + ": expected " + std::to_string(width) + "x" + std::to_string(height) +
                    ", found " + std::to_string(img.width) + "x" + std::to_string(img.height));
    const int nc = img.channels;
    const std::vector<std::uint8_t> &px = img.pixels;
    rgb.resize(std::size_t(width) * height * 3);
    const std::size_t n = std::size_t(width) * height;
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint8_t a = nc >= 4 ? px[i * nc + 3] : 255;
        for (int c = 0; c < 3; ++c) {
            const std::uint8_t s = px[i * nc + (nc >= 3 ? c : 0)];
            rgb[3 * i + c] = a == 255 ? s : compositeOverBlack(s, a);
        }
    }
}

bool FrameFolder::hasManifest() const {
    return fs::is_regular_file(fs::path(m_path) / "movie.toml");
}

FrameManifest FrameFolder::readManifest() const {
    const std::string path = (fs::path(m_path) / "movie.toml").string();
    if (!hasManifest())
        throw Error(m_path +
                    "/: not a lakecast frame folder (no movie.toml; render one with "
                    "'lakecast movie -o " +
                    m_path + "/')");
    FrameManifest m;
    try {
        std::istringstream text(readTomlText(path));
        const toml::value v = toml::parse(text, path);
        m.frames = int(toml::find<toml::integer>(v, "frames"));
        m.fps = toml::find<double>(v, "fps");
        m.width = int(toml::find<toml::integer>(v, "width"));
        m.height = int(toml::find<toml::integer>(v, "height"));
        m.format = toml::find<std::string>(v, "format");
        m.key = toml::find<std::string>(v, "key");
        if (v.contains("description")) m.description = toml::find<std::string>(v, "description");
    } catch (const std::exception &e) {
        throw Error(path + ": cannot read the frame folder's manifest: " + e.what());
    }
    if (m.frames < 1 || m.width < 1 || m.height < 1 || !(m.fps > 0) ||
        (m.format != "png" && m.format != "exr"))
        throw Error(path + ": malformed manifest (frames, fps, width, height, format)");
    return m;
}

void FrameFolder::writeManifest(const FrameManifest &m) const {
    auto quote = [](const std::string &s) {
        std::string out = "\"";
        for (char c : s) {
            if (c == '"' || c == '\\') out += '\\';
            if (c == '\n') {
                out += "\\n";
                continue;
            }
            out += c;
        }
        return out + "\"";
    };
    std::ostringstream os;
    os << "# lakecast movie frame folder: 'lakecast movie --encode " << m_path
       << "/ -o movie.mp4' assembles it\n";
    os << "frames = " << m.frames << "\n";
    os << "fps = " << std::setprecision(10) << m.fps << (m.fps == double(long(m.fps)) ? ".0" : "")
       << "\n";
    os << "width = " << m.width << "\nheight = " << m.height << "\n";
    os << "format = " << quote(m.format) << "\nkey = " << quote(m.key) << "\n";
    os << "description = " << quote(m.description) << "\n";
    // Unique temporary + rename: concurrent shards each write the same content
    writeFileAtomically((fs::path(m_path) / "movie.toml").string(), os.str());
}

}  // namespace lakecast
