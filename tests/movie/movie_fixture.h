// movie_fixture.h -- a small synthetic lake series for the movie tests, written with netCDF-C:
// a sigma grid with a bowl bathymetry and a blob that moves east over the time steps.
#pragma once

#include <netcdf.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/io/nc_fixture.h"

namespace lakecast::test {

/// Writes (time, sigma, y, x) 'chla' with a time axis in hours (steps `stepHours` apart),
/// projected x/y in metres (dx = dy = 100 m) and depth 'h' (a bowl, 1..4 m; land outside an
/// ellipse). The value field is a Gaussian blob whose centre moves east with t.
inline std::string writeMovieSeries(const std::string &path, int nx, int ny, int nk, int nt,
                                    double stepHours = 6.0) {
    int id = -1;
    ncCheck(nc_create(path.c_str(), NC_NETCDF4 | NC_CLOBBER, &id));
    int dT, dK, dY, dX;
    ncCheck(nc_def_dim(id, "time", NC_UNLIMITED, &dT));
    ncCheck(nc_def_dim(id, "sigma", std::size_t(nk), &dK));
    ncCheck(nc_def_dim(id, "y", std::size_t(ny), &dY));
    ncCheck(nc_def_dim(id, "x", std::size_t(nx), &dX));
    int vT, vK, vY, vX, vH, vC;
    ncCheck(nc_def_var(id, "time", NC_DOUBLE, 1, &dT, &vT));
    ncCheck(nc_put_att_text(id, vT, "units", 30, "hours since 2020-07-01 00:00:00"));
    ncCheck(nc_put_att_text(id, vT, "calendar", 8, "standard"));
    ncCheck(nc_put_att_text(id, vT, "standard_name", 4, "time"));
    ncCheck(nc_def_var(id, "sigma", NC_DOUBLE, 1, &dK, &vK));
    ncCheck(nc_put_att_text(id, vK, "standard_name", 22, "ocean_sigma_coordinate"));
    ncCheck(nc_put_att_text(id, vK, "positive", 2, "up"));
    ncCheck(nc_def_var(id, "y", NC_DOUBLE, 1, &dY, &vY));
    ncCheck(nc_put_att_text(id, vY, "units", 1, "m"));
    ncCheck(nc_put_att_text(id, vY, "standard_name", 23, "projection_y_coordinate"));
    ncCheck(nc_def_var(id, "x", NC_DOUBLE, 1, &dX, &vX));
    ncCheck(nc_put_att_text(id, vX, "units", 1, "m"));
    ncCheck(nc_put_att_text(id, vX, "standard_name", 23, "projection_x_coordinate"));
    int dimsH[2] = {dY, dX};
    ncCheck(nc_def_var(id, "h", NC_FLOAT, 2, dimsH, &vH));
    const float fill = -999.f;
    ncCheck(nc_put_att_float(id, vH, "_FillValue", NC_FLOAT, 1, &fill));
    ncCheck(nc_put_att_text(id, vH, "units", 1, "m"));
    ncCheck(nc_put_att_text(id, vH, "standard_name", 27, "sea_floor_depth_below_geoid"));
    int dimsC[4] = {dT, dK, dY, dX};
    ncCheck(nc_def_var(id, "chla", NC_FLOAT, 4, dimsC, &vC));
    ncCheck(nc_put_att_float(id, vC, "_FillValue", NC_FLOAT, 1, &fill));
    ncCheck(nc_put_att_text(id, vC, "units", 4, "ug/L"));
    ncCheck(nc_enddef(id));

    std::vector<double> xs(nx), ys(ny), sig(nk);
    for (int i = 0; i < nx; ++i) xs[i] = 500000.0 + 100.0 * i;
    for (int j = 0; j < ny; ++j) ys[j] = 3500000.0 + 100.0 * j;
    for (int k = 0; k < nk; ++k) sig[k] = -(k + 0.5) / nk;
    ncCheck(nc_put_var_double(id, vX, xs.data()));
    ncCheck(nc_put_var_double(id, vY, ys.data()));
    ncCheck(nc_put_var_double(id, vK, sig.data()));
    std::vector<float> h(std::size_t(nx) * ny);
    auto ellipse = [&](int i, int j) {
        const double u = (i + 0.5) / nx * 2 - 1, v = (j + 0.5) / ny * 2 - 1;
        return u * u + v * v;
    };
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const double r2 = ellipse(i, j);
            h[std::size_t(j) * nx + i] = r2 < 0.9 ? float(1.0 + 3.0 * (1.0 - r2 / 0.9)) : fill;
        }
    ncCheck(nc_put_var_float(id, vH, h.data()));
    std::vector<float> step(std::size_t(nx) * ny * nk);
    for (int t = 0; t < nt; ++t) {
        const double hours = stepHours * t;
        std::size_t s0 = std::size_t(t), one = 1;
        ncCheck(nc_put_vara_double(id, vT, &s0, &one, &hours));
        const double cx = 0.2 + 0.6 * (nt > 1 ? double(t) / (nt - 1) : 0.0);
        for (int k = 0; k < nk; ++k)
            for (int j = 0; j < ny; ++j)
                for (int i = 0; i < nx; ++i) {
                    const std::size_t n = (std::size_t(k) * ny + j) * nx + i;
                    if (ellipse(i, j) >= 0.9) {
                        step[n] = fill;
                        continue;
                    }
                    const double u = (i + 0.5) / nx - cx, v = (j + 0.5) / ny - 0.5;
                    step[n] = float(10.0 + 20.0 * std::exp(-(u * u + v * v) / 0.02) - 1.0 * k);
                }
        std::size_t start[4] = {std::size_t(t), 0, 0, 0};
        std::size_t count[4] = {1, std::size_t(nk), std::size_t(ny), std::size_t(nx)};
        ncCheck(nc_put_vara_float(id, vC, start, count, step.data()));
    }
    ncCheck(nc_close(id));
    return path;
}

}  // namespace lakecast::test
