// image_codec.h -- the interface between render/image_io.cpp and the image codec module
// (liblakecast_oiio.so, render/image_codec_oiio.cpp), which holds every OpenImageIO call.
//
// OpenImageIO pulls ~250 shared libraries (FFmpeg, OpenCV, OpenVDB, DCMTK, GStreamer...)
// whose loading and relocation cost ~0.5 s CPU at every process start. The module is
// loaded with dlopen on the first image read or write, so `lakecast --version`, `info`,
// `tf`, `histogram` and the PNG path of `render` (libpng, render/image_io.cpp) never pay it.
// Plain C++ types only: no OIIO type crosses this boundary.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace lakecast::detail {

/// The version of this table; the loader refuses a module of another version.
constexpr int kImageCodecApiVersion = 2;

struct ImageCodecApi {
    int version;
    /// Encodes w x h x 4 float pixels (already converted: straight sRGB for 8/16-bit,
    /// linear premultiplied for float) as the format of `path`'s extension, with
    /// `sampleType` 0 = uint8, 1 = uint16, 2 = float, and text attributes. Returns false
    /// and sets *error on failure.
    bool (*encode)(const std::string &path, int width, int height, int sampleType,
                   const float *pixels,
                   const std::vector<std::pair<std::string, std::string>> &attributes,
                   const std::string &colourSpace, std::vector<unsigned char> *out,
                   std::string *error);
    /// Reads an image: straight (unassociated) alpha, all channels, as float (asUint8 =
    /// false: *floats) or as 8-bit (*bytes). Returns false and sets *error on failure.
    bool (*read)(const std::string &path, bool asUint8, int *width, int *height, int *channels,
                 std::vector<float> *floats, std::vector<std::uint8_t> *bytes, std::string *error);
    /// Reads an image's text attributes (PNG tEXt, EXR/TIFF string attributes) without its
    /// pixels. Returns false and sets *error if the file cannot be opened as an image.
    bool (*readAttributes)(const std::string &path,
                           std::vector<std::pair<std::string, std::string>> *attributes,
                           std::string *error);
};

}  // namespace lakecast::detail

/// The module's one exported symbol.
extern "C" const lakecast::detail::ImageCodecApi *lakecast_image_codec_api();
