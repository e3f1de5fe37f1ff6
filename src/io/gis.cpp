// gis.cpp -- GDAL/OGR shoreline and bathymetry readers (GDAL stays in this file).
#include "src/io/gis.h"

#include <cpl_error.h>
#include <cpl_vsi.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iomanip>
#include <memory>
#include <mutex>
#include <sstream>
#include <vector>

#include "geometry/error.h"
#include "render/volume_grid.h"

namespace lakecast {

namespace {

void registerGdal() {
    static std::once_flag once;
    std::call_once(once, [] { GDALAllRegister(); });
}

/// Silences GDAL's own stderr messages while alive; lastError() gives the last one.
class QuietGdal {
  public:
    QuietGdal() {
        CPLPushErrorHandler(CPLQuietErrorHandler);
        CPLErrorReset();
    }
    ~QuietGdal() { CPLPopErrorHandler(); }
    static std::string lastError() {
        const char *m = CPLGetLastErrorMsg();
        if (!m || !*m) return std::string();
        std::string msg = m;
        if (msg.size() > 240) msg = msg.substr(0, 240) + "...";
        return " (GDAL: " + msg + ")";
    }
};

struct DatasetCloser {
    void operator()(GDALDataset *d) const { GDALClose(d); }
};
using DatasetPtr = std::unique_ptr<GDALDataset, DatasetCloser>;
struct FeatureDeleter {
    void operator()(OGRFeature *f) const { OGRFeature::DestroyFeature(f); }
};
using FeaturePtr = std::unique_ptr<OGRFeature, FeatureDeleter>;
struct TransformDeleter {
    void operator()(OGRCoordinateTransformation *t) const {
        OGRCoordinateTransformation::DestroyCT(t);
    }
};

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

std::string trimQuotes(std::string s) {
    while (!s.empty() && std::isspace((unsigned char)s.front())) s.erase(s.begin());
    while (!s.empty() && std::isspace((unsigned char)s.back())) s.pop_back();
    if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front())
        s = s.substr(1, s.size() - 2);
    return s;
}

std::string crsName(const OGRSpatialReference &s) {
    const char *n = s.GetName();
    return n ? n : "(unnamed CRS)";
}

/// Appends the polygons of a (multi)polygon geometry, raw source coordinates.
void appendPolygons(const OGRGeometry *g, Shoreline &out) {
    const auto type = wkbFlatten(g->getGeometryType());
    if (type == wkbPolygon) {
        const auto *poly = g->toPolygon();
        LakePolygon lp;
        auto ring = [](const OGRLinearRing *r) {
            Ring out;
            if (!r) return out;
            for (int i = 0; i < r->getNumPoints(); ++i)
                out.points.push_back({r->getX(i), r->getY(i)});
            return out;
        };
        lp.outer = ring(poly->getExteriorRing());
        for (int h = 0; h < poly->getNumInteriorRings(); ++h)
            lp.holes.push_back(ring(poly->getInteriorRing(h)));
        out.polygons.push_back(std::move(lp));
    } else if (type == wkbMultiPolygon || type == wkbGeometryCollection) {
        const auto *c = g->toGeometryCollection();
        for (int i = 0; i < c->getNumGeometries(); ++i) appendPolygons(c->getGeometryRef(i), out);
    }
}

bool isPolygonal(const OGRGeometry *g) {
    if (!g) return false;
    const auto t = wkbFlatten(g->getGeometryType());
    return t == wkbPolygon || t == wkbMultiPolygon;
}

/// Target CRS from the frame; null when the frame has none.
std::unique_ptr<OGRSpatialReference> frameCrs(const LakeFrame &frame, const std::string &path) {
    if (frame.crsWkt.empty()) return nullptr;
    auto s = std::make_unique<OGRSpatialReference>();
    if (s->SetFromUserInput(frame.crsWkt.c_str()) != OGRERR_NONE)
        throw Error(path + ": the grid's CRS cannot be parsed: '" + frame.crsWkt.substr(0, 80) +
                    "'" + QuietGdal::lastError());
    s->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    return s;
}

}  // namespace

Shoreline readShoreline(const std::string &path, const std::string &feature,
                        const LakeFrame &frame) {
    registerGdal();
    QuietGdal quiet;
    VSIStatBufL st;
    if (VSIStatL(path.c_str(), &st) != 0) throw Error(path + ": shoreline file not found");
    DatasetPtr ds(static_cast<GDALDataset *>(
        GDALOpenEx(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
    if (!ds)
        throw Error(path +
                    ": cannot open as a shoreline (expected a GeoJSON, shapefile or "
                    "GeoPackage file with polygons)" +
                    QuietGdal::lastError());

    // Parse the feature filter.
    std::string key, value;
    if (!feature.empty()) {
        const auto eq = feature.find('=');
        if (eq == std::string::npos || eq == 0)
            throw Error("--feature '" + feature + "': expected KEY=VALUE, e.g. name=\"Chao Hu\"");
        key = trimQuotes(feature.substr(0, eq));
        value = trimQuotes(feature.substr(eq + 1));
    }

    // Pick the feature: the match, or the only / largest polygon.
    FeaturePtr chosen;
    const OGRSpatialReference *srcCrs = nullptr;
    double chosenArea = -1.0;
    int polygonFeatures = 0, matches = 0;
    bool keyFound = false;
    std::vector<std::string> fieldNames, seenValues;
    for (OGRLayer *layer : ds->GetLayers()) {
        OGRFeatureDefn *defn = layer->GetLayerDefn();
        const int fieldIndex = key.empty() ? -1 : defn->GetFieldIndex(key.c_str());
        if (fieldIndex >= 0) keyFound = true;
        for (int f = 0; f < defn->GetFieldCount(); ++f)
            fieldNames.push_back(defn->GetFieldDefn(f)->GetNameRef());
        layer->ResetReading();
        while (OGRFeature *raw = layer->GetNextFeature()) {
            FeaturePtr feat(raw);
            const OGRGeometry *g = feat->GetGeometryRef();
            if (!isPolygonal(g)) continue;
            ++polygonFeatures;
            if (!key.empty()) {
                if (fieldIndex < 0) continue;
                const std::string v = feat->GetFieldAsString(fieldIndex);
                if (seenValues.size() < 12) seenValues.push_back(v);
                if (lower(v) != lower(value)) continue;
                ++matches;
            }
            double area = 0.0;
            if (wkbFlatten(g->getGeometryType()) == wkbPolygon)
                area = g->toPolygon()->get_Area();
            else
                area = g->toMultiPolygon()->get_Area();
            if (area > chosenArea) {
                chosenArea = area;
                chosen = std::move(feat);
                srcCrs = layer->GetSpatialRef();
            }
        }
    }
    if (!key.empty() && !keyFound) {
        std::string avail;
        for (const auto &n : fieldNames) avail += (avail.empty() ? "" : ", ") + n;
        throw Error(path + ": --feature " + key + "=...: no attribute '" + key +
                    "'; available: " + (avail.empty() ? "(none)" : avail));
    }
    if (!chosen) {
        if (!key.empty()) {
            std::string seen;
            for (const auto &v : seenValues) seen += (seen.empty() ? "'" : ", '") + v + "'";
            throw Error(path + ": no polygon feature with " + key + "='" + value +
                        "'; values found: " + (seen.empty() ? "(none)" : seen));
        }
        throw Error(path +
                    ": no polygon or multipolygon feature found (a shoreline needs "
                    "at least one polygon)");
    }
    Shoreline s;
    appendPolygons(chosen->GetGeometryRef(), s);
    if (s.polygons.empty())
        throw Error(path + ": the chosen feature has an empty geometry (no polygon)");

    // Reproject into the grid's CRS, then move to the lake-local origin (double).
    auto dst = frameCrs(frame, path);
    std::unique_ptr<OGRSpatialReference> src;
    if (srcCrs) {
        src.reset(srcCrs->Clone());
        src->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    }
    if (src && !dst && src->IsGeographic())
        throw Error(path + ": the shoreline is in geographic coordinates (" + crsName(*src) +
                    ") but the grid has no CRS to project it to; give the grid a CRS or the "
                    "shoreline in the grid's coordinates");
    std::unique_ptr<OGRCoordinateTransformation, TransformDeleter> ct;
    if (src && dst && !src->IsSame(dst.get())) {
        ct.reset(OGRCreateCoordinateTransformation(src.get(), dst.get()));
        if (!ct) {
            const glm::dvec2 q = s.polygons[0].outer.points.empty() ? glm::dvec2(0.0)
                                                                    : s.polygons[0].outer.points[0];
            throw Error(path + ": cannot transform the shoreline from " + crsName(*src) +
                        " to the grid's CRS " + crsName(*dst) + " (" + ringName(0, -1) +
                        ", vertex 0 at (" + std::to_string(q.x) + ", " + std::to_string(q.y) +
                        "))" + QuietGdal::lastError());
        }
    }
    for (std::size_t p = 0; p < s.polygons.size(); ++p) {
        for (int h = -1; h < int(s.polygons[p].holes.size()); ++h) {
            Ring &r = h < 0 ? s.polygons[p].outer : s.polygons[p].holes[h];
            if (ct && !r.points.empty()) {
                std::vector<double> xs, ys;
                for (const auto &q : r.points) xs.push_back(q.x), ys.push_back(q.y);
                std::vector<int> ok(xs.size(), 0);
                const bool all =
                    ct->Transform(int(xs.size()), xs.data(), ys.data(), nullptr, ok.data());
                for (std::size_t i = 0; i < xs.size(); ++i)
                    if (!all || !ok[i] || !std::isfinite(xs[i]) || !std::isfinite(ys[i]))
                        throw Error(path + ": " + ringName(p, h) + ": vertex " + std::to_string(i) +
                                    " (" + std::to_string(r.points[i].x) + ", " +
                                    std::to_string(r.points[i].y) +
                                    ") cannot be transformed from " + crsName(*src) + " to " +
                                    crsName(*dst) + QuietGdal::lastError());
                for (std::size_t i = 0; i < xs.size(); ++i) r.points[i] = {xs[i], ys[i]};
            }
            for (auto &q : r.points) q = {q.x - frame.originX, q.y - frame.originY};
        }
    }
    validateShoreline(s, path.c_str());
    return s;
}

Bathymetry readBathymetry(const std::string &path, const LakeFrame &frame) {
    registerGdal();
    QuietGdal quiet;
    VSIStatBufL st;
    if (VSIStatL(path.c_str(), &st) != 0) throw Error(path + ": bathymetry file not found");
    DatasetPtr ds(static_cast<GDALDataset *>(
        GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
    if (!ds)
        throw Error(path +
                    ": cannot open as a bathymetry raster (expected a GeoTIFF or "
                    "ESRI ASCII grid)" +
                    QuietGdal::lastError());
    if (ds->GetRasterCount() < 1) throw Error(path + ": the raster has no band");
    double gt[6];
    if (ds->GetGeoTransform(gt) != CE_None)
        throw Error(path + ": the raster has no georeferencing (geotransform)");
    if (gt[2] != 0.0 || gt[4] != 0.0)
        throw Error(path +
                    ": rotated rasters are not supported; warp it north-up first "
                    "(gdalwarp)");
    const OGRSpatialReference *rs = ds->GetSpatialRef();
    auto dst = frameCrs(frame, path);
    if (rs && dst && !rs->IsSame(dst.get()))
        throw Error(path + ": the raster's CRS (" + crsName(*rs) + ") differs from the grid's (" +
                    crsName(*dst) + "); reproject it first, e.g. gdalwarp -t_srs EPSG:<grid>");
    GDALRasterBand *band = ds->GetRasterBand(1);
    const int nx = ds->GetRasterXSize(), ny = ds->GetRasterYSize();
    if (nx < 2 || ny < 2) throw Error(path + ": the raster needs at least 2 x 2 cells");
    std::vector<float> rows(std::size_t(nx) * ny);
    if (band->RasterIO(GF_Read, 0, 0, nx, ny, rows.data(), nx, ny, GDT_Float32, 0, 0) != CE_None)
        throw Error(path + ": reading band 1 failed" + QuietGdal::lastError());
    int hasNoData = 0;
    const double noData = band->GetNoDataValue(&hasNoData);

    Bathymetry b;
    b.nx = nx;
    b.ny = ny;
    b.dx = std::abs(gt[1]);
    b.dy = std::abs(gt[5]);
    // Cell centres; rows are flipped so that j grows northward.
    const double xc0 = gt[0] + 0.5 * gt[1];
    const double yTop = gt[3] + 0.5 * gt[5], yBottom = gt[3] + (ny - 0.5) * gt[5];
    const bool northUp = gt[5] < 0.0;
    b.x0 = (gt[1] > 0 ? xc0 : gt[0] + (nx - 0.5) * gt[1]) - frame.originX;
    b.y0 = (northUp ? yBottom : yTop) - frame.originY;
    b.depth.resize(rows.size());
    bool anyPositive = false, anyValid = false;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const int srcRow = northUp ? ny - 1 - j : j;
            const int srcCol = gt[1] > 0 ? i : nx - 1 - i;
            float v = rows[std::size_t(srcRow) * nx + srcCol];
            if (!std::isfinite(v) ||
                (hasNoData &&
                 (double(v) == noData || std::abs(double(v) - noData) <= 1e-6 * std::abs(noData))))
                v = std::nanf("");
            if (std::isfinite(v)) {
                anyValid = true;
                anyPositive = anyPositive || v > 0.f;
            }
            b.depth[std::size_t(j) * nx + i] = v;
        }
    if (!anyValid) throw Error(path + ": every cell of band 1 is nodata");
    if (!anyPositive)
        for (float &v : b.depth) v = -v;  // elevations (<= 0 under water) -> depths
    return b;
}

namespace {

struct Box {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    void add(double x, double y) {
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
};

bool isWaterColumn(const GridGeometry &g, std::size_t c, bool anyDepth) {
    if (!anyDepth) return true;
    const float h = c < g.depth.size() ? g.depth[c] : std::nanf("");
    return std::isfinite(h) && h > 0.f;
}

/// Valid raster cell nearest to (x, y), lake-local; false outside the raster's cells.
bool onValidCell(const Bathymetry &b, double x, double y) {
    const double fi = (x - b.x0) / b.dx, fj = (y - b.y0) / b.dy;
    if (!(fi >= -0.5 && fi <= b.nx - 0.5 && fj >= -0.5 && fj <= b.ny - 0.5)) return false;
    const int i = std::clamp(int(std::lround(fi)), 0, b.nx - 1);
    const int j = std::clamp(int(std::lround(fj)), 0, b.ny - 1);
    return std::isfinite(b.at(i, j));
}

}  // namespace

double rasterOverlapFraction(const Bathymetry &raster, const GridGeometry &grid) {
    bool anyDepth = false;
    for (float h : grid.depth) anyDepth = anyDepth || (std::isfinite(h) && h > 0.f);
    std::size_t water = 0, inside = 0;
    for (int j = 0; j < grid.ny; ++j)
        for (int i = 0; i < grid.nx; ++i) {
            if (!isWaterColumn(grid, grid.columnIndex(i, j), anyDepth)) continue;
            ++water;
            if (!raster.empty() && onValidCell(raster, double(grid.x0) + i * double(grid.dx),
                                               double(grid.y0) + j * double(grid.dy)))
                ++inside;
        }
    return water ? double(inside) / double(water) : 0.0;
}

void checkRasterOverlap(const Bathymetry &raster, const GridGeometry &grid, const std::string &path,
                        double minFraction) {
    const double f = rasterOverlapFraction(raster, grid);
    if (f >= minFraction) return;
    bool anyDepth = false;
    for (float h : grid.depth) anyDepth = anyDepth || (std::isfinite(h) && h > 0.f);
    Box wb;
    std::size_t water = 0;
    for (int j = 0; j < grid.ny; ++j)
        for (int i = 0; i < grid.nx; ++i)
            if (isWaterColumn(grid, grid.columnIndex(i, j), anyDepth)) {
                ++water;
                wb.add(double(grid.x0) + i * double(grid.dx),
                       double(grid.y0) + j * double(grid.dy));
            }
    Box rb;
    rb.add(raster.x0 - 0.5 * raster.dx, raster.y0 - 0.5 * raster.dy);
    rb.add(raster.x0 + (raster.nx - 0.5) * raster.dx, raster.y0 + (raster.ny - 0.5) * raster.dy);
    std::ostringstream m;
    m.setf(std::ios::fixed);
    m.precision(0);
    m << path << ": the bathymetry raster covers " << std::setprecision(1) << 100.0 * f
      << " % of the grid's " << water << " water columns; expected at least "
      << std::setprecision(0) << 100.0 * minFraction << " %. Raster extent x " << rb.x0
      << " .. " << rb.x1 << ", y " << rb.y0 << " .. " << rb.y1 << " m; grid water columns x "
      << wb.x0 << " .. " << wb.x1 << ", y " << wb.y0 << " .. " << wb.y1 << " m (lake-local, origin "
      << grid.originX << ", " << grid.originY
      << " in the grid's CRS). Is it the right raster, and in the grid's CRS?";
    throw Error(m.str());
}

}  // namespace lakecast
