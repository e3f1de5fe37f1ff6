// image_io.h -- writing Framebuffers as PNG / EXR / TIFF with metadata (OIIO inside).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "render/framebuffer.h"

namespace lakecast {

/// Key/value text stored in the image (PNG tEXt, EXR/TIFF attributes).
using ImageMetadata = std::vector<std::pair<std::string, std::string>>;

/// Writes by extension: .png 8-bit sRGB (straight alpha), .exr 32-bit float linear
/// premultiplied, .tif/.tiff 16-bit sRGB. Writes to a temporary name in the same
/// folder, then renames, so a failure never leaves a half-written file.
/// Throws lakecast::Error for an unsupported extension or an unwritable path.
void writeImage(const std::string &path, const Framebuffer &fb, const ImageMetadata &metadata = {});

/// Reads an image written by writeImage (or any OIIO-readable file) back into linear,
/// premultiplied RGBA. Throws lakecast::Error if it cannot be read.
Framebuffer readImage(const std::string &path);

}  // namespace lakecast
