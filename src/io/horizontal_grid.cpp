// horizontal_grid.cpp -- x/y, lon/lat and curvilinear grids; the CRS (GDAL/OSR inside).
#include "src/io/horizontal_grid.h"

#include <cpl_conv.h>
#include <ogr_srs_api.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "geometry/error.h"
#include "geometry/math_constants.h"
#include "src/io/cf_roles.h"
#include "src/io/grid_columns.h"

namespace lakecast {
namespace {

constexpr double kEarthRadius = 6371008.8;  // mean Earth radius (m), local equirectangular

/// Mean spacing of a 1D coordinate (times scale, metres), checking that it is finite and
/// strictly monotonic; flip = decreasing.
double spacing(const NcFile &f, const NcVar &var, const std::vector<double> &c, double scale,
               bool &flip, std::vector<std::string> &notes) {
    const std::size_t n = c.size();
    for (std::size_t i = 0; i < n; ++i)
        if (!std::isfinite(c[i]))
            throw Error(f.where(var.name) + ": expected finite coordinate values, found " +
                        (std::isnan(c[i]) ? std::string("fill/NaN") : fmtNum(c[i])) + " at index " +
                        std::to_string(i));
    if (n < 2) return 1.0;
    const double d = (c[n - 1] - c[0]) / double(n - 1) * scale;
    flip = d < 0;
    for (std::size_t i = 1; i < n; ++i)
        if (!(flip ? c[i] < c[i - 1] : c[i] > c[i - 1]))
            throw Error(f.where(var.name) + ": expected strictly " +
                        (flip ? "decreasing" : "increasing") + " coordinate values, found " +
                        (c[i] == c[i - 1] ? "a duplicate: " : "") + var.name + "[" +
                        std::to_string(i) + "] = " + fmtNum(c[i]) + " after " + var.name + "[" +
                        std::to_string(i - 1) + "] = " + fmtNum(c[i - 1]));
    double worst = 0;
    for (std::size_t i = 1; i < n; ++i)
        worst = std::max(worst, std::abs((c[i] - c[i - 1]) * scale - d));
    if (worst > 0.01 * std::abs(d))
        notes.push_back("coordinate '" + var.name + "' is not evenly spaced (deviation up to " +
                        fmtNum(worst) + " m); using the mean spacing " + fmtNum(std::abs(d)) +
                        " m");
    return std::abs(d);
}

void centre(HorizontalGrid &h) {
    h.x0 = float(-0.5 * (h.nx - 1) * double(h.dx));
    h.y0 = float(-0.5 * (h.ny - 1) * double(h.dy));
}

void setLocalEquirectangular(HorizontalGrid &h, double lon0, double lat0) {
    char proj[256];
    std::snprintf(proj, sizeof proj,
                  "+proj=eqc +lat_ts=%.8f +lat_0=%.8f +lon_0=%.8f +x_0=0 +y_0=0 +R=%.1f "
                  "+units=m +no_defs",
                  lat0, lat0, lon0, kEarthRadius);
    OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
    char *wkt = nullptr;
    if (OSRImportFromProj4(srs, proj) == OGRERR_NONE && OSRExportToWkt(srs, &wkt) == OGRERR_NONE &&
        wkt)
        h.crsWkt = wkt;
    else
        h.crsWkt = proj;
    if (wkt) CPLFree(wkt);
    OSRDestroySpatialReference(srs);
    h.crsName = "local equirectangular about lon " + fmtNum(lon0) + ", lat " + fmtNum(lat0);
    h.originX = h.originY = 0.0;
}

bool degenerate(const std::vector<float> &v) {
    float lo = INFINITY, hi = -INFINITY;
    for (float x : v)
        if (std::isfinite(x)) {
            lo = std::min(lo, x);
            hi = std::max(hi, x);
        }
    return !(hi > lo);
}

/// lon, lat in grid order (no flips).
void curvilinear(const NcFile &f, HorizontalGrid &h, const std::vector<float> &lon,
                 const std::vector<float> &lat, const std::string &lonName,
                 const std::string &latName) {
    const int nx = h.nx, ny = h.ny;
    const auto col = [&](int i, int j) { return std::size_t(j) * nx + i; };
    double lon0 = 0, lat0 = 0;
    std::size_t n = 0;
    for (std::size_t c = 0; c < lon.size(); ++c)
        if (std::isfinite(lon[c]) && std::isfinite(lat[c])) {
            lon0 += lon[c];
            lat0 += lat[c];
            ++n;
        }
    if (n == 0) throw Error(f.where(lonName) + ": no valid longitude values");
    lon0 /= double(n);
    lat0 /= double(n);
    const double k = kPi / 180.0 * kEarthRadius, cl = std::cos(lat0 * kPi / 180.0);
    const auto px = [&](int i, int j) { return (lon[col(i, j)] - lon0) * k * cl; };
    const auto py = [&](int i, int j) { return (lat[col(i, j)] - lat0) * k; };
    double sxi = 0, sxj = 0, ax = 0, ay = 0, bx = 0, by = 0;
    int cxn = 0, cyn = 0;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i + 1 < nx; ++i) {
            const double ex = px(i + 1, j) - px(i, j), ey = py(i + 1, j) - py(i, j);
            sxi += std::hypot(ex, ey);
            ax += ex;
            ay += ey;
            ++cxn;
        }
    for (int j = 0; j + 1 < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const double ex = px(i, j + 1) - px(i, j), ey = py(i, j + 1) - py(i, j);
            sxj += std::hypot(ex, ey);
            bx += ex;
            by += ey;
            ++cyn;
        }
    double dx = cxn ? sxi / cxn : 1.0, dy = cyn ? sxj / cyn : 1.0;
    if (!(dx > 0) || !std::isfinite(dx) || !(dy > 0) || !std::isfinite(dy)) {
        h.notes.push_back("lon/lat '" + lonName + "'/'" + latName +
                          "' give no usable spacing: unit spacing (1 m) assumed");
        dx = dx > 0 && std::isfinite(dx) ? dx : 1.0;
        dy = dy > 0 && std::isfinite(dy) ? dy : 1.0;
    }
    const double angle = std::atan2(ay, ax) * 180.0 / kPi;
    // Is the j direction to the left of the i direction (counter-clockwise)?
    h.flipY = ax * by - ay * bx < 0;
    h.dx = float(dx);
    h.dy = float(dy);
    h.x0 = float(-0.5 * (nx - 1) * dx);
    h.y0 = float(-0.5 * (ny - 1) * dy);
    setLocalEquirectangular(h, lon0, lat0);
    h.curvilinear = true;
    h.description = "curvilinear 2D lon/lat ('" + lonName + "', '" + latName + "')";
    h.notes.push_back(
        "curvilinear lon/lat grid approximated by a regular grid of mean spacing dx = " +
        fmtNum(dx) + " m, dy = " + fmtNum(dy) + " m (local equirectangular projection about lon " +
        fmtNum(lon0) + ", lat " + fmtNum(lat0) + "); the grid's x axis runs " + fmtNum(angle) +
        " deg from east, drawn as if it ran east; cell sizes that vary are not represented");
}

/// 1D x/y (metres) or lon/lat coordinates; false if the coordinates are not usable.
bool fromCoordinates(const NcFile &f, HorizontalGrid &h, const NcVar &cx, const NcVar &cy) {
    const std::string ux = f.attText(cx, "units"), uy = f.attText(cy, "units");
    const double mx = metresPerUnit(ux), my = metresPerUnit(uy);
    if (mx > 0 && my > 0) {
        const auto xs = f.readAll(cx), ys = f.readAll(cy);
        const double dx = spacing(f, cx, xs, mx, h.flipX, h.notes);
        const double dy = spacing(f, cy, ys, my, h.flipY, h.notes);
        h.dx = float(dx);
        h.dy = float(dy);
        h.originX = 0.5 * (xs.front() + xs.back()) * mx;
        h.originY = 0.5 * (ys.front() + ys.back()) * my;
        h.x0 = float(-0.5 * (h.nx - 1) * dx);
        h.y0 = float(-0.5 * (h.ny - 1) * dy);
        h.description = "projected x/y ('" + cx.name + "', '" + cy.name + "', " +
                        (mx == 1.0 ? "m" : "km") + ")";
        return true;
    }
    if (isDegreesEast(ux) || isDegreesNorth(uy) || f.attLower(cx, "standard_name") == "longitude") {
        // Regular lon/lat: local equirectangular about the grid centre.
        const auto xs = f.readAll(cx), ys = f.readAll(cy);
        const double lon0 = 0.5 * (xs.front() + xs.back());
        const double lat0 = 0.5 * (ys.front() + ys.back());
        const double k = kPi / 180.0 * kEarthRadius;
        h.dx = float(spacing(f, cx, xs, k * std::cos(lat0 * kPi / 180.0), h.flipX, h.notes));
        h.dy = float(spacing(f, cy, ys, k, h.flipY, h.notes));
        centre(h);
        setLocalEquirectangular(h, lon0, lat0);
        h.geographic = true;
        h.description = "regular lon/lat ('" + cx.name + "', '" + cy.name + "', degrees)";
        h.notes.push_back(
            "lon/lat degrees converted to metres with a local equirectangular projection about "
            "lon " +
            fmtNum(lon0) + ", lat " + fmtNum(lat0) + " (approximation)");
        return true;
    }
    return false;
}

/// The CRS named by the field's grid_mapping (crs_wkt, spatial_ref or epsg_code).
void gridMappingCrs(const NcFile &f, const NcVar &field, HorizontalGrid &h) {
    const std::string gm = f.attText(field, "grid_mapping");
    if (gm.empty()) return;
    // "crs" or the CF-1.7 extended form "crs: x y"
    const std::string name = gm.substr(0, gm.find_first_of(": "));
    const NcVar *v = f.find(name);
    if (!v) {
        h.notes.push_back("grid_mapping variable '" + name + "' not found");
        return;
    }
    std::string wkt = f.attText(*v, "crs_wkt");
    if (wkt.empty()) wkt = f.attText(*v, "spatial_ref");
    const std::string epsgAtt = f.attAsText(*v, "epsg_code");
    const std::string epsg =
        epsgAtt.empty() || epsgAtt.find(':') != std::string::npos ? epsgAtt : "EPSG:" + epsgAtt;
    if (wkt.empty()) wkt = epsg;
    if (wkt.empty()) {
        h.notes.push_back("grid_mapping '" + name + "' (" + f.attText(*v, "grid_mapping_name") +
                          ") has no crs_wkt, spatial_ref or epsg_code: CRS unknown");
        return;
    }
    h.crsWkt = wkt;
    const auto q = wkt.find('"');
    if (q != std::string::npos) {
        const auto e = wkt.find('"', q + 1);
        h.crsName = wkt.substr(q + 1, e - q - 1);
    } else {
        h.crsName = wkt;
    }
    if (!epsg.empty() && h.crsName != epsg) h.crsName += " (" + epsg + ")";
}

}  // namespace

HorizontalGrid horizontalGrid(const NcFile &f, const NcVar &field, const std::string &yDim,
                              const std::string &xDim, int ny, int nx) {
    HorizontalGrid h;
    h.nx = nx;
    h.ny = ny;
    const NcVar *cx = f.coordinateOf(xDim);
    const NcVar *cy = f.coordinateOf(yDim);
    bool done = cx && cy && fromCoordinates(f, h, *cx, *cy);
    if (!done) {
        ColumnFrame frame{&f, yDim, xDim, nx, ny, false, false};
        // 2D lon/lat (curvilinear), from the `coordinates` attribute or common names.
        const NcVar *lon = nullptr, *lat = nullptr;
        std::istringstream coords(f.attText(field, "coordinates"));
        std::vector<std::string> candidates;
        for (std::string w; coords >> w;) candidates.push_back(w);
        for (const char *n : kLonLatNames) candidates.push_back(n);
        for (const auto &c : candidates) {
            const NcVar *v = f.find(c);
            if (!v || v->dims.size() != 2) continue;
            const bool onGrid = (v->dims[0] == yDim && v->dims[1] == xDim) ||
                                (v->dims[1] == yDim && v->dims[0] == xDim);
            if (!onGrid) continue;
            const std::string sn = f.attLower(*v, "standard_name");
            const std::string u = f.attText(*v, "units");
            const std::string ln = lowerCase(v->name);
            if (!lon && (sn == "longitude" || isDegreesEast(u) || startsWith(ln, "lon")))
                lon = v;
            else if (!lat && (sn == "latitude" || isDegreesNorth(u) || startsWith(ln, "lat")))
                lat = v;
        }
        if (lon && lat) {
            const auto lo = frame.read(*lon), la = frame.read(*lat);
            if (!degenerate(lo) && !degenerate(la)) {
                curvilinear(f, h, lo, la, lon->name, lat->name);
                done = true;
            } else {
                h.notes.push_back("'" + lon->name + "'/'" + lat->name +
                                  "' are constant (cut from a larger grid?): not usable");
            }
        }
        // Staggered fields (ROMS u/v): fall back to the rho-point lon/lat.
        const NcVar *lr = f.find("lon_rho"), *ar = f.find("lat_rho");
        if (!done && lr && ar && lr != lon) {
            std::vector<float> lo, la;
            std::string how;
            if (frame.readStaggered(*lr, lo, how) && frame.readStaggered(*ar, la, how) &&
                !degenerate(lo) && !degenerate(la)) {
                h.notes.push_back("horizontal positions from 'lon_rho'/'lat_rho', " + how);
                curvilinear(f, h, lo, la, lr->name, ar->name);
                done = true;
            }
        }
    }
    if (!done) {
        h.dx = h.dy = 1.f;
        centre(h);
        h.description = "no horizontal coordinates (grid indices)";
        h.notes.push_back("no x/y or lon/lat coordinates found: unit spacing (1 m) assumed");
    }
    gridMappingCrs(f, field, h);
    return h;
}

}  // namespace lakecast
