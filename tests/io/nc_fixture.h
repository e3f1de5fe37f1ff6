// nc_fixture.h -- tiny helpers to write NetCDF fixtures with the netCDF-C API in tests.
#pragma once

#include <netcdf.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace lakecast::test {

inline void ncCheck(int status) {
    INFO("netCDF: " << nc_strerror(status));
    REQUIRE(status == NC_NOERR);
}

/// A per-test temporary directory, removed at the end.
struct TempDir {
    std::filesystem::path path;
    explicit TempDir(const std::string &name) {
        // The pid keeps concurrent test runs (other build dirs, ctest -j) apart.
        path = std::filesystem::temp_directory_path() /
               ("lakecast_test_io_" + name + "_" + std::to_string(::getpid()));
        std::filesystem::remove_all(path);
        std::filesystem::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
    std::string file(const std::string &name) const { return (path / name).string(); }
};

/// A NetCDF file being written; closed by close() or the destructor.
struct NcOut {
    int id = -1;
    explicit NcOut(const std::string &path, int mode = NC_NETCDF4 | NC_CLOBBER) {
        ncCheck(nc_create(path.c_str(), mode, &id));
    }
    ~NcOut() {
        if (id >= 0) nc_close(id);
    }
    int dim(const char *name, std::size_t len) {
        int d;
        ncCheck(nc_def_dim(id, name, len, &d));
        return d;
    }
    int var(const char *name, nc_type type, std::vector<int> dims) {
        int v;
        ncCheck(
            nc_def_var(id, name, type, int(dims.size()), dims.empty() ? nullptr : dims.data(), &v));
        return v;
    }
    void text(int var, const char *name, const std::string &value) {
        ncCheck(nc_put_att_text(id, var, name, value.size(), value.c_str()));
    }
    void att(int var, const char *name, nc_type type, std::vector<double> values) {
        ncCheck(nc_put_att_double(id, var, name, type, values.size(), values.data()));
    }
    /// The time coordinate variable on `dim` with CF `units`.
    int timeVar(int dim, const std::string &units) {
        const int v = var("time", NC_DOUBLE, {dim});
        text(v, "units", units);
        return v;
    }
    /// A CF sigma layer coordinate (`positive = up`) named `name` on `dim`.
    int sigmaVar(const char *name, int dim) {
        const int v = var(name, NC_DOUBLE, {dim});
        text(v, "standard_name", "ocean_sigma_coordinate");
        text(v, "positive", "up");
        return v;
    }
    /// A z-level coordinate in metres, positive down, named `name` on `dim`.
    int depthLevelsVar(const char *name, int dim) {
        const int v = var(name, NC_DOUBLE, {dim});
        text(v, "standard_name", "depth");
        text(v, "positive", "down");
        text(v, "units", "m");
        return v;
    }
    /// Projected x / y coordinate variables in metres on `dx` / `dy`; returns {y, x}.
    std::pair<int, int> projectedXY(int dy, int dx) {
        const int vy = var("y", NC_DOUBLE, {dy});
        text(vy, "standard_name", "projection_y_coordinate");
        text(vy, "units", "m");
        const int vx = var("x", NC_DOUBLE, {dx});
        text(vx, "standard_name", "projection_x_coordinate");
        text(vx, "units", "m");
        return {vy, vx};
    }
    void endDef() { ncCheck(nc_enddef(id)); }
    void put(int var, const std::vector<double> &values) {
        ncCheck(nc_put_var_double(id, var, values.data()));
    }
    void close() {
        ncCheck(nc_close(id));
        id = -1;
    }
};

}  // namespace lakecast::test
