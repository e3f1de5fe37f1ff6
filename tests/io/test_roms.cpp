// test_roms.cpp -- ROMS done properly: a rotated curvilinear grid drawn in a frame that
// follows it, the free surface zeta of each time step and per-column s-coordinate depths
// (Vtransform 1 and 2), checked against the ROMS formulas written out here.
#include <ogr_spatialref.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "src/io/dataset.h"
#include "tests/io/nc_fixture.h"
#include "tests/support/cli.h"
#include "tests/support/realdata.h"

using namespace lakecast;
using lakecast::test::NcOut;
using lakecast::test::TempDir;

namespace {

constexpr int kNx = 9, kNy = 6, kNk = 8, kNt = 2;
constexpr double kHc = 20.0;
constexpr double kAngleDeg = 30.0;  // the grid's xi axis, counter-clockwise from east
constexpr double kLon0 = 10.0, kLat0 = 60.0, kCell = 1000.0;
constexpr double kR = 6371008.8;

double sOf(int kFile) { return (kFile - kNk + 0.5) / kNk; }  // file order: bed (-1) .. surface
double cOf(double s) { return -s * s; }                      // stretching, -1 .. 0
double hOf(int i, int j) { return 8.0 + 190.0 * i / (kNx - 1) + 3.0 * j; }
double zetaOf(int t, int i, int j) { return t == 0 ? 0.4 * std::sin(i + j) : -1.5 + 0.1 * i; }
bool landOf(int i, int j) { return (i == 0 && j == 0) || (i == kNx - 1 && j == kNy - 1); }
/// The analytic field: linear in the height z (m, up), so linear interpolation is exact.
double tempOf(double z, int t) { return 10.0 + 0.05 * z + t; }

/// ROMS layer-centre height (m, positive up) of file layer kFile, written out independently.
double zRoms(int vtransform, int kFile, double h, double zeta) {
    const double s = sOf(kFile), C = cOf(s);
    if (vtransform == 1) {
        const double z0 = kHc * s + (h - kHc) * C;
        return z0 + zeta * (1.0 + z0 / h);
    }
    const double z0 = (kHc * s + h * C) / (kHc + h);
    return zeta + (zeta + h) * z0;
}

/// lon/lat of cell (i, j) of a grid rotated kAngleDeg from east, 1 km cells.
void lonLatOf(int i, int j, double &lon, double &lat) {
    const double a = kAngleDeg * M_PI / 180.0;
    const double u = (i - 0.5 * (kNx - 1)) * kCell, v = (j - 0.5 * (kNy - 1)) * kCell;
    const double e = u * std::cos(a) - v * std::sin(a), n = u * std::sin(a) + v * std::cos(a);
    lat = kLat0 + n / (kR * M_PI / 180.0);
    lon = kLon0 + e / (kR * M_PI / 180.0 * std::cos(lat * M_PI / 180.0));
}

std::string writeRoms(const TempDir &dir, int vtransform, bool withZeta = true) {
    const std::string p = dir.file("roms_v" + std::to_string(vtransform) + ".nc");
    NcOut f(p);
    const int dt = f.dim("ocean_time", kNt), dk = f.dim("s_rho", kNk), de = f.dim("eta_rho", kNy),
              dx = f.dim("xi_rho", kNx);
    const int vt = f.var("ocean_time", NC_DOUBLE, {dt});
    f.text(vt, "units", "seconds since 2020-01-01 00:00:00");
    const int vs = f.var("s_rho", NC_DOUBLE, {dk});
    f.text(vs, "standard_name",
           vtransform == 1 ? "ocean_s_coordinate_g1" : "ocean_s_coordinate_g2");
    f.text(vs, "positive", "up");
    f.text(vs, "formula_terms", "s: s_rho C: Cs_r eta: zeta depth: h depth_c: hc");
    const int vc = f.var("Cs_r", NC_DOUBLE, {dk});
    const int vhc = f.var("hc", NC_DOUBLE, {});
    const int vvt = f.var("Vtransform", NC_INT, {});
    const int vlon = f.var("lon_rho", NC_DOUBLE, {de, dx});
    f.text(vlon, "units", "degree_east");
    f.text(vlon, "standard_name", "longitude");
    const int vlat = f.var("lat_rho", NC_DOUBLE, {de, dx});
    f.text(vlat, "units", "degree_north");
    f.text(vlat, "standard_name", "latitude");
    const int van = f.var("angle", NC_DOUBLE, {de, dx});
    f.text(van, "units", "radians");
    const int vh = f.var("h", NC_DOUBLE, {de, dx});
    f.text(vh, "units", "meter");
    const int vm = f.var("mask_rho", NC_DOUBLE, {de, dx});
    f.text(vm, "flag_meanings", "land water");
    const int vz = withZeta ? f.var("zeta", NC_DOUBLE, {dt, de, dx}) : -1;
    const int vf = f.var("temp", NC_DOUBLE, {dt, dk, de, dx});
    f.text(vf, "units", "Celsius");
    f.text(vf, "coordinates", "lon_rho lat_rho s_rho ocean_time");
    f.endDef();
    f.put(vt, {0.0, 86400.0});
    std::vector<double> s(kNk), C(kNk);
    for (int k = 0; k < kNk; ++k) {
        s[k] = sOf(k);
        C[k] = cOf(s[k]);
    }
    f.put(vs, s);
    f.put(vc, C);
    f.put(vhc, {kHc});
    test::ncCheck(nc_put_var_int(f.id, vvt, &vtransform));
    std::vector<double> lon(kNx * kNy), lat(kNx * kNy), an(kNx * kNy, kAngleDeg * M_PI / 180.0),
        h(kNx * kNy), m(kNx * kNy), z(kNt * kNx * kNy), temp(std::size_t(kNt) * kNk * kNx * kNy);
    for (int j = 0; j < kNy; ++j)
        for (int i = 0; i < kNx; ++i) {
            const int c = j * kNx + i;
            lonLatOf(i, j, lon[c], lat[c]);
            h[c] = hOf(i, j);
            m[c] = landOf(i, j) ? 0.0 : 1.0;
            for (int t = 0; t < kNt; ++t) {
                const double zeta = withZeta ? zetaOf(t, i, j) : 0.0;
                if (withZeta) z[t * kNx * kNy + c] = zeta;
                for (int k = 0; k < kNk; ++k)
                    temp[((std::size_t(t) * kNk + k) * kNy + j) * kNx + i] =
                        tempOf(zRoms(vtransform, k, h[c], zeta), t);
            }
        }
    f.put(vlon, lon);
    f.put(vlat, lat);
    f.put(van, an);
    f.put(vh, h);
    f.put(vm, m);
    if (withZeta) f.put(vz, z);
    f.put(vf, temp);
    f.close();
    return p;
}

bool hasNote(const std::vector<std::string> &notes, const std::string &part) {
    for (const auto &n : notes)
        if (n.find(part) != std::string::npos) return true;
    return false;
}

}  // namespace

TEST_CASE("ROMS: s-coordinate depths per column and zeta per step (Vtransform 1 and 2)",
          "[io][roms]") {
    TempDir dir("roms_s");
    for (const int vt : {1, 2}) {
        for (const bool withZeta : {true, false}) {
            INFO("Vtransform " << vt << (withZeta ? ", with zeta" : ", no zeta"));
            const Dataset ds = Dataset::open(writeRoms(dir, vt, withZeta));
            const GridGeometry &g = ds.grid();
            REQUIRE(g.nk == kNk);
            REQUIRE(ds.layout().flippedK);  // file layers run from the bed up
            CHECK(hasNote(ds.layout().notes, "each column's layer depths come from its own"));
            CHECK(hasNote(ds.layout().warnings, "zeta taken as 0") == !withZeta);
            for (int t = 0; t < kNt; ++t) {
                const auto v = ds.readStep(t);
                double worst = 0.0, worstMedian = 0.0;
                std::size_t checked = 0, clamped = 0;
                for (int j = 0; j < g.ny; ++j)
                    for (int i = 0; i < g.nx; ++i) {
                        const float h = g.depth[g.columnIndex(i, j)];
                        if (landOf(i, j)) {
                            CHECK(std::isnan(v[g.voxelIndex(i, j, 0)]));
                            continue;
                        }
                        REQUIRE(h == Approx(hOf(i, j)));
                        const double zeta = withZeta ? zetaOf(t, i, j) : 0.0;
                        // True layer-centre depths (positive down) of this column, this step
                        const double top = -zRoms(vt, kNk - 1, h, zeta);
                        const double bed = -zRoms(vt, 0, h, zeta);
                        for (int k = 0; k < kNk; ++k) {
                            const double d = double(g.levels[k]) * h;   // drawn depth
                            const double dc = std::clamp(d, top, bed);  // held beyond the ends
                            const double want = tempOf(-dc, t);
                            const double got = v[g.voxelIndex(i, j, k)];
                            worst = std::max(worst, std::abs(got - want));
                            clamped += d != dc;
                            ++checked;
                            // The file's own layer k (no resampling) would be off by this much
                            const double asFile = tempOf(zRoms(vt, kNk - 1 - k, h, zeta), t);
                            worstMedian = std::max(worstMedian, std::abs(asFile - want));
                        }
                    }
                INFO("step " << t << ": " << checked << " voxels, " << clamped
                             << " beyond the end layers, worst error " << worst
                             << ", unresampled error " << worstMedian);
                CHECK(checked == std::size_t(kNx * kNy - 2) * kNk);
                CHECK(worst < 2e-4);
                CHECK(worstMedian > 0.1);  // 2 m of depth: the test tells the two apart
            }
        }
    }
}

TEST_CASE("ROMS: a rotated curvilinear grid is drawn in a frame that follows it", "[io][roms]") {
    TempDir dir("roms_rot");
    const std::string p = writeRoms(dir, 2);
    const Dataset ds = Dataset::open(p);
    const GridGeometry &g = ds.grid();
    const FieldLayout &l = ds.layout();
    CHECK(l.curvilinear);
    CHECK_FALSE(l.flippedY);
    CHECK(g.dx == Approx(kCell).epsilon(0.002));
    CHECK(g.dy == Approx(kCell).epsilon(0.002));
    CHECK_THAT(l.crsName, Catch::Contains("oblique Mercator") && Catch::Contains("rotated 30"));
    CHECK(hasNote(l.notes, "the file's 'angle' says 30 deg"));
    // Each cell's lon/lat, projected into the lake-local CRS, lands on its grid cell centre.
    OGRSpatialReference wgs, local;
    wgs.SetFromUserInput("+proj=longlat +R=6371008.8 +no_defs");
    wgs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    REQUIRE(local.SetFromUserInput(g.crsWkt.c_str()) == OGRERR_NONE);
    local.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    std::unique_ptr<OGRCoordinateTransformation> ct(
        OGRCreateCoordinateTransformation(&wgs, &local));
    REQUIRE(ct);
    double worst = 0.0;
    for (int j = 0; j < kNy; ++j)
        for (int i = 0; i < kNx; ++i) {
            double x, y;
            lonLatOf(i, j, x, y);
            REQUIRE(ct->Transform(1, &x, &y));
            const double gx = g.originX + g.x0 + i * double(g.dx);
            const double gy = g.originY + g.y0 + j * double(g.dy);
            worst = std::max(worst, std::hypot(x - gx, y - gy));
        }
    INFO("worst cell-centre offset " << worst << " m (1 km cells)");
    CHECK(worst < 5.0);
    // A north-up frame (the grid drawn as if its x axis ran east) would be ~2 km off here.
    // info names the CRS and where it came from.
    const auto r = test::runLakecast("info " + p);
    INFO(r.out);
    CHECK(r.status == 0);
    CHECK_THAT(r.out, Catch::Contains("CRS: oblique Mercator") &&
                          Catch::Contains("(lake-local frame derived from lon/lat)") &&
                          Catch::Contains("CRS of the file: WGS 84 (EPSG:4326), from longitude"));
}

TEST_CASE("ROMS Nordic-4km: rotated 44 deg, zeta per step, per-column depths (needs realdata)",
          "[io][roms][realdata]") {
    const std::string path = test::realDataPath("roms-nordic4km-sigma/Nordic_subset.nc");
    if (!test::haveRealData(path)) return;
    const Dataset ds = Dataset::open(path);
    const FieldLayout &l = ds.layout();
    CHECK_THAT(l.crsName, Catch::Contains("oblique Mercator"));
    // The lon/lat and the file's own 'angle' agree on the rotation (about 44 deg).
    CHECK(hasNote(l.notes, "rotated 43.97"));
    CHECK(hasNote(l.notes, "the file's 'angle' says 43.97"));
    CHECK(hasNote(l.notes, "the free surface 'zeta' of each time step"));
    const GridGeometry &g = ds.grid();
    CHECK(g.dx == Approx(4125).epsilon(0.01));
    // Step 0: temperature at the drawn depths stays in the range of the column's own values.
    const auto v = ds.readStep(0);
    std::size_t wet = 0;
    for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
            if (!std::isfinite(g.depth[g.columnIndex(i, j)])) continue;
            ++wet;
            for (int k = 0; k < g.nk; ++k) {
                const float x = v[g.voxelIndex(i, j, k)];
                CHECK(x > -2.f);
                CHECK(x < 12.f);
            }
        }
    CHECK(wet == 466);
}
