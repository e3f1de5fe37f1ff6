// image_codec_oiio.cpp -- the image codec module (liblakecast_oiio.so): every OpenImageIO
// call of lakecast, behind the plain table of render/detail/image_codec.h. Loaded with
// dlopen by render/image_io.cpp on first use (see there why).
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>

#include "render/detail/image_codec.h"

namespace {

bool isTiff(const std::string &path) {
    const auto dot = path.rfind('.');
    std::string ext = dot == std::string::npos ? "" : path.substr(dot);
    for (char &c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext == ".tif" || ext == ".tiff";
}

bool encode(const std::string &path, int width, int height, int sampleType, const float *pixels,
            const std::vector<std::pair<std::string, std::string>> &attributes,
            const std::string &colourSpace, std::vector<unsigned char> *out, std::string *error) {
    const OIIO::TypeDesc type = sampleType == 2   ? OIIO::TypeDesc::FLOAT
                                : sampleType == 1 ? OIIO::TypeDesc::UINT16
                                                  : OIIO::TypeDesc::UINT8;
    OIIO::ImageSpec spec(width, height, 4, type);
    spec.alpha_channel = 3;
    for (const auto &kv : attributes) spec.attribute(kv.first, kv.second);
    spec.attribute("oiio:ColorSpace", colourSpace);
    if (sampleType != 2) spec.attribute("oiio:UnassociatedAlpha", 1);
    // Encode into memory (OIIO's file writers do not report every write error, e.g. PNG
    // on a full disk); the caller writes the bytes through the checked atomic writer.
    out->clear();
    auto writer = OIIO::ImageOutput::create(path);
    if (!writer) {
        *error = "cannot create an image writer: " + OIIO::geterror();
        return false;
    }
    if (!isTiff(path)) {
        OIIO::Filesystem::IOVecOutput proxy(*out);
        if (!writer->supports("ioproxy") || !writer->set_ioproxy(&proxy)) {
            *error = "the image writer cannot encode into memory";
            return false;
        }
        if (!writer->open(path, spec) || !writer->write_image(OIIO::TypeDesc::FLOAT, pixels) ||
            !writer->close()) {
            *error = "cannot encode image: " + writer->geterror();
            return false;
        }
        return true;
    }
    // libtiff through OIIO 2.4's in-memory proxy writes a directory without its
    // ImageLength (an unreadable file), so TIFF is encoded into a private temporary file
    // and read back; the caller still writes the bytes through the checked atomic writer.
    char tmpl[] = "/tmp/lakecast-tiff-XXXXXX";
    const int fd = ::mkstemp(tmpl);
    if (fd < 0) {
        *error =
            std::string("cannot create a temporary file to encode TIFF: ") + std::strerror(errno);
        return false;
    }
    ::close(fd);
    const std::string tmp = std::string(tmpl) + ".tif";
    if (std::rename(tmpl, tmp.c_str()) != 0) {
        ::unlink(tmpl);
        *error = "cannot name the temporary TIFF file";
        return false;
    }
    errno = 0;
    const bool ok = writer->open(tmp, spec) && writer->write_image(OIIO::TypeDesc::FLOAT, pixels) &&
                    writer->close();
    if (!ok) {
        const int err = errno;
        *error = "cannot encode image: " + writer->geterror();
        if (err != 0) *error += std::string(" (") + std::strerror(err) + ")";
    }
    if (ok) {
        std::ifstream in(tmp, std::ios::binary);
        out->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
        if (!in.good() && !in.eof()) *error = "cannot read back the encoded TIFF";
    }
    ::unlink(tmp.c_str());
    return ok && !out->empty();
}

bool read(const std::string &path, bool asUint8, int *width, int *height, int *channels,
          std::vector<float> *floats, std::vector<std::uint8_t> *bytes, std::string *error) {
    // Straight alpha, so that sRGB decoding can happen before premultiplication
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path, &config);
    if (!in) {
        *error = OIIO::geterror();
        return false;
    }
    const OIIO::ImageSpec &spec = in->spec();
    *width = spec.width;
    *height = spec.height;
    *channels = spec.nchannels;
    const std::size_t n = std::size_t(spec.width) * spec.height * spec.nchannels;
    bool ok;
    if (asUint8) {
        bytes->resize(n);
        ok = in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, bytes->data());
    } else {
        floats->resize(n);
        ok = in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, floats->data());
    }
    if (!ok) *error = in->geterror();
    return ok;
}

bool readAttributes(const std::string &path,
                    std::vector<std::pair<std::string, std::string>> *attributes,
                    std::string *error) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        *error = OIIO::geterror();
        return false;
    }
    attributes->clear();
    for (const auto &p : in->spec().extra_attribs)
        if (p.type() == OIIO::TypeDesc::STRING)
            attributes->emplace_back(p.name().string(), p.get_string());
    return true;
}

const lakecast::detail::ImageCodecApi kApi{lakecast::detail::kImageCodecApiVersion, &encode, &read,
                                           &readAttributes};

}  // namespace

extern "C" __attribute__((visibility("default"))) const lakecast::detail::ImageCodecApi *
lakecast_image_codec_api() {
    return &kApi;
}
