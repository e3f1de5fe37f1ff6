// test_dataset.cpp -- the CF NetCDF reader against fixtures written here with netCDF-C.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

#include "geometry/error.h"
#include "src/io/cf_time.h"
#include "src/io/dataset.h"
#include "tests/io/nc_fixture.h"
#include "tests/support/realdata.h"

using namespace lakecast;
using lakecast::test::NcOut;
using lakecast::test::TempDir;

namespace {

constexpr int kT = 2, kK = 3, kY = 4, kX = 5;

DatasetOptions field(const std::string &name) {
    DatasetOptions o;
    o.variable = name;
    return o;
}

double truth(int t, int k, int j, int i) { return 1000.0 * t + 100.0 * k + 10.0 * j + i; }

struct FixtureLayout {
    std::string order = "tkyx";  // the field's dims, in file order
    bool yDescending = false;    // rows stored north to south
    bool bedFirst = false;       // layers stored bed to surface
};

/// time(2) x sigma(3) x y(4) x x(5) field `temp` = truth(t, k, j, i) in logical (south-up,
/// surface-first) indices; column (i=0, j=0) is land (h = _FillValue).
void writeBasic(const std::string &path, const FixtureLayout &L) {
    NcOut f(path);
    std::map<char, int> dim{{'t', f.dim("time", kT)},
                            {'k', f.dim("sigma", kK)},
                            {'y', f.dim("y", kY)},
                            {'x', f.dim("x", kX)}};
    std::map<char, int> len{{'t', kT}, {'k', kK}, {'y', kY}, {'x', kX}};
    const int vt = f.var("time", NC_DOUBLE, {dim['t']});
    f.text(vt, "units", "days since 2000-01-01 00:00:00");
    f.text(vt, "calendar", "proleptic_gregorian");
    const int vk = f.var("sigma", NC_DOUBLE, {dim['k']});
    f.text(vk, "standard_name", "ocean_sigma_coordinate");
    f.text(vk, "positive", "up");
    const int vy = f.var("y", NC_DOUBLE, {dim['y']});
    f.text(vy, "standard_name", "projection_y_coordinate");
    f.text(vy, "units", "m");
    const int vx = f.var("x", NC_DOUBLE, {dim['x']});
    f.text(vx, "standard_name", "projection_x_coordinate");
    f.text(vx, "units", "m");
    const int vcrs = f.var("crs", NC_INT, {});
    f.text(vcrs, "grid_mapping_name", "transverse_mercator");
    f.text(vcrs, "epsg_code", "EPSG:32650");
    const int vh = f.var("h", NC_FLOAT, {dim['y'], dim['x']});
    f.att(vh, "_FillValue", NC_FLOAT, {-999.0});
    f.text(vh, "units", "m");
    std::vector<int> fd;
    for (char c : L.order) fd.push_back(dim[c]);
    const int vf = f.var("temp", NC_FLOAT, fd);
    f.text(vf, "units", "degC");
    f.text(vf, "grid_mapping", "crs");
    f.endDef();

    const auto jLogical = [&](int jf) { return L.yDescending ? kY - 1 - jf : jf; };
    const auto kLogical = [&](int kf) { return L.bedFirst ? kK - 1 - kf : kf; };
    f.put(vt, {0.0, 1.0});
    std::vector<double> sig(kK), ys(kY), xs(kX);
    for (int kf = 0; kf < kK; ++kf) sig[kf] = -(kLogical(kf) + 0.5) / kK;
    for (int jf = 0; jf < kY; ++jf) ys[jf] = 3000000.0 + 20.0 * jLogical(jf);
    for (int i = 0; i < kX; ++i) xs[i] = 500000.0 + 10.0 * i;
    f.put(vk, sig);
    f.put(vy, ys);
    f.put(vx, xs);
    std::vector<double> h(kY * kX, 10.0);
    h[std::size_t(jLogical(0) == 0 ? 0 : kY - 1) * kX + 0] = -999.0;
    f.put(vh, h);
    std::vector<double> data(std::size_t(kT) * kK * kY * kX);
    int idx[4];
    for (std::size_t n = 0; n < data.size(); ++n) {
        std::size_t r = n;
        for (int d = 3; d >= 0; --d) {
            idx[d] = int(r % len[L.order[d]]);
            r /= len[L.order[d]];
        }
        int t = 0, k = 0, j = 0, i = 0;
        for (int d = 0; d < 4; ++d) switch (L.order[d]) {
                case 't':
                    t = idx[d];
                    break;
                case 'k':
                    k = kLogical(idx[d]);
                    break;
                case 'y':
                    j = jLogical(idx[d]);
                    break;
                case 'x':
                    i = idx[d];
                    break;
            }
        data[n] = truth(t, k, j, i);
    }
    f.put(vf, data);
    f.close();
}

void checkBasic(const Dataset &ds) {
    const GridGeometry &g = ds.grid();
    REQUIRE(g.nx == kX);
    REQUIRE(g.ny == kY);
    REQUIRE(g.nk == kK);
    REQUIRE(ds.timeCount() == kT);
    CHECK(g.dx == Approx(10.f));
    CHECK(g.dy == Approx(20.f));
    CHECK(g.originX == Approx(500020.0));
    CHECK(g.originY == Approx(3000030.0));
    CHECK(g.x0 == Approx(-20.f));
    CHECK(g.y0 == Approx(-30.f));
    CHECK(g.vertical == VerticalKind::Sigma);
    REQUIRE(g.levels.size() == std::size_t(kK));
    for (int k = 0; k < kK; ++k) CHECK(g.levels[k] == Approx((k + 0.5) / kK));
    CHECK(g.crsWkt == "EPSG:32650");
    CHECK(ds.layout().depthVariable == "h");
    CHECK(std::isnan(g.depth[g.columnIndex(0, 0)]));
    CHECK(g.depth[g.columnIndex(1, 0)] == Approx(10.f));
    for (int t = 0; t < kT; ++t) {
        const auto v = ds.readStep(t);
        REQUIRE(v.size() == g.voxelCount());
        for (int k = 0; k < kK; ++k)
            for (int j = 0; j < kY; ++j)
                for (int i = 0; i < kX; ++i) {
                    const float x = v[g.voxelIndex(i, j, k)];
                    if (i == 0 && j == 0) {
                        CHECK(std::isnan(x));
                    } else {
                        INFO("t=" << t << " k=" << k << " j=" << j << " i=" << i);
                        CHECK(x == float(truth(t, k, j, i)));
                    }
                }
    }
    CHECK(ds.timeLabel(0) == "2000-01-01T00:00:00Z");
    CHECK(ds.timeLabel(1) == "2000-01-02T00:00:00Z");
    CHECK(ds.timeSeconds(1) == Approx(946771200.0));
}

std::vector<float> readAllSteps(const Dataset &ds) {
    std::vector<float> all;
    for (int t = 0; t < ds.timeCount(); ++t) {
        const auto v = ds.readStep(t);
        all.insert(all.end(), v.begin(), v.end());
    }
    return all;
}

/// A minimal (time=1, layer=L, y=2, x=3) field of the given type with attributes set by `atts`.
template <class Atts>
std::string writeSmall(const TempDir &dir, const std::string &name, nc_type type,
                       const std::vector<double> &raw, Atts atts, int layers = 1,
                       int mode = NC_NETCDF4 | NC_CLOBBER) {
    const std::string p = dir.file(name + ".nc");
    NcOut f(p, mode);
    const int dt = f.dim("time", 1), dk = f.dim("layer", std::size_t(layers)), dy = f.dim("y", 2),
              dx = f.dim("x", 3);
    const int v = f.var("field", type, {dt, dk, dy, dx});
    atts(f, v);
    f.endDef();
    REQUIRE(raw.size() == std::size_t(6 * layers));
    f.put(v, raw);
    f.close();
    return p;
}

std::vector<float> fileOrder(const Dataset &ds) {
    // For these fixtures y is not flipped and there is one time step: voxel order = file order.
    return ds.readStep(0);
}

}  // namespace

TEST_CASE("reader round trip: coordinates, sigma, depth, time and values", "[io]") {
    TempDir dir("roundtrip");
    writeBasic(dir.file("basic.nc"), {});
    const Dataset ds = Dataset::open(dir.file("basic.nc"));
    CHECK(ds.variable().name == "temp");
    CHECK(ds.variable().units == "degC");
    CHECK(ds.layout().timeDim == "time");
    CHECK(ds.layout().layerDim == "sigma");
    CHECK_FALSE(ds.layout().flippedY);
    CHECK_FALSE(ds.layout().flippedK);
    checkBasic(ds);
    const VolumeGrid vol = ds.readVolume(1);
    CHECK(vol.timeLabel == "2000-01-02T00:00:00Z");
    const auto step = ds.readStep(1);
    REQUIRE(vol.values.size() == step.size());
    for (std::size_t n = 0; n < step.size(); ++n)
        CHECK(((vol.values[n] == step[n]) || (std::isnan(vol.values[n]) && std::isnan(step[n]))));
    CHECK_THROWS_AS(ds.readStep(2), Error);
    CHECK_THROWS_AS(ds.readStep(-1), Error);
}

TEST_CASE(
    "reader: any dimension order, north-to-south rows and bed-first layers give the same voxels",
    "[io]") {
    TempDir dir("dimorder");
    writeBasic(dir.file("ref.nc"), {});
    const auto reference = readAllSteps(Dataset::open(dir.file("ref.nc")));
    for (const std::string order : {"txyk", "tkxy", "ktyx", "xykt"}) {
        SECTION("order " + order) {
            FixtureLayout L;
            L.order = order;
            writeBasic(dir.file("o.nc"), L);
            const Dataset ds = Dataset::open(dir.file("o.nc"));
            checkBasic(ds);
            const auto all = readAllSteps(ds);
            REQUIRE(all.size() == reference.size());
            for (std::size_t n = 0; n < all.size(); ++n)
                if (!(std::isnan(all[n]) && std::isnan(reference[n])))
                    REQUIRE(all[n] == reference[n]);
        }
    }
    SECTION("rows stored north to south") {
        FixtureLayout L;
        L.yDescending = true;
        writeBasic(dir.file("yd.nc"), L);
        const Dataset ds = Dataset::open(dir.file("yd.nc"));
        CHECK(ds.layout().flippedY);
        checkBasic(ds);
    }
    SECTION("layers stored bed first, in (time, x, y, layer) order") {
        FixtureLayout L;
        L.bedFirst = true;
        L.order = "txyk";
        writeBasic(dir.file("kb.nc"), L);
        const Dataset ds = Dataset::open(dir.file("kb.nc"));
        CHECK(ds.layout().flippedK);
        checkBasic(ds);
    }
}

TEST_CASE("reader: variable by name or standard_name", "[io]") {
    TempDir dir("byname");
    const std::string p = dir.file("two.nc");
    {
        NcOut f(p);
        const int dk = f.dim("z", 2), dy = f.dim("y", 2), dx = f.dim("x", 2);
        const int a = f.var("a", NC_FLOAT, {dk, dy, dx});
        const int b = f.var("b", NC_FLOAT, {dk, dy, dx});
        f.text(b, "standard_name", "sea_water_temperature");
        f.endDef();
        f.put(a, std::vector<double>(8, 1.0));
        f.put(b, std::vector<double>(8, 2.0));
        f.close();
    }
    CHECK(Dataset::open(p).variable().name == "a");  // the first 3D field
    CHECK(Dataset::open(p, field("b")).readStep(0)[0] == 2.f);
    const Dataset bySn = Dataset::open(p, field("sea_water_temperature"));
    CHECK(bySn.variable().name == "b");
    CHECK(bySn.timeCount() == 1);  // no time dimension: one step
    CHECK(bySn.readStep(0)[7] == 2.f);
}

TEST_CASE("reader: scale_factor/add_offset packing and _FillValue", "[io]") {
    TempDir dir("packing");
    SECTION("short with a short _FillValue") {
        const auto p = writeSmall(dir, "packed", NC_SHORT, {-32767, 0, 100, 200, -100, 32000},
                                  [](NcOut &f, int v) {
                                      f.att(v, "scale_factor", NC_DOUBLE, {0.01});
                                      f.att(v, "add_offset", NC_DOUBLE, {20.0});
                                      f.att(v, "_FillValue", NC_SHORT, {-32767});
                                  });
        const Dataset ds = Dataset::open(p);
        CHECK(ds.variable().packed);
        CHECK(ds.variable().type == "short");
        const auto v = fileOrder(ds);
        CHECK(std::isnan(v[0]));
        CHECK(v[1] == Approx(20.0));
        CHECK(v[2] == Approx(21.0));
        CHECK(v[3] == Approx(22.0));
        CHECK(v[4] == Approx(19.0));
        CHECK(v[5] == Approx(340.0));
    }
    SECTION("ROMS quirk: a float _FillValue on a short variable cannot apply and is ignored") {
        const auto p = writeSmall(
            dir, "roms", NC_SHORT, {-32767, 0, 100, 200, -100, 32000},
            [](NcOut &f, int v) {
                f.att(v, "scale_factor", NC_FLOAT, {0.01});
                f.att(v, "add_offset", NC_FLOAT, {20.0});
                // netCDF-C now refuses a mismatched _FillValue (old
                // writers made it): write it under a name of the
                // same length and patch the classic-format header.
                f.att(v, "_FillValuZ", NC_FLOAT, {1e37});
            },
            1, NC_CLOBBER);
        {
            std::fstream io(p, std::ios::in | std::ios::out | std::ios::binary);
            std::string bytes((std::istreambuf_iterator<char>(io)),
                              std::istreambuf_iterator<char>());
            const auto at = bytes.find("_FillValuZ");
            REQUIRE(at != std::string::npos);
            io.seekp(std::streamoff(at + 9));
            io.put('e');
        }
        const Dataset ds = Dataset::open(p);
        const auto v = fileOrder(ds);
        CHECK(v[0] == Approx(20.0 - 327.67).epsilon(1e-5));  // an ordinary value
        CHECK(v[2] == Approx(21.0));
        CHECK(ds.variable().note.find("ignored") != std::string::npos);
    }
    SECTION("no _FillValue attribute: the netCDF default fill is blank") {
        const auto p = writeSmall(dir, "deffill", NC_FLOAT, {double(NC_FILL_FLOAT), 1, 2, 3, 4, 5},
                                  [](NcOut &, int) {});
        const auto v = fileOrder(Dataset::open(p));
        CHECK(std::isnan(v[0]));
        CHECK(v[1] == 1.f);
    }
}

TEST_CASE("reader: missing_value and valid_min/valid_max/valid_range", "[io]") {
    TempDir dir("valid");
    SECTION("float: _FillValue, missing_value, valid_range") {
        const auto p =
            writeSmall(dir, "f", NC_FLOAT, {-999, -1, 150, 50, 0, 100}, [](NcOut &f, int v) {
                f.att(v, "_FillValue", NC_FLOAT, {-999});
                f.att(v, "missing_value", NC_FLOAT, {-1});
                f.att(v, "valid_range", NC_FLOAT, {0, 100});
            });
        const auto v = fileOrder(Dataset::open(p));
        CHECK(std::isnan(v[0]));
        CHECK(std::isnan(v[1]));
        CHECK(std::isnan(v[2]));
        CHECK(v[3] == 50.f);
        CHECK(v[4] == 0.f);
        CHECK(v[5] == 100.f);
    }
    SECTION("valid_min only") {
        const auto p = writeSmall(dir, "m", NC_DOUBLE, {5, 10, 20, 9.99, 1e6, -3},
                                  [](NcOut &f, int v) { f.att(v, "valid_min", NC_DOUBLE, {10}); });
        const auto v = fileOrder(Dataset::open(p));
        CHECK(std::isnan(v[0]));
        CHECK(v[1] == 10.f);
        CHECK(v[2] == 20.f);
        CHECK(std::isnan(v[3]));
        CHECK(v[4] == 1e6f);
        CHECK(std::isnan(v[5]));
    }
    SECTION("packed: valid_range of the variable's type is in packed units") {
        const auto p =
            writeSmall(dir, "pr", NC_SHORT, {0, 1000, 1001, -1, 500, 2}, [](NcOut &f, int v) {
                f.att(v, "scale_factor", NC_FLOAT, {0.01});
                f.att(v, "add_offset", NC_FLOAT, {20});
                f.att(v, "valid_range", NC_SHORT, {0, 1000});
            });
        const auto v = fileOrder(Dataset::open(p));
        CHECK(v[0] == Approx(20.0));
        CHECK(v[1] == Approx(30.0));
        CHECK(std::isnan(v[2]));
        CHECK(std::isnan(v[3]));
        CHECK(v[4] == Approx(25.0));
    }
    SECTION("packed: valid_max of the scale_factor's type is in unpacked units") {
        const auto p =
            writeSmall(dir, "pu", NC_SHORT, {400, 600, 0, 500, 501, -2000}, [](NcOut &f, int v) {
                f.att(v, "scale_factor", NC_FLOAT, {0.01});
                f.att(v, "add_offset", NC_FLOAT, {20});
                f.att(v, "valid_max", NC_FLOAT, {25});
            });
        const auto v = fileOrder(Dataset::open(p));
        CHECK(v[0] == Approx(24.0));
        CHECK(std::isnan(v[1]));
        CHECK(v[2] == Approx(20.0));
        CHECK(v[3] == Approx(25.0));
        CHECK(std::isnan(v[4]));
        CHECK(v[5] == Approx(0.0).margin(1e-5));
    }
}

TEST_CASE("reader: mask variable blanks whole columns", "[io]") {
    TempDir dir("mask");
    const std::string p = dir.file("mask.nc");
    {
        NcOut f(p);
        const int dt = f.dim("ocean_time", 1), dk = f.dim("s_rho", 2), dy = f.dim("eta_rho", 2),
                  dx = f.dim("xi_rho", 3);
        const int vm = f.var("mask_rho", NC_DOUBLE, {dy, dx});
        f.text(vm, "flag_meanings", "land water");
        const int vh = f.var("h", NC_DOUBLE, {dy, dx});
        const int v = f.var("temp", NC_FLOAT, {dt, dk, dy, dx});
        f.endDef();
        f.put(vm, {1, 0, 1, 1, 1, 0});
        f.put(vh, {5, 5, 5, 5, 5, 5});
        std::vector<double> d(12);
        for (int n = 0; n < 12; ++n) d[n] = n + 1;
        f.put(v, d);
        f.close();
    }
    const Dataset ds = Dataset::open(p);
    const auto &g = ds.grid();
    CHECK(ds.layout().maskVariable == "mask_rho");
    const auto v = ds.readStep(0);
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 3; ++i) {
                const bool land = (j == 0 && i == 1) || (j == 1 && i == 2);
                // No s_rho coordinate: layers are taken in file order, k = 0 first.
                const float expect = float(k * 6 + j * 3 + i + 1);
                if (land) {
                    CHECK(std::isnan(v[g.voxelIndex(i, j, k)]));
                    CHECK(std::isnan(g.depth[g.columnIndex(i, j)]));
                } else {
                    CHECK(v[g.voxelIndex(i, j, k)] == expect);
                    CHECK(g.depth[g.columnIndex(i, j)] == 5.f);
                }
            }
}

TEST_CASE("reader: z-levels blank the layers below the bed", "[io]") {
    TempDir dir("zlevel");
    const std::string p = dir.file("z.nc");
    {
        NcOut f(p);
        const int dk = f.dim("depth", 3), dy = f.dim("y", 1), dx = f.dim("x", 3);
        const int vk = f.var("depth", NC_DOUBLE, {dk});
        f.text(vk, "units", "m");
        f.text(vk, "positive", "down");
        f.text(vk, "axis", "Z");
        const int vh = f.var("bathymetry", NC_DOUBLE, {dy, dx});
        f.text(vh, "units", "m");
        const int v = f.var("o2", NC_FLOAT, {dk, dy, dx});
        f.endDef();
        f.put(vk, {1, 3, 5});
        f.put(vh, {2, 4, 6});
        f.put(v, {1, 2, 3, 4, 5, 6, 7, 8, 9});
        f.close();
    }
    const Dataset ds = Dataset::open(p);
    const auto &g = ds.grid();
    REQUIRE(g.vertical == VerticalKind::ZLevel);
    CHECK(g.levels == std::vector<float>{1.f, 3.f, 5.f});
    const auto v = ds.readStep(0);
    // column 0 (H = 2): only the 1 m layer; column 1 (H = 4): 1 and 3 m; column 2: all.
    CHECK(v[g.voxelIndex(0, 0, 0)] == 1.f);
    CHECK(std::isnan(v[g.voxelIndex(0, 0, 1)]));
    CHECK(std::isnan(v[g.voxelIndex(0, 0, 2)]));
    CHECK(v[g.voxelIndex(1, 0, 1)] == 5.f);
    CHECK(std::isnan(v[g.voxelIndex(1, 0, 2)]));
    CHECK(v[g.voxelIndex(2, 0, 2)] == 9.f);

    SECTION("positive up (negative z) is read as depth") {
        const std::string q = dir.file("zup.nc");
        {
            NcOut f(q);
            const int dk = f.dim("z", 2), dy = f.dim("y", 1), dx = f.dim("x", 1);
            const int vk = f.var("z", NC_DOUBLE, {dk});
            f.text(vk, "units", "m");
            f.text(vk, "positive", "up");
            const int v2 = f.var("t", NC_FLOAT, {dk, dy, dx});
            f.endDef();
            f.put(vk, {-8, -2});  // stored bed first
            f.put(v2, {80, 20});
            f.close();
        }
        const Dataset dz = Dataset::open(q);
        CHECK(dz.grid().levels == std::vector<float>{2.f, 8.f});
        CHECK(dz.layout().flippedK);
        const auto w = dz.readStep(0);
        CHECK(w[0] == 20.f);
        CHECK(w[1] == 80.f);
    }
}

TEST_CASE("reader: CF time in non-standard calendars", "[io]") {
    TempDir dir("calendars");
    const auto write = [&](const std::string &name, const std::string &units,
                           const std::string &cal, const std::vector<double> &times) {
        const std::string p = dir.file(name);
        NcOut f(p);
        const int dt = f.dim("time", times.size()), dk = f.dim("layer", 1), dy = f.dim("y", 1),
                  dx = f.dim("x", 1);
        const int vt = f.var("time", NC_DOUBLE, {dt});
        f.text(vt, "units", units);
        f.text(vt, "calendar", cal);
        const int v = f.var("c", NC_FLOAT, {dt, dk, dy, dx});
        f.endDef();
        f.put(vt, times);
        f.put(v, std::vector<double>(times.size(), 1.0));
        f.close();
        return p;
    };
    const Dataset noleap =
        Dataset::open(write("noleap.nc", "days since 2001-02-27", "noleap", {0, 1, 2, 365}));
    CHECK(noleap.timeLabel(1) == "2001-02-28T00:00:00Z");
    CHECK(noleap.timeLabel(2) == "2001-03-01T00:00:00Z");
    CHECK(noleap.timeLabel(3) == "2002-02-27T00:00:00Z");
    const Dataset d360 =
        Dataset::open(write("360.nc", "hours since 2000-02-29 12:00", "360_day", {0, 12, 24 * 31}));
    CHECK(d360.timeLabel(0) == "2000-02-29T12:00:00Z");
    CHECK(d360.timeLabel(1) == "2000-02-30T00:00:00Z");
    CHECK(d360.timeLabel(2) == "2000-03-30T12:00:00Z");
    const std::string bad = write("bad.nc", "days since 2000-01-01", "julian_like", {0});
    try {
        Dataset::open(bad);
        FAIL("expected an Error for an unknown calendar");
    } catch (const Error &e) {
        const std::string m = e.what();
        CHECK(m.find("unknown calendar 'julian_like'") != std::string::npos);
        CHECK(m.find("bad.nc") != std::string::npos);
    }
}

TEST_CASE("reader: lon/lat grids are converted to metres and flagged", "[io]") {
    TempDir dir("lonlat");
    SECTION("regular 1D lon/lat") {
        const std::string p = dir.file("ll.nc");
        {
            NcOut f(p);
            const int dk = f.dim("lev", 2), dy = f.dim("lat", 3), dx = f.dim("lon", 4);
            const int vy = f.var("lat", NC_DOUBLE, {dy});
            f.text(vy, "units", "degrees_north");
            const int vx = f.var("lon", NC_DOUBLE, {dx});
            f.text(vx, "units", "degrees_east");
            const int v = f.var("c", NC_FLOAT, {dk, dy, dx});
            f.endDef();
            f.put(vy, {59.9, 60.0, 60.1});
            f.put(vx, {10.0, 10.2, 10.4, 10.6});
            f.put(v, std::vector<double>(24, 1.0));
            f.close();
        }
        const Dataset ds = Dataset::open(p);
        CHECK(ds.layout().geographic);
        CHECK_FALSE(ds.layout().curvilinear);
        const double k = 3.14159265358979 / 180.0 * 6371008.8;
        CHECK(ds.grid().dy == Approx(0.1 * k).epsilon(1e-4));
        CHECK(ds.grid().dx == Approx(0.2 * k * 0.5).epsilon(1e-3));  // cos 60 deg = 0.5
        CHECK_FALSE(ds.grid().crsWkt.empty());
    }
    SECTION("curvilinear 2D lon/lat") {
        const std::string p = dir.file("curv.nc");
        {
            NcOut f(p);
            const int dk = f.dim("s_rho", 2), dy = f.dim("eta_rho", 3), dx = f.dim("xi_rho", 4);
            const int vlon = f.var("lon_rho", NC_DOUBLE, {dy, dx});
            f.text(vlon, "units", "degree_east");
            const int vlat = f.var("lat_rho", NC_DOUBLE, {dy, dx});
            f.text(vlat, "units", "degree_north");
            const int v = f.var("temp", NC_FLOAT, {dk, dy, dx});
            f.text(v, "coordinates", "lon_rho lat_rho");
            f.endDef();
            std::vector<double> lon(12), lat(12);
            for (int j = 0; j < 3; ++j)
                for (int i = 0; i < 4; ++i) {
                    lon[j * 4 + i] = 10.0 + 0.02 * i;
                    lat[j * 4 + i] = 60.0 + 0.01 * j;
                }
            f.put(vlon, lon);
            f.put(vlat, lat);
            f.put(v, std::vector<double>(24, 1.0));
            f.close();
        }
        const Dataset ds = Dataset::open(p);
        CHECK(ds.layout().curvilinear);
        CHECK_FALSE(ds.layout().flippedY);
        const double k = 3.14159265358979 / 180.0 * 6371008.8;
        CHECK(ds.grid().dy == Approx(0.01 * k).epsilon(1e-3));
        CHECK(ds.grid().dx ==
              Approx(0.02 * k * std::cos(60.01 * 3.14159265358979 / 180.0)).epsilon(1e-3));
        bool said = false;
        for (const auto &n : ds.layout().notes) said |= n.find("curvilinear") != std::string::npos;
        CHECK(said);
    }
}

TEST_CASE("reader: bad inputs throw one clear lakecast::Error", "[io]") {
    TempDir dir("bad");
    const auto message = [](const std::string &path, const DatasetOptions &o = {}) {
        try {
            Dataset::open(path, o);
        } catch (const Error &e) {
            return std::string(e.what());
        }
        return std::string("(no error)");
    };
    CHECK(message(dir.file("nope.nc")).find("file not found") != std::string::npos);
    {
        std::FILE *f = std::fopen(dir.file("text.nc").c_str(), "w");
        std::fputs("this is not netcdf\n", f);
        std::fclose(f);
    }
    CHECK(message(dir.file("text.nc")).find("not a NetCDF file") != std::string::npos);
    writeBasic(dir.file("basic.nc"), {});
    const std::string missing = message(dir.file("basic.nc"), field("chl"));
    CHECK(missing.find("'chl'") != std::string::npos);
    CHECK(missing.find("temp(time, sigma, y, x)") != std::string::npos);
    CHECK(missing.find("h(y, x)") != std::string::npos);
    const std::string rank = message(dir.file("basic.nc"), field("x"));
    CHECK(rank.find("variable 'x'") != std::string::npos);
    CHECK(rank.find("expected a 3D or 4D field") != std::string::npos);
    CHECK(rank.find("found 1 dimension (x)") != std::string::npos);
    {
        // A 2-D field is a map: one layer, the whole water column
        const Dataset map = Dataset::open(dir.file("basic.nc"), field("h"));
        CHECK(map.grid().nk == 1);
        CHECK(map.layout().layerDim.empty());
        CHECK(map.timeCount() == 1);
        CHECK(map.readStep(0).size() == map.grid().columnCount());
    }
    DatasetOptions badMask;
    badMask.maskVariable = "mask_psi";
    CHECK(message(dir.file("basic.nc"), badMask).find("mask variable 'mask_psi' not found") !=
          std::string::npos);
}

TEST_CASE("reader: the ROMS Nordic-4km file (needs realdata)", "[io][realdata]") {
    const std::string path = lakecast::test::realDataPath("roms-nordic4km-sigma/Nordic_subset.nc");
    if (!lakecast::test::haveRealData(path)) return;
    const Dataset ds = Dataset::open(path);
    const auto &g = ds.grid();
    const auto &l = ds.layout();
    CHECK(ds.variable().name == "temp");
    CHECK(ds.variable().packed);
    CHECK(ds.variable().type == "short");
    CHECK(ds.timeCount() == 3);
    CHECK(g.nx == 31);
    CHECK(g.ny == 21);
    CHECK(g.nk == 35);
    CHECK(l.maskVariable == "mask_rho");
    CHECK(l.depthVariable == "h");
    CHECK(l.curvilinear);
    CHECK(l.flippedK);  // s_rho runs from the bed (-0.986) to the surface
    CHECK(l.verticalDescription.find("Vtransform 2") != std::string::npos);
    CHECK(ds.timeLabel(0) == "2016-02-02T12:00:00Z");
    CHECK(ds.timeSeconds(2) - ds.timeSeconds(0) == Approx(2 * 86400.0));
    for (int k = 1; k < g.nk; ++k) CHECK(g.levels[k] > g.levels[k - 1]);
    CHECK(g.levels.front() < 0.01f);
    CHECK(g.levels.back() > 0.9f);
    std::size_t wet = 0;
    for (float h : g.depth)
        if (std::isfinite(h)) {
            ++wet;
            CHECK(h > 30.f);
            CHECK(h < 320.f);
        }
    CHECK(wet == 651 - 185);
    const auto v = ds.readStep(0);
    std::size_t valid = 0;
    for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
            const bool water = std::isfinite(g.depth[g.columnIndex(i, j)]);
            for (int k = 0; k < g.nk; ++k) {
                const float x = v[g.voxelIndex(i, j, k)];
                if (!water) {
                    CHECK(std::isnan(x));
                } else {
                    CHECK(x > -2.f);  // sea water in February off Lofoten, degrees Celsius
                    CHECK(x < 12.f);
                    ++valid;
                }
            }
        }
    CHECK(valid == wet * 35);
    // u on its own (staggered) grid: mask_u, and lon_rho/lat_rho because lon_u/lat_u are
    // all zero in this cut.
    const Dataset u = Dataset::open(path, field("u"));
    CHECK(u.layout().maskVariable == "mask_u");
    CHECK(u.grid().dx == Approx(g.dx));
    CHECK(u.layout().depthVariable == "h");
    const Dataset s = Dataset::open(path, field("salt"));
    const auto sv = s.readStep(1);
    for (float x : sv)
        if (!std::isnan(x)) {
            CHECK(x > 15.f);
            CHECK(x < 36.f);
        }
}

TEST_CASE("reader: value ranges of large variables are read in bounded pieces", "[io]") {
    TempDir dir("pieces");
    const std::string p = dir.file("big.nc");
    // 1 x 3 x 700 x 701 = 1.47 M values (more than one piece); the extremes sit at the first,
    // a middle and the very last value, a fill value in between.
    const std::size_t nk = 3, ny = 700, nx = 701, n = nk * ny * nx;
    {
        NcOut f(p);
        const int dt = f.dim("time", 1), dk = f.dim("sigma", nk), dy = f.dim("y", ny),
                  dx = f.dim("x", nx);
        const int v = f.var("big", NC_FLOAT, {dt, dk, dy, dx});
        f.att(v, "_FillValue", NC_FLOAT, {-999.0});
        const int w = f.var("flat", NC_FLOAT, {dy, dx});
        f.endDef();
        std::vector<double> data(n);
        for (std::size_t q = 0; q < n; ++q) data[q] = double(q % 1000) / 100.0;
        data[0] = -5.0;
        data[n / 2 + 17] = 42.0;
        data[n - 1] = -7.5;
        data[n / 3] = -999.0;
        f.put(v, data);
        f.put(w, std::vector<double>(ny * nx, 3.0));
        f.close();
    }
    const Dataset ds = Dataset::open(p);
    for (const auto &s : ds.variables(true)) {
        if (s.name == "big") {
            CHECK(s.totalCount == n);
            CHECK(s.validCount == n - 1);
            CHECK(s.minValue == Approx(-7.5));
            CHECK(s.maxValue == Approx(42.0));
        } else if (s.name == "flat") {
            CHECK(s.validCount == ny * nx);
            CHECK(s.minValue == 3.0);
            CHECK(s.maxValue == 3.0);
        }
    }
}
