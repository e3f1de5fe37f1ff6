// test_crs.cpp -- the CRS of every grid (WKT, proj4, EPSG code, CF grid-mapping
// parameters, lon/lat) and unstructured meshes named as such.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>

#include "geometry/error.h"
#include "src/io/crs.h"
#include "src/io/dataset.h"
#include "tests/io/nc_fixture.h"
#include "tests/support/cli.h"

using namespace lakecast;
using lakecast::test::NcOut;
using lakecast::test::TempDir;

namespace {

/// (time 1, sigma 2, y 3, x 4) on projected x/y metres with a grid-mapping variable `crs`
/// whose attributes `atts` sets (or, with lonLat, on lon/lat degrees without one).
std::string writeGrid(const TempDir &dir, const std::string &name,
                      const std::function<void(NcOut &, int)> &atts, bool lonLat = false,
                      bool globalOnly = false) {
    const std::string p = dir.file(name);
    NcOut f(p);
    const int dt = f.dim("time", 1), dk = f.dim("sigma", 2);
    const int dy = f.dim(lonLat ? "lat" : "y", 3), dx = f.dim(lonLat ? "lon" : "x", 4);
    const int vk = f.var("sigma", NC_DOUBLE, {dk});
    f.text(vk, "standard_name", "ocean_sigma_coordinate");
    const int vy = f.var(lonLat ? "lat" : "y", NC_DOUBLE, {dy});
    f.text(vy, "units", lonLat ? "degrees_north" : "m");
    const int vx = f.var(lonLat ? "lon" : "x", NC_DOUBLE, {dx});
    f.text(vx, "units", lonLat ? "degrees_east" : "m");
    const int vh = f.var("h", NC_FLOAT, {dy, dx});
    const int v = f.var("temp", NC_FLOAT, {dt, dk, dy, dx});
    if (atts && !lonLat && !globalOnly) {
        const int vc = f.var("crs", NC_INT, {});
        f.text(v, "grid_mapping", "crs");
        atts(f, vc);
    } else if (atts) {
        atts(f, NC_GLOBAL);
    }
    f.endDef();
    f.put(vk, {-0.25, -0.75});
    f.put(vy, lonLat ? std::vector<double>{45.0, 45.1, 45.2}
                     : std::vector<double>{-1000.0, 0.0, 1000.0});
    f.put(vx, lonLat ? std::vector<double>{10.0, 10.1, 10.2, 10.3}
                     : std::vector<double>{-1500.0, -500.0, 500.0, 1500.0});
    f.put(vh, std::vector<double>(12, 10.0));
    f.put(v, std::vector<double>(24, 1.0));
    f.close();
    return p;
}

}  // namespace

TEST_CASE("CRS: from CF grid-mapping parameters", "[io][crs]") {
    std::string why;
    CHECK(projFromCfGridMapping("polar_stereographic",
                                {{"straight_vertical_longitude_from_pole", -45.0},
                                 {"latitude_of_projection_origin", 90.0},
                                 {"standard_parallel", 70.0},
                                 {"false_easting", 0.0},
                                 {"false_northing", 0.0},
                                 {"semi_major_axis", 6378273.0},
                                 {"semi_minor_axis", 6356889.449}},
                                why) ==
          "+proj=stere +lat_0=90 +lon_0=-45 +lat_ts=70 +x_0=0 +y_0=0 +a=6378273 +b=6356889.449 "
          "+units=m +no_defs");
    CHECK(projFromCfGridMapping("lambert_conformal_conic",
                                {{"standard_parallel", 33.0},
                                 {"standard_parallel", 45.0},
                                 {"latitude_of_projection_origin", 40.0},
                                 {"longitude_of_central_meridian", -97.0}},
                                why) ==
          "+proj=lcc +lat_1=33 +lat_2=45 +lat_0=40 +lon_0=-97 +x_0=0 +y_0=0 +datum=WGS84 +units=m "
          "+no_defs");
    CHECK(projFromCfGridMapping("transverse_mercator",
                                {{"longitude_of_central_meridian", 15.0},
                                 {"scale_factor_at_central_meridian", 0.9996},
                                 {"false_easting", 500000.0},
                                 {"earth_radius", 6371000.0}},
                                why) ==
          "+proj=tmerc +lat_0=0 +lon_0=15 +k_0=0.9996 +x_0=500000 +y_0=0 +R=6371000 +units=m "
          "+no_defs");
    CHECK(projFromCfGridMapping(
              "rotated_latitude_longitude",
              {{"grid_north_pole_latitude", 39.25}, {"grid_north_pole_longitude", -162.0}}, why) ==
          "+proj=ob_tran +o_proj=longlat +o_lat_p=39.25 +o_lon_p=0 +lon_0=18 +datum=WGS84 "
          "+no_defs");
    CHECK(projFromCfGridMapping("vertical_perspective", {}, why).empty());
    CHECK(why.find("'vertical_perspective' is not supported") != std::string::npos);
}

TEST_CASE("CRS: every way a file can state it", "[io][crs]") {
    TempDir dir("crs");
    SECTION("CF parameters only: polar stereographic becomes a WKT") {
        const Dataset ds = Dataset::open(writeGrid(dir, "ps.nc", [](NcOut &f, int v) {
            f.text(v, "grid_mapping_name", "polar_stereographic");
            f.att(v, "straight_vertical_longitude_from_pole", NC_DOUBLE, {-45.0});
            f.att(v, "latitude_of_projection_origin", NC_DOUBLE, {90.0});
            f.att(v, "standard_parallel", NC_DOUBLE, {70.0});
            f.att(v, "false_easting", NC_DOUBLE, {0.0});
            f.att(v, "false_northing", NC_DOUBLE, {0.0});
        }));
        CHECK(ds.layout().crsSource == "grid_mapping 'crs': CF parameters of polar_stereographic");
        CHECK(ds.grid().crsWkt.rfind("PROJCS[", 0) == 0);
        CHECK(ds.grid().crsWkt.find("Polar_Stereographic") != std::string::npos);
        CHECK(ds.grid().crsWkt.find("PARAMETER[\"central_meridian\",-45]") != std::string::npos);
        CHECK(ds.grid().crsWkt.find("PARAMETER[\"latitude_of_origin\",70]") != std::string::npos);
        CHECK_FALSE(ds.layout().fileCrsName.empty());
    }
    SECTION("CF parameters: Lambert conformal with two standard parallels") {
        const Dataset ds = Dataset::open(writeGrid(dir, "lcc.nc", [](NcOut &f, int v) {
            f.text(v, "grid_mapping_name", "lambert_conformal_conic");
            f.att(v, "standard_parallel", NC_DOUBLE, {33.0, 45.0});
            f.att(v, "latitude_of_projection_origin", NC_DOUBLE, {40.0});
            f.att(v, "longitude_of_central_meridian", NC_DOUBLE, {-97.0});
        }));
        CHECK(ds.grid().crsWkt.find("Lambert_Conformal_Conic_2SP") != std::string::npos);
        CHECK(ds.grid().crsWkt.find("PARAMETER[\"standard_parallel_2\",45]") != std::string::npos);
        CHECK(ds.grid().crsWkt.find("PARAMETER[\"central_meridian\",-97]") != std::string::npos);
    }
    SECTION("proj4 string") {
        const Dataset ds = Dataset::open(writeGrid(dir, "p4.nc", [](NcOut &f, int v) {
            f.text(v, "proj4", "+proj=utm +zone=33 +datum=WGS84 +units=m +no_defs");
        }));
        CHECK(ds.layout().crsSource == "grid_mapping 'crs': proj4");
        CHECK(ds.grid().crsWkt.find("Transverse_Mercator") != std::string::npos);
        CHECK(ds.grid().crsWkt.find("\"central_meridian\",15]") != std::string::npos);
        CHECK(ds.layout().crsName == "WGS 84 / UTM zone 33N (EPSG:32633)");
    }
    SECTION("crs_wkt is kept as written and named from it") {
        const Dataset ds = Dataset::open(writeGrid(dir, "wkt.nc", [](NcOut &f, int v) {
            f.text(v, "crs_wkt",
                   "PROJCS[\"WGS 84 / UTM zone 50N\",GEOGCS[\"WGS 84\",DATUM[\"WGS_1984\","
                   "SPHEROID[\"WGS 84\",6378137,298.257223563]],PRIMEM[\"Greenwich\",0],"
                   "UNIT[\"degree\",0.0174532925199433]],PROJECTION[\"Transverse_Mercator\"],"
                   "PARAMETER[\"latitude_of_origin\",0],PARAMETER[\"central_meridian\",117],"
                   "PARAMETER[\"scale_factor\",0.9996],PARAMETER[\"false_easting\",500000],"
                   "PARAMETER[\"false_northing\",0],UNIT[\"metre\",1]]");
        }));
        CHECK(ds.layout().crsSource == "grid_mapping 'crs': crs_wkt");
        CHECK(ds.layout().crsName.find("WGS 84 / UTM zone 50N") == 0);
        CHECK(ds.grid().crsWkt.rfind("PROJCS[\"WGS 84 / UTM zone 50N\"", 0) == 0);
    }
    SECTION("epsg_code as a global attribute") {
        const Dataset ds = Dataset::open(writeGrid(
            dir, "glob.nc", [](NcOut &f, int v) { f.text(v, "epsg_code", "32633"); }, false, true));
        CHECK(ds.layout().crsSource == "global attribute: epsg_code");
        CHECK(ds.grid().crsWkt == "EPSG:32633");
        CHECK(ds.layout().crsName.find("UTM zone 33N") != std::string::npos);
        CHECK(ds.layout().crsName.find("EPSG:32633") != std::string::npos);
    }
    SECTION("a lon/lat grid is geographic, EPSG:4326 unless the file says otherwise") {
        const Dataset ds = Dataset::open(writeGrid(dir, "ll.nc", {}, true));
        CHECK(ds.layout().geographic);
        CHECK(ds.layout().fileCrsName.find("WGS 84") == 0);
        CHECK(ds.layout().fileCrsName.find("EPSG:4326") != std::string::npos);
        CHECK(ds.layout().crsSource.find("EPSG:4326 assumed") != std::string::npos);
        // The lake-local frame stays the local equirectangular projection (metres).
        CHECK(ds.layout().crsName.find("local equirectangular") == 0);
        const Dataset own = Dataset::open(writeGrid(
            dir, "ll_own.nc", [](NcOut &f, int v) { f.text(v, "epsg_code", "EPSG:4258"); }, true));
        CHECK(own.layout().fileCrsName.find("ETRS89") == 0);
        CHECK(own.layout().crsSource == "global attribute: epsg_code");
        CHECK(own.layout().crsName.find("local equirectangular") == 0);
    }
    SECTION("a grid mapping that cannot be used says why") {
        const Dataset ds = Dataset::open(writeGrid(dir, "vp.nc", [](NcOut &f, int v) {
            f.text(v, "grid_mapping_name", "vertical_perspective");
        }));
        CHECK(ds.grid().crsWkt.empty());
        bool said = false;
        for (const auto &n : ds.warnings())
            said |=
                n.find("'vertical_perspective' is not supported: CRS unknown") != std::string::npos;
        CHECK(said);
    }
    SECTION("info prints the CRS found and from what") {
        const std::string p = writeGrid(dir, "info.nc", [](NcOut &f, int v) {
            f.text(v, "grid_mapping_name", "transverse_mercator");
            f.att(v, "longitude_of_central_meridian", NC_DOUBLE, {15.0});
            f.att(v, "scale_factor_at_central_meridian", NC_DOUBLE, {0.9996});
            f.att(v, "false_easting", NC_DOUBLE, {500000.0});
        });
        const auto r = lakecast::test::runLakecast("info \"" + p + "\"");
        INFO(r.out);
        CHECK(r.status == 0);
        CHECK(r.out.find("CRS of the file: ") != std::string::npos);
        CHECK(r.out.find(", from grid_mapping 'crs': CF parameters of transverse_mercator") !=
              std::string::npos);
    }
}

TEST_CASE("unstructured meshes are named as such, not 'no field'", "[io][crs]") {
    TempDir dir("mesh");
    const std::string p = dir.file("ugrid.nc");
    {
        NcOut f(p);
        const int dn = f.dim("nMesh2_node", 5), dk = f.dim("nlay", 2), dt = f.dim("time", 1);
        const int vm = f.var("Mesh2", NC_INT, {});
        f.text(vm, "cf_role", "mesh_topology");
        f.att(vm, "topology_dimension", NC_INT, {2.0});
        const int vx = f.var("Mesh2_node_x", NC_DOUBLE, {dn});
        f.text(vx, "standard_name", "longitude");
        const int vt = f.var("temp", NC_FLOAT, {dt, dk, dn});
        f.endDef();
        f.put(vx, {1, 2, 3, 4, 5});
        f.put(vt, std::vector<double>(10, 1.0));
        f.close();
    }
    const auto r = lakecast::test::runLakecast("render --data \"" + p + "\" -o \"" +
                                               dir.file("m.png") + "\" --size 32x24");
    INFO(r.out);
    CHECK(r.status == 2);
    CHECK(r.out.find("ugrid.nc") != std::string::npos);
    CHECK(r.out.find("unstructured UGRID mesh ('Mesh2'") != std::string::npos);
    // What is missing to read it: the mesh's node coordinates and connectivity.
    CHECK(r.out.find("node_coordinates") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir.file("m.png")));
    const auto i = lakecast::test::runLakecast("info \"" + p + "\"");
    CHECK(i.status == 0);
    CHECK(i.out.find("none: ") != std::string::npos);
    CHECK(i.out.find("unstructured UGRID mesh ('Mesh2'") != std::string::npos);
}

TEST_CASE(
    "realdata: FVCOM is read as an unstructured mesh; ROMS lon/lat is geographic (needs realdata)",
    "[io][crs][realdata]") {
    const std::string fvcom = "/work/shared/realdata/fvcom-leofs-lake-erie/test_leofs_fvcom.nc";
    const std::string roms = "/work/shared/realdata/roms-nordic4km-sigma/Nordic_subset.nc";
    if (!std::filesystem::exists(fvcom) || !std::filesystem::exists(roms)) {
        if (std::getenv("LAKECAST_REALDATA"))
            FAIL("LAKECAST_REALDATA is set but realdata is absent");
        WARN("skipped: " << fvcom << " or " << roms << " not present");
        return;
    }
    TempDir dir("fvcom");
    // FVCOM: read as an unstructured mesh (tests/io/test_unstructured.cpp renders it).
    const Dataset fv = Dataset::open(fvcom, DatasetOptions{"temp", {}, {}, 0.0});
    CHECK(fv.layout().horizontalDescription.find("unstructured FVCOM mesh") == 0);
    CHECK(fv.layout().fileCrsName.find("WGS 84") == 0);
    const Dataset ds = Dataset::open(roms);
    CHECK(ds.layout().fileCrsName.find("WGS 84") == 0);
    CHECK(ds.layout().crsSource.find("longitude/latitude") == 0);
}
