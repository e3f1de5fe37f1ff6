#include "render/image_io.h"

#include <dlfcn.h>
#include <png.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <sstream>

#include "geometry/atomic_file.h"
#include "geometry/error.h"
#include "render/detail/image_codec.h"

namespace lakecast {
namespace {

namespace fs = std::filesystem;

std::string lowerExtension(const std::string &path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

// ---------------------------------------------------------------------------------
// The OIIO codec module (render/detail/image_codec.h): found next to the executable
// (bin/../lib/lakecast, an installed tree), in $LAKECAST_MODULE_DIR, or in the build tree
// (build-tree executables only), loaded once.

constexpr const char *kModuleName = "liblakecast_oiio.so";

bool insideFolder(const fs::path &p, const fs::path &dir) {
    std::error_code ec;
    const fs::path a = fs::weakly_canonical(p, ec);
    if (ec) return false;
    const fs::path b = fs::weakly_canonical(dir, ec);
    if (ec || b.empty()) return false;
    const fs::path rel = a.lexically_relative(b);
    return !rel.empty() && *rel.begin() != "..";
}

std::vector<std::string> moduleCandidates() {
    std::vector<std::string> c;
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec && !exe.empty())
        c.push_back(
            (exe.parent_path() / LAKECAST_MODULES_FROM_BIN / kModuleName).lexically_normal());
    if (const char *env = std::getenv("LAKECAST_MODULE_DIR"); env && *env)
        c.push_back((fs::path(env) / kModuleName).string());
    if (!ec && insideFolder(exe, LAKECAST_BUILD_TREE))
        c.push_back((fs::path(LAKECAST_BUILD_TREE_MODULE_DIR) / kModuleName).string());
    return c;
}

const detail::ImageCodecApi &codec() {
    static std::once_flag once;
    static const detail::ImageCodecApi *api = nullptr;
    static std::string failure;
    std::call_once(once, [] {
        std::string looked;
        for (const std::string &path : moduleCandidates()) {
            std::error_code ec;
            if (!fs::is_regular_file(path, ec)) {
                looked += (looked.empty() ? "" : ", ") + path + " (absent)";
                continue;
            }
            void *handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
            if (!handle) {
                const char *why = dlerror();
                looked += (looked.empty() ? "" : ", ") + path + " (" + (why ? why : "?") + ")";
                continue;
            }
            using Entry = const detail::ImageCodecApi *(*)();
            auto entry = reinterpret_cast<Entry>(dlsym(handle, "lakecast_image_codec_api"));
            const detail::ImageCodecApi *a = entry ? entry() : nullptr;
            if (!a || a->version != detail::kImageCodecApiVersion) {
                looked += (looked.empty() ? "" : ", ") + path +
                          " (not lakecast's codec module "
                          "of this version)";
                continue;
            }
            api = a;  // the handle stays open for the life of the process
            return;
        }
        failure = std::string("lakecast's image codec module ") + kModuleName +
                  " (OpenImageIO) not found or not loadable; looked in " +
                  (looked.empty() ? std::string("(nowhere)") : looked) +
                  ". Reinstall lakecast or set LAKECAST_MODULE_DIR to the folder that holds it";
    });
    if (!api) throw Error(failure);
    return *api;
}

// ---------------------------------------------------------------------------------
// PNG through libpng directly (the common output; no OIIO load). The file carries what
// OIIO's PNG writer wrote (sRGB + gAMA + cHRM, oFFs 0 0, the metadata as tEXt, then
// oiio:ColorSpace = sRGB), and the samples are converted as OIIO converts float to uint8
// (round half away from zero, clamp to 0..255), so readers see the same image.

std::uint8_t toUint8(float f) {
    float s = f * 255.f;
    s += s < 0.f ? -0.5f : 0.5f;
    s = std::clamp(s, 0.f, 255.f);
    return std::uint8_t(s);
}

struct PngWriteState {
    std::vector<unsigned char> *out;
};

extern "C" void pngWriteToVector(png_structp png, png_bytep data, png_size_t size) {
    auto *st = static_cast<PngWriteState *>(png_get_io_ptr(png));
    st->out->insert(st->out->end(), data, data + size);
}
extern "C" void pngFlushNothing(png_structp) {}
extern "C" void pngErrorToException(png_structp png, png_const_charp message) {
    auto *text = static_cast<std::string *>(png_get_error_ptr(png));
    *text = message ? message : "libpng error";
    png_longjmp(png, 1);
}
extern "C" void pngWarningIgnored(png_structp, png_const_charp) {}

// Everything the libpng calls touch lives here, outside the function that calls setjmp
// (no C++ object is created or changed between setjmp and a longjmp).
struct PngJob {
    int width = 0, height = 0;
    const std::uint8_t *rgba = nullptr;
    std::vector<png_text> texts;
    std::vector<png_bytep> rows;
    PngWriteState state;
    std::string error;
};

bool runPng(PngJob *job) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &job->error,
                                              pngErrorToException, pngWarningIgnored);
    if (!png) return false;
    png_infop info = png_create_info_struct(png);
    if (!info || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, info ? &info : nullptr);
        return false;
    }
    png_set_write_fn(png, &job->state, pngWriteToVector, pngFlushNothing);
    // One filter (Paeth) and run-length deflate instead of libpng's adaptive filter choice
    // and zlib level 6: a 1280x720 frame encodes in 20 ms instead of 86 ms of CPU, 1 % larger
    // (the same pixels: PNG is lossless whatever the filter and deflate strategy).
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_PAETH);
    png_set_compression_strategy(png, Z_RLE);
    png_set_IHDR(png, info, png_uint_32(job->width), png_uint_32(job->height), 8,
                 PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_ABSOLUTE);
    png_set_oFFs(png, info, 0, 0, PNG_OFFSET_PIXEL);
    png_set_text(png, info, job->texts.data(), int(job->texts.size()));
    png_write_info(png, info);
    png_write_image(png, job->rows.data());
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return true;
}

std::vector<unsigned char> encodePngLibpng(const std::string &path, int width, int height,
                                           const std::vector<std::uint8_t> &rgba,
                                           const ImageMetadata &metadata) {
    std::vector<unsigned char> bytes;
    // PNG keywords are 1..79 Latin-1 characters; the strings outlive the encoding
    std::vector<std::string> keys, values;
    for (const auto &kv : metadata) {
        keys.push_back(kv.first.substr(0, 79));
        values.push_back(kv.second);
    }
    keys.emplace_back("oiio:ColorSpace");
    values.emplace_back("sRGB");
    PngJob job;
    job.width = width;
    job.height = height;
    job.rgba = rgba.data();
    job.state.out = &bytes;
    for (std::size_t i = 0; i < keys.size(); ++i) {
        if (keys[i].empty()) continue;
        png_text t{};
        t.compression = PNG_TEXT_COMPRESSION_NONE;
        t.key = keys[i].data();
        t.text = values[i].data();
        t.text_length = values[i].size();
        job.texts.push_back(t);
    }
    job.rows.resize(std::size_t(height));
    for (int y = 0; y < height; ++y)
        job.rows[std::size_t(y)] =
            const_cast<png_bytep>(rgba.data() + std::size_t(y) * std::size_t(width) * 4);
    if (!runPng(&job))
        throw Error(path + ": cannot encode PNG: " +
                    (job.error.empty() ? std::string("libpng failed") : job.error));
    return bytes;
}

}  // namespace

void checkImagePath(const std::string &path) {
    const std::string ext = lowerExtension(path);
    if (ext != ".png" && ext != ".exr" && ext != ".tif" && ext != ".tiff")
        throw Error(path + ": unsupported image extension '" + ext +
                    "'; expected .png, .exr, .tif or .tiff");
    checkOutputPath(path);
}

std::vector<unsigned char> encodeImage(const std::string &path, const Framebuffer &fb,
                                       const ImageMetadata &metadata) {
    return encodeImage(path, fb, metadata, false);
}

// TIFF has no free-form text attributes (OIIO's writer drops them), so the lakecast:*
// entries travel inside ImageDescription, after the description, one "@@key" line before
// each value; readImageMetadata unpacks them.
constexpr const char *kTiffPackHeader = "\n\n-- lakecast metadata --\n";

ImageMetadata packForTiff(const ImageMetadata &metadata) {
    ImageMetadata out;
    std::string description, packed;
    for (const auto &kv : metadata) {
        if (kv.first == "ImageDescription")
            description = kv.second;
        else if (kv.first.rfind("lakecast:", 0) == 0)
            packed += "@@" + kv.first + "\n" + kv.second + "\n";
        else
            out.push_back(kv);
    }
    if (!packed.empty()) description += kTiffPackHeader + packed;
    if (!description.empty()) out.emplace_back("ImageDescription", description);
    return out;
}

ImageMetadata unpackFromTiff(ImageMetadata md) {
    for (auto &kv : md) {
        if (kv.first != "ImageDescription") continue;
        const auto at = kv.second.find(kTiffPackHeader);
        if (at == std::string::npos) return md;
        const std::string packed = kv.second.substr(at + std::strlen(kTiffPackHeader));
        kv.second.resize(at);
        std::string key, value;
        std::istringstream in(packed);
        std::string line;
        ImageMetadata extra;
        auto flush = [&] {
            if (key.empty()) return;
            if (!value.empty()) value.pop_back();  // the newline packForTiff added
            extra.emplace_back(key, value);
        };
        while (std::getline(in, line)) {
            if (line.rfind("@@lakecast:", 0) == 0) {
                flush();
                key = line.substr(2);
                value.clear();
            } else {
                value += line + "\n";
            }
        }
        flush();
        md.insert(md.end(), extra.begin(), extra.end());
        return md;
    }
    return md;
}

std::vector<unsigned char> encodeImage(const std::string &path, const Framebuffer &fb,
                                       const ImageMetadata &metadataIn, bool forceModule) {
    const bool tiffOut = lowerExtension(path) == ".tif" || lowerExtension(path) == ".tiff";
    const ImageMetadata metadata = tiffOut ? packForTiff(metadataIn) : metadataIn;
    const std::string ext = lowerExtension(path);
    const bool png = ext == ".png", exr = ext == ".exr", tif = ext == ".tif" || ext == ".tiff";
    if (!png && !exr && !tif)
        throw Error(path + ": unsupported image extension '" + ext +
                    "'; expected .png, .exr, .tif or .tiff");
    if (fb.width <= 0 || fb.height <= 0) throw Error(path + ": empty image");

    const std::size_t n = std::size_t(fb.width) * fb.height;
    // 8/16-bit: straight (un-premultiplied) alpha, sRGB-encoded colour
    auto straightSrgb = [&fb](std::size_t i, int c) {
        const glm::vec4 p = fb.rgba[i];
        const float a = std::clamp(p.a, 0.f, 1.f);
        if (c == 3) return a;
        return a > 0.f ? linearToSrgb(p[c] / a) : 0.f;
    };
    if (png && !forceModule) {  // straight to 8-bit, no float copy of the frame
        std::vector<std::uint8_t> rgba(n * 4);
        for (std::size_t i = 0; i < n; ++i)
            for (int c = 0; c < 4; ++c) rgba[4 * i + c] = toUint8(straightSrgb(i, c));
        return encodePngLibpng(path, fb.width, fb.height, rgba, metadata);
    }
    std::vector<float> pixels(n * 4);
    for (std::size_t i = 0; i < n; ++i)
        for (int c = 0; c < 4; ++c) pixels[4 * i + c] = exr ? fb.rgba[i][c] : straightSrgb(i, c);

    std::vector<unsigned char> bytes;
    std::string error;
    // TIFF is encoded through a temporary file: a file-size limit must fail that write
    // (EFBIG, reported), not kill the process with SIGXFSZ
    if (tiffOut) installOutputSignalHandlers();
    if (!codec().encode(path, fb.width, fb.height, exr ? 2 : (png ? 0 : 1), pixels.data(), metadata,
                        exr ? "Linear" : "sRGB", &bytes, &error))
        throw Error(path + ": " + error);
    if (bytes.size() < 8) throw Error(path + ": the image encoder produced no data");
    return bytes;
}

void writeImage(const std::string &path, const Framebuffer &fb, const ImageMetadata &metadata) {
    checkImagePath(path);
    const std::vector<unsigned char> bytes = encodeImage(path, fb, metadata);
    writeFileAtomically(
        path, std::string_view(reinterpret_cast<const char *>(bytes.data()), bytes.size()));
}

ImageMetadata readImageMetadata(const std::string &path) {
    std::vector<std::pair<std::string, std::string>> attributes;
    std::string error;
    if (!codec().readAttributes(path, &attributes, &error))
        throw Error(path + ": cannot read image: " + error);
    ImageMetadata md;
    for (auto &kv : attributes) md.emplace_back(std::move(kv.first), std::move(kv.second));
    const std::string ext = lowerExtension(path);
    return ext == ".tif" || ext == ".tiff" ? unpackFromTiff(std::move(md)) : md;
}

Image8 readImage8(const std::string &path) {
    Image8 img;
    std::vector<float> unused;
    std::string error;
    if (!codec().read(path, true, &img.width, &img.height, &img.channels, &unused, &img.pixels,
                      &error))
        throw Error(path + ": cannot read image: " + error);
    return img;
}

Framebuffer readImage(const std::string &path) {
    int width = 0, height = 0, nc = 0;
    std::vector<float> pixels;
    std::vector<std::uint8_t> unused;
    std::string error;
    if (!codec().read(path, false, &width, &height, &nc, &pixels, &unused, &error))
        throw Error(path + ": cannot read image: " + error);
    const bool linear = lowerExtension(path) == ".exr";
    Framebuffer fb(width, height);
    for (std::size_t i = 0; i < fb.rgba.size(); ++i) {
        glm::vec4 p(0.f, 0.f, 0.f, 1.f);
        for (int c = 0; c < std::min(nc, 4); ++c) p[c] = pixels[i * nc + c];
        if (nc == 1) p = glm::vec4(p.r, p.r, p.r, 1.f);
        if (!linear) {
            for (int c = 0; c < 3; ++c) p[c] = srgbToLinear(p[c]) * p.a;
        }
        fb.rgba[i] = p;
    }
    return fb;
}

}  // namespace lakecast
