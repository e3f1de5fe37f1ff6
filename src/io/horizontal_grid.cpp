// horizontal_grid.cpp -- x/y, lon/lat and curvilinear grids; the CRS (GDAL/OSR inside).
#include "src/io/horizontal_grid.h"

#include <cpl_conv.h>
#include <ogr_srs_api.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "geometry/error.h"
#include "geometry/math_constants.h"
#include "src/io/cf_roles.h"
#include "src/io/crs.h"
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
    h.crsWkt = localEquirectangularWkt(lon0, lat0);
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

/// The mean of the finite values (NaN when there is none).
double finiteMean(const std::vector<double> &values) {
    double sum = 0;
    std::size_t n = 0;
    for (double v : values)
        if (std::isfinite(v)) {
            sum += v;
            ++n;
        }
    return n ? sum / double(n) : NAN;
}

/// Longitudes continuous across the antimeridian / 0-360 seam, centred on (-180, 180]:
/// true if any value changed (a note for `info`).
bool unwrapLongitudes(std::vector<double> &lon) {
    double ref = NAN;
    for (double v : lon)
        if (std::isfinite(v)) {
            ref = v;
            break;
        }
    if (!std::isfinite(ref)) return false;
    bool changed = false;
    for (double &v : lon) {
        if (!std::isfinite(v)) continue;
        const double w = v - 360.0 * std::round((v - ref) / 360.0);
        changed |= w != v;
        v = w;
    }
    const double shift = 360.0 * std::round(finiteMean(lon) / 360.0);
    if (shift != 0.0) {
        for (double &v : lon) v -= shift;
        changed = true;
    }
    return changed;
}

/// Below this rotation (degrees) a curvilinear grid keeps the north-up local frame.
constexpr double kMinRotationDeg = 0.5;

/// lon/lat (degrees) of every cell -> x/y in the CRS `wkt` (false if OSR fails).
bool projectLonLat(const std::vector<float> &lon, const std::vector<float> &lat,
                   const std::string &wkt, std::vector<double> &x, std::vector<double> &y) {
    OGRSpatialReferenceH src = OSRNewSpatialReference(nullptr);
    OGRSpatialReferenceH dst = OSRNewSpatialReference(nullptr);
    OSRSetAxisMappingStrategy(src, OAMS_TRADITIONAL_GIS_ORDER);
    OSRSetAxisMappingStrategy(dst, OAMS_TRADITIONAL_GIS_ORDER);
    char proj[160];
    std::snprintf(proj, sizeof proj, "+proj=longlat +R=%.1f +no_defs", kEarthRadius);
    bool ok = OSRImportFromProj4(src, proj) == OGRERR_NONE;
    if (ok) {
        if (wkt.size() > 0 && wkt[0] == '+')
            ok = OSRImportFromProj4(dst, wkt.c_str()) == OGRERR_NONE;
        else {
            char *w = const_cast<char *>(wkt.c_str());
            ok = OSRImportFromWkt(dst, &w) == OGRERR_NONE;
        }
    }
    OGRCoordinateTransformationH ct = ok ? OCTNewCoordinateTransformation(src, dst) : nullptr;
    ok = ct != nullptr;
    if (ok) {
        x.assign(lon.begin(), lon.end());
        y.assign(lat.begin(), lat.end());
        std::vector<int> success(x.size(), 0);
        OCTTransformEx(ct, int(x.size()), x.data(), y.data(), nullptr, success.data());
        for (std::size_t c = 0; c < x.size(); ++c)
            if (!success[c] || !std::isfinite(x[c]) || !std::isfinite(y[c]))
                x[c] = y[c] = std::numeric_limits<double>::quiet_NaN();
    }
    if (ct) OCTDestroyCoordinateTransformation(ct);
    OSRDestroySpatialReference(src);
    OSRDestroySpatialReference(dst);
    return ok;
}

/// The largest distance (m) between a cell's lon/lat, projected into `wkt`, and its centre
/// on the regular grid h (grid order: h.flipY reverses j). angleOut: the direction of the
/// grid's x axis in that CRS (degrees from its +x), when given. Sets h.originX/Y to the mean
/// of the projected centres (the best-fitting regular grid's centre).
double regularFitError(HorizontalGrid &h, const std::vector<float> &lon,
                       const std::vector<float> &lat, const std::string &wkt, double *angleOut) {
    std::vector<double> x, y;
    if (!projectLonLat(lon, lat, wkt, x, y)) return std::numeric_limits<double>::infinity();
    const int nx = h.nx, ny = h.ny;
    double mx = 0, my = 0, ax = 0, ay = 0;
    std::size_t n = 0;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const std::size_t c = std::size_t(j) * nx + i;
            if (!std::isfinite(x[c])) continue;
            mx += x[c];
            my += y[c];
            ++n;
            if (i + 1 < nx && std::isfinite(x[c + 1])) {
                ax += x[c + 1] - x[c];
                ay += y[c + 1] - y[c];
            }
        }
    if (n == 0) return std::numeric_limits<double>::infinity();
    mx /= double(n);
    my /= double(n);
    if (angleOut) *angleOut = std::atan2(ay, ax) * 180.0 / kPi;
    double worst = 0;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const std::size_t c = std::size_t(j) * nx + i;
            if (!std::isfinite(x[c])) continue;
            const int gj = h.flipY ? ny - 1 - j : j;
            const double gx = mx + h.x0 + i * double(h.dx), gy = my + h.y0 + gj * double(h.dy);
            worst = std::max(worst, std::hypot(x[c] - gx, y[c] - gy));
        }
    h.originX = mx;
    h.originY = my;
    return worst;
}

/// The WKT of a PROJ string ("" when OSR cannot read it).
std::string wktFromProj(const char *proj) {
    OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
    char *wkt = nullptr;
    std::string text;
    if (OSRImportFromProj4(srs, proj) == OGRERR_NONE && OSRExportToWkt(srs, &wkt) == OGRERR_NONE &&
        wkt)
        text = wkt;
    if (wkt) CPLFree(wkt);
    OSRDestroySpatialReference(srs);
    return text;
}

/// A lake-local frame whose x axis runs along a grid rotated `angle` degrees from east:
/// Hotine oblique Mercator (scale 1 on its centre line) about (lon0, lat0). PROJ's sense
/// of the azimuth depends on its sign, so both candidates are tried and the one in which
/// the grid's x axis runs along +x (within 0.1 deg) is kept. False: none fits.
bool rotatedFrame(HorizontalGrid &h, const std::vector<float> &lon, const std::vector<float> &lat,
                  double lon0, double lat0, double angle) {
    for (const double alpha : {-angle, angle, 180.0 - angle, angle - 180.0}) {
        char proj[320];
        std::snprintf(proj, sizeof proj,
                      "+proj=omerc +lat_0=%.8f +lonc=%.8f +alpha=%.8f +gamma=0 +k_0=1 +x_0=0 "
                      "+y_0=0 +R=%.1f +units=m +no_defs",
                      lat0, lon0, alpha, kEarthRadius);
        const std::string text = wktFromProj(proj);
        if (text.empty()) continue;
        HorizontalGrid trial = h;
        double residual = 0;
        const double err = regularFitError(trial, lon, lat, text, &residual);
        if (!std::isfinite(err) || std::abs(residual) > 0.1) continue;
        trial.fitError = err;
        trial.crsWkt = text;
        trial.crsName = "oblique Mercator about lon " + fmtNum(lon0) + ", lat " + fmtNum(lat0) +
                        ", x along the grid (rotated " + fmtNum(angle) + " deg from east)";
        trial.rotationDeg = angle;
        h = trial;
        return true;
    }
    return false;
}

/// ROMS `angle` (angle between the XI axis and east, radians) compared with the direction
/// the lon/lat give; "" when the file has none on the grid.
std::string romsAngleNote(const NcFile &f, const HorizontalGrid &h) {
    const NcVar *a = f.find("angle");
    if (!a || a->dims.size() != 2 || a->shape[0] * a->shape[1] != std::size_t(h.nx) * h.ny)
        return "";
    const double mean = finiteMean(f.readAll(*a));
    if (!std::isfinite(mean)) return "";
    const std::string u = lowerCase(f.attText(*a, "units"));
    const double deg = mean * (startsWith(u, "deg") ? 1.0 : 180.0 / kPi);
    return " (the file's '" + a->name + "' says " + fmtNum(deg) + " deg on average)";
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
    h.curvilinear = true;
    h.description = "curvilinear 2D lon/lat ('" + lonName + "', '" + latName + "')";
    const std::string angleNote = romsAngleNote(f, h);
    if (std::abs(angle) >= kMinRotationDeg && rotatedFrame(h, lon, lat, lon0, lat0, angle)) {
        h.notes.push_back(
            "curvilinear lon/lat grid rotated " + fmtNum(angle) +
            " deg from east: the lake-local frame is an oblique Mercator projection about lon " +
            fmtNum(lon0) + ", lat " + fmtNum(lat0) +
            " whose x axis runs along the grid's x axis (shorelines and rasters are "
            "reprojected into it, so +y is not north); cells drawn as a regular grid of mean "
            "spacing dx = " +
            fmtNum(h.dx) + " m, dy = " + fmtNum(h.dy) + " m, cell centres within " +
            fmtNum(h.fitError) + " m of their lon/lat" + angleNote);
        return;
    }
    setLocalEquirectangular(h, lon0, lat0);
    h.fitError = regularFitError(h, lon, lat, h.crsWkt, nullptr);
    h.notes.push_back(
        "curvilinear lon/lat grid approximated by a regular grid of mean spacing dx = " +
        fmtNum(dx) + " m, dy = " + fmtNum(dy) + " m (local equirectangular projection about lon " +
        fmtNum(lon0) + ", lat " + fmtNum(lat0) + "); the grid's x axis runs " + fmtNum(angle) +
        " deg from east" + (std::abs(angle) >= kMinRotationDeg ? ", drawn as if it ran east" : "") +
        "; cell centres within " + fmtNum(h.fitError) + " m of their lon/lat" + angleNote);
}

/// 2-D x/y in metres on the grid (ROMS x_rho/y_rho on a Cartesian grid, spherical = 0):
/// a regular grid of the mean spacing; rotated grids keep their own axes (no CRS then).
bool cartesian2d(const NcFile &f, HorizontalGrid &h, const ColumnFrame &frame, const NcVar &field) {
    std::istringstream coords(f.attText(field, "coordinates"));
    std::vector<std::string> names;
    for (std::string w; coords >> w;) names.push_back(w);
    names.push_back("x_rho");
    names.push_back("y_rho");
    const NcVar *vx = nullptr, *vy = nullptr;
    for (const auto &n : names) {
        const NcVar *v = f.find(n);
        if (!v || v->dims.size() != 2 || !frame.onGrid(*v)) continue;
        const std::string u = f.attText(*v, "units"), sn = f.attLower(*v, "standard_name");
        const std::string ln = lowerCase(v->name);
        if (!(metresPerUnit(u) > 0 || startsWith(ln, "x_") || startsWith(ln, "y_"))) continue;
        if (!vx && (sn == "projection_x_coordinate" || startsWith(ln, "x")))
            vx = v;
        else if (!vy && (sn == "projection_y_coordinate" || startsWith(ln, "y")))
            vy = v;
    }
    if (!vx || !vy) return false;
    const double m =
        metresPerUnit(f.attText(*vx, "units")) > 0 ? metresPerUnit(f.attText(*vx, "units")) : 1.0;
    const auto xs = frame.read(*vx), ys = frame.read(*vy);
    if (degenerate(xs) || degenerate(ys)) return false;
    const int nx = h.nx, ny = h.ny;
    const auto at = [&](int i, int j) { return std::size_t(j) * nx + i; };
    double ax = 0, ay = 0, bx = 0, by = 0, li = 0, lj = 0, mx = 0, my = 0;
    int ni = 0, nj = 0;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            mx += xs[at(i, j)] * m;
            my += ys[at(i, j)] * m;
            if (i + 1 < nx) {
                const double ex = (xs[at(i + 1, j)] - xs[at(i, j)]) * m,
                             ey = (ys[at(i + 1, j)] - ys[at(i, j)]) * m;
                ax += ex;
                ay += ey;
                li += std::hypot(ex, ey);
                ++ni;
            }
            if (j + 1 < ny) {
                const double ex = (xs[at(i, j + 1)] - xs[at(i, j)]) * m,
                             ey = (ys[at(i, j + 1)] - ys[at(i, j)]) * m;
                bx += ex;
                by += ey;
                lj += std::hypot(ex, ey);
                ++nj;
            }
        }
    mx /= double(nx) * ny;
    my /= double(nx) * ny;
    const double dx = ni ? li / ni : 1.0, dy = nj ? lj / nj : 1.0;
    if (!(dx > 0) || !(dy > 0) || !std::isfinite(dx) || !std::isfinite(dy)) return false;
    double angle = ni ? std::atan2(ay, ax) : 0.0;
    if (!ni && nj) angle = std::atan2(by, bx) - kPi / 2;
    h.flipY = ax * by - ay * bx < 0;
    h.dx = float(dx);
    h.dy = float(dy);
    centre(h);
    const double deg = angle * 180.0 / kPi;
    const bool rotated = std::abs(deg) >= kMinRotationDeg;
    // Fit: each centre in the grid's own axes against its regular position.
    const double c = std::cos(angle), sn = std::sin(angle);
    double worst = 0;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const double px = xs[at(i, j)] * m - mx, py = ys[at(i, j)] * m - my;
            const double u = rotated ? c * px + sn * py : px, v = rotated ? -sn * px + c * py : py;
            const int gj = h.flipY ? ny - 1 - j : j;
            worst = std::max(worst, std::hypot(u - (h.x0 + i * dx), v - (h.y0 + gj * dy)));
        }
    h.fitError = worst;
    h.description = "curvilinear 2D x/y ('" + vx->name + "', '" + vy->name + "', m)";
    if (rotated) {
        h.rotationDeg = deg;
        h.originX = h.originY = 0.0;
        h.notes.push_back("2D x/y grid rotated " + fmtNum(deg) +
                          " deg from the x axis of its coordinates: drawn in its own axes (x along "
                          "the grid, no CRS: shorelines and rasters in a CRS cannot be placed "
                          "on it); mean spacing dx = " +
                          fmtNum(dx) + " m, dy = " + fmtNum(dy) + " m, cell centres within " +
                          fmtNum(worst) + " m of their x/y" + romsAngleNote(f, h));
    } else {
        h.originX = mx;
        h.originY = my;
        h.notes.push_back("2D x/y '" + vx->name + "'/'" + vy->name +
                          "' drawn as a regular grid of mean spacing dx = " + fmtNum(dx) +
                          " m, dy = " + fmtNum(dy) + " m (cell centres within " + fmtNum(worst) +
                          " m of their x/y)");
    }
    return true;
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
        auto xs = f.readAll(cx);
        const auto ys = f.readAll(cy);
        if (unwrapLongitudes(xs))
            h.notes.push_back("longitudes '" + cx.name + "' (" + fmtNum(f.readAll(cx).front()) +
                              " .. " + fmtNum(f.readAll(cx).back()) + ") read as " +
                              fmtNum(xs.front()) + " .. " + fmtNum(xs.back()) +
                              " (0-360 or across the antimeridian)");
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

}  // namespace

std::string namedUnsupportedMesh(const NcFile &f) {
    const auto dimLength = [&](const char *name) -> long {
        for (const NcDim &d : f.dimensions())
            if (d.name == name) return long(d.length);
        return -1;
    };
    const long cells = dimLength("nCells");
    if (cells >= 0 && (f.find("lonCell") || f.find("latCell") || f.find("verticesOnCell") ||
                       f.find("cellsOnCell")))
        return "an MPAS unstructured Voronoi (hexagonal) mesh: 'nCells' = " +
               std::to_string(cells) + " cells, positions 'lonCell'/'latCell'";
    const NcVar *clon = f.find("clon");
    if (clon && f.find("clat") && clon->dims.size() == 1) {
        const long n = long(clon->shape[0]);
        return "an ICON unstructured triangular mesh: '" + clon->dims[0] +
               "' = " + std::to_string(n) + " cells, positions 'clon'/'clat'";
    }
    return {};
}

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
            auto lo = frame.read(*lon);
            const auto la = frame.read(*lat);
            std::vector<double> lod(lo.begin(), lo.end());
            if (unwrapLongitudes(lod)) {
                lo.assign(lod.begin(), lod.end());
                h.notes.push_back("longitudes '" + lon->name +
                                  "' shifted by multiples of 360 deg into one range about " +
                                  fmtNum(lod.front()) + " (0-360 or across the antimeridian)");
            }
            if (!degenerate(lo) && !degenerate(la)) {
                curvilinear(f, h, lo, la, lon->name, lat->name);
                done = true;
            } else {
                h.notes.push_back("'" + lon->name + "'/'" + lat->name +
                                  "' are constant (cut from a larger grid?): not usable");
            }
        }
        // ROMS Cartesian grids (spherical = 0): 2-D x_rho/y_rho in metres.
        const NcVar *sph = f.find("spherical");
        const bool cartesianRoms =
            sph && sph->dims.empty() && ncIsNumeric(sph->type) && f.readScalar(*sph) == 0.0;
        if (!done && (cartesianRoms || !(lon && lat))) done = cartesian2d(f, h, frame, field);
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
    const FileCrs crs = fileCrs(f, field, h.geographic || h.curvilinear);
    h.fileCrsName = crs.name;
    h.crsSource = crs.source;
    h.notes.insert(h.notes.end(), crs.notes.begin(), crs.notes.end());
    if (!crs.wkt.empty() && !h.geographic && !h.curvilinear && h.rotationDeg == 0.0) {
        // Projected x/y: lake-local metres are in the file's CRS. (Lon/lat grids keep their
        // local equirectangular frame; the file's geographic CRS is reported only.)
        h.crsWkt = crs.wkt;
        h.crsName = crs.name;
        if (crs.geographic)
            h.notes.push_back("the CRS (" + crs.name +
                              ") is geographic but the coordinates are in metres: CRS ignored "
                              "for reprojection");
        if (crs.geographic) h.crsWkt.clear();
    }
    return h;
}

std::string localEquirectangularWkt(double lon0, double lat0) {
    char proj[256];
    std::snprintf(proj, sizeof proj,
                  "+proj=eqc +lat_ts=%.8f +lat_0=%.8f +lon_0=%.8f +x_0=0 +y_0=0 +R=%.1f "
                  "+units=m +no_defs",
                  lat0, lat0, lon0, kEarthRadius);
    const std::string wkt = wktFromProj(proj);
    return wkt.empty() ? std::string(proj) : wkt;
}

}  // namespace lakecast
