// test_geotiff.cpp -- 'lakecast render --geotiff': the top view as a GeoTIFF, read back
// with GDAL (CRS, geotransform against the grid's corners, transparent land, metadata).
#include <gdal.h>
#include <ogr_srs_api.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "render/image_io.h"
#include "src/geotiff_out.h"
#include "src/io/dataset.h"
#include "tests/io/nc_fixture.h"
#include "tests/support/cli.h"

namespace {

using lakecast::test::runLakecast;
using lakecast::test::TempDir;

const std::string kDemo = LAKECAST_SOURCE_DIR "/data/demo/chaohu_chla.nc";

bool sameCrs(const std::string &a, const std::string &b) {
    OGRSpatialReferenceH sa = OSRNewSpatialReference(nullptr);
    OGRSpatialReferenceH sb = OSRNewSpatialReference(nullptr);
    const bool ok = OSRSetFromUserInput(sa, a.c_str()) == OGRERR_NONE &&
                    OSRSetFromUserInput(sb, b.c_str()) == OGRERR_NONE && OSRIsSame(sa, sb);
    OSRDestroySpatialReference(sa);
    OSRDestroySpatialReference(sb);
    return ok;
}

}  // namespace

TEST_CASE("render --geotiff: the grid's CRS, its corners in the geotransform, land transparent",
          "[geotiff][cli]") {
    REQUIRE(std::filesystem::exists(kDemo));
    TempDir dir("geotiff");
    const std::string out = dir.file("map.tif");
    const auto r = runLakecast("render " + kDemo + " --geotiff --size 240x100 -o " + out);
    INFO(r.out);
    REQUIRE(r.status == 0);
    CHECK(r.out.find("geotiff   240 x ") != std::string::npos);

    const lakecast::Dataset data = lakecast::Dataset::open(kDemo);
    const lakecast::GridGeometry &g = data.grid();
    REQUIRE(!g.crsWkt.empty());
    // The grid's cell-edge corners in its CRS
    const double west = g.originX + g.x0 - 0.5 * g.dx;
    const double east = g.originX + g.x0 + (g.nx - 0.5) * double(g.dx);
    const double south = g.originY + g.y0 - 0.5 * g.dy;
    const double north = g.originY + g.y0 + (g.ny - 0.5) * double(g.dy);

    GDALAllRegister();
    GDALDatasetH ds = GDALOpen(out.c_str(), GA_ReadOnly);
    REQUIRE(ds != nullptr);
    const int w = GDALGetRasterXSize(ds), h = GDALGetRasterYSize(ds);
    CHECK(w == 240);
    // Square pixels: the height follows the grid's aspect
    CHECK(h == int(std::lround(240.0 * (north - south) / (east - west))));
    CHECK(GDALGetRasterCount(ds) == 4);
    CHECK(sameCrs(GDALGetProjectionRef(ds), g.crsWkt));
    CHECK(sameCrs(GDALGetProjectionRef(ds), "EPSG:32650"));  // the demo's UTM 50N
    double gt[6];
    REQUIRE(GDALGetGeoTransform(ds, gt) == CE_None);
    const double px = (east - west) / 240.0;
    CHECK(gt[1] == Approx(px).epsilon(1e-6));
    CHECK(gt[5] == Approx(-px).epsilon(1e-6));
    CHECK(gt[2] == 0.0);
    CHECK(gt[4] == 0.0);
    CHECK(gt[0] == Approx(west).margin(1e-3 * px));
    CHECK(gt[0] + w * gt[1] == Approx(east).margin(1e-3 * px));
    // north and south: the extent rounded to whole pixels about the centre
    CHECK(std::abs(gt[3] - north) <= 0.5 * px + 1e-6);
    CHECK(std::abs(gt[3] + h * gt[5] - south) <= 0.5 * px + 1e-6);
    CHECK(gt[3] + 0.5 * h * gt[5] == Approx(0.5 * (north + south)).margin(1e-3 * px));

    // Land transparent, the lake's middle opaque: the alpha band
    GDALRasterBandH alpha = GDALGetRasterBand(ds, 4);
    CHECK(GDALGetRasterColorInterpretation(alpha) == GCI_AlphaBand);
    std::vector<float> a(std::size_t(w) * h);
    REQUIRE(GDALRasterIO(alpha, GF_Read, 0, 0, w, h, a.data(), w, h, GDT_Float32, 0, 0) == CE_None);
    GDALClose(ds);
    CHECK(a[0] == 0.f);  // the north-west corner is land
    std::size_t opaque = 0, clear = 0;
    for (float v : a) (v > 0.f ? opaque : clear) += 1;
    CHECK(opaque > a.size() / 4);
    CHECK(clear > a.size() / 10);

    // The scene is embedded as in every TIFF lakecast writes
    bool scene = false;
    for (const auto &kv : lakecast::readImageMetadata(out))
        if (kv.first == "lakecast:scene" && kv.second.find("[data]") != std::string::npos)
            scene = true;
    CHECK(scene);
}

TEST_CASE("render --geotiff: a non-TIFF output or an explicit camera is refused",
          "[geotiff][cli]") {
    TempDir dir("geotiff_bad");
    const std::string png = dir.file("map.png");
    const auto a = runLakecast("render " + kDemo + " --geotiff -o " + png);
    INFO(a.out);
    CHECK(a.status == 2);
    CHECK(a.out.find("--geotiff: -o " + png + ": expected a .tif or .tiff file") !=
          std::string::npos);
    CHECK_FALSE(std::filesystem::exists(png));
    const std::string tif = dir.file("map.tif");
    const auto b = runLakecast("render " + kDemo +
                               " --geotiff --position 0,-30000,20000 --target 0,0,0 -o " + tif);
    INFO(b.out);
    CHECK(b.status == 2);
    CHECK(b.out.find("explicit camera") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(tif));
    CHECK(lakecast::isTiffPath("a/b.TIFF"));
    CHECK_FALSE(lakecast::isTiffPath("a.tif/b"));
}

TEST_CASE("render --from-image on a GeoTIFF renders the same GeoTIFF again", "[geotiff][cli]") {
    TempDir dir("geotiff_again");
    const std::string a = dir.file("a.tif"), b = dir.file("b.tif"), png = dir.file("b.png");
    REQUIRE(
        runLakecast("render " + kDemo + " --geotiff --size 200x80 --time last -q -o " + a).status ==
        0);
    const auto r = runLakecast("render --from-image " + a + " -o " + b);
    INFO(r.out);
    REQUIRE(r.status == 0);
    CHECK(r.out.find("geotiff   200 x ") != std::string::npos);
    // The same pixels, CRS and geotransform
    CHECK(lakecast::readImage8(a).pixels == lakecast::readImage8(b).pixels);
    GDALAllRegister();
    std::string crs[2];
    double gt[2][6];
    for (int n = 0; n < 2; ++n) {
        GDALDatasetH ds = GDALOpen((n ? b : a).c_str(), GA_ReadOnly);
        REQUIRE(ds != nullptr);
        crs[n] = GDALGetProjectionRef(ds);
        REQUIRE(GDALGetGeoTransform(ds, gt[n]) == CE_None);
        GDALClose(ds);
    }
    CHECK(!crs[0].empty());
    CHECK(crs[0] == crs[1]);
    for (int k = 0; k < 6; ++k) CHECK(gt[0][k] == gt[1][k]);
    // To a PNG: the same map without the georeferencing (the same pixels, 8-bit)
    const auto p = runLakecast("render --from-image " + a + " -o " + png);
    INFO(p.out);
    REQUIRE(p.status == 0);
    CHECK(p.out.find("without georeferencing") != std::string::npos);
    const lakecast::Image8 p8 = lakecast::readImage8(png), a8 = lakecast::readImage8(a);
    REQUIRE(p8.pixels.size() == a8.pixels.size());
    int worst = 0;
    for (std::size_t i = 0; i < p8.pixels.size(); ++i)
        worst = std::max(worst, std::abs(int(p8.pixels[i]) - int(a8.pixels[i])));
    CHECK(worst <= 1);  // 8-bit PNG against the 16-bit TIFF read as 8 bits
}
