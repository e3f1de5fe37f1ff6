// test_gis.cpp -- bathymetry rasters as products ship them: any CRS (reprojected in-process),
// land stored as 0, elevations vs depths, datum offsets, Si3D grids with a user georeference.
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <string>
#include <vector>

#include "geometry/error.h"
#include "src/io/dataset.h"
#include "src/io/gis.h"
#include "src/io/lake_shell.h"
#include "tests/io/nc_fixture.h"
#include "tests/support/cli.h"
#include "tests/support/realdata.h"

using namespace lakecast;
using lakecast::test::NcOut;
using lakecast::test::TempDir;

namespace {

constexpr double kLon0 = 117.6, kLat0 = 31.6;  // lake centre
constexpr double kRadius = 3000.0;             // m
constexpr double kDeep = 10.0;                 // centre depth below 0.5 m at the shore

/// Lake-centre elevation model: a paraboloid bowl, -0.5 m at the shore, -10.5 m at the centre.
double bowlElevation(double r) { return -(0.5 + kDeep * (1.0 - r * r / (kRadius * kRadius))); }

/// WGS84 GeoTIFF, 0.001 degree cells around the lake, land = 0 and no nodata tag, water as
/// negative elevations (the convention of many survey products).
std::string writeWgs84Raster(const TempDir &dir, const char *name) {
    GDALAllRegister();
    const std::string path = dir.file(name);
    const int nx = 100, ny = 80;
    GDALDriver *drv = GetGDALDriverManager()->GetDriverByName("GTiff");
    REQUIRE(drv != nullptr);
    GDALDataset *ds = drv->Create(path.c_str(), nx, ny, 1, GDT_Float32, nullptr);
    REQUIRE(ds != nullptr);
    double gt[6] = {kLon0 - 0.05, 0.001, 0, kLat0 + 0.04, 0, -0.001};
    ds->SetGeoTransform(gt);
    OGRSpatialReference srs;
    srs.importFromEPSG(4326);
    ds->SetSpatialRef(&srs);
    const double mLon = 111320.0 * std::cos(kLat0 * M_PI / 180.0), mLat = 110574.0;
    std::vector<float> v(std::size_t(nx) * ny);
    for (int r = 0; r < ny; ++r)
        for (int c = 0; c < nx; ++c) {
            const double lon = gt[0] + (c + 0.5) * gt[1], lat = gt[3] + (r + 0.5) * gt[5];
            const double d = std::hypot((lon - kLon0) * mLon, (lat - kLat0) * mLat);
            v[std::size_t(r) * nx + c] = d < kRadius ? float(bowlElevation(d)) : 0.f;
        }
    REQUIRE(ds->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, nx, ny, v.data(), nx, ny, GDT_Float32, 0,
                                           0) == CE_None);
    GDALClose(ds);
    return path;
}

/// A 1-step, 2-sigma-layer NetCDF grid with field `temp` and no depth or mask (every
/// column water): regular lon/lat degrees, or UTM 50N metres (EPSG:32650).
void writeGrid(const std::string &path, bool lonLat, double cx, double cy, double step, int nx,
               int ny) {
    NcOut f(path);
    const int dt = f.dim("time", 1), dk = f.dim("sigma", 2), dy = f.dim(lonLat ? "lat" : "y", ny),
              dx = f.dim(lonLat ? "lon" : "x", nx);
    const int vt = f.var("time", NC_DOUBLE, {dt});
    f.text(vt, "units", "days since 2020-01-01 00:00:00");
    const int vk = f.var("sigma", NC_DOUBLE, {dk});
    f.text(vk, "standard_name", "ocean_sigma_coordinate");
    f.text(vk, "positive", "up");
    const int vy = f.var(lonLat ? "lat" : "y", NC_DOUBLE, {dy});
    const int vx = f.var(lonLat ? "lon" : "x", NC_DOUBLE, {dx});
    if (lonLat) {
        f.text(vy, "units", "degrees_north");
        f.text(vx, "units", "degrees_east");
    } else {
        f.text(vy, "standard_name", "projection_y_coordinate");
        f.text(vy, "units", "m");
        f.text(vx, "standard_name", "projection_x_coordinate");
        f.text(vx, "units", "m");
    }
    int vcrs = -1;
    if (!lonLat) {
        vcrs = f.var("crs", NC_INT, {});
        f.text(vcrs, "grid_mapping_name", "transverse_mercator");
        f.text(vcrs, "epsg_code", "EPSG:32650");
    }
    const int vf = f.var("temp", NC_FLOAT, {dt, dk, dy, dx});
    f.text(vf, "units", "degC");
    if (!lonLat) f.text(vf, "grid_mapping", "crs");
    f.endDef();
    f.put(vt, {0.0});
    f.put(vk, {-0.25, -0.75});
    std::vector<double> ys(ny), xs(nx), data(std::size_t(2) * nx * ny);
    for (int j = 0; j < ny; ++j) ys[j] = cy + (j - 0.5 * (ny - 1)) * step;
    for (int i = 0; i < nx; ++i) xs[i] = cx + (i - 0.5 * (nx - 1)) * step;
    for (std::size_t n = 0; n < data.size(); ++n) data[n] = 10.0 + double(n % nx) / nx;
    f.put(vy, ys);
    f.put(vx, xs);
    f.put(vf, data);
    f.close();
}

glm::dvec2 utm50(double lon, double lat) {
    OGRSpatialReference ll, utm;
    ll.importFromEPSG(4326);
    utm.importFromEPSG(32650);
    ll.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    utm.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    auto *ct = OGRCreateCoordinateTransformation(&ll, &utm);
    REQUIRE(ct != nullptr);
    double x = lon, y = lat;
    REQUIRE(ct->Transform(1, &x, &y));
    OGRCoordinateTransformation::DestroyCT(ct);
    return {x, y};
}

bool hasNote(const std::vector<std::string> &notes, const std::string &part) {
    for (const auto &n : notes)
        if (n.find(part) != std::string::npos) return true;
    return false;
}

std::string joined(const std::vector<std::string> &notes) {
    std::string s;
    for (const auto &n : notes) s += n + "\n";
    return s;
}

std::string writeText(const TempDir &dir, const char *name, const std::string &text) {
    const std::string p = dir.file(name);
    std::ofstream(p) << text;
    return p;
}

/// The bowl's shell: certified, the raster's land (0) outlines the lake, auto-detected
/// elevations turned into depths, the deepest point where the bowl is deepest.
void checkBowlShell(const LakeShell &s, glm::dvec2 centre) {
    INFO(joined(s.bathymetryNotes));
    CHECK(s.report.certified);
    CHECK(hasNote(s.bathymetryNotes, "reprojected from WGS 84"));
    CHECK(hasNote(s.bathymetryNotes, "land value 0"));
    CHECK(hasNote(s.bathymetryNotes, "sign: elevation (auto"));
    CHECK(s.shorelineSource.find("valid cells of") == 0);
    // The outline of the land = 0 mask is the 3 km circle (raster cells ~100 m).
    CHECK(waterArea(s.shoreline) == Approx(M_PI * kRadius * kRadius).epsilon(0.08));
    glm::dvec2 lo, hi;
    s.shoreline.bounds(lo, hi);
    CHECK(0.5 * (lo.x + hi.x) == Approx(centre.x).margin(150.0));
    CHECK(0.5 * (lo.y + hi.y) == Approx(centre.y).margin(150.0));
    CHECK(s.bathymetry.sample(centre.x, centre.y) == Approx(0.5 + kDeep).margin(0.3));
    CHECK(s.bathymetry.maxDepth() == Approx(0.5 + kDeep).margin(0.3));
    CHECK(s.bathymetry.sample(centre.x + 0.5 * kRadius, centre.y) ==
          Approx(-bowlElevation(0.5 * kRadius)).margin(0.4));
}

/// Where realdata lives: $LAKECAST_REALDATA_DIR, else ../shared/realdata beside the source
/// tree (a clone), else two levels up (a worktree under wt/). "" when absent.
/// The realdata folder as every realdata test finds it (tests/support/realdata.h), "" if absent.
std::string realdataDir() {
    std::string p = test::realDataPath("");
    p.pop_back();  // the trailing '/'
    return std::filesystem::is_directory(p) ? p : "";
}

}  // namespace

TEST_CASE("a WGS84 GeoTIFF (land = 0, elevations) under a lon/lat grid: reprojected in-process",
          "[io][gis]") {
    TempDir dir("gis_lonlat");
    const std::string tif = writeWgs84Raster(dir, "bowl_wgs84.tif");
    const std::string nc = dir.file("lonlat.nc");
    writeGrid(nc, /*lonLat=*/true, kLon0, kLat0, 0.0025, 40, 34);
    const Dataset ds = Dataset::open(nc);
    REQUIRE(ds.layout().geographic);
    LakeShellOptions o;
    o.bathymetryPath = tif;
    o.conventions = makeBathymetryConventions("auto", "0", 0.0, "");
    const LakeShell s = buildLakeShellForGrid(ds.grid(), o);
    checkBowlShell(s, {0.0, 0.0});  // the grid is centred on the lake

    SECTION("through the binary: shell certified, info names the CRS and its source") {
        const std::string ply = dir.file("lonlat.ply");
        const auto r = test::runLakecast("shell " + nc + " --bathymetry " + tif +
                                         " --land-value 0 --json -o " + ply);
        INFO(r.out);
        REQUIRE(r.status == 0);
        CHECK_THAT(r.out, Catch::Contains("\"certified\": true") &&
                              Catch::Contains("reprojected from WGS 84") &&
                              Catch::Contains("sign: elevation"));
        const auto i = test::runLakecast("info " + nc);
        INFO(i.out);
        CHECK_THAT(i.out, Catch::Contains("CRS: local equirectangular") &&
                              Catch::Contains("CRS of the file: WGS 84 (EPSG:4326), from"));
    }
    SECTION("without --land-value, land is a valid depth of 0 m: the lake is the raster") {
        LakeShellOptions p;
        p.bathymetryPath = tif;
        const LakeShell w = buildLakeShellForGrid(ds.grid(), p);
        CHECK(!hasNote(w.bathymetryNotes, "land value"));
        CHECK(waterArea(w.shoreline) > 2.5 * M_PI * kRadius * kRadius);
    }
}

TEST_CASE("the same WGS84 GeoTIFF under a UTM grid: no manual gdalwarp", "[io][gis]") {
    TempDir dir("gis_utm");
    const std::string tif = writeWgs84Raster(dir, "bowl_wgs84.tif");
    const glm::dvec2 c = utm50(kLon0, kLat0);
    // Grid centre 700 m east / 400 m south of the lake centre, 250 m cells.
    const std::string nc = dir.file("utm.nc");
    writeGrid(nc, /*lonLat=*/false, c.x + 700.0, c.y - 400.0, 250.0, 36, 32);
    const Dataset ds = Dataset::open(nc);
    REQUIRE(ds.layout().crsName.find("32650") != std::string::npos);
    LakeShellOptions o;
    o.bathymetryPath = tif;
    o.conventions = makeBathymetryConventions("auto", "0", 0.0, "");
    const LakeShell s = buildLakeShellForGrid(ds.grid(), o);
    checkBowlShell(s, {-700.0, 400.0});
    CHECK(hasNote(s.bathymetryNotes, "WGS 84 / UTM zone 50N"));
}

TEST_CASE("one lakebed: with a raster the volume's columns take the shell's bed", "[io][gis]") {
    TempDir dir("gis_onebed");
    const std::string tif = writeWgs84Raster(dir, "bowl_wgs84.tif");
    const glm::dvec2 c = utm50(kLon0, kLat0);
    const std::string nc = dir.file("utm.nc");
    writeGrid(nc, /*lonLat=*/false, c.x, c.y, 250.0, 32, 30);  // no depth: 1 m nominal
    const Dataset ds = Dataset::open(nc);
    LakeShellOptions o;
    o.bathymetryPath = tif;
    o.conventions = makeBathymetryConventions("auto", "0", 0.0, "");
    const LakeShell s = buildLakeShellForGrid(ds.grid(), o);
    std::size_t replaced = 0;
    const GridGeometry g = gridWithShellBed(ds.grid(), s, &replaced);
    REQUIRE(g.columnCount() == ds.grid().columnCount());
    std::size_t water = 0;
    double worst = 0.0;
    for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
            const double x = g.x0 + i * g.dx, y = g.y0 + j * g.dy;
            const float h = g.depth[g.columnIndex(i, j)];
            // Inside the shoreline: the raster's depth; outside: land (the grid had none)
            CHECK(std::isfinite(h) == containsPoint(s.shoreline, {x, y}));
            if (!std::isfinite(h)) continue;
            ++water;
            // The analytic bowl (depth = -elevation), within the raster's ~100 m cells
            const double r = std::hypot(x, y);
            worst = std::max(worst, std::abs(h + bowlElevation(std::min(r, kRadius))));
        }
    INFO("worst depth error " << worst << " m over " << water << " columns");
    CHECK(replaced == water);
    CHECK(water > 300u);  // pi * 3 km^2 / (250 m)^2 ~ 450 columns
    CHECK(worst < 0.6);
    CHECK(g.maxDepth() == Approx(s.bathymetry.maxDepth()).margin(0.3));
    CHECK(g.maxDepth() > 9.5f);  // not the grid's nominal 1 m

    // Through the binary: sigma layers without a depth variable render once the raster
    // gives the bed (and are refused without it)
    const std::string png = dir.file("onebed.png");
    const auto r = test::runLakecast("render " + nc + " --bathymetry " + tif +
                                     " --land-value 0 --size 160x90 -o " + png);
    INFO(r.out);
    CHECK(r.status == 0);
    CHECK_THAT(r.out, Catch::Contains("comes from the raster"));
    const auto refused = test::runLakecast("render " + nc + " --size 160x90 -o " + png + "2.png");
    CHECK(refused.status == 2);
    CHECK_THAT(refused.out, Catch::Contains("--bathymetry FILE"));
}

TEST_CASE("bathymetry conventions: sign, land value, datum offset", "[io][gis]") {
    TempDir dir("gis_conv");
    // 4 x 3, north row first; lake-local = raster coordinates (no CRS, no origin).
    const std::string header =
        "ncols 4\nnrows 3\nxllcorner 0\nyllcorner 0\ncellsize 10\nNODATA_value -9999\n";
    SECTION("depth: positive values kept; elevation: negated") {
        const auto p = writeText(dir, "d.asc", header + "1 2 3 4\n5 6 7 8\n9 10 11 -9999\n");
        std::vector<std::string> notes;
        Bathymetry b = readBathymetry(p, {}, makeBathymetryConventions("depth", "", 0, ""), &notes);
        CHECK(b.at(0, 0) == 9.f);
        CHECK(b.at(3, 2) == 4.f);
        CHECK(std::isnan(b.at(3, 0)));
        CHECK(hasNote(notes, "sign: depth (positive down"));
        b = readBathymetry(p, {}, makeBathymetryConventions("elevation", "", 0, ""), &notes);
        CHECK(b.at(0, 0) == -9.f);
        CHECK(hasNote(notes, "sign: elevation (negated"));
        // auto over the whole raster: all positive -> depth
        b = readBathymetry(p, {}, {}, &notes);
        CHECK(b.at(0, 0) == 9.f);
        CHECK(hasNote(notes, "sign: depth (auto: 11 of 11"));
    }
    SECTION("auto judges the majority inside the lake, not the whole raster") {
        // A DEM: land above the datum (+), the lake below it (-). Over the raster positive
        // values win (8 vs 4); inside the lake (the 2 x 2 cells of x 10..30, y 0..20) the
        // negatives do.
        const auto p = writeText(dir, "dem.asc", header + "5 5 5 5\n5 -2 -3 5\n5 -4 -1 5\n");
        BathymetryRaster r = readBathymetryRaster(p, {});
        Shoreline lake;
        lake.polygons.push_back({});
        lake.polygons[0].outer.points = {{10, 0}, {30, 0}, {30, 20}, {10, 20}};
        std::vector<std::string> notes;
        Bathymetry whole = r.values;
        applyBathymetryConventions(whole, {}, nullptr, notes, p);
        CHECK(whole.at(1, 1) == -2.f);  // taken as depths: the lake's values stay negative
        applyBathymetryConventions(r.values, {}, &lake, notes, p);
        CHECK(r.values.at(1, 1) == 2.f);  // taken as elevations inside the lake
        CHECK(r.values.at(2, 0) == 1.f);
        CHECK(hasNote(notes, "sign: elevation (auto: 4 of 4 non-zero values inside the lake"));
    }
    SECTION("--land-value 0 without a nodata tag") {
        const auto p = writeText(dir, "l.asc",
                                 "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n"
                                 "0 -4 0\n0 -2 -3\n");
        std::vector<std::string> notes;
        const Bathymetry b =
            readBathymetry(p, {}, makeBathymetryConventions("auto", "0", 0, ""), &notes);
        CHECK(std::isnan(b.at(0, 0)));
        CHECK(std::isnan(b.at(2, 1)));
        CHECK(b.at(1, 1) == 4.f);
        CHECK(b.at(2, 0) == 3.f);
        CHECK(hasNote(notes, "land value 0: 3 cells taken as land"));
        // Without it, 0 stays a (zero) depth.
        const Bathymetry z = readBathymetry(p, {});
        CHECK(z.at(0, 0) == 0.f);
    }
    SECTION("--datum-offset: elevations above sea level under a lake surface at 1897 m") {
        const auto p = writeText(dir, "a.asc",
                                 "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n"
                                 "1896 1890\n1700 1396\n");
        std::vector<std::string> notes;
        const Bathymetry b =
            readBathymetry(p, {}, makeBathymetryConventions("elevation", "", 1897.0, ""), &notes);
        CHECK(b.at(0, 1) == Approx(1.0));
        CHECK(b.at(1, 0) == Approx(501.0));
        CHECK(hasNote(notes, "datum offset 1897 m added"));
        // Depths below a datum 2 m under the surface: +2 m.
        const Bathymetry d =
            readBathymetry(p, {}, makeBathymetryConventions("depth", "", 2.0, ""), &notes);
        CHECK(d.at(0, 1) == Approx(1898.0));
    }
    SECTION("bad option values: one clear message each") {
        CHECK_THROWS_WITH(makeBathymetryConventions("up", "", 0, ""),
                          "--bathymetry-sign 'up': expected depth, elevation or auto");
        CHECK_THROWS_WITH(makeBathymetryConventions("auto", "zero", 0, ""),
                          Catch::Contains("--land-value 'zero': expected a number"));
        CHECK_THROWS_WITH(makeBathymetryConventions("auto", "", 0, "1,2"),
                          Catch::Contains("expected [CRS,]XMIN,YMIN,CELL"));
        CHECK_THROWS_WITH(makeBathymetryConventions("auto", "", 0, "EPSG:32610,1,2,-5"),
                          Catch::Contains("CELL must be positive"));
        LakeShellOptions o;
        o.conventions.hasLandValue = true;
        GridGeometry g;
        g.nx = g.ny = 3;
        g.depth.assign(9, 1.f);
        CHECK_THROWS_WITH(buildLakeShellForGrid(g, o),
                          Catch::Contains("they need --bathymetry FILE"));
    }
}

TEST_CASE("a Si3D bathymetry (dm, -99 = land, no georeference) with --georef", "[io][gis]") {
    TempDir dir("gis_si3d");
    // 4 columns x 3 rows, north row (index 4) first.
    const std::string text =
        "Test UPR6  (dx= 100m),   imx =  4,jmx =  3,ncols = 4\n"
        "HV   V   V   V   V\n"
        "     2   3   4   5\n"
        "  4 -99 -99  10 -99\n"
        "  3 -99 250 5024 -99\n"
        "  2 -99 -99 -99 -99\n";
    const std::string p = writeText(dir, "h", text);
    CHECK_THROWS_WITH(readBathymetryRaster(p, {}),
                      Catch::Contains("no georeferencing") && Catch::Contains("--georef"));
    const LakeFrame frame{"EPSG:32610", 745000.0, 4315000.0};
    BathymetryConventions c = makeBathymetryConventions("auto", "", 0, "745000,4315000,100");
    std::vector<std::string> notes;
    const Bathymetry b = readBathymetry(p, frame, c, &notes);
    INFO(joined(notes));
    REQUIRE(b.nx == 4);
    REQUIRE(b.ny == 3);
    CHECK(b.dx == 100.0);
    CHECK(b.x0 == Approx(50.0));
    CHECK(b.y0 == Approx(50.0));
    CHECK(std::isnan(b.at(0, 0)));
    CHECK(b.at(1, 1) == Approx(25.0));   // 250 dm
    CHECK(b.at(2, 1) == Approx(502.4));  // 5024 dm
    CHECK(b.at(2, 2) == Approx(1.0));    // north row
    CHECK(hasNote(notes, "Si3D ASCII bathymetry: 4 x 3 cells, decimetres"));
    CHECK(hasNote(notes, "georeference from --georef"));
    // In another CRS than the grid's: reprojected (UTM 10N -> 11N).
    c.georef = "EPSG:32611,745000,4315000,100";
    const BathymetryRaster r = readBathymetryRaster(p, frame, c);
    CHECK(hasNote(r.notes, "reprojected from WGS 84 / UTM zone 11N"));
    // A malformed row names its line.
    const std::string bad = writeText(dir, "bad", text.substr(0, text.size() - 4) + "x\n");
    CHECK_THROWS_WITH(readBathymetryRaster(bad, frame, c), Catch::Contains("line 6"));
}

TEST_CASE("lakecast shell reports the applied conventions (stderr and JSON)", "[io][gis][cli]") {
    TempDir dir("gis_cli");
    const std::string tif = writeWgs84Raster(dir, "bowl.tif");
    const glm::dvec2 c = utm50(kLon0, kLat0);
    const std::string nc = dir.file("utm.nc");
    writeGrid(nc, false, c.x, c.y, 250.0, 32, 30);
    const std::string ply = dir.file("shell.ply");
    const auto r =
        test::runLakecast("shell " + nc + " --bathymetry " + tif +
                          " --land-value 0 --bathymetry-sign elevation --json -o " + ply);
    INFO(r.out);
    REQUIRE(r.status == 0);
    CHECK_THAT(r.out, Catch::Contains("\"bathymetry_conventions\": [\"land value 0:"));
    CHECK_THAT(r.out, Catch::Contains("sign: elevation (negated to depths)"));
    CHECK_THAT(r.out, Catch::Contains("lakecast: bathymetry " + tif + ": reprojected from WGS 84"));
    CHECK_THAT(r.out, Catch::Contains("\"certified\": true"));
    const auto bad = test::runLakecast("shell " + nc + " --bathymetry " + tif +
                                       " --bathymetry-sign up -o " + ply);
    CHECK(bad.status == 2);
    CHECK_THAT(bad.out, Catch::Contains("--bathymetry-sign 'up': expected depth, elevation"));
}

namespace {

/// Skips (WARN + return) a realdata test whose folder is absent; fails instead when
/// LAKECAST_REALDATA is set (CI with the data must not skip silently).
#define LAKECAST_NEED_REALDATA(dir, sub)                                           \
    const std::string dir = !*sub ? realdataDir() : realdataDir() + "/" + sub;     \
    if (realdataDir().empty() || !std::filesystem::is_directory(dir)) {            \
        if (std::getenv("LAKECAST_REALDATA"))                                      \
            FAIL("LAKECAST_REALDATA is set but realdata/" << sub << " is absent"); \
        WARN(test::kSkipMarker << " realdata/" << sub << " not present");          \
        return;                                                                    \
    }

/// Georeference of the Si3D Lake Tahoe grid, matched to the Natural Earth outline (the
/// centres of the two outlines' bounding boxes agree); the README gives the same.
constexpr const char *kTahoeGeoref = "EPSG:32610,745750,4314940,100";

/// A coarse UTM 10N box grid over Lake Tahoe (1 km cells, no depth: all water).
std::string writeTahoeGrid(const TempDir &dir) {
    const std::string nc = dir.file("tahoe_box.nc");
    NcOut f(nc);
    const int nx = 22, ny = 37;
    const int dt = f.dim("time", 1), dk = f.dim("z", 3), dy = f.dim("y", ny), dx = f.dim("x", nx);
    const int vt = f.timeVar(dt, "days since 2020-07-01 00:00:00");
    const int vk = f.depthLevelsVar("z", dk);
    const auto [vy, vx] = f.projectedXY(dy, dx);
    const int vcrs = f.var("crs", NC_INT, {});
    f.text(vcrs, "epsg_code", "EPSG:32610");
    const int vf = f.var("temp", NC_FLOAT, {dt, dk, dy, dx});
    f.text(vf, "units", "degC");
    f.text(vf, "grid_mapping", "crs");
    f.endDef();
    f.put(vt, {0.0});
    f.put(vk, {10.0, 100.0, 400.0});
    std::vector<double> ys(ny), xs(nx), data(std::size_t(3) * nx * ny);
    for (int j = 0; j < ny; ++j) ys[j] = 4314500.0 + 1000.0 * j;
    for (int i = 0; i < nx; ++i) xs[i] = 745500.0 + 1000.0 * i;
    for (std::size_t n = 0; n < data.size(); ++n)
        data[n] = 5.0 + 12.0 * std::exp(-double(n / (nx * ny)) * 2.0) + double(n % nx) / nx;
    f.put(vy, ys);
    f.put(vx, xs);
    f.put(vf, data);
    f.close();
    return nc;
}

}  // namespace

TEST_CASE("Lake Tahoe: the Si3D grid becomes a lake, paired with Natural Earth (needs realdata)",
          "[io][gis][realdata]") {
    LAKECAST_NEED_REALDATA(tahoeDir, "lake-tahoe-bathymetry");
    TempDir dir("gis_tahoe");
    const Dataset ds = Dataset::open(writeTahoeGrid(dir));
    LakeShellOptions o;
    o.bathymetryPath = tahoeDir + "/h";
    o.conventions = makeBathymetryConventions("auto", "", 0.0, kTahoeGeoref);
    // Without the georeference: one message naming the option.
    {
        LakeShellOptions bare;
        bare.bathymetryPath = o.bathymetryPath;
        CHECK_THROWS_WITH(buildLakeShellForGrid(ds.grid(), bare),
                          Catch::Contains("no georeferencing") && Catch::Contains("--georef"));
    }
    const LakeShell mask = buildLakeShellForGrid(ds.grid(), o);
    INFO(joined(mask.bathymetryNotes));
    CHECK(mask.report.certified);
    CHECK(mask.shorelineSource.find("valid cells of") == 0);
    CHECK(hasNote(mask.bathymetryNotes, "Si3D ASCII bathymetry: 203 x 348 cells"));
    CHECK(hasNote(mask.bathymetryNotes, "sign: depth (auto"));
    CHECK(mask.bathymetry.maxDepth() == Approx(502.4).margin(0.01));  // 5024 dm
    // 49 717 water cells of 1 ha: ~497 km2 (the outline is smoothed, so a little less).
    CHECK(waterArea(mask.shoreline) == Approx(497e6).epsilon(0.03));

    LAKECAST_NEED_REALDATA(neDir, "natural-earth-lakes");
    o.shorelinePath = neDir + "/ne_10m_lakes.json";
    o.feature = "name=Lake Tahoe";
    const LakeShell ne = buildLakeShellForGrid(ds.grid(), o);
    CHECK(ne.report.certified);
    // The two outlines describe the same lake: similar area, the same centre (< 1 km).
    CHECK(waterArea(ne.shoreline) == Approx(waterArea(mask.shoreline)).epsilon(0.12));
    glm::dvec2 lo1, hi1, lo2, hi2;
    mask.shoreline.bounds(lo1, hi1);
    ne.shoreline.bounds(lo2, hi2);
    CHECK(glm::length(0.5 * (lo1 + hi1) - 0.5 * (lo2 + hi2)) < 1000.0);
    // Inside the Natural Earth outline the Si3D bed is deep water almost everywhere.
    CHECK(ne.bathymetry.sample(0.5 * (lo2.x + hi2.x), 0.5 * (lo2.y + hi2.y)) > 300.f);
}

TEST_CASE("every realdata file renders or fails naming what is unsupported (needs realdata)",
          "[io][gis][realdata][cli]") {
    LAKECAST_NEED_REALDATA(root, "");
    TempDir dir("gis_realdata");
    const std::string png = dir.file("r.png");
    const std::string small = " --width 96 --height 72 -o " + png;
    SECTION("ROMS Nordic-4km: curvilinear lon/lat, packed shorts, mask_rho") {
        const std::string nc = root + "/roms-nordic4km-sigma/Nordic_subset.nc";
        if (!std::filesystem::exists(nc)) return;
        const auto r = test::runLakecast("render --data " + nc + small);
        INFO(r.out);
        CHECK(r.status == 0);
        CHECK_THAT(r.out, Catch::Contains("certified closed"));
        CHECK(std::filesystem::file_size(png) > 1000);
    }
    SECTION("Lake Tahoe Si3D + Natural Earth") {
        const std::string h = root + "/lake-tahoe-bathymetry/h";
        const std::string ne = root + "/natural-earth-lakes/ne_10m_lakes.json";
        if (!std::filesystem::exists(h) || !std::filesystem::exists(ne)) return;
        const auto r = test::runLakecast("render --data " + writeTahoeGrid(dir) + " --bathymetry " +
                                         h + " --georef " + kTahoeGeoref + " --shoreline " + ne +
                                         " --feature 'name=Lake Tahoe'" + small);
        INFO(r.out);
        CHECK(r.status == 0);
        CHECK_THAT(r.out, Catch::Contains("Si3D ASCII bathymetry"));
        CHECK_THAT(r.out, Catch::Contains("certified closed"));
    }
    SECTION("FVCOM and SCHISM unstructured meshes: rendered, the mesh boundary as shoreline") {
        for (const char *f : {"/fvcom-leofs-lake-erie/test_leofs_fvcom.nc",
                              "/schism-baydelta-carquinez/salinity_1.nc"}) {
            const std::string nc = root + f;
            if (!std::filesystem::exists(nc)) continue;
            const auto r = test::runLakecast("render --data " + nc + small);
            INFO(r.out);
            CHECK(r.status == 0);
            CHECK_THAT(r.out, Catch::Contains("certified closed"));
            CHECK(std::filesystem::file_size(png) > 1000);
            std::filesystem::remove(png);
        }
    }
}
