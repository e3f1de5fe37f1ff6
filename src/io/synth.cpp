// synth.cpp -- the embedded demo lake: the real Chao Hu outline (Natural Earth, CC0) with a
// synthetic bathymetry and a synthetic chlorophyll-a series, written as CF NetCDF-4.
#include "src/io/synth.h"

#include <cpl_conv.h>
#include <gdal.h>
#include <netcdf.h>
#include <ogr_api.h>
#include <ogr_srs_api.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <vector>

#include "geometry/atomic_file.h"
#include "geometry/error.h"
#include "geometry/math_constants.h"
#include "src/app_paths.h"
#include "src/io/gis.h"

namespace lakecast {
namespace {

namespace fs = std::filesystem;
constexpr float kFill = -999.f;
const char *kNaturalEarthLakes = "/work/shared/realdata/natural-earth-lakes/ne_10m_lakes.json";

struct Ring {
    std::vector<double> x, y;  // closed or open; treated as closed
};
struct Polygon {
    std::vector<Ring> rings;  // [0] outer, then holes
};

/// splitmix64: a tiny, fully specified generator (same numbers on every platform).
struct SplitMix64 {
    std::uint64_t s;
    std::uint64_t next() {
        std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double uniform() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }  // [0,1)
};

/// Smooth noise: a sum of plane waves with random directions, wavelengths and phases,
/// drifting slowly in time. Zero mean, standard deviation ~1.
struct SmoothNoise {
    struct Wave {
        double kx, ky, phase, omega;
    };
    std::vector<Wave> waves;
    SmoothNoise(SplitMix64 &rng, int count, double minWavelength, double maxWavelength) {
        for (int w = 0; w < count; ++w) {
            const double dir = 2.0 * kPi * rng.uniform();
            const double lambda = minWavelength + (maxWavelength - minWavelength) * rng.uniform();
            const double k = 2.0 * kPi / lambda;
            waves.push_back({k * std::cos(dir), k * std::sin(dir), 2.0 * kPi * rng.uniform(),
                             0.6 * (rng.uniform() - 0.5)});
        }
    }
    double operator()(double x, double y, double t = 0.0) const {
        double s = 0;
        for (const auto &w : waves) s += std::cos(w.kx * x + w.ky * y + w.phase + w.omega * t);
        return s * std::sqrt(2.0 / double(waves.size()));
    }
};

bool insidePolygon(const Polygon &p, double x, double y) {
    bool in = false;
    for (const auto &r : p.rings) {
        const std::size_t n = r.x.size();
        for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
            if ((r.y[i] > y) != (r.y[j] > y) &&
                x < (r.x[j] - r.x[i]) * (y - r.y[i]) / (r.y[j] - r.y[i]) + r.x[i])
                in = !in;
        }
    }
    return in;
}

double distanceToBoundary(const std::vector<Polygon> &ps, double x, double y) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto &p : ps)
        for (const auto &r : p.rings) {
            const std::size_t n = r.x.size();
            for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
                const double ax = r.x[j], ay = r.y[j], bx = r.x[i], by = r.y[i];
                const double vx = bx - ax, vy = by - ay;
                const double l2 = vx * vx + vy * vy;
                double t = l2 > 0 ? ((x - ax) * vx + (y - ay) * vy) / l2 : 0.0;
                t = std::clamp(t, 0.0, 1.0);
                best = std::min(best, std::hypot(x - (ax + t * vx), y - (ay + t * vy)));
            }
        }
    return best;
}

std::string shortest(double v) {
    char buf[64];
    const auto res = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, res.ptr);
}

std::string jsonEscape(const std::string &s) {
    std::string r;
    for (char c : s) {
        if (c == '"' || c == '\\') r += '\\';
        r += c;
    }
    return r;
}

struct Outline {
    std::vector<Polygon> lonLat;
    std::string name, nameAlt, featurecla;
};

Outline readOutline(const std::string &path, const std::string &featureName) {
    if (!fs::exists(path))
        throw Error("'" + path +
                    "': outline source not found (expected a GeoJSON/shapefile with "
                    "a feature named '" +
                    featureName + "'; use --outline)");
    GDALAllRegister();
    GDALDatasetH ds =
        GDALOpenEx(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr);
    if (!ds) throw Error("'" + path + "': not a vector dataset GDAL/OGR can read");
    Outline out;
    bool found = false;
    for (int li = 0; li < GDALDatasetGetLayerCount(ds) && !found; ++li) {
        OGRLayerH layer = GDALDatasetGetLayer(ds, li);
        OGR_L_ResetReading(layer);
        OGRFeatureDefnH defn = OGR_L_GetLayerDefn(layer);
        const int nameField = OGR_FD_GetFieldIndex(defn, "name");
        if (nameField < 0) continue;
        const int altField = OGR_FD_GetFieldIndex(defn, "name_alt");
        const int claField = OGR_FD_GetFieldIndex(defn, "featurecla");
        while (OGRFeatureH f = OGR_L_GetNextFeature(layer)) {
            if (OGR_F_IsFieldSetAndNotNull(f, nameField) &&
                featureName == OGR_F_GetFieldAsString(f, nameField)) {
                out.name = OGR_F_GetFieldAsString(f, nameField);
                if (altField >= 0 && OGR_F_IsFieldSetAndNotNull(f, altField))
                    out.nameAlt = OGR_F_GetFieldAsString(f, altField);
                if (claField >= 0 && OGR_F_IsFieldSetAndNotNull(f, claField))
                    out.featurecla = OGR_F_GetFieldAsString(f, claField);
                OGRGeometryH g = OGR_F_GetGeometryRef(f);
                const auto addPolygon = [&](OGRGeometryH poly) {
                    Polygon p;
                    for (int r = 0; r < OGR_G_GetGeometryCount(poly); ++r) {
                        OGRGeometryH ring = OGR_G_GetGeometryRef(poly, r);
                        Ring rr;
                        for (int i = 0; i < OGR_G_GetPointCount(ring); ++i) {
                            rr.x.push_back(OGR_G_GetX(ring, i));
                            rr.y.push_back(OGR_G_GetY(ring, i));
                        }
                        p.rings.push_back(std::move(rr));
                    }
                    out.lonLat.push_back(std::move(p));
                };
                if (g) {
                    const auto type = wkbFlatten(OGR_G_GetGeometryType(g));
                    if (type == wkbPolygon)
                        addPolygon(g);
                    else if (type == wkbMultiPolygon)
                        for (int k = 0; k < OGR_G_GetGeometryCount(g); ++k)
                            addPolygon(OGR_G_GetGeometryRef(g, k));
                }
                found = true;
            }
            OGR_F_Destroy(f);
            if (found) break;
        }
    }
    GDALClose(ds);
    if (!found) throw Error("'" + path + "': no feature named '" + featureName + "'");
    if (out.lonLat.empty())
        throw Error("'" + path + "': feature '" + featureName + "' is not a polygon");
    return out;
}

void writeShoreline(const Outline &o, const std::string &source, const std::string &path) {
    std::string s = "{\n\"type\": \"FeatureCollection\",\n\"name\": \"chaohu_shoreline\",\n";
    s += "\"features\": [\n{ \"type\": \"Feature\", \"properties\": { \"name\": \"" +
         jsonEscape(o.name) + "\"";
    if (!o.nameAlt.empty()) s += ", \"name_alt\": \"" + jsonEscape(o.nameAlt) + "\"";
    if (!o.featurecla.empty()) s += ", \"featurecla\": \"" + jsonEscape(o.featurecla) + "\"";
    s += ", \"source\": \"Natural Earth 1:10m lakes (ne_10m_lakes.json from GitHub "
         "martynafford/natural-earth-geojson, 10m/physical), feature 'Chao Hu', coordinates "
         "unchanged; extracted by lakecast synth from " +
         jsonEscape(fs::path(source).filename().string()) +
         "\", \"licence\": \"CC0 1.0 (Natural Earth: public domain)\", \"crs\": \"WGS 84 lon/lat "
         "(EPSG:4326)\" },\n";
    const bool multi = o.lonLat.size() > 1;
    s += std::string("\"geometry\": { \"type\": \"") + (multi ? "MultiPolygon" : "Polygon") +
         "\", \"coordinates\": ";
    if (multi) s += "[ ";
    for (std::size_t p = 0; p < o.lonLat.size(); ++p) {
        s += (p ? ", [ " : "[ ");
        for (std::size_t r = 0; r < o.lonLat[p].rings.size(); ++r) {
            const Ring &ring = o.lonLat[p].rings[r];
            s += (r ? ", [ " : "[ ");
            for (std::size_t i = 0; i < ring.x.size(); ++i)
                s += (i ? ", [ " : "[ ") + shortest(ring.x[i]) + ", " + shortest(ring.y[i]) + " ]";
            s += " ]";
        }
        s += " ]";
    }
    if (multi) s += " ]";
    s += " }\n}\n]\n}\n";
    writeFileAtomically(path, s);
}

std::string utm50nWkt() {
    OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
    if (OSRImportFromEPSG(srs, 32650) != OGRERR_NONE) {
        OSRDestroySpatialReference(srs);
        throw std::runtime_error("GDAL/PROJ cannot build EPSG:32650 (is proj-data installed?)");
    }
    char *wkt = nullptr;
    const char *opts[] = {"FORMAT=WKT2_2019", nullptr};
    OSRExportToWktEx(srs, &wkt, opts);
    std::string r = wkt ? wkt : "";
    CPLFree(wkt);
    OSRDestroySpatialReference(srs);
    return r;
}

std::vector<Polygon> projectToUtm50n(const std::vector<Polygon> &ll) {
    OGRSpatialReferenceH src = OSRNewSpatialReference(nullptr),
                         dst = OSRNewSpatialReference(nullptr);
    OSRImportFromEPSG(src, 4326);
    OSRImportFromEPSG(dst, 32650);
    OSRSetAxisMappingStrategy(src, OAMS_TRADITIONAL_GIS_ORDER);
    OSRSetAxisMappingStrategy(dst, OAMS_TRADITIONAL_GIS_ORDER);
    OGRCoordinateTransformationH ct = OCTNewCoordinateTransformation(src, dst);
    if (!ct) {
        OSRDestroySpatialReference(src);
        OSRDestroySpatialReference(dst);
        throw std::runtime_error("GDAL/PROJ cannot transform EPSG:4326 -> EPSG:32650");
    }
    std::vector<Polygon> out = ll;
    for (auto &p : out)
        for (auto &r : p.rings)
            if (!OCTTransform(ct, int(r.x.size()), r.x.data(), r.y.data(), nullptr)) {
                OCTDestroyCoordinateTransformation(ct);
                throw std::runtime_error("coordinate transformation to UTM 50N failed");
            }
    OCTDestroyCoordinateTransformation(ct);
    OSRDestroySpatialReference(src);
    OSRDestroySpatialReference(dst);
    return out;
}

struct NcWriter {
    int id = -1;
    std::string path;
    ~NcWriter() {
        if (id >= 0) nc_close(id);
    }
    void check(int st, const char *what) const {
        if (st != NC_NOERR)
            throw std::runtime_error("writing '" + path + "' (" + what + "): " + nc_strerror(st));
    }
    void text(int var, const char *name, const std::string &v) const {
        check(nc_put_att_text(id, var, name, v.size(), v.c_str()), name);
    }
    void dbl(int var, const char *name, double v) const {
        check(nc_put_att_double(id, var, name, NC_DOUBLE, 1, &v), name);
    }
    void flt(int var, const char *name, float v) const {
        check(nc_put_att_float(id, var, name, NC_FLOAT, 1, &v), name);
    }
};

/// Text attributes of a variable, written in this order.
using TextAttrs = std::vector<std::pair<const char *, std::string>>;

/// The dimensions and coordinate variables of a synth grid: time (unlimited), the layer
/// axis, y and x, each a double coordinate variable of its dimension.
struct GridCoords {
    int dT = -1, dK = -1, dY = -1, dX = -1;
    int vT = -1, vK = -1, vY = -1, vX = -1;
};

/// Defines time, `layer` (nk), y (ny) and x (nx) and their coordinate variables with the
/// attributes given (the demo lake and synth --si3d write their grids through this).
GridCoords defineGridCoords(const NcWriter &w, const char *layer, int nk, int ny, int nx,
                            const TextAttrs &time, const TextAttrs &layerAttrs, const TextAttrs &y,
                            const TextAttrs &x) {
    GridCoords c;
    w.check(nc_def_dim(w.id, "time", NC_UNLIMITED, &c.dT), "dim time");
    w.check(nc_def_dim(w.id, layer, std::size_t(nk), &c.dK), "dim layer");
    w.check(nc_def_dim(w.id, "y", std::size_t(ny), &c.dY), "dim y");
    w.check(nc_def_dim(w.id, "x", std::size_t(nx), &c.dX), "dim x");
    const auto var = [&](const char *name, int dim, int &v, const TextAttrs &attrs) {
        w.check(nc_def_var(w.id, name, NC_DOUBLE, 1, &dim, &v), name);
        for (const auto &[key, value] : attrs) w.text(v, key, value);
    };
    var("time", c.dT, c.vT, time);
    var(layer, c.dK, c.vK, layerAttrs);
    var("y", c.dY, c.vY, y);
    var("x", c.dX, c.vX, x);
    return c;
}

/// Writes the coordinate values (after nc_enddef): time for every step, the layer axis, y, x.
void putGridCoords(const NcWriter &w, const GridCoords &c, const std::vector<double> &time,
                   const std::vector<double> &layer, const std::vector<double> &y,
                   const std::vector<double> &x) {
    const std::size_t s0[1] = {0}, cT[1] = {time.size()};
    w.check(nc_put_vara_double(w.id, c.vT, s0, cT, time.data()), "time");
    w.check(nc_put_var_double(w.id, c.vK, layer.data()), "layer");
    w.check(nc_put_var_double(w.id, c.vY, y.data()), "y");
    w.check(nc_put_var_double(w.id, c.vX, x.data()), "x");
}

}  // namespace

std::string defaultOutlineSource() {
    if (fs::exists(kNaturalEarthLakes)) return kNaturalEarthLakes;
    return demoShorelinePath();
}

SynthReport writeDemoData(const SynthOptions &o) {
    if (o.nx < 8 || o.ny < 8 || o.nk < 1 || o.nt < 1)
        throw Error("synth: grid must be at least 8 x 8 x 1 with 1 time step");
    SynthReport rep;
    rep.outlineSource = o.outlineSource.empty() ? defaultOutlineSource() : o.outlineSource;
    const std::string outDir = o.outDir.empty() ? dataDir() + "/demo" : o.outDir;
    std::error_code ec;
    fs::create_directories(outDir, ec);
    if (!fs::is_directory(outDir))
        throw Error("'" + outDir + "': cannot create the output directory");
    rep.shorelinePath = (fs::path(outDir) / "chaohu_shoreline.geojson").string();
    rep.datasetPath = (fs::path(outDir) / "chaohu_chla.nc").string();

    // --- the real outline ---
    const Outline outline = readOutline(rep.outlineSource, o.featureName);
    // Write the shoreline unless we are regenerating from that very file.
    std::error_code eq;
    const bool sameFile =
        fs::exists(rep.shorelinePath) && fs::equivalent(rep.outlineSource, rep.shorelinePath, eq);
    if (!sameFile) writeShoreline(outline, rep.outlineSource, rep.shorelinePath);
    const std::vector<Polygon> utm = projectToUtm50n(outline.lonLat);

    // --- the grid: the outline's bounding box in UTM 50N plus a margin ---
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    for (const auto &p : utm)
        for (const auto &r : p.rings)
            for (std::size_t i = 0; i < r.x.size(); ++i) {
                xmin = std::min(xmin, r.x[i]);
                xmax = std::max(xmax, r.x[i]);
                ymin = std::min(ymin, r.y[i]);
                ymax = std::max(ymax, r.y[i]);
            }
    const double margin = 0.02 * std::max(xmax - xmin, ymax - ymin);
    const int nx = o.nx, ny = o.ny, nk = o.nk, nt = o.nt;
    // Round the spacing to 0.1 m so the coordinates are readable.
    const double dx = std::ceil((xmax - xmin + 2 * margin) / nx * 10.0) / 10.0;
    const double dy = std::ceil((ymax - ymin + 2 * margin) / ny * 10.0) / 10.0;
    const double cx = 0.5 * (xmin + xmax), cy = 0.5 * (ymin + ymax);
    const double x0 = std::round(cx - 0.5 * (nx - 1) * dx),
                 y0 = std::round(cy - 0.5 * (ny - 1) * dy);
    std::vector<double> xs(nx), ys(ny);
    for (int i = 0; i < nx; ++i) xs[i] = x0 + i * dx;
    for (int j = 0; j < ny; ++j) ys[j] = y0 + j * dy;
    rep.dx = dx;
    rep.dy = dy;
    rep.originX = x0;
    rep.originY = y0;

    SplitMix64 rng{o.seed * 0x2545F4914F6CDD1Dull + 12345};
    const SmoothNoise depthNoise(rng, 8, 6000.0, 20000.0);
    const SmoothNoise bgNoise(rng, 10, 3000.0, 14000.0);
    const SmoothNoise plumeNoise(rng, 8, 2000.0, 8000.0);

    // --- water and bathymetry ---
    const std::size_t ncol = std::size_t(nx) * ny;
    std::vector<unsigned char> water(ncol, 0);
    std::vector<float> h(ncol, kFill);
    const double hMax = 4.9, shoreScale = 1800.0;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            bool in = false;
            for (const auto &p : utm) in = in || insidePolygon(p, xs[i], ys[j]);
            const double d = distanceToBoundary(utm, xs[i], ys[j]);
            // A cell counts as water when its centre is inside the outline or the outline
            // passes through the cell (centre within half a cell diagonal of it): the grid
            // then covers the whole lake, and the shell -- not the cells -- clips the
            // volume at the real shoreline.
            if (!in && d > 0.5 * std::hypot(dx, dy)) continue;
            const double shape = in ? 1.0 - std::exp(-d / shoreScale) : 0.0;
            double depth = hMax * shape * (1.0 + 0.04 * depthNoise(xs[i], ys[j]));
            depth = std::clamp(depth, 0.1, 5.0);
            water[std::size_t(j) * nx + i] = 1;
            h[std::size_t(j) * nx + i] = float(std::round(depth * 1000.0) / 1000.0);
            rep.maxDepth = std::max(rep.maxDepth, depth);
            ++rep.waterColumns;
        }
    if (rep.waterColumns == 0) throw Error("synth: no grid cell lies inside the outline");

    // --- the plume: enters at the west shore, spreads east ---
    // Source: the westmost water column; centreline: mean y of the water in each grid column.
    int iWest = nx;
    for (int i = 0; i < nx && iWest == nx; ++i)
        for (int j = 0; j < ny; ++j)
            if (water[std::size_t(j) * nx + i]) {
                iWest = i;
                break;
            }
    std::vector<double> centre(nx, cy);
    {
        std::vector<double> raw(nx, std::nan(""));
        for (int i = 0; i < nx; ++i) {
            double s = 0;
            int n = 0;
            for (int j = 0; j < ny; ++j)
                if (water[std::size_t(j) * nx + i]) {
                    s += ys[j];
                    ++n;
                }
            if (n) raw[i] = s / n;
        }
        // Fill gaps, then smooth with a wide box filter.
        double last = cy;
        for (int i = 0; i < nx; ++i) {
            if (std::isnan(raw[i])) raw[i] = last;
            last = raw[i];
        }
        const int w = 15;
        for (int i = 0; i < nx; ++i) {
            double s = 0;
            int n = 0;
            for (int q = std::max(0, i - w); q <= std::min(nx - 1, i + w); ++q) {
                s += raw[q];
                ++n;
            }
            centre[i] = s / n;
        }
    }
    const double xSource = xs[iWest];
    std::vector<double> sigma(nk), frac(nk);
    for (int k = 0; k < nk; ++k) {
        frac[k] = (k + 0.5) / nk;  // 0.1, 0.3, ... for nk = 5
        sigma[k] = -frac[k];
    }

    std::vector<float> chla(std::size_t(nt) * nk * ncol, kFill);
    rep.minValue = 1e30;
    rep.maxValue = -1e30;
    for (int t = 0; t < nt; ++t) {
        const double front = 5000.0 + 6500.0 * t;  // metres east of the source
        for (int k = 0; k < nk; ++k) {
            const double vPlume = std::exp(-1.5 * frac[k]);  // richer at the surface
            const double vBg = 1.0 - 0.06 * frac[k];
            for (int j = 0; j < ny; ++j)
                for (int i = 0; i < nx; ++i) {
                    const std::size_t col = std::size_t(j) * nx + i;
                    if (!water[col]) continue;
                    const double x = xs[i], y = ys[j];
                    const double s = std::max(0.0, x - xSource);
                    const double n = y - centre[i];
                    const double width = 1300.0 + 0.07 * s;
                    const double along =
                        std::exp(-s / 40000.0) / (1.0 + std::exp((s - front) / 2500.0));
                    const double across = std::exp(-0.5 * n * n / (width * width));
                    const double plume =
                        45.0 * along * across * vPlume * (1.0 + 0.12 * plumeNoise(x, y, 0.5 * t));
                    const double bg = (14.0 + 0.9 * bgNoise(x, y, 0.3 * t)) * vBg;
                    const float v =
                        float(std::round((bg + std::max(0.0, plume)) * 1000.0) / 1000.0);
                    chla[(std::size_t(t) * nk + k) * ncol + col] = v;
                    rep.minValue = std::min(rep.minValue, double(v));
                    rep.maxValue = std::max(rep.maxValue, double(v));
                }
        }
    }

    // --- write the NetCDF-4 file (temporary name, then rename) ---
    AtomicFile file(rep.datasetPath);  // netCDF writes the unique temporary by name
    {
        NcWriter w;
        w.path = rep.datasetPath;
        w.check(nc_create(file.tempPath().c_str(), NC_NETCDF4 | NC_CLOBBER, &w.id), "create");
        const GridCoords gc =
            defineGridCoords(w, "sigma", nk, ny, nx,
                             {{"standard_name", "time"},
                              {"long_name", "time"},
                              {"units", "hours since 2020-07-01 00:00:00"},
                              {"calendar", "standard"},
                              {"axis", "T"}},
                             {{"standard_name", "ocean_sigma_coordinate"},
                              {"long_name", "sigma at layer midpoints"},
                              {"units", "1"},
                              {"positive", "up"},
                              {"axis", "Z"},
                              {"formula_terms", "sigma: sigma eta: zeta depth: h"}},
                             {{"standard_name", "projection_y_coordinate"},
                              {"long_name", "northing (UTM zone 50N)"},
                              {"units", "m"},
                              {"axis", "Y"}},
                             {{"standard_name", "projection_x_coordinate"},
                              {"long_name", "easting (UTM zone 50N)"},
                              {"units", "m"},
                              {"axis", "X"}});
        const int dT = gc.dT, dK = gc.dK, dY = gc.dY, dX = gc.dX;
        int vCrs, vH, vZeta, vChl;
        w.check(nc_def_var(w.id, "crs", NC_INT, 0, nullptr, &vCrs), "var crs");
        w.text(vCrs, "grid_mapping_name", "transverse_mercator");
        w.dbl(vCrs, "longitude_of_central_meridian", 117.0);
        w.dbl(vCrs, "latitude_of_projection_origin", 0.0);
        w.dbl(vCrs, "scale_factor_at_central_meridian", 0.9996);
        w.dbl(vCrs, "false_easting", 500000.0);
        w.dbl(vCrs, "false_northing", 0.0);
        w.dbl(vCrs, "semi_major_axis", 6378137.0);
        w.dbl(vCrs, "inverse_flattening", 298.257223563);
        const std::string wkt = utm50nWkt();
        w.text(vCrs, "crs_wkt", wkt);
        w.text(vCrs, "spatial_ref", wkt);
        w.text(vCrs, "epsg_code", "EPSG:32650");
        const int dYX[2] = {dY, dX};
        w.check(nc_def_var(w.id, "h", NC_FLOAT, 2, dYX, &vH), "var h");
        w.check(nc_def_var_fill(w.id, vH, 0, &kFill), "fill h");
        w.check(nc_def_var_deflate(w.id, vH, 1, 1, 5), "deflate h");
        w.text(vH, "standard_name", "sea_floor_depth_below_geoid");
        w.text(vH, "long_name", "bathymetry (synthetic)");
        w.text(vH, "units", "m");
        w.text(vH, "positive", "down");
        w.text(vH, "grid_mapping", "crs");
        const int dTYX[3] = {dT, dY, dX};
        w.check(nc_def_var(w.id, "zeta", NC_FLOAT, 3, dTYX, &vZeta), "var zeta");
        w.check(nc_def_var_fill(w.id, vZeta, 0, &kFill), "fill zeta");
        w.check(nc_def_var_deflate(w.id, vZeta, 1, 1, 5), "deflate zeta");
        w.text(vZeta, "standard_name", "sea_surface_height_above_geoid");
        w.text(vZeta, "long_name", "free surface elevation (synthetic: zero)");
        w.text(vZeta, "units", "m");
        w.text(vZeta, "grid_mapping", "crs");
        const int dTKYX[4] = {dT, dK, dY, dX};
        w.check(nc_def_var(w.id, "chla", NC_FLOAT, 4, dTKYX, &vChl), "var chla");
        const std::size_t chunk[4] = {1, std::size_t(nk), std::size_t(ny), std::size_t(nx)};
        w.check(nc_def_var_chunking(w.id, vChl, NC_CHUNKED, chunk), "chunk chla");
        w.check(nc_def_var_fill(w.id, vChl, 0, &kFill), "fill chla");
        w.check(nc_def_var_deflate(w.id, vChl, 1, 1, 6), "deflate chla");
        w.text(vChl, "standard_name", "mass_concentration_of_chlorophyll_a_in_sea_water");
        w.text(vChl, "long_name", "chlorophyll-a concentration (synthetic)");
        w.text(vChl, "units", "\xC2\xB5g/L");
        w.flt(vChl, "valid_min", 0.f);
        w.text(vChl, "grid_mapping", "crs");
        w.text(vChl, "coordinates", "time sigma y x");
        const int G = NC_GLOBAL;
        w.text(G, "Conventions", "CF-1.8");
        w.text(G, "title",
               "Chaohu Lake demo: synthetic chlorophyll-a on a 330 x 66 x 5 sigma grid");
        w.text(G, "institution", "lakecast demo data (synthetic)");
        w.text(G, "source",
               "lakecast synth: real Chao Hu outline (Natural Earth 1:10m lakes, CC0); synthetic "
               "bathymetry and chlorophyll-a (not observations or model output)");
        w.text(G, "history", "lakecast synth --seed " + std::to_string(o.seed));
        w.text(G, "comment",
               "Water columns: cells whose centre lies inside the outline reprojected to UTM 50N, "
               "or that the outline crosses. Bathymetry "
               "from the distance to the shore. Chlorophyll-a: a background of about 14 ug/L with "
               "smooth noise and a plume entering at the west shore, spreading east, richer at the "
               "surface. See data/README.md.");
        w.text(G, "license", "outline CC0 1.0 (Natural Earth); synthetic fields CC0 1.0");
        // The shoreline written beside the file (lakecast reads it for this file)
        w.text(G, "lakecast_shoreline", "chaohu_shoreline.geojson");
        w.check(nc_put_att_ulonglong(w.id, G, "lakecast_seed", NC_UINT64, 1,
                                     reinterpret_cast<const unsigned long long *>(&o.seed)),
                "seed");
        w.check(nc_enddef(w.id), "enddef");

        std::vector<double> tv(nt);
        for (int t = 0; t < nt; ++t) tv[t] = t * o.stepHours;
        const std::size_t s0[4] = {0, 0, 0, 0};
        putGridCoords(w, gc, tv, sigma, ys, xs);
        const int crsValue = 0;
        w.check(nc_put_var_int(w.id, vCrs, &crsValue), "crs");
        w.check(nc_put_var_float(w.id, vH, h.data()), "h");
        std::vector<float> zeta(std::size_t(nt) * ncol, kFill);
        for (int t = 0; t < nt; ++t)
            for (std::size_t c = 0; c < ncol; ++c)
                if (water[c]) zeta[std::size_t(t) * ncol + c] = 0.f;
        const std::size_t cZ[3] = {std::size_t(nt), std::size_t(ny), std::size_t(nx)};
        w.check(nc_put_vara_float(w.id, vZeta, s0, cZ, zeta.data()), "zeta");
        const std::size_t cC[4] = {std::size_t(nt), std::size_t(nk), std::size_t(ny),
                                   std::size_t(nx)};
        w.check(nc_put_vara_float(w.id, vChl, s0, cC, chla.data()), "chla");
        w.check(nc_close(w.id), "close");
        w.id = -1;
    }
    file.commit(8);
    return rep;
}

namespace {

/// Synthetic summer temperature (deg C) at depth d (m) under an upwelling event: a warm
/// epilimnion over a cold hypolimnion, the thermocline raised towards the west shore as the
/// event grows (u = 0 .. 1 across the lake west to east, e = 0 .. 1 over the event).
double upwellingTemperature(double d, double u, double v, double e) {
    const double thermocline = 18.0 - 14.0 * e * (1.0 - u) * (1.0 - u) + 3.0 * e * u;
    const double surface = 19.0 - 4.0 * e * (1.0 - u) * (1.0 - u) - 0.5 * v;
    const double deep = 5.0;
    return deep + (surface - deep) / (1.0 + std::exp((d - std::max(thermocline, 2.0)) / 2.5)) +
           0.6 * std::exp(-d / 60.0) * (1.0 - std::exp(-d / 8.0));
}

}  // namespace

Si3dLakeReport writeSi3dLake(const Si3dLakeOptions &o) {
    if (o.nt < 1) throw Error("synth --si3d: expected at least 1 time step");
    const Si3dGrid si = readSi3dGrid(o.si3dPath);
    Si3dLakeReport rep;
    rep.nx = si.nx;
    rep.ny = si.ny;
    double cell = si.cell > 0 ? si.cell : 0.0;
    double xmin = 0.0, ymin = 0.0;
    std::string wkt, crsText;
    if (!o.georef.empty()) {
        const GeorefSpec g = parseGeorefSpec(o.georef);
        if (si.cell > 0 && std::abs(g.cell - si.cell) > 1e-6 * si.cell)
            throw Error("--georef '" + o.georef + "': cell size " + shortest(g.cell) +
                        " differs from the " + shortest(si.cell) + " m the Si3D file states (" +
                        o.si3dPath + ")");
        cell = g.cell;
        xmin = g.xmin;
        ymin = g.ymin;
        crsText = g.crs;
        if (!g.crs.empty()) {
            OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
            char *w = nullptr;
            const bool ok = OSRSetFromUserInput(srs, g.crs.c_str()) == OGRERR_NONE &&
                            OSRExportToWkt(srs, &w) == OGRERR_NONE && w;
            if (ok) {
                wkt = w;
                const char *n = OSRGetName(srs);
                rep.crsName = n ? n : g.crs;
            }
            const bool geographic = ok && OSRIsGeographic(srs);
            if (w) CPLFree(w);
            OSRDestroySpatialReference(srs);
            if (!ok) throw Error("--georef: cannot parse the CRS '" + g.crs + "'");
            if (geographic)
                throw Error("--georef '" + o.georef +
                            "': expected a projected CRS in metres (the Si3D cells are square "
                            "metres), found the geographic " +
                            rep.crsName);
        }
    }
    if (!(cell > 0))
        throw Error(o.si3dPath +
                    ": the Si3D title states no cell size (dx=); give it with --georef "
                    "[CRS,]XMIN,YMIN,CELL");
    rep.cell = cell;
    if (o.margin < 0 || o.margin > 1000)
        throw Error("synth --margin " + std::to_string(o.margin) + ": expected 0 .. 1000 cells");
    const int pad = o.margin;
    const int nx = si.nx + 2 * pad, ny = si.ny + 2 * pad;
    rep.nx = nx;
    rep.ny = ny;
    xmin -= pad * cell;
    ymin -= pad * cell;
    const std::size_t ncol = std::size_t(nx) * ny;
    // Grid order: j = 0 at the south (the file's last row), `pad` land cells around.
    std::vector<float> h(ncol, kFill);
    double hmax = 0.0;
    for (int j = pad; j < ny - pad; ++j)
        for (int i = pad; i < nx - pad; ++i) {
            const float d = si.depth[std::size_t(si.ny - 1 - (j - pad)) * si.nx + (i - pad)];
            if (std::isfinite(d) && d > 0.f) {
                h[std::size_t(j) * nx + i] = d;
                hmax = std::max(hmax, double(d));
                ++rep.waterColumns;
            }
        }
    if (rep.waterColumns == 0) throw Error(o.si3dPath + ": Si3D bathymetry has no water cells");
    rep.maxDepth = hmax;
    // z-levels: fine in the top 30 m (the thermocline), coarser to the deepest cell.
    std::vector<double> z = {0.5, 1.5, 3, 5, 7.5, 10, 12.5, 15, 17.5, 20, 25, 30, 40, 60, 90};
    for (double d = 130; d < hmax; d += 60) z.push_back(d);
    const int nk = int(z.size());
    rep.nk = nk;
    std::vector<double> xs(nx), ys(ny);
    for (int i = 0; i < nx; ++i) xs[i] = xmin + (i + 0.5) * cell;
    for (int j = 0; j < ny; ++j) ys[j] = ymin + (j + 0.5) * cell;
    // Lake extent (for the synthetic field's west-east / south-north coordinates).
    int i0 = nx, i1 = -1, j0 = ny, j1 = -1;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
            if (h[std::size_t(j) * nx + i] > 0.f) {
                i0 = std::min(i0, i);
                i1 = std::max(i1, i);
                j0 = std::min(j0, j);
                j1 = std::max(j1, j);
            }
    const int nt = o.nt;
    std::vector<float> temp(std::size_t(nt) * nk * ncol, kFill);
    rep.minValue = std::numeric_limits<double>::infinity();
    rep.maxValue = -rep.minValue;
    for (int t = 0; t < nt; ++t) {
        const double e = nt > 1 ? double(t) / (nt - 1) : 0.0;
        for (int k = 0; k < nk; ++k)
            for (int j = 0; j < ny; ++j)
                for (int i = 0; i < nx; ++i) {
                    const std::size_t c = std::size_t(j) * nx + i;
                    if (!(h[c] > 0.f) || z[k] > h[c]) continue;
                    const double u = double(i - i0) / std::max(1, i1 - i0);
                    const double v = double(j - j0) / std::max(1, j1 - j0);
                    const float x =
                        float(std::round(upwellingTemperature(z[k], u, v, e) * 1000.0) / 1000.0);
                    temp[(std::size_t(t) * nk + k) * ncol + c] = x;
                    rep.minValue = std::min(rep.minValue, double(x));
                    rep.maxValue = std::max(rep.maxValue, double(x));
                }
    }
    std::error_code ec;
    fs::create_directories(o.outDir.empty() ? "." : o.outDir, ec);
    rep.datasetPath = (fs::path(o.outDir.empty() ? "." : o.outDir) / "si3d_lake.nc").string();
    AtomicFile file(rep.datasetPath);
    {
        NcWriter w;
        w.path = rep.datasetPath;
        w.check(nc_create(file.tempPath().c_str(), NC_NETCDF4 | NC_CLOBBER, &w.id), "create");
        TextAttrs yAttrs{
            {"standard_name", "projection_y_coordinate"}, {"units", "m"}, {"axis", "Y"}};
        TextAttrs xAttrs{
            {"standard_name", "projection_x_coordinate"}, {"units", "m"}, {"axis", "X"}};
        if (wkt.empty()) {
            xAttrs.push_back(
                {"long_name", "metres east of the Si3D grid's south-west corner (no CRS)"});
            yAttrs.push_back(
                {"long_name", "metres north of the Si3D grid's south-west corner (no CRS)"});
        }
        const GridCoords gc =
            defineGridCoords(w, "z", nk, ny, nx,
                             {{"standard_name", "time"},
                              {"units", "hours since 2018-07-01 00:00:00"},
                              {"calendar", "standard"}},
                             {{"standard_name", "depth"},
                              {"long_name", "depth of the layer centre below the lake surface"},
                              {"units", "m"},
                              {"positive", "down"},
                              {"axis", "Z"}},
                             yAttrs, xAttrs);
        const int dT = gc.dT, dK = gc.dK, dY = gc.dY, dX = gc.dX;
        int vCrs = -1, vH, vMask, vTemp;
        if (!wkt.empty()) {
            w.check(nc_def_var(w.id, "crs", NC_INT, 0, nullptr, &vCrs), "var crs");
            w.text(vCrs, "crs_wkt", wkt);
            w.text(vCrs, "spatial_ref", wkt);
        }
        const int dYX[2] = {dY, dX};
        w.check(nc_def_var(w.id, "h", NC_FLOAT, 2, dYX, &vH), "var h");
        w.check(nc_def_var_fill(w.id, vH, 0, &kFill), "fill h");
        w.check(nc_def_var_deflate(w.id, vH, 1, 1, 5), "deflate h");
        w.text(vH, "standard_name", "sea_floor_depth_below_geoid");
        w.text(vH, "long_name", "water depth (Si3D bathymetry, decimetres converted to m)");
        w.text(vH, "units", "m");
        w.text(vH, "positive", "down");
        if (vCrs >= 0) w.text(vH, "grid_mapping", "crs");
        w.check(nc_def_var(w.id, "mask", NC_BYTE, 2, dYX, &vMask), "var mask");
        w.text(vMask, "long_name", "water mask (Si3D: -99 = land)");
        w.text(vMask, "flag_meanings", "land water");
        w.check(nc_def_var_deflate(w.id, vMask, 1, 1, 5), "deflate mask");
        const int dTKYX[4] = {dT, dK, dY, dX};
        w.check(nc_def_var(w.id, "temp", NC_FLOAT, 4, dTKYX, &vTemp), "var temp");
        const std::size_t chunk[4] = {1, std::size_t(nk), std::size_t(ny), std::size_t(nx)};
        w.check(nc_def_var_chunking(w.id, vTemp, NC_CHUNKED, chunk), "chunk temp");
        w.check(nc_def_var_fill(w.id, vTemp, 0, &kFill), "fill temp");
        w.check(nc_def_var_deflate(w.id, vTemp, 1, 1, 6), "deflate temp");
        w.text(vTemp, "standard_name", "sea_water_temperature");
        w.text(vTemp, "long_name", "water temperature (synthetic upwelling event)");
        w.text(vTemp, "units", "degC");
        if (vCrs >= 0) w.text(vTemp, "grid_mapping", "crs");
        const int G = NC_GLOBAL;
        w.text(G, "Conventions", "CF-1.8");
        w.text(G, "title", "Si3D bathymetry grid with a synthetic temperature field");
        w.text(G, "source",
               "lakecast synth --si3d: bathymetry and land mask from " +
                   fs::path(o.si3dPath).filename().string() +
                   " (Si3D ASCII, decimetres, -99 = land); temperature synthetic (not model "
                   "output): a summer thermocline raised towards the west shore over the event");
        w.text(G, "history",
               "lakecast synth --si3d " + o.si3dPath +
                   (o.georef.empty() ? std::string() : " --georef " + o.georef));
        if (!o.georef.empty()) w.text(G, "lakecast_georef", o.georef);
        w.check(nc_enddef(w.id), "enddef");
        std::vector<double> tv(nt);
        for (int t = 0; t < nt; ++t) tv[t] = t * o.stepHours;
        const std::size_t s0[4] = {0, 0, 0, 0};
        putGridCoords(w, gc, tv, z, ys, xs);
        if (vCrs >= 0) {
            const int crsValue = 0;
            w.check(nc_put_var_int(w.id, vCrs, &crsValue), "crs");
        }
        w.check(nc_put_var_float(w.id, vH, h.data()), "h");
        std::vector<signed char> mask(ncol);
        for (std::size_t c = 0; c < ncol; ++c) mask[c] = h[c] > 0.f ? 1 : 0;
        w.check(nc_put_var_schar(w.id, vMask, mask.data()), "mask");
        const std::size_t cC[4] = {std::size_t(nt), std::size_t(nk), std::size_t(ny),
                                   std::size_t(nx)};
        w.check(nc_put_vara_float(w.id, vTemp, s0, cC, temp.data()), "temp");
        w.check(nc_close(w.id), "close");
        w.id = -1;
    }
    file.commit(8);
    return rep;
}

}  // namespace lakecast
