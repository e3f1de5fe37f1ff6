// test_bad_inputs.cpp -- a corpus of bad inputs run through the real binary, table-driven.
//
// Every case runs `lakecast ...` in a fresh folder that already holds "earlier good
// outputs" (out.png, h.csv, s.ply, ...). Each case checks the exit status, the message
// fragments, that every earlier output is byte-identical afterwards and that no other file
// (a new output, a temporary) is left in the folder. Inputs are made here (tiny NetCDF,
// GeoJSON, ASCII grids, palettes, scenes) in a fixtures folder outside the run folder.
// "Disk full" is a file-size limit (ulimit -f) on the child; concurrency is two writers.
#include <netcdf.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "render/image_io.h"
#include "tests/io/nc_fixture.h"

namespace fs = std::filesystem;
using lakecast::test::NcOut;

namespace {

struct Run {
    int status = -1;  // exit status; 128 + signal when killed
    std::string out;  // stdout + stderr
};

std::string quote(const std::string &s) { return "'" + s + "'"; }

/// Runs `lakecast <args>` in `dir`; with fsizeBlocks > 0 under `ulimit -f` (sh: 512-byte
/// blocks) -- the "disk full" of these tests.
Run runIn(const fs::path &dir, const std::string &args, long fsizeBlocks = 0,
          const std::string &path = {}) {
    std::string cmd = "cd " + quote(dir.string()) + " && ";
    if (fsizeBlocks > 0) cmd += "ulimit -f " + std::to_string(fsizeBlocks) + " && ";
    if (!path.empty()) cmd += "export PATH=" + quote(path) + " && ";
    cmd += std::string("exec \"") + LAKECAST_BINARY_PATH + "\" " + args + " 2>&1";
    Run r;
    FILE *p = popen(cmd.c_str(), "r");
    REQUIRE(p != nullptr);
    char buf[4096];
    while (std::fgets(buf, sizeof buf, p)) r.out += buf;
    const int st = pclose(p);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : WIFSIGNALED(st) ? 128 + WTERMSIG(st) : -1;
    // sh reports a child killed by a signal as exit status 128 + signal as well.
    return r;
}

void writeText(const fs::path &p, const std::string &text) {
    std::ofstream f(p, std::ios::binary);
    f << text;
    REQUIRE(f.good());
}

std::string slurp(const fs::path &p) {
    std::ifstream f(p, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

// --- fixtures ---------------------------------------------------------------------------

struct GridSpec {
    int nt = 2, nk = 2, ny = 4, nx = 5;
    std::vector<double> x;  // empty: 500000 + 10 i
    bool depth = true;      // an h(y, x) variable
    bool allFill = false;   // every value of the field is _FillValue
    bool zLevels = false;   // z levels (metres, positive down) instead of sigma layers
    std::string timeUnits = "days since 2000-01-01 00:00:00";
};

void writeGrid(const std::string &path, const GridSpec &g) {
    NcOut f(path);
    const char *layer = g.zLevels ? "z" : "sigma";
    const int dt = f.dim("time", std::size_t(g.nt)), dk = f.dim(layer, std::size_t(g.nk));
    const int dy = f.dim("y", std::size_t(g.ny)), dx = f.dim("x", std::size_t(g.nx));
    const int vt = f.timeVar(dt, g.timeUnits);
    const int vk = g.zLevels ? f.depthLevelsVar(layer, dk) : f.sigmaVar(layer, dk);
    const auto [vy, vx] = f.projectedXY(dy, dx);
    int vh = -1;
    if (g.depth) {
        vh = f.var("h", NC_FLOAT, {dy, dx});
        f.text(vh, "units", "m");
    }
    const int vf = f.var("temp", NC_FLOAT, {dt, dk, dy, dx});
    f.text(vf, "units", "degC");
    f.att(vf, "_FillValue", NC_FLOAT, {-999.0});
    f.endDef();
    std::vector<double> t(std::size_t(g.nt)), k(std::size_t(g.nk)), y(std::size_t(g.ny)), x = g.x;
    for (int i = 0; i < g.nt; ++i) t[std::size_t(i)] = i;
    for (int i = 0; i < g.nk; ++i) k[std::size_t(i)] = g.zLevels ? i + 0.5 : -(i + 0.5) / g.nk;
    for (int i = 0; i < g.ny; ++i) y[std::size_t(i)] = 3000000.0 + 10.0 * i;
    if (x.empty())
        for (int i = 0; i < g.nx; ++i) x.push_back(500000.0 + 10.0 * i);
    f.put(vt, t);
    f.put(vk, k);
    f.put(vy, y);
    f.put(vx, x);
    if (g.depth) f.put(vh, std::vector<double>(std::size_t(g.ny) * g.nx, 5.0));
    std::vector<double> v(std::size_t(g.nt) * g.nk * g.ny * g.nx);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = g.allFill ? -999.0 : 10.0 + double(i % 7);
    f.put(vf, v);
    f.close();
}

std::string asc(int nx, int ny, double x0, double y0, double cell, const std::string &value,
                bool nodata = false) {
    std::ostringstream s;
    s << "ncols " << nx << "\nnrows " << ny << "\nxllcorner " << x0 << "\nyllcorner " << y0
      << "\ncellsize " << cell << "\n";
    if (nodata) s << "NODATA_value -9999\n";
    for (int j = 0; j < ny; ++j) {
        for (int i = 0; i < nx; ++i) s << (i ? " " : "") << value;
        s << "\n";
    }
    return s.str();
}

std::string geojson(const std::string &geometry, const std::string &props = "{}") {
    return "{\"type\": \"FeatureCollection\", \"crs\": {\"type\": \"name\", \"properties\": "
           "{\"name\": \"urn:ogc:def:crs:EPSG::32650\"}}, \"features\": [{\"type\": "
           "\"Feature\", \"properties\": " +
           props + ", \"geometry\": " + geometry + "}]}\n";
}

/// The fixtures folder (made once per process). The demo grid is UTM 50N, lake-local
/// origin (559028, 3494114), water columns within x 526000..592000, y 3478000..3510000.
const fs::path &fixtures() {
    static const fs::path dir = [] {
        const fs::path d = fs::temp_directory_path() /
                           ("lakecast_badinput_fixtures_" + std::to_string(::getpid()));
        fs::remove_all(d);
        fs::create_directories(d / "adir");
        // data files
        writeText(d / "text.nc", "this is not NetCDF\n");
        writeText(d / "empty.nc", "");
        const std::string demo =
            slurp(fs::path(LAKECAST_SOURCE_DIR) / "data" / "demo" / "chaohu_chla.nc");
        writeText(d / "trunc.nc", demo.substr(0, 300));
        writeText(d / "half.nc", demo.substr(0, demo.size() / 2));
        GridSpec g;
        writeGrid((d / "good.nc").string(), g);
        GridSpec one = g;
        one.nx = 1;
        writeGrid((d / "one_column.nc").string(), one);
        GridSpec fill = g;
        fill.allFill = true;
        writeGrid((d / "all_fill.nc").string(), fill);
        GridSpec nodepth = g;
        nodepth.depth = false;
        writeGrid((d / "no_depth.nc").string(), nodepth);
        nodepth.zLevels = true;
        writeGrid((d / "z_no_depth.nc").string(), nodepth);
        GridSpec badtime = g;
        badtime.timeUnits = "fortnights after the flood";
        writeGrid((d / "bad_time.nc").string(), badtime);
        // shorelines (UTM 50N, around the demo lake)
        writeText(d / "garbage.geojson", "{ this is not json");
        writeText(d / "no_features.geojson",
                  "{\"type\": \"FeatureCollection\", \"features\": []}\n");
        writeText(d / "point.geojson",
                  geojson("{\"type\": \"Point\", \"coordinates\": [559000, 3494000]}"));
        writeText(d / "bowtie.geojson",
                  geojson("{\"type\": \"Polygon\", \"coordinates\": [[[550000, 3490000], "
                          "[560000, 3500000], [560000, 3490000], [550000, 3500000], "
                          "[550000, 3490000]]]}"));
        writeText(d / "far.geojson",
                  geojson("{\"type\": \"Polygon\", \"coordinates\": [[[1550000, 3490000], "
                          "[1560000, 3490000], [1560000, 3500000], [1550000, 3490000]]]}"));
        writeText(d / "lake.geojson",
                  geojson("{\"type\": \"Polygon\", \"coordinates\": [[[550000, 3490000], "
                          "[560000, 3490000], [560000, 3500000], [550000, 3490000]]]}",
                          "{\"name\": \"Little Lake\"}"));
        writeText(d / "two_vertices.geojson",
                  geojson("{\"type\": \"Polygon\", \"coordinates\": [[[550000, 3490000], "
                          "[560000, 3490000], [550000, 3490000]]]}"));
        // bathymetry rasters (ESRI ASCII, no CRS: taken in the grid's CRS)
        writeText(d / "far.asc", asc(40, 25, 1520000, 3470000, 2000, "3"));
        writeText(d / "west_strip.asc", asc(8, 25, 520000, 3470000, 2000, "3"));
        writeText(d / "all_nodata.asc", asc(40, 25, 520000, 3470000, 2000, "-9999", true));
        writeText(d / "one_cell.asc", asc(1, 1, 520000, 3470000, 2000, "3"));
        writeText(d / "garbage.asc", "ncols banana\n");
        // palettes
        writeText(d / "short_line.pal", "0 0 0\n0.5 0.5\n1 1 1\n");
        writeText(d / "out_of_range.pal", "0 0 0\n2 0 0\n");
        writeText(d / "one_colour.pal", "0.2 0.4 0.6\n");
        writeText(d / "empty.pal", "# nothing here\n");
        writeText(d / "bad_hex.pal", "#000000\n#12345g\n");
        writeText(d / "words.pal", "red green blue\nblack white\n");
        // scene files
        writeText(d / "syntax.toml", "[render\nwidth = 64\n");
        writeText(d / "unknown_key.toml", "[render]\nsize = 64\n");
        writeText(d / "unknown_section.toml", "[colour]\nmap = \"x\"\n");
        writeText(d / "wrong_type.toml", "[render]\nwidth = \"wide\"\n");
        writeText(d / "bad_value.toml", "[render]\nspp = 0\n");
        writeText(d / "missing_data.toml", "[data]\nfile = \"no_such_run.nc\"\n");
        writeText(d / "bad_tf.toml", "[tf]\nkind = \"rainbow\"\n");
        writeText(d / "bad_view.toml", "[camera]\nview = \"sideways\"\n");
        writeText(d / "bad_output.toml", "[output]\nfile = \"frame.gif\"\n");
        writeText(d / "binary.toml", std::string("\x00\x01\x02\xff\xfe", 5));
        return d;
    }();
    return dir;
}

// --- the corpus -------------------------------------------------------------------------

/// Earlier good outputs placed in every run folder (must stay byte-identical).
const std::vector<std::string> kEarlier = {"out.png", "out.exr", "out.tif", "h.csv", "t.json",
                                           "m.json",  "s.ply",   "s.obj",   "b.json"};

struct BadCase {
    const char *name;
    std::string args;  // "{F}" is replaced by the fixtures folder
    int status;
    std::vector<std::string> fragments;  // each must appear in the output
    long fsizeBlocks = 0;                // ulimit -f for the child (0: none)
};

std::string expand(std::string s) {
    const std::string key = "{F}";
    for (std::size_t p; (p = s.find(key)) != std::string::npos;)
        s.replace(p, key.size(), fixtures().string());
    return s;
}

void runCorpus(const std::string &group, const std::vector<BadCase> &cases) {
    for (const BadCase &c : cases) {
        const fs::path dir = fs::temp_directory_path() /
                             ("lakecast_badinput_" + group + "_" + std::to_string(::getpid()));
        fs::remove_all(dir);
        fs::create_directories(dir);
        for (const auto &e : kEarlier) writeText(dir / e, "earlier good " + e + "\n");
        const Run r = runIn(dir, expand(c.args), c.fsizeBlocks);
        INFO("case '" << c.name << "': lakecast " << expand(c.args) << "\n" << r.out);
        CHECK(r.status == c.status);
        if (c.status == 2) CHECK(r.out.find("lakecast: error: ") != std::string::npos);
        for (const auto &f : c.fragments) CHECK_THAT(r.out, Catch::Contains(expand(f)));
        // Earlier outputs untouched, nothing new (no output, no temporary) left behind.
        std::set<std::string> names;
        for (const auto &e : fs::directory_iterator(dir)) names.insert(e.path().filename());
        for (const auto &e : kEarlier) {
            CHECK(slurp(dir / e) == "earlier good " + e + "\n");
            names.erase(e);
        }
        CHECK(names.empty());
        if (!names.empty()) INFO("left behind: " << *names.begin());
        fs::remove_all(dir);
    }
}

}  // namespace

TEST_CASE("bad inputs: data files and variables", "[reliability][cli]") {
    runCorpus(
        "data",
        {
            {"missing data file", "info {F}/nope.nc", 2, {"nope.nc", "not found"}},
            {"text file", "info {F}/text.nc", 2, {"text.nc", "not a NetCDF file"}},
            {"empty file", "info {F}/empty.nc", 2, {"empty.nc", "not a NetCDF file"}},
            {"truncated header", "info {F}/trunc.nc", 2, {"trunc.nc"}},
            {"folder as data", "info {F}/adir", 2, {"adir", "directory"}},
            {"render: text file", "render --data {F}/text.nc -o out.png", 2, {"text.nc"}},
            {"histogram: missing file", "histogram {F}/nope.nc -o out.png", 2, {"nope.nc"}},
            {"shell: empty file", "shell {F}/empty.nc -o s.ply", 2, {"empty.nc"}},
            {"unknown variable", "info --var nope", 2, {"'nope'", "available", "chla"}},
            {"render: unknown variable", "render --var nope -o out.png", 2, {"'nope'", "chla"}},
            {"2-D variable", "info --var h", 2, {"'h'", "2 dimensions"}},
            {"tf: unknown variable", "tf --var salinity -o out.png", 2, {"'salinity'"}},
        });
}

TEST_CASE("bad inputs: grids and time", "[reliability][cli]") {
    runCorpus(
        "grid",
        {
            {"one column grid", "shell {F}/one_column.nc -o s.ply", 2, {"2 x 2", "1 x 4"}},
            {"every value is fill", "histogram {F}/all_fill.nc -o out.png", 2, {"all_fill.nc"}},
            {"bad time units", "info {F}/bad_time.nc", 2, {"bad_time.nc", "time"}},
            {"sigma grid without depth: shell",
             "shell {F}/no_depth.nc -o s.ply",
             2,
             {"no_depth.nc': variable 'temp' is on sigma layers", "no bathymetry variable",
              "lake's depth is unknown", "with --depth VAR", "--assume-depth METRES"}},
            {"sigma grid without depth: render",
             "render --data {F}/no_depth.nc -o out.png",
             2,
             {"no_depth.nc': variable 'temp' is on sigma layers", "lake's depth is unknown",
              "--depth VAR (data.depth)", "--assume-depth METRES (data.assume_depth)"}},
            {"sigma grid without depth: movie",
             "movie --data {F}/no_depth.nc -o m.mp4",
             2,
             {"no_depth.nc': variable 'temp' is on sigma layers"}},
            {"render: depth variable that is not there",
             "render --data {F}/good.nc --depth nope -o out.png",
             2,
             {"nope"}},
            {"render: assumed depth negative",
             "render --data {F}/no_depth.nc --assume-depth -1 -o out.png",
             2,
             {"data.assume_depth", "-1"}},
            {"assumed depth not positive",
             "shell {F}/no_depth.nc --assume-depth -3 -o s.ply",
             2,
             {"--assume-depth"}},
            {"time step beyond the series",
             "render --time 99 -o out.png",
             2,
             {"99", "8 time steps"}},
            {"time step before the first", "render --time -9 -o out.png", 2, {"data.time", "-9"}},
            {"histogram: frame beyond", "histogram --frame 8 -o out.png", 2, {"8"}},
        });
}

TEST_CASE("a grid without depth: sigma needs a depth, --assume-depth draws a flat bed",
          "[reliability][cli]") {
    const fs::path dir =
        fs::temp_directory_path() / ("lakecast_badinput_nodepth_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    // Sigma layers and an assumed depth: every column 6 m deep, so the enclosed volume is
    // the water surface's area times 6 m (a flat bed), and the warning says so.
    const Run r = runIn(dir, expand("shell {F}/no_depth.nc --assume-depth 6 --json -o s.ply"));
    INFO(r.out);
    REQUIRE(r.status == 0);
    CHECK_THAT(r.out, Catch::Contains("every water column is 6 m deep (assumed: a flat bed"));
    auto number = [](const Run &run, const std::string &key) {
        const auto p = run.out.find("\"" + key + "\": ");
        REQUIRE(p != std::string::npos);
        return std::stod(run.out.substr(p + key.size() + 4));
    };
    CHECK(number(r, "max_depth_m") == Approx(6.0).epsilon(1e-6));
    CHECK(number(r, "volume_m3") == Approx(6.0 * number(r, "surface_area_m2")).epsilon(1e-6));
    CHECK(number(r, "surface_area_m2") > 0.0);
    // render with an assumed depth draws; the warning says so
    const Run rr =
        runIn(dir, expand("render --data {F}/no_depth.nc --assume-depth 6 --size 64x48 -o r.png"));
    INFO(rr.out);
    CHECK(rr.status == 0);
    CHECK(fs::exists(dir / "r.png"));
    CHECK_THAT(rr.out, Catch::Contains("every water column is 6 m deep (assumed: a flat bed"));
    // A file with a depth variable keeps it; the assumed depth is reported as not used.
    const Run g = runIn(dir, expand("shell {F}/good.nc --assume-depth 9 --json -o s.ply"));
    INFO(g.out);
    REQUIRE(g.status == 0);
    CHECK_THAT(g.out, Catch::Contains("assumed depth of 9 m is not used"));
    CHECK(number(g, "max_depth_m") == Approx(5.0).epsilon(1e-6));
    // z levels without depth: the levels are metres, so the nominal depth (the deepest
    // level's bottom, 2 m here) is a stated approximation, not refused.
    const Run z = runIn(dir, expand("shell {F}/z_no_depth.nc --json -o s.ply"));
    INFO(z.out);
    REQUIRE(z.status == 0);
    CHECK_THAT(z.out, Catch::Contains("every water column is 2 m deep (nominal)"));
    CHECK(number(z, "max_depth_m") == Approx(2.0).epsilon(1e-6));
    fs::remove_all(dir);
}

TEST_CASE("bad inputs: shorelines and bathymetry", "[reliability][cli]") {
    runCorpus(
        "gis",
        {
            {"missing shoreline",
             "shell --shoreline {F}/nope.geojson -o s.ply",
             2,
             {"nope.geojson"}},
            {"not GeoJSON",
             "shell --shoreline {F}/garbage.geojson -o s.ply",
             2,
             {"garbage.geojson"}},
            {"no features",
             "shell --shoreline {F}/no_features.geojson -o s.ply",
             2,
             {"no_features.geojson"}},
            {"point, not polygon",
             "shell --shoreline {F}/point.geojson -o s.ply",
             2,
             {"point.geojson"}},
            {"self-intersecting",
             "shell --shoreline {F}/bowtie.geojson -o s.ply",
             2,
             {"bowtie.geojson"}},
            {"shoreline 1000 km away",
             "shell --shoreline {F}/far.geojson -o s.ply",
             2,
             {"far.geojson", "outside the grid"}},
            {"degenerate ring",
             "shell --shoreline {F}/two_vertices.geojson -o s.ply",
             2,
             {"two_vertices.geojson"}},
            {"feature filter matches nothing",
             "shell --shoreline {F}/lake.geojson --feature name=Nope -o s.ply",
             2,
             {"Nope"}},
            {"feature without shoreline",
             "shell {F}/good.nc --feature name=x -o s.ply",
             2,
             {"--feature needs --shoreline"}},
            {"render: shoreline far away",
             "render --shoreline {F}/far.geojson -o out.png",
             2,
             {"far.geojson"}},
            {"missing bathymetry", "shell --bathymetry {F}/nope.asc -o s.ply", 2, {"nope.asc"}},
            {"not a raster", "shell --bathymetry {F}/garbage.asc -o s.ply", 2, {"garbage.asc"}},
            {"raster 1000 km away (no CRS)",
             "shell --bathymetry {F}/far.asc -o s.ply",
             2,
             {"far.asc", "covers 0.0 %", "8117 water columns", "at least 50 %"}},
            {"raster covering a strip",
             "shell --bathymetry {F}/west_strip.asc -o s.ply",
             2,
             {"west_strip.asc", "water columns", "Raster extent"}},
            {"raster all nodata",
             "shell --bathymetry {F}/all_nodata.asc -o s.ply",
             2,
             {"all_nodata.asc", "nodata"}},
            {"raster of one cell",
             "shell --bathymetry {F}/one_cell.asc -o s.ply",
             2,
             {"one_cell.asc"}},
        });
}

TEST_CASE("bad inputs: palettes and transfer-function options", "[reliability][cli]") {
    runCorpus(
        "tf",
        {
            {"unknown palette", "tf --palette nope -o out.png", 2, {"nope", "available"}},
            {"missing palette file", "tf --palette {F}/nope.pal -o out.png", 2, {"nope.pal"}},
            {"palette: short line",
             "tf --palette {F}/short_line.pal -o out.png",
             2,
             {"short_line.pal"}},
            {"palette: value above 1",
             "tf --palette {F}/out_of_range.pal -o out.png",
             2,
             {"out_of_range.pal"}},
            {"palette: one colour",
             "tf --palette {F}/one_colour.pal -o out.png",
             2,
             {"one_colour.pal"}},
            {"palette: no colours", "tf --palette {F}/empty.pal -o out.png", 2, {"empty.pal"}},
            {"palette: bad hex", "tf --palette {F}/bad_hex.pal -o out.png", 2, {"bad_hex.pal"}},
            {"palette: words", "tf --palette {F}/words.pal -o out.png", 2, {"words.pal"}},
            {"render: palette file",
             "render --palette {F}/bad_hex.pal -o out.png",
             2,
             {"bad_hex.pal"}},
            {"unknown TF", "tf --tf bogus -o out.png", 2, {"bogus", "segment, linear, frequency"}},
            {"zero bins", "tf --bins 0 -o out.png", 2, {"--bins", "0"}},
            {"zero levels", "tf --levels 0 -o out.png", 2, {"--levels"}},
            {"reversed range", "tf --range 5:1 -o out.png", 2, {"5:1"}},
            {"unparsable range", "tf --range abc -o out.png", 2, {"abc", "LO:HI"}},
            {"histogram: unknown scope", "histogram --scope month -o out.png", 2, {"month"}},
        });
}

TEST_CASE("bad inputs: scene files and options", "[reliability][cli]") {
    runCorpus(
        "scene",
        {
            {"missing scene file", "render {F}/nope.toml -o out.png", 2, {"nope.toml"}},
            {"TOML syntax error", "render {F}/syntax.toml -o out.png", 2, {"syntax.toml"}},
            {"unknown key",
             "render {F}/unknown_key.toml -o out.png",
             2,
             {"render.size", "width, height"}},
            {"unknown section", "render {F}/unknown_section.toml -o out.png", 2, {"colour"}},
            {"wrong type", "render {F}/wrong_type.toml -o out.png", 2, {"render.width"}},
            {"spp 0 in the scene", "render {F}/bad_value.toml -o out.png", 2, {"render.spp"}},
            {"data file in the scene missing",
             "render {F}/missing_data.toml -o out.png",
             2,
             {"no_such_run.nc"}},
            {"unknown TF in the scene", "render {F}/bad_tf.toml -o out.png", 2, {"rainbow"}},
            {"unknown view in the scene", "render {F}/bad_view.toml -o out.png", 2, {"sideways"}},
            {"output extension in the scene", "render {F}/bad_output.toml", 2, {"frame.gif"}},
            {"binary garbage as scene", "render {F}/binary.toml -o out.png", 2, {"binary.toml"}},
            {"unknown option", "render --bogus", 2, {"--bogus"}},
            {"size 0", "render --size 0x10 -o out.png", 2, {"render.width"}},
            {"size not WxH", "render --size abc -o out.png", 2, {"--size", "abc"}},
            {"spp 0", "render --spp 0 -o out.png", 2, {"render.spp"}},
            {"unknown view", "render --view bogus -o out.png", 2, {"bogus", "oblique"}},
            {"unknown marcher", "render --marcher bogus -o out.png", 2, {"render.marcher"}},
            {"bad background", "render --background '#zzz' -o out.png", 2, {"#zzz"}},
            {"bad clip", "render --clip bad -o out.png", 2, {"render.clip"}},
            {"bad trace pixel", "render --trace-pixel 1", 2, {"--trace-pixel"}},
            {"bench: zero frames", "bench --frames 0 -o b.json", 2, {"--frames"}},
            {"bench: unknown marcher", "bench --marcher fast -o b.json", 2, {"fast"}},
            {"no subcommand",
             "",
             2,
             {"no subcommand given (expected one of: info, synth, shell, histogram, tf, render, "
              "movie, demo, bench"}},
            {"unknown subcommand",
             "paint",
             2,
             {"unknown subcommand 'paint' (expected one of: info, synth, shell, histogram, tf, "
              "render, movie, demo, bench"}},
            {"unknown subcommand with options", "rendr -o out.png", 2, {"'rendr'", "render"}},
        });
}

TEST_CASE("bad outputs: paths and formats", "[reliability][cli]") {
    runCorpus(
        "out",
        {
            {"unsupported image type", "render -o out.bmp", 2, {"out.bmp", "expected .png"}},
            {"output folder missing", "render -o nodir/out.png", 2, {"'nodir' does not exist"}},
            {"output folder is a file", "render -o out.png/x.png", 2, {"is a file, not a folder"}},
            {"output under a file", "render -o out.png/a/x.png", 2, {"is not a folder"}},
            {"output is a folder", "render -o .", 2, {"."}},
            {"shell: unsupported mesh type", "shell -o s.stl", 2, {"s.stl", ".ply or .obj"}},
            {"shell: folder missing", "shell -o nodir/s.ply", 2, {"does not exist"}},
            {"histogram: csv folder missing keeps -o",
             "histogram -o out.png --csv nodir/h.csv",
             2,
             {"nodir/h.csv", "does not exist"}},
            {"tf: json folder missing keeps -o",
             "tf -o out.png --json nodir/t.json",
             2,
             {"nodir/t.json"}},
            {"tf: metrics folder missing keeps -o",
             "tf -o out.png --metrics out.png/m.json",
             2,
             {"m.json"}},
            {"tf: same file twice", "tf -o out.png --json out.png", 2, {"same file"}},
            {"histogram: same file twice", "histogram -o out.png --csv out.png", 2, {"same file"}},
            {"demo into a file", "demo -o out.png", 2, {"out.png"}},
            {"bench: folder missing", "bench --frames 1 -o nodir/b.json", 2, {"does not exist"}},
        });
}

TEST_CASE("disk full (file-size limit): an error, the earlier output kept, no temporary",
          "[reliability][cli]") {
    // sh's ulimit -f counts 512-byte blocks: 8 blocks = 4 KiB, smaller than any output.
    runCorpus(
        "full",
        {
            {"render PNG", "render --size 160x90 -o out.png", 2, {"out.png", "File too large"}, 8},
            {"render EXR", "render --size 160x90 -o out.exr", 2, {"out.exr", "File too large"}, 8},
            {"render TIFF", "render --size 160x90 -o out.tif", 2, {"out.tif", "File too large"}, 8},
            {"histogram PNG + CSV", "histogram -o out.png --csv h.csv", 2, {"File too large"}, 8},
            {"tf PNG + JSON", "tf --no-metrics -o out.png --json t.json", 2, {"File too large"}, 8},
            {"shell PLY", "shell -o s.ply", 2, {"s.ply", "File too large"}, 8},
            {"shell OBJ", "shell -o s.obj", 2, {"s.obj", "File too large"}, 8},
            {"demo", "demo -o .", 2, {"File too large"}, 8},
            // 200 blocks = 100 KiB: the histogram, bands and LUTs fit, the montages do not --
            // the demo fails half-way and must leave no folder or file. (Which figure is the
            // first too large depends on the figures' sizes, so it is not named here.)
            {"demo half-way, new folder",
             "demo -q --size 320x180 --spp 1 -o new/sub",
             2,
             {"demo -o new/sub: montage_fig", "could not be made, so no output was kept",
              "File too large"},
             200},
            {"demo half-way, existing folder",
             "demo -q --size 320x180 --spp 1 -o .",
             2,
             {"could not be made, so no output was kept", "File too large"},
             200},
        });
}

TEST_CASE("concurrent writers to one path leave one complete, valid file", "[reliability][cli]") {
    const fs::path dir =
        fs::temp_directory_path() / ("lakecast_badinput_concurrent_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    Run a, b;
    std::thread ta([&] { a = runIn(dir, "render -q --size 200x120 --tf linear -o same.png"); });
    std::thread tb([&] { b = runIn(dir, "render -q --size 200x120 --view top -o same.png"); });
    ta.join();
    tb.join();
    INFO(a.out << b.out);
    CHECK(a.status == 0);
    CHECK(b.status == 0);
    const lakecast::Framebuffer fb = lakecast::readImage((dir / "same.png").string());
    CHECK(fb.width == 200);
    CHECK(fb.height == 120);
    Run c, d;
    std::thread tc([&] { c = runIn(dir, "shell -o same.ply"); });
    std::thread td([&] { d = runIn(dir, "shell -o same.ply"); });
    tc.join();
    td.join();
    CHECK(c.status == 0);
    CHECK(d.status == 0);
    const std::string ply = slurp(dir / "same.ply");
    CHECK(ply.rfind("ply\n", 0) == 0);
    // Both runs write the same mesh: the result must equal one sequential run exactly.
    REQUIRE(runIn(dir, "shell -o once.ply").status == 0);
    CHECK(ply == slurp(dir / "once.ply"));
    fs::remove(dir / "once.ply");
    std::vector<std::string> names;
    for (const auto &e : fs::directory_iterator(dir)) names.push_back(e.path().filename());
    std::sort(names.begin(), names.end());
    CHECK(names == std::vector<std::string>{"same.ply", "same.png"});
    fs::remove_all(dir);
}

TEST_CASE("demo: demo.mp4 with ffmpeg, a note and every other file without it",
          "[reliability][cli][demo]") {
    const fs::path dir =
        fs::temp_directory_path() / ("lakecast_badinput_demomovie_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string args = "demo --size 160x90 --spp 1 -o out";
    const bool haveFfmpeg = std::system("command -v ffmpeg >/dev/null 2>&1") == 0 &&
                            std::system("command -v ffprobe >/dev/null 2>&1") == 0;
    if (haveFfmpeg) {
        const Run r = runIn(dir, args);
        INFO(r.out);
        REQUIRE(r.status == 0);
        REQUIRE(fs::exists(dir / "out" / "demo.mp4"));
        // H.264, yuv420p, the demo size, 8 steps at half a second each: 7 * 12 + 1 frames
        const std::string probe =
            "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
            "stream=codec_name,pix_fmt,width,height,nb_read_frames,r_frame_rate -of "
            "default=nw=1 " +
            quote((dir / "out" / "demo.mp4").string()) + " 2>&1";
        std::string info;
        FILE *f = popen(probe.c_str(), "r");
        REQUIRE(f != nullptr);
        char buf[512];
        while (std::fgets(buf, sizeof buf, f)) info += buf;
        pclose(f);
        INFO(info);
        CHECK_THAT(info, Catch::Contains("codec_name=h264"));
        CHECK_THAT(info, Catch::Contains("pix_fmt=yuv420p"));
        CHECK_THAT(info, Catch::Contains("width=160"));
        CHECK_THAT(info, Catch::Contains("height=90"));
        CHECK_THAT(info, Catch::Contains("r_frame_rate=24/1"));
        CHECK_THAT(info, Catch::Contains("nb_read_frames=85"));
        const std::string html = slurp(dir / "out" / "index.html");
        CHECK_THAT(html, Catch::Contains("<video controls"));
        CHECK_THAT(html, Catch::Contains("src=\"demo.mp4\""));
        fs::remove_all(dir / "out");
    }
    // Without ffmpeg on PATH: a note, exit 0, every other file, no video in index.html
    const Run r = runIn(dir, args, 0, "/nonexistent");
    INFO(r.out);
    REQUIRE(r.status == 0);
    CHECK_THAT(r.out, Catch::Contains("demo.mp4 skipped: the ffmpeg program is not on PATH"));
    CHECK_FALSE(fs::exists(dir / "out" / "demo.mp4"));
    CHECK(fs::exists(dir / "out" / "fig5_frequency.png"));
    CHECK(fs::exists(dir / "out" / "metrics.json"));
    const std::string html = slurp(dir / "out" / "index.html");
    CHECK_THAT(html, !Catch::Contains("<video"));
    CHECK_THAT(html, Catch::Contains("demo.mp4 was not made: the ffmpeg program is not installed"));
    // Nothing but the output folder (no staging folder left)
    std::vector<std::string> names;
    for (const auto &e : fs::directory_iterator(dir)) names.push_back(e.path().filename());
    CHECK(names == std::vector<std::string>{"out"});
    fs::remove_all(dir);
}

TEST_CASE("demo: Ctrl-C or kill half-way leaves no staging folder and no output",
          "[reliability][cli][demo]") {
    const fs::path dir =
        fs::temp_directory_path() / ("lakecast_badinput_demosignal_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir / "existing");
    const std::string earlier = "an earlier demo's metrics";
    {
        std::ofstream out(dir / "existing" / "metrics.json", std::ios::binary);
        out << earlier;
    }
    // Both staging forms: a new folder (staged as .new.XXXXXX beside it) and an existing
    // one (staged inside it as .lakecast-demo.XXXXXX).
    for (const std::string target : {"new", "existing"}) {
        for (int sig : {SIGINT, SIGTERM}) {
            CAPTURE(target, sig);
            const fs::path stageParent = target == "new" ? dir : dir / target;
            const std::string cmd = std::string("cd \"") + dir.string() + "\" && exec \"" +
                                    LAKECAST_BINARY_PATH + "\" demo -q --size 320x180 --spp 1 -o " +
                                    target + " >/dev/null 2>&1";
            const pid_t pid = fork();
            REQUIRE(pid >= 0);
            if (pid == 0) {
                for (int s : {SIGINT, SIGTERM}) ::signal(s, SIG_DFL);
                execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char *>(nullptr));
                _exit(127);
            }
            // Wait until the staging folder holds a finished figure, then signal.
            auto stagedFiles = [&] {
                int n = 0;
                std::error_code ec;
                for (const auto &e : fs::directory_iterator(stageParent, ec)) {
                    const std::string name = e.path().filename().string();
                    if (e.is_directory() && name.size() > 1 && name[0] == '.')
                        for (const auto &f : fs::directory_iterator(e.path(), ec))
                            if (f.path().filename().string()[0] != '.') ++n;
                }
                return n;
            };
            const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
            while (stagedFiles() < 2 && std::chrono::steady_clock::now() < deadline)
                std::this_thread::sleep_for(std::chrono::milliseconds(2));
            ::kill(pid, sig);
            int status = 0;
            ::waitpid(pid, &status, 0);
            // The demo was stopped half-way (it had not finished when the signal came).
            REQUIRE(WIFSIGNALED(status));
            CHECK(WTERMSIG(status) == sig);
            std::vector<std::string> names;
            for (const auto &e : fs::directory_iterator(dir)) names.push_back(e.path().filename());
            std::sort(names.begin(), names.end());
            CHECK(names == std::vector<std::string>{"existing"});
            std::vector<std::string> inside;
            for (const auto &e : fs::directory_iterator(dir / "existing"))
                inside.push_back(e.path().filename());
            CHECK(inside == std::vector<std::string>{"metrics.json"});
            CHECK(slurp(dir / "existing" / "metrics.json") == earlier);
        }
    }
    fs::remove_all(dir);
}
