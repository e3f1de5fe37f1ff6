// test_bad_files.cpp -- a corpus of damaged or inconsistent NetCDF files through the real
// binary: each gives exit status 2, one message naming the file (and variable), what was
// expected and what was found, and writes no output. Also: approximations are warned
// about on stderr by the commands that render.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "tests/io/nc_fixture.h"
#include "tests/support/cli.h"

using lakecast::test::NcOut;
using lakecast::test::TempDir;

namespace {

namespace fs = std::filesystem;

/// A small but complete lake file; every field can be spoilt.
struct Spec {
    int mode = NC_NETCDF4 | NC_CLOBBER;
    int nt = 2, nk = 3, ny = 4, nx = 5;
    bool unlimitedTime = false;
    bool coords = true, depth = true;
    std::vector<double> xs, ys, sigma, h;  // empty = a good default
    std::string hPositive;
    bool scaleZero = false;
};

void write(const std::string &path, const Spec &s) {
    NcOut f(path, s.mode);
    const int dt = f.dim("time", s.unlimitedTime ? NC_UNLIMITED : std::size_t(s.nt));
    const int dk = f.dim("sigma", std::size_t(s.nk));
    const int dy = f.dim("y", std::size_t(s.ny)), dx = f.dim("x", std::size_t(s.nx));
    const int vt = f.var("time", NC_DOUBLE, {dt});
    f.text(vt, "units", "days since 2000-01-01");
    const int vk = f.var("sigma", NC_DOUBLE, {dk});
    f.text(vk, "standard_name", "ocean_sigma_coordinate");
    int vx = -1, vy = -1, vh = -1;
    if (s.coords) {
        vy = f.var("y", NC_DOUBLE, {dy});
        f.text(vy, "units", "m");
        vx = f.var("x", NC_DOUBLE, {dx});
        f.text(vx, "units", "m");
    }
    if (s.depth) {
        vh = f.var("h", NC_FLOAT, {dy, dx});
        f.text(vh, "units", "m");
        if (!s.hPositive.empty()) f.text(vh, "positive", s.hPositive);
    }
    const int vf = f.var("chla", NC_FLOAT, {dt, dk, dy, dx});
    f.text(vf, "units", "ug/L");
    if (s.scaleZero) f.att(vf, "scale_factor", NC_FLOAT, {0.0});
    f.endDef();
    std::vector<double> t, sig = s.sigma, xs = s.xs, ys = s.ys, h = s.h;
    for (int i = 0; i < s.nt; ++i) t.push_back(i);
    if (sig.empty())
        for (int k = 0; k < s.nk; ++k) sig.push_back(-(k + 0.5) / s.nk);
    if (xs.empty())
        for (int i = 0; i < s.nx; ++i) xs.push_back(500000.0 + 10.0 * i);
    if (ys.empty())
        for (int j = 0; j < s.ny; ++j) ys.push_back(3000000.0 + 20.0 * j);
    if (h.empty())
        for (int j = 0; j < s.ny; ++j)
            for (int i = 0; i < s.nx; ++i) h.push_back(5.0 + i + j);
    if (!s.unlimitedTime) f.put(vt, t);
    f.put(vk, sig);
    if (s.coords) {
        f.put(vx, xs);
        f.put(vy, ys);
    }
    if (s.depth) f.put(vh, h);
    if (!s.unlimitedTime) {
        std::vector<double> v(std::size_t(s.nt) * s.nk * s.ny * s.nx);
        for (std::size_t n = 0; n < v.size(); ++n) v[n] = 1.0 + double(n % 97) / 10.0;
        f.put(vf, v);
    }
    f.close();
}

/// A copy of `from` cut to `fraction` of its size.
std::string cut(const TempDir &dir, const std::string &from, double fraction,
                const std::string &name) {
    const std::string to = dir.file(name);
    fs::copy_file(from, to, fs::copy_options::overwrite_existing);
    fs::resize_file(to, std::uintmax_t(double(fs::file_size(to)) * fraction));
    return to;
}

struct Case {
    std::string name;
    std::function<std::string(const TempDir &)> make;  // returns the file
    std::string args;                                  // after the file; "render" adds -o
    std::string command;                               // info, render, shell
    std::vector<std::string> expected;                 // fragments of the message
};

std::string lastLine(const std::string &s) {
    std::string t = s;
    while (!t.empty() && t.back() == '\n') t.pop_back();
    const auto p = t.rfind('\n');
    return p == std::string::npos ? t : t.substr(p + 1);
}

std::string made(const TempDir &dir, const std::string &name, const Spec &s) {
    const std::string p = dir.file(name);
    write(p, s);
    return p;
}

std::vector<Case> corpus() {
    std::vector<Case> c;
    const auto spec = [](auto edit) {
        Spec s;
        edit(s);
        return s;
    };
    const Spec big = spec([](Spec &s) {
        s.nt = 4;
        s.ny = 16;
        s.nx = 20;
    });
    for (int mode : {NC_CLOBBER, NC_CLOBBER | NC_64BIT_OFFSET})
        for (double fraction : {0.5, 0.9}) {
            const std::string fmt = mode == NC_CLOBBER ? "cdf1" : "cdf2";
            const std::string name = fmt + "_cut" + std::to_string(int(fraction * 100)) + ".nc";
            for (const char *cmd : {"info", "render"})
                c.push_back({std::string(cmd) + " " + name,
                             [=](const TempDir &d) {
                                 Spec s = big;
                                 s.mode = mode;
                                 return cut(d, made(d, fmt + ".nc", s), fraction, name);
                             },
                             "",
                             cmd,
                             {name, "truncated", "bytes", "found"}});
        }
    c.push_back({"netCDF-4 file cut to 200 bytes",
                 [=](const TempDir &d) {
                     const std::string full = made(d, "n4b.nc", big);
                     const std::string to = d.file("n4_cut.nc");
                     fs::copy_file(full, to, fs::copy_options::overwrite_existing);
                     fs::resize_file(to, 200);
                     return to;
                 },
                 "",
                 "info",
                 {"n4_cut.nc", "expected a complete HDF5 file", "found 200 bytes"}});
    c.push_back({"depths all 0 (empty lake)",
                 [=](const TempDir &d) {
                     return made(d, "zero.nc", spec([](Spec &s) { s.h.assign(20, 0.0); }));
                 },
                 "",
                 "render",
                 {"zero.nc", "variable 'h'", "expected water depths > 0", "empty lake"}});
    c.push_back({"depths all negative, positive down",
                 [=](const TempDir &d) {
                     return made(d, "neg.nc", spec([](Spec &s) {
                                     s.h.assign(20, -3.0);
                                     s.hPositive = "down";
                                 }));
                 },
                 "",
                 "info",
                 {"neg.nc", "variable 'h'", "found none", "empty lake"}});
    c.push_back({"some depths negative",
                 [=](const TempDir &d) {
                     return made(d, "someneg.nc", spec([](Spec &s) {
                                     s.h.assign(20, 4.0);
                                     s.h[7] = -2.0;
                                 }));
                 },
                 "",
                 "render",
                 {"someneg.nc", "variable 'h'", "expected depths >= 0", "1 of 20 negative", "-2"}});
    c.push_back(
        {"sigma below -1",
         [=](const TempDir &d) {
             return made(d, "sig.nc", spec([](Spec &s) { s.sigma = {-0.25, -0.75, -1.5}; }));
         },
         "",
         "render",
         {"sig.nc", "variable 'sigma'", "expected sigma values in [-1, 0]", "found -1.5"}});
    c.push_back(
        {"duplicate sigma",
         [=](const TempDir &d) {
             return made(d, "sigdup.nc", spec([](Spec &s) { s.sigma = {-0.25, -0.25, -0.75}; }));
         },
         "",
         "info",
         {"sigdup.nc", "variable 'sigma'", "strictly monotonic", "duplicate"}});
    c.push_back(
        {"sigma levels that collapse at the surface",
         [=](const TempDir &d) {
             return made(d, "sig0.nc", spec([](Spec &s) { s.sigma = {-1e-9, -2e-9, -0.5}; }));
         },
         "",
         "render",
         {"sig0.nc", "variable 'sigma'", "expected layers at distinct depths"}});
    c.push_back({"scale_factor 0",
                 [=](const TempDir &d) {
                     return made(d, "scale0.nc", spec([](Spec &s) { s.scaleZero = true; }));
                 },
                 "",
                 "render",
                 {"scale0.nc", "variable 'chla'", "scale_factor", "non-zero", "found 0"}});
    c.push_back({"a 4-D field as depth",
                 [=](const TempDir &d) { return made(d, "depth4d.nc", Spec{}); },
                 "--depth chla",
                 "info",
                 {"depth4d.nc", "variable 'chla'", "expected a 2D depth variable on (y, x)",
                  "found 4 non-singleton dimensions (time, sigma, y, x)"}});
    c.push_back({"non-monotonic x",
                 [=](const TempDir &d) {
                     return made(d, "xmono.nc", spec([](Spec &s) { s.xs = {0, 10, 5, 20, 30}; }));
                 },
                 "",
                 "render",
                 {"xmono.nc", "variable 'x'", "strictly increasing", "x[2] = 5 after x[1] = 10"}});
    c.push_back({"duplicate y",
                 [=](const TempDir &d) {
                     return made(d, "ydup.nc", spec([](Spec &s) { s.ys = {0, 20, 20, 40}; }));
                 },
                 "",
                 "shell",
                 {"ydup.nc", "variable 'y'", "duplicate", "y[2] = 20"}});
    c.push_back({"constant x",
                 [=](const TempDir &d) {
                     return made(d, "xconst.nc", spec([](Spec &s) { s.xs.assign(5, 7.0); }));
                 },
                 "",
                 "render",
                 {"xconst.nc", "variable 'x'", "duplicate", "x[1] = 7 after x[0] = 7"}});
    c.push_back(
        {"non-finite x",
         [=](const TempDir &d) {
             return made(d, "xnan.nc", spec([](Spec &s) { s.xs = {0, 10, std::nan(""), 30, 40}; }));
         },
         "",
         "render",
         {"xnan.nc", "variable 'x'", "expected finite coordinate values", "index 2"}});
    c.push_back({"no time records",
                 [=](const TempDir &d) {
                     return made(d, "norec.nc", spec([](Spec &s) { s.unlimitedTime = true; }));
                 },
                 "",
                 "render",
                 {"norec.nc", "variable 'chla'", "expected at least one time step", "no records"}});
    c.push_back({"a grid that does not fit in memory",
                 [=](const TempDir &d) {
                     const std::string p = d.file("huge.nc");
                     NcOut f(p);
                     const int dk = f.dim("sigma", 50), dy = f.dim("y", 100000),
                               dx = f.dim("x", 100000);
                     f.var("chla", NC_FLOAT, {dk, dy, dx});
                     f.endDef();
                     f.close();
                     return p;
                 },
                 "",
                 "render",
                 {"huge.nc", "variable 'chla'", "100000 x 100000 x 50", "GiB", "available"}});
    return c;
}

}  // namespace

TEST_CASE("bad files: exit 2, one message naming file and what was expected/found, no output",
          "[io][cli]") {
    TempDir dir("badfiles");
    for (const Case &k : corpus()) {
        INFO("case: " << k.name);
        const std::string file = k.make(dir);
        const std::string out = dir.file(k.command == "shell" ? "out.ply" : "out.png");
        std::error_code ec;
        fs::remove(out, ec);
        std::string args = k.command + " ";
        if (k.command == "info")
            args += "\"" + file + "\"";
        else if (k.command == "shell")
            args += "\"" + file + "\" -o \"" + out + "\"";
        else
            args += "--data \"" + file + "\" --size 64x48 -o \"" + out + "\"";
        args += " " + k.args;
        const auto r = lakecast::test::runLakecast(args, true);
        INFO(r.out);
        CHECK(r.status == 2);
        const std::string line = lastLine(r.out);
        CHECK(line.rfind("lakecast: error: ", 0) == 0);
        CHECK(r.out.find("internal error") == std::string::npos);
        for (const auto &e : k.expected) CHECK(line.find(e) != std::string::npos);
        if (k.command == "info") {
            std::size_t n = 0;
            for (char ch : r.out) n += ch == '\n';
            CHECK(n == 1);
        }
        CHECK_FALSE(fs::exists(out));
    }
}

TEST_CASE("a complete classic file still opens (the size check is exact)", "[io][cli]") {
    TempDir dir("classicok");
    for (int mode : {NC_CLOBBER, NC_CLOBBER | NC_64BIT_OFFSET}) {
        Spec s;
        s.mode = mode;
        s.nt = 3;
        const std::string p = dir.file("ok.nc");
        write(p, s);
        const auto r = lakecast::test::runLakecast("info \"" + p + "\"");
        INFO(r.out);
        CHECK(r.status == 0);
        CHECK(r.out.find("chla(time, sigma, y, x)") != std::string::npos);
        // One byte short of the last value is already truncated.
        fs::resize_file(p, fs::file_size(p) - 1);
        const auto t = lakecast::test::runLakecast("info \"" + p + "\"");
        INFO(t.out);
        CHECK(t.status == 2);
        CHECK(t.out.find("truncated") != std::string::npos);
    }
}

TEST_CASE("approximations reach render and shell as warnings on stderr", "[io][cli]") {
    TempDir dir("warn");
    Spec s;
    s.coords = false;
    s.depth = false;
    const std::string p = dir.file("nocoords.nc");
    write(p, s);
    const std::string png = dir.file("nocoords.png");
    const auto r = lakecast::test::runLakecast(
        "render --data \"" + p + "\" --assume-depth 4 --size 64x48 -o \"" + png + "\"", true);
    INFO(r.out);
    CHECK(r.status == 0);
    CHECK(fs::exists(png));
    CHECK(r.out.find("lakecast: warning: '" + p +
                     "': no x/y or lon/lat coordinates found: "
                     "unit spacing (1 m) assumed") != std::string::npos);
    CHECK(r.out.find("every water column is 4 m deep (assumed") != std::string::npos);
    const auto q = lakecast::test::runLakecast(
        "render --quiet --data \"" + p + "\" --assume-depth 4 --size 64x48 -o \"" + png + "\"",
        true);
    CHECK(q.out.find("unit spacing (1 m) assumed") != std::string::npos);
    const auto sh = lakecast::test::runLakecast(
        "shell \"" + p + "\" --assume-depth 4 -o \"" + dir.file("s.ply") + "\"", true);
    INFO(sh.out);
    CHECK(sh.status == 0);
    CHECK(sh.out.find("every water column is 4 m deep (assumed") != std::string::npos);
    CHECK(sh.out.find("lakecast: warning:") != std::string::npos);
    CHECK(sh.out.find("unit spacing (1 m) assumed") != std::string::npos);
    // A file with coordinates and bathymetry has nothing to warn about.
    Spec good;
    const std::string g = dir.file("good.nc");
    write(g, good);
    const auto ok = lakecast::test::runLakecast(
        "render --data \"" + g + "\" --size 64x48 -o \"" + png + "\"", true);
    INFO(ok.out);
    CHECK(ok.status == 0);
    CHECK(ok.out.find("warning") == std::string::npos);
}
