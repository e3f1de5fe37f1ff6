#include "render/image_io.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "geometry/atomic_file.h"
#include "geometry/error.h"

namespace lakecast {
namespace {

std::string lowerExtension(const std::string &path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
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
    const std::string ext = lowerExtension(path);
    const bool png = ext == ".png", exr = ext == ".exr", tif = ext == ".tif" || ext == ".tiff";
    if (!png && !exr && !tif)
        throw Error(path + ": unsupported image extension '" + ext +
                    "'; expected .png, .exr, .tif or .tiff");
    if (fb.width <= 0 || fb.height <= 0) throw Error(path + ": empty image");

    const std::size_t n = std::size_t(fb.width) * fb.height;
    OIIO::ImageSpec spec(
        fb.width, fb.height, 4,
        exr ? OIIO::TypeDesc::FLOAT : (png ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::UINT16));
    spec.alpha_channel = 3;
    for (const auto &kv : metadata) spec.attribute(kv.first, kv.second);
    std::vector<float> pixels(n * 4);
    if (exr) {
        spec.attribute("oiio:ColorSpace", "Linear");
        for (std::size_t i = 0; i < n; ++i)
            for (int c = 0; c < 4; ++c) pixels[4 * i + c] = fb.rgba[i][c];
    } else {
        // 8/16-bit: straight (un-premultiplied) alpha, sRGB-encoded colour.
        spec.attribute("oiio:ColorSpace", "sRGB");
        spec.attribute("oiio:UnassociatedAlpha", 1);
        for (std::size_t i = 0; i < n; ++i) {
            const glm::vec4 p = fb.rgba[i];
            const float a = std::clamp(p.a, 0.f, 1.f);
            for (int c = 0; c < 3; ++c) pixels[4 * i + c] = a > 0.f ? linearToSrgb(p[c] / a) : 0.f;
            pixels[4 * i + 3] = a;
        }
    }

    // Encode into memory (OIIO's file writers do not report every write error, e.g. PNG
    // on a full disk); the bytes then go to disk through the checked atomic writer.
    std::vector<unsigned char> bytes;
    OIIO::Filesystem::IOVecOutput proxy(bytes);
    auto out = OIIO::ImageOutput::create(path);
    if (!out) throw Error(path + ": cannot create an image writer: " + OIIO::geterror());
    if (!out->supports("ioproxy") || !out->set_ioproxy(&proxy))
        throw Error(path + ": the image writer cannot encode into memory");
    if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()) ||
        !out->close())
        throw Error(path + ": cannot encode image: " + out->geterror());
    out.reset();
    if (bytes.size() < 8) throw Error(path + ": the image encoder produced no data");
    return bytes;
}

void writeImage(const std::string &path, const Framebuffer &fb, const ImageMetadata &metadata) {
    checkImagePath(path);
    const std::vector<unsigned char> bytes = encodeImage(path, fb, metadata);
    writeFileAtomically(
        path, std::string_view(reinterpret_cast<const char *>(bytes.data()), bytes.size()));
}

Framebuffer readImage(const std::string &path) {
    // Ask for straight alpha so sRGB decoding happens before premultiplication.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path, &config);
    if (!in) throw Error(path + ": cannot read image: " + OIIO::geterror());
    const OIIO::ImageSpec &spec = in->spec();
    const int nc = spec.nchannels;
    std::vector<float> pixels(std::size_t(spec.width) * spec.height * nc);
    if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, pixels.data()))
        throw Error(path + ": cannot read image: " + in->geterror());
    const bool linear = lowerExtension(path) == ".exr";
    Framebuffer fb(spec.width, spec.height);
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
