// image_io.h -- writing Framebuffers as PNG / EXR / TIFF with metadata. PNG is written
// with libpng; EXR, TIFF and every read go through the OpenImageIO codec module, loaded
// on first use (render/detail/image_codec.h).
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "render/framebuffer.h"

namespace lakecast {

/// Key/value text stored in the image (PNG tEXt, EXR/TIFF attributes).
using ImageMetadata = std::vector<std::pair<std::string, std::string>>;

/// Writes by extension: .png 8-bit sRGB (straight alpha), .exr 32-bit float linear
/// premultiplied, .tif/.tiff 16-bit sRGB. Encodes in memory, then writes through
/// writeFileAtomically (geometry/atomic_file.h): a failure never leaves a half-written
/// file or replaces an earlier one. Throws lakecast::Error for an unsupported extension,
/// an unwritable path or a failed write (with the system's reason).
void writeImage(const std::string &path, const Framebuffer &fb, const ImageMetadata &metadata = {});

/// Checks, writing nothing, that writeImage(path, ...) could write: a supported extension
/// and a writable folder (checkOutputPath). Throws lakecast::Error otherwise.
void checkImagePath(const std::string &path);

/// The encoded file bytes writeImage would write (format by the extension of `path`;
/// nothing is written). For commands that write several outputs as one step
/// (writeFilesAtomically).
std::vector<unsigned char> encodeImage(const std::string &path, const Framebuffer &fb,
                                       const ImageMetadata &metadata = {});

/// encodeImage with the choice of encoder: forceModule = true encodes PNG through the
/// OIIO module too (the reference the libpng writer is tested against).
std::vector<unsigned char> encodeImage(const std::string &path, const Framebuffer &fb,
                                       const ImageMetadata &metadata, bool forceModule);

/// Reads an image written by writeImage (or any OIIO-readable file) back into linear,
/// premultiplied RGBA. Throws lakecast::Error if it cannot be read.
Framebuffer readImage(const std::string &path);

/// An image's stored 8-bit samples as they are in the file (straight alpha, sRGB),
/// row-major, `channels` per pixel.
struct Image8 {
    int width = 0, height = 0, channels = 0;
    std::vector<std::uint8_t> pixels;
};
/// The text attributes stored in an image (what writeImage's metadata became: PNG tEXt,
/// EXR / TIFF attributes). Throws lakecast::Error if the file cannot be read as an image.
ImageMetadata readImageMetadata(const std::string &path);

/// Reads any image OIIO can read as 8-bit samples. Throws lakecast::Error on failure.
Image8 readImage8(const std::string &path);

}  // namespace lakecast
