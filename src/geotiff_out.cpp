#include "src/geotiff_out.h"

#include <cpl_conv.h>
#include <cpl_vsi.h>
#include <gdal.h>
#include <ogr_srs_api.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <string_view>

#include "geometry/atomic_file.h"
#include "geometry/error.h"

namespace lakecast {

bool isTiffPath(const std::string &path) {
    std::string ext;
    const auto dot = path.find_last_of('.');
    if (dot != std::string::npos && path.find('/', dot) == std::string::npos)
        ext = path.substr(dot);
    for (char &c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext == ".tif" || ext == ".tiff";
}

GeoMapFrame geoMapFrame(const GridGeometry &grid, const Bounds3 &box, int width) {
    if (width < 1) throw Error("--geotiff: the image width must be at least 1");
    const glm::vec3 e = box.extent();
    if (!(e.x > 0.f) || !(e.y > 0.f))
        throw Error("--geotiff: the grid has no horizontal extent to map");
    GeoMapFrame f;
    f.width = width;
    const double pixel = double(e.x) / double(width);  // square pixels
    f.height = std::max(1, int(std::lround(double(e.y) / pixel)));
    const double viewHeight = pixel * f.height;
    const glm::vec3 c = box.centre();
    f.camera.orthographic = true;
    f.camera.target = glm::vec3(c.x, c.y, c.z);
    f.camera.position = glm::vec3(c.x, c.y, box.hi.z + std::max(e.z, 1e-3f) * 2.f + 1.f);
    f.camera.up = glm::vec3(0.f, 1.f, 0.f);
    f.camera.orthoHeight = float(viewHeight);
    // Render x, y are lake-local metres: the CRS point is origin + local
    f.geoTransform = {grid.originX + double(box.lo.x),
                      pixel,
                      0.0,
                      grid.originY + double(c.y) + 0.5 * viewHeight,
                      0.0,
                      -pixel};
    f.crsWkt = grid.crsWkt;
    return f;
}

namespace {

/// GDAL's last error message, or `fallback`.
std::string gdalError(const char *fallback) {
    const char *m = CPLGetLastErrorMsg();
    return m && *m ? std::string(m) : std::string(fallback);
}

}  // namespace

std::vector<unsigned char> encodeGeoTiff(const Framebuffer &fb, const GeoMapFrame &frame,
                                         const ImageMetadata &metadata) {
    if (fb.width != frame.width || fb.height != frame.height)
        throw std::logic_error("encodeGeoTiff: the image is not the frame's size");
    // The TIFF as writeImage makes it (pixels, lakecast:* metadata), then the geotransform
    // and CRS added by GDAL in memory
    std::vector<unsigned char> tiff = encodeImage("map.tif", fb, metadata);
    GDALAllRegister();
    static std::atomic<unsigned> counter{0};
    const std::string mem = "/vsimem/lakecast_geotiff_" + std::to_string(::getpid()) + "_" +
                            std::to_string(counter++) + ".tif";
    // A memory file GDAL owns (it may grow it when it adds the tags)
    struct Unlink {
        std::string path;
        ~Unlink() { VSIUnlink(path.c_str()); }
    } unlink{mem};
    VSILFILE *vf = VSIFOpenL(mem.c_str(), "wb");
    const bool staged = vf && VSIFWriteL(tiff.data(), 1, tiff.size(), vf) == tiff.size();
    if (vf) VSIFCloseL(vf);
    if (!staged) throw Error("--geotiff: cannot stage the TIFF in memory");
    CPLErrorReset();
    GDALDatasetH ds = GDALOpen(mem.c_str(), GA_Update);
    if (!ds) throw Error("--geotiff: GDAL cannot open the encoded TIFF: " + gdalError("unknown"));
    double gt[6];
    std::copy(frame.geoTransform.begin(), frame.geoTransform.end(), gt);
    bool ok = GDALSetGeoTransform(ds, gt) == CE_None;
    if (ok && !frame.crsWkt.empty()) {
        OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
        char *wkt = nullptr;
        ok = OSRSetFromUserInput(srs, frame.crsWkt.c_str()) == OGRERR_NONE &&
             OSRExportToWkt(srs, &wkt) == OGRERR_NONE && wkt &&
             GDALSetProjection(ds, wkt) == CE_None;
        CPLFree(wkt);
        OSRDestroySpatialReference(srs);
    }
    const std::string why = ok ? "" : gdalError("cannot set the geotransform or CRS");
    GDALClose(ds);
    if (!ok) throw Error("--geotiff: " + why);
    vsi_l_offset size = 0;
    GByte *bytes = VSIGetMemFileBuffer(mem.c_str(), &size, /*bUnlinkAndSeize=*/FALSE);
    if (!bytes || size == 0) throw Error("--geotiff: GDAL wrote no TIFF");
    return std::vector<unsigned char>(bytes, bytes + size);
}

void writeGeoTiff(const std::string &path, const Framebuffer &fb, const GeoMapFrame &frame,
                  const ImageMetadata &metadata) {
    if (!isTiffPath(path)) throw Error("--geotiff: -o " + path + ": expected a .tif or .tiff file");
    const std::vector<unsigned char> bytes = encodeGeoTiff(fb, frame, metadata);
    writeFileAtomically(
        path, std::string_view(reinterpret_cast<const char *>(bytes.data()), bytes.size()));
}

}  // namespace lakecast
