// transect_input.cpp -- transects from the command line or a LineString file into the
// lake-local frame (docs/method.md §8).
#include "src/io/transect_input.h"

#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <sstream>

#include "geometry/error.h"

namespace lakecast {

namespace {

void registerGdalOnce() {
    static std::once_flag once;
    std::call_once(once, [] { GDALAllRegister(); });
}

/// Silences GDAL's stderr while alive; lastError() gives GDAL's last message.
class GdalQuiet {
  public:
    GdalQuiet() {
        CPLPushErrorHandler(CPLQuietErrorHandler);
        CPLErrorReset();
    }
    ~GdalQuiet() { CPLPopErrorHandler(); }
    static std::string lastError() {
        const char *m = CPLGetLastErrorMsg();
        if (!m || !*m) return std::string();
        std::string msg = m;
        if (msg.size() > 200) msg = msg.substr(0, 200) + "...";
        return " (GDAL: " + msg + ")";
    }
};

std::string fmtNum(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.10g", v);
    return b;
}

std::string fmtPoint(glm::dvec2 p) { return "(" + fmtNum(p.x) + ", " + fmtNum(p.y) + ")"; }

std::string trim(std::string s) {
    while (!s.empty() && std::isspace((unsigned char)s.front())) s.erase(s.begin());
    while (!s.empty() && std::isspace((unsigned char)s.back())) s.pop_back();
    return s;
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

const char *kExpected =
    "expected 'x0,y0;x1,y1[;...]' (at least 2 vertices, in the grid's CRS or lon/lat) or "
    "a GeoJSON LineString file";

bool looksLikeVectorFile(const std::string &spec) {
    const std::string ext = lower(std::filesystem::path(spec).extension().string());
    return ext == ".geojson" || ext == ".json" || ext == ".gpkg" || ext == ".shp" || ext == ".kml";
}

struct DatasetCloser {
    void operator()(GDALDataset *d) const { GDALClose(d); }
};
struct FeatureDeleter {
    void operator()(OGRFeature *f) const { OGRFeature::DestroyFeature(f); }
};
struct TransformDeleter {
    void operator()(OGRCoordinateTransformation *t) const {
        OGRCoordinateTransformation::DestroyCT(t);
    }
};

std::unique_ptr<OGRSpatialReference> gridSrs(const GridGeometry &grid, const std::string &what) {
    if (grid.crsWkt.empty()) return nullptr;
    auto s = std::make_unique<OGRSpatialReference>();
    if (s->SetFromUserInput(grid.crsWkt.c_str()) != OGRERR_NONE)
        throw Error(what + ": the grid's CRS cannot be parsed" + GdalQuiet::lastError());
    s->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    return s;
}

/// Transforms points from src to the grid's CRS (in place); errors name `what`.
void transformToGrid(std::vector<glm::dvec2> &pts, const OGRSpatialReference &src,
                     const OGRSpatialReference &dst, const std::string &what) {
    if (src.IsSame(&dst)) return;
    std::unique_ptr<OGRCoordinateTransformation, TransformDeleter> ct(
        OGRCreateCoordinateTransformation(&src, &dst));
    if (!ct)
        throw Error(what + ": cannot transform from " +
                    std::string(src.GetName() ? src.GetName() : "its CRS") + " to the grid's CRS" +
                    GdalQuiet::lastError());
    for (std::size_t i = 0; i < pts.size(); ++i) {
        double x = pts[i].x, y = pts[i].y;
        if (!ct->Transform(1, &x, &y) || !std::isfinite(x) || !std::isfinite(y))
            throw Error(what + ": vertex " + std::to_string(i) + " " + fmtPoint(pts[i]) +
                        " cannot be transformed to the grid's CRS" + GdalQuiet::lastError());
        pts[i] = {x, y};
    }
}

std::vector<glm::dvec2> readLineStringFile(const std::string &path,
                                           std::unique_ptr<OGRSpatialReference> &srs) {
    registerGdalOnce();
    GdalQuiet quiet;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw Error("--transect " + path + ": file not found (" + kExpected + ")");
    std::unique_ptr<GDALDataset, DatasetCloser> ds(static_cast<GDALDataset *>(
        GDALOpenEx(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
    if (!ds)
        throw Error("--transect " + path +
                    ": cannot open as a vector file (expected a GeoJSON LineString)" +
                    GdalQuiet::lastError());
    std::string seen;
    for (int li = 0; li < ds->GetLayerCount(); ++li) {
        OGRLayer *layer = ds->GetLayer(li);
        layer->ResetReading();
        for (;;) {
            std::unique_ptr<OGRFeature, FeatureDeleter> f(layer->GetNextFeature());
            if (!f) break;
            const OGRGeometry *g = f->GetGeometryRef();
            if (!g) continue;
            const auto type = wkbFlatten(g->getGeometryType());
            const OGRLineString *line = nullptr;
            if (type == wkbLineString) {
                line = g->toLineString();
            } else if (type == wkbMultiLineString &&
                       g->toMultiLineString()->getNumGeometries() == 1) {
                line = g->toMultiLineString()->getGeometryRef(0);
            } else {
                if (seen.find(g->getGeometryName()) == std::string::npos)
                    seen += std::string(seen.empty() ? "" : ", ") + g->getGeometryName();
                continue;
            }
            std::vector<glm::dvec2> pts;
            for (int i = 0; i < line->getNumPoints(); ++i)
                pts.push_back({line->getX(i), line->getY(i)});
            const OGRSpatialReference *s = layer->GetSpatialRef();
            if (s) {
                srs.reset(s->Clone());
                srs->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
            }
            return pts;
        }
    }
    throw Error("--transect " + path + ": no LineString feature found (" +
                (seen.empty() ? std::string("no geometries") : "found: " + seen) +
                "; a transect is one LineString, or a MultiLineString of one part)");
}

void checkVertices(const std::vector<glm::dvec2> &pts, const std::string &what) {
    if (pts.size() < 2)
        throw Error(what + ": " + kExpected + ", found " + std::to_string(pts.size()) +
                    (pts.size() == 1 ? " vertex" : " vertices"));
    for (std::size_t i = 0; i < pts.size(); ++i) {
        if (!std::isfinite(pts[i].x) || !std::isfinite(pts[i].y))
            throw Error(what + ": vertex " + std::to_string(i) + " is not finite");
        if (i && pts[i] == pts[i - 1])
            throw Error(what + ": vertices " + std::to_string(i - 1) + " and " + std::to_string(i) +
                        " are the same point " + fmtPoint(pts[i]) +
                        " (a transect needs distinct consecutive vertices)");
    }
}

}  // namespace

bool isTransectFile(const std::string &spec) {
    std::error_code ec;
    return spec.find(';') == std::string::npos &&
           (looksLikeVectorFile(spec) || std::filesystem::is_regular_file(spec, ec));
}

TransectCrs parseTransectCrs(const std::string &text) {
    const std::string t = lower(trim(text));
    if (t == "auto") return TransectCrs::Auto;
    if (t == "grid") return TransectCrs::Grid;
    if (t == "lonlat" || t == "lon/lat") return TransectCrs::LonLat;
    throw Error("--transect-crs: expected auto, grid or lonlat, found '" + text + "'");
}

std::vector<glm::dvec2> parseTransectText(const std::string &text) {
    std::vector<glm::dvec2> pts;
    std::string body = trim(text);
    if (body.empty()) throw Error(std::string("--transect: ") + kExpected + ", found ''");
    std::stringstream all(body);
    std::string vertex;
    while (std::getline(all, vertex, ';')) {
        vertex = trim(vertex);
        if (vertex.empty() && all.eof()) break;  // a trailing ';'
        const auto comma = vertex.find(',');
        auto number = [&](const std::string &s, double &out) {
            const std::string t = trim(s);
            if (t.empty()) return false;
            char *end = nullptr;
            out = std::strtod(t.c_str(), &end);
            return end && *end == '\0' && std::isfinite(out);
        };
        double x = 0, y = 0;
        if (comma == std::string::npos || !number(vertex.substr(0, comma), x) ||
            !number(vertex.substr(comma + 1), y))
            throw Error(std::string("--transect: ") + kExpected + "; vertex " +
                        std::to_string(pts.size()) + " is '" + vertex +
                        "', not two finite numbers 'x,y', in '" + text + "'");
        pts.push_back({x, y});
    }
    checkVertices(pts, "--transect '" + text + "'");
    return pts;
}

Transect resolveTransect(const std::string &spec, const GridGeometry &grid, bool geographicGrid,
                         TransectCrs mode) {
    registerGdalOnce();
    GdalQuiet quiet;
    Transect t;
    const glm::dvec2 origin(grid.originX, grid.originY);
    if (isTransectFile(spec)) {
        std::unique_ptr<OGRSpatialReference> src;
        t.given = readLineStringFile(spec, src);
        checkVertices(t.given, "--transect " + spec);
        std::vector<glm::dvec2> pts = t.given;
        auto dst = gridSrs(grid, "--transect " + spec);
        if (src && dst) {
            transformToGrid(pts, *src, *dst, "--transect " + spec);
            t.how = std::string("read from ") + spec + " (" +
                    (src->GetName() ? src->GetName() : "its CRS") +
                    "), projected to the grid's CRS";
        } else if (src && src->IsGeographic()) {
            throw Error("--transect " + spec +
                        ": the LineString is in lon/lat but the grid has no CRS to project it "
                        "to; give its vertices in the grid's coordinates");
        } else {
            t.how = "read from " + spec + " (taken to be in the grid's coordinates)";
        }
        for (auto &p : pts) t.local.push_back(p - origin);
        return t;
    }

    t.given = parseTransectText(spec);
    bool lonLat = false;
    if (mode == TransectCrs::LonLat || geographicGrid) {
        lonLat = true;
    } else if (mode == TransectCrs::Auto && !grid.crsWkt.empty()) {
        const glm::dvec2 lo(origin.x + grid.x0 - 0.5 * grid.dx, origin.y + grid.y0 - 0.5 * grid.dy);
        const glm::dvec2 hi(origin.x + grid.x0 + (grid.nx - 0.5) * grid.dx,
                            origin.y + grid.y0 + (grid.ny - 0.5) * grid.dy);
        bool allLonLat = true, anyInside = false;
        for (const auto &p : t.given) {
            allLonLat = allLonLat && std::abs(p.x) <= 180.0 && std::abs(p.y) <= 90.0;
            anyInside = anyInside || (p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y);
        }
        lonLat = allLonLat && !anyInside;
    }
    std::vector<glm::dvec2> pts = t.given;
    if (lonLat) {
        if (mode == TransectCrs::LonLat || !geographicGrid)
            for (std::size_t i = 0; i < pts.size(); ++i)
                if (std::abs(pts[i].x) > 180.0 || std::abs(pts[i].y) > 90.0)
                    throw Error("--transect: vertex " + std::to_string(i) + " " + fmtPoint(pts[i]) +
                                " is not a longitude, latitude (expected |lon| <= 180, "
                                "|lat| <= 90)");
        auto dst = gridSrs(grid, "--transect");
        if (!dst)
            throw Error(
                "--transect: lon/lat vertices given, but the grid has no CRS to project them "
                "to; give the vertices in the grid's coordinates (--transect-crs grid)");
        OGRSpatialReference wgs84;
        wgs84.importFromEPSG(4326);
        wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
        transformToGrid(pts, wgs84, *dst, "--transect");
        t.how = geographicGrid ? "lon/lat (the grid's coordinates)"
                               : "lon/lat (EPSG:4326), projected to the grid's CRS";
    } else {
        t.how = grid.crsWkt.empty() ? "in the grid's coordinates (the grid has no CRS)"
                                    : "in the grid's CRS coordinates";
    }
    for (auto &p : pts) t.local.push_back(p - origin);
    return t;
}

std::string waterLonLatExtent(const GridGeometry &grid) {
    registerGdalOnce();
    GdalQuiet quiet;
    if (grid.crsWkt.empty()) return "";
    std::unique_ptr<OGRSpatialReference> dst;
    try {
        dst = gridSrs(grid, "grid");
    } catch (const Error &) {
        return "";
    }
    OGRSpatialReference wgs84;
    wgs84.importFromEPSG(4326);
    wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    std::unique_ptr<OGRCoordinateTransformation, TransformDeleter> ct(
        OGRCreateCoordinateTransformation(dst.get(), &wgs84));
    if (!ct) return "";
    double lon0 = 1e300, lon1 = -1e300, lat0 = 1e300, lat1 = -1e300;
    for (int j = 0; j < grid.ny; ++j)
        for (int i = 0; i < grid.nx; ++i) {
            const float h = grid.depth[grid.columnIndex(i, j)];
            if (!(std::isfinite(h) && h > 0.f)) continue;
            double x = grid.originX + grid.x0 + i * double(grid.dx);
            double y = grid.originY + grid.y0 + j * double(grid.dy);
            if (!ct->Transform(1, &x, &y) || !std::isfinite(x) || !std::isfinite(y)) continue;
            lon0 = std::min(lon0, x), lon1 = std::max(lon1, x);
            lat0 = std::min(lat0, y), lat1 = std::max(lat1, y);
        }
    if (lon0 > lon1) return "";
    char b[160];
    std::snprintf(b, sizeof b, "lon %.4f .. %.4f, lat %.4f .. %.4f", lon0, lon1, lat0, lat1);
    return b;
}

}  // namespace lakecast
