// gis.cpp -- GDAL/OGR shoreline and bathymetry readers (GDAL stays in this file).
#include "src/io/gis.h"

#include <cpl_error.h>
#include <cpl_string.h>
#include <cpl_vsi.h>
#include <gdal_priv.h>
#include <gdalwarper.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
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
            Ring result;
            if (!r) return result;
            for (int i = 0; i < r->getNumPoints(); ++i)
                result.points.push_back({r->getX(i), r->getY(i)});
            return result;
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

/// The area of a polygon, multipolygon or collection of them (0 for anything else / null).
double geometryArea(const OGRGeometry *g) {
    if (!g) return 0.0;
    const auto t = wkbFlatten(g->getGeometryType());
    if (t == wkbPolygon) return g->toPolygon()->get_Area();
    if (t == wkbMultiPolygon) return g->toMultiPolygon()->get_Area();
    if (t == wkbGeometryCollection) {
        double a = 0.0;
        const auto *c = g->toGeometryCollection();
        for (int i = 0; i < c->getNumGeometries(); ++i) a += geometryArea(c->getGeometryRef(i));
        return a;
    }
    return 0.0;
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
    double chosenOverlap = 0.0;
    // Without --feature: the overlap of each polygon feature with the grid box, in the
    // grid's CRS (the box shifted by the origin)
    const auto boxCrs = key.empty() && frame.hasBox ? frameCrs(frame, path) : nullptr;
    OGRPolygon box;
    if (key.empty() && frame.hasBox) {
        OGRLinearRing ring;
        ring.addPoint(frame.originX + frame.boxX0, frame.originY + frame.boxY0);
        ring.addPoint(frame.originX + frame.boxX1, frame.originY + frame.boxY0);
        ring.addPoint(frame.originX + frame.boxX1, frame.originY + frame.boxY1);
        ring.addPoint(frame.originX + frame.boxX0, frame.originY + frame.boxY1);
        ring.closeRings();
        box.addRing(&ring);
    }
    for (OGRLayer *layer : ds->GetLayers()) {
        OGRFeatureDefn *defn = layer->GetLayerDefn();
        std::unique_ptr<OGRCoordinateTransformation, TransformDeleter> toGrid;
        std::unique_ptr<OGRSpatialReference> layerCrs;
        if (boxCrs && layer->GetSpatialRef() && !layer->GetSpatialRef()->IsSame(boxCrs.get())) {
            layerCrs.reset(layer->GetSpatialRef()->Clone());
            layerCrs->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
            toGrid.reset(OGRCreateCoordinateTransformation(layerCrs.get(), boxCrs.get()));
        }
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
            double overlap = 0.0;
            if (key.empty() && frame.hasBox) {
                std::unique_ptr<OGRGeometry> inGrid(g->clone());
                if (!toGrid || inGrid->transform(toGrid.get()) == OGRERR_NONE) {
                    std::unique_ptr<OGRGeometry> common(inGrid->Intersection(&box));
                    overlap = geometryArea(common.get());
                }
            }
            if (overlap > chosenOverlap || (overlap == chosenOverlap && area > chosenArea)) {
                chosenOverlap = overlap;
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

Shoreline clipShorelineToBox(const Shoreline &s, double x0, double y0, double x1, double y1,
                             const std::string &what) {
    registerGdal();
    QuietGdal quiet;
    OGRMultiPolygon all;
    for (const auto &p : s.polygons) {
        OGRPolygon poly;
        for (int h = -1; h < int(p.holes.size()); ++h) {
            const Ring &r = h < 0 ? p.outer : p.holes[h];
            OGRLinearRing ring;
            for (const auto &q : r.points) ring.addPoint(q.x, q.y);
            ring.closeRings();
            poly.addRing(&ring);
        }
        all.addGeometry(&poly);
    }
    OGRPolygon box;
    {
        OGRLinearRing ring;
        ring.addPoint(x0, y0);
        ring.addPoint(x1, y0);
        ring.addPoint(x1, y1);
        ring.addPoint(x0, y1);
        ring.closeRings();
        box.addRing(&ring);
    }
    std::unique_ptr<OGRGeometry> clipped(all.Intersection(&box));
    Shoreline out;
    if (clipped) appendPolygons(clipped.get(), out);
    // Rings as the readers give them: open (the first vertex not repeated at the end)
    for (auto &p : out.polygons)
        for (int h = -1; h < int(p.holes.size()); ++h) {
            auto &pts = (h < 0 ? p.outer : p.holes[h]).points;
            if (pts.size() > 1 && pts.front() == pts.back()) pts.pop_back();
        }
    if (out.polygons.empty())
        throw Error(what + ": nothing of the shoreline is left inside the grid" +
                    QuietGdal::lastError());
    validateShoreline(out, what.c_str());
    return out;
}

namespace {

std::string num(double v) {
    std::ostringstream o;
    o.precision(10);
    o << v;
    return o.str();
}

struct Georef {
    std::string crs;  // "" = the grid's
    double xmin = 0, ymin = 0, cell = 0;
};

Georef parseGeoref(const std::string &text) {
    std::vector<std::string> f;
    std::size_t a = 0;
    for (;;) {
        const auto b = text.find(',', a);
        f.push_back(trimQuotes(text.substr(a, b == std::string::npos ? b : b - a)));
        if (b == std::string::npos) break;
        a = b + 1;
    }
    const std::string expected =
        "--georef '" + text +
        "': expected [CRS,]XMIN,YMIN,CELL (south-west corner and cell size "
        "in CRS units), e.g. EPSG:32610,745750,4314940,100";
    if (f.size() != 3 && f.size() != 4) throw Error(expected);
    Georef g;
    if (f.size() == 4) g.crs = f[0];
    double *dst[3] = {&g.xmin, &g.ymin, &g.cell};
    for (int i = 0; i < 3; ++i) {
        const std::string &t = f[f.size() - 3 + i];
        char *endp = nullptr;
        *dst[i] = std::strtod(t.c_str(), &endp);
        if (t.empty() || *endp || !std::isfinite(*dst[i])) throw Error(expected);
    }
    if (g.cell <= 0) throw Error(expected + " (CELL must be positive)");
    return g;
}

/// Si3D ASCII bathymetry: a title line naming imx/jmx, an "HV" line, a line of column
/// indices, then one row per line (north first): row index, then ncols integers.
bool looksLikeSi3d(const std::string &path) {
    std::ifstream in(path);
    std::string l1, l2;
    if (!std::getline(in, l1) || !std::getline(in, l2)) return false;
    const std::string t = lower(l1);
    return t.find("imx") != std::string::npos && t.find("jmx") != std::string::npos &&
           l2.compare(0, 2, "HV") == 0;
}

DatasetPtr memRaster(int nx, int ny, const std::vector<float> &rows, const std::string &path) {
    GDALDriver *mem = GetGDALDriverManager()->GetDriverByName("MEM");
    if (!mem) throw Error(path + ": GDAL has no MEM driver" + QuietGdal::lastError());
    DatasetPtr d(mem->Create("", nx, ny, 1, GDT_Float32, nullptr));
    if (!d) throw Error(path + ": cannot allocate the raster in memory" + QuietGdal::lastError());
    GDALRasterBand *b = d->GetRasterBand(1);
    b->SetNoDataValue(std::nan(""));
    if (b->RasterIO(GF_Write, 0, 0, nx, ny, const_cast<float *>(rows.data()), nx, ny, GDT_Float32,
                    0, 0) != CE_None)
        throw Error(path + ": cannot copy the raster in memory" + QuietGdal::lastError());
    return d;
}

/// The Si3D values in metres (row 0 = north), -99 = NaN.
std::vector<float> readSi3d(const std::string &path, int &nx, int &ny) {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    const std::string title = lower(line);
    int jmx = -1;
    const auto jp = title.find("jmx");
    if (jp != std::string::npos) {
        const auto eq = title.find('=', jp);
        if (eq != std::string::npos) jmx = std::atoi(title.c_str() + eq + 1);
    }
    std::getline(in, line);  // HV V V ...
    std::getline(in, line);  // column indices
    {
        std::istringstream cols(line);
        std::string t;
        nx = 0;
        while (cols >> t) ++nx;
    }
    if (nx < 2) throw Error(path + ": Si3D bathymetry: line 3 should list the column indices");
    std::vector<float> rows;
    ny = 0;
    int lineNo = 3;
    while (std::getline(in, line)) {
        ++lineNo;
        std::istringstream r(line);
        long rowIndex;
        if (!(r >> rowIndex)) continue;  // blank line
        int count = 0;
        long v;
        while (r >> v) {
            rows.push_back(v == -99 ? std::nanf("") : float(v) / 10.f);
            ++count;
        }
        if (!r.eof() || count != nx)
            throw Error(path + ": Si3D bathymetry line " + std::to_string(lineNo) + ": expected " +
                        std::to_string(nx) + " integer depths (dm) after the row index, found " +
                        std::to_string(count) + (r.eof() ? "" : " and a non-integer"));
        ++ny;
    }
    if (ny < 2) throw Error(path + ": Si3D bathymetry: fewer than 2 rows");
    if (jmx > 0 && jmx != ny)
        throw Error(path + ": Si3D bathymetry: the title says jmx = " + std::to_string(jmx) +
                    " rows, the file has " + std::to_string(ny));
    return rows;
}

}  // namespace

bool isSi3dBathymetry(const std::string &path) { return looksLikeSi3d(path); }

GeorefSpec parseGeorefSpec(const std::string &text) {
    const Georef g = parseGeoref(text);
    return {g.crs, g.xmin, g.ymin, g.cell};
}

Si3dGrid readSi3dGrid(const std::string &path) {
    if (!std::filesystem::exists(path)) throw Error(path + ": no such file");
    if (!looksLikeSi3d(path))
        throw Error(path +
                    ": expected a Si3D ASCII bathymetry (a title line naming imx and jmx, then a "
                    "line starting with HV), found something else");
    Si3dGrid g;
    g.depth = readSi3d(path, g.nx, g.ny);
    std::ifstream in(path);
    std::string title;
    std::getline(in, title);
    title = lower(title);
    const auto dp = title.find("dx");
    if (dp != std::string::npos) {
        const auto eq = title.find('=', dp);
        if (eq != std::string::npos && eq < dp + 4) g.cell = std::atof(title.c_str() + eq + 1);
    }
    if (!(g.cell > 0)) g.cell = 0.0;
    return g;
}

BathymetrySign parseBathymetrySign(const std::string &text) {
    const std::string t = lower(trimQuotes(text));
    if (t.empty() || t == "auto") return BathymetrySign::Auto;
    if (t == "depth") return BathymetrySign::Depth;
    if (t == "elevation") return BathymetrySign::Elevation;
    throw Error("--bathymetry-sign '" + text + "': expected depth, elevation or auto");
}

const char *bathymetrySignName(BathymetrySign s) {
    switch (s) {
        case BathymetrySign::Depth:
            return "depth";
        case BathymetrySign::Elevation:
            return "elevation";
        default:
            return "auto";
    }
}

BathymetryConventions makeBathymetryConventions(const std::string &sign,
                                                const std::string &landValue, double datumOffset,
                                                const std::string &georef) {
    BathymetryConventions c;
    c.sign = parseBathymetrySign(sign);
    const std::string lv = trimQuotes(landValue);
    if (!lv.empty()) {
        char *endp = nullptr;
        c.landValue = std::strtod(lv.c_str(), &endp);
        if (*endp || !std::isfinite(c.landValue))
            throw Error("--land-value '" + landValue + "': expected a number, e.g. 0");
        c.hasLandValue = true;
    }
    if (!std::isfinite(datumOffset))
        throw Error("--datum-offset: expected a finite number of metres");
    c.datumOffset = datumOffset;
    if (!georef.empty()) parseGeoref(georef);  // fail early, naming the option
    c.georef = georef;
    return c;
}

BathymetryRaster readBathymetryRaster(const std::string &path, const LakeFrame &frame,
                                      const BathymetryConventions &conv) {
    registerGdal();
    QuietGdal quiet;
    BathymetryRaster out;
    VSIStatBufL st;
    if (VSIStatL(path.c_str(), &st) != 0) throw Error(path + ": bathymetry file not found");
    const bool hasGeoref = !conv.georef.empty();
    const Georef georef = hasGeoref ? parseGeoref(conv.georef) : Georef{};

    // 1. Values as stored, north row first, with the source's geotransform and CRS.
    int nx = 0, ny = 0;
    std::vector<float> rows;
    double gt[6] = {0, 1, 0, 0, 0, 1};
    bool haveGt = false;
    std::unique_ptr<OGRSpatialReference> src;
    int hasNoData = 0;
    double noData = 0.0;
    if (looksLikeSi3d(path)) {
        rows = readSi3d(path, nx, ny);
        out.notes.push_back("Si3D ASCII bathymetry: " + std::to_string(nx) + " x " +
                            std::to_string(ny) + " cells, decimetres -> metres, -99 = land");
    } else {
        DatasetPtr ds(static_cast<GDALDataset *>(GDALOpenEx(
            path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
        if (!ds)
            throw Error(path +
                        ": cannot open as a bathymetry raster (expected a GeoTIFF, ESRI ASCII "
                        "grid, any GDAL raster, or a Si3D bathymetry file)" +
                        QuietGdal::lastError());
        if (ds->GetRasterCount() < 1) throw Error(path + ": the raster has no band");
        nx = ds->GetRasterXSize();
        ny = ds->GetRasterYSize();
        if (nx < 2 || ny < 2) throw Error(path + ": the raster needs at least 2 x 2 cells");
        haveGt = ds->GetGeoTransform(gt) == CE_None;
        if (const OGRSpatialReference *rs = ds->GetSpatialRef()) src.reset(rs->Clone());
        GDALRasterBand *band = ds->GetRasterBand(1);
        rows.resize(std::size_t(nx) * ny);
        if (band->RasterIO(GF_Read, 0, 0, nx, ny, rows.data(), nx, ny, GDT_Float32, 0, 0) !=
            CE_None)
            throw Error(path + ": reading band 1 failed" + QuietGdal::lastError());
        noData = band->GetNoDataValue(&hasNoData);
    }
    if (nx < 2 || ny < 2) throw Error(path + ": the raster needs at least 2 x 2 cells");
    if (hasGeoref) {
        gt[0] = georef.xmin;
        gt[1] = georef.cell;
        gt[2] = 0;
        gt[3] = georef.ymin + ny * georef.cell;
        gt[4] = 0;
        gt[5] = -georef.cell;
        haveGt = true;
        src.reset();
        if (!georef.crs.empty()) {
            src = std::make_unique<OGRSpatialReference>();
            if (src->SetFromUserInput(georef.crs.c_str()) != OGRERR_NONE)
                throw Error("--georef: cannot parse the CRS '" + georef.crs + "'" +
                            QuietGdal::lastError());
        }
        out.notes.push_back("georeference from --georef: south-west corner (" + num(georef.xmin) +
                            ", " + num(georef.ymin) + "), cells of " + num(georef.cell) +
                            (georef.crs.empty() ? ", the grid's CRS" : ", " + georef.crs));
    }
    if (!haveGt)
        throw Error(path +
                    ": the raster has no georeferencing (geotransform); give it with --georef "
                    "[CRS,]XMIN,YMIN,CELL (south-west corner and cell size)");
    if (src) src->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);

    // 2. Nodata and the land value -> NaN.
    std::size_t land = 0, valid = 0;
    for (float &v : rows) {
        if (!std::isfinite(v) ||
            (hasNoData &&
             (double(v) == noData || std::abs(double(v) - noData) <= 1e-6 * std::abs(noData)))) {
            v = std::nanf("");
        } else if (conv.hasLandValue && std::abs(double(v) - conv.landValue) <=
                                            1e-6 * std::max(1.0, std::abs(conv.landValue))) {
            v = std::nanf("");
            ++land;
        } else {
            ++valid;
        }
    }
    if (conv.hasLandValue)
        out.notes.push_back("land value " + num(conv.landValue) + ": " + std::to_string(land) +
                            " cells taken as land");
    if (valid == 0) throw Error(path + ": every cell of band 1 is nodata or land");

    // 3. Into the grid's CRS: reproject (GDAL warper) when the CRSs differ or the raster
    // is rotated.
    auto dst = frameCrs(frame, path);
    if (src && !dst && src->IsGeographic())
        throw Error(path + ": the raster is in geographic coordinates (" + crsName(*src) +
                    ") but the grid has no CRS to project it to; give the grid a CRS or the "
                    "raster in the grid's coordinates");
    const bool reproject = src && dst && !src->IsSame(dst.get());
    const bool rotated = gt[2] != 0.0 || gt[4] != 0.0;
    DatasetPtr work = memRaster(nx, ny, rows, path);
    work->SetGeoTransform(gt);
    if (src) work->SetSpatialRef(src.get());
    DatasetPtr warped;
    if (reproject || rotated) {
        char *srcWkt = nullptr, *dstWkt = nullptr;
        if (src) src->exportToWkt(&srcWkt);
        if (reproject) dst->exportToWkt(&dstWkt);
        GDALWarpOptions *wo = GDALCreateWarpOptions();
        wo->nBandCount = 1;
        wo->panSrcBands = static_cast<int *>(CPLMalloc(sizeof(int)));
        wo->panDstBands = static_cast<int *>(CPLMalloc(sizeof(int)));
        wo->panSrcBands[0] = wo->panDstBands[0] = 1;
        wo->padfSrcNoDataReal = static_cast<double *>(CPLMalloc(sizeof(double)));
        wo->padfDstNoDataReal = static_cast<double *>(CPLMalloc(sizeof(double)));
        wo->padfSrcNoDataReal[0] = wo->padfDstNoDataReal[0] = std::nan("");
        wo->papszWarpOptions = CSLSetNameValue(wo->papszWarpOptions, "INIT_DEST", "NO_DATA");
        GDALDatasetH v = GDALAutoCreateWarpedVRT(GDALDataset::ToHandle(work.get()), srcWkt,
                                                 dstWkt ? dstWkt : srcWkt, GRA_Bilinear, 0.125, wo);
        GDALDestroyWarpOptions(wo);
        CPLFree(srcWkt);
        CPLFree(dstWkt);
        if (!v)
            throw Error(path + ": cannot reproject the raster from " +
                        (src ? crsName(*src) : std::string("its CRS")) + " to the grid's CRS " +
                        (dst ? crsName(*dst) : std::string("(none)")) + QuietGdal::lastError());
        warped.reset(GDALDataset::FromHandle(v));
        nx = warped->GetRasterXSize();
        ny = warped->GetRasterYSize();
        warped->GetGeoTransform(gt);
        rows.assign(std::size_t(nx) * ny, 0.f);
        if (warped->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, nx, ny, rows.data(), nx, ny,
                                               GDT_Float32, 0, 0) != CE_None)
            throw Error(path + ": reprojecting the raster failed" + QuietGdal::lastError());
        if (nx < 2 || ny < 2)
            throw Error(path + ": the reprojected raster has fewer than 2 x 2 cells");
        out.notes.push_back(std::string(reproject ? "reprojected from " + crsName(*src) +
                                                        " to the grid's CRS " + crsName(*dst)
                                                  : "rotated raster warped north-up") +
                            " (GDAL warper, bilinear): " + std::to_string(nx) + " x " +
                            std::to_string(ny) + " cells of " + num(std::abs(gt[1])) + " x " +
                            num(std::abs(gt[5])));
    }

    // 4. Cell centres in the lake frame; rows flipped so that j grows northward.
    Bathymetry &b = out.values;
    b.nx = nx;
    b.ny = ny;
    b.dx = std::abs(gt[1]);
    b.dy = std::abs(gt[5]);
    const double xc0 = gt[0] + 0.5 * gt[1];
    const double yTop = gt[3] + 0.5 * gt[5], yBottom = gt[3] + (ny - 0.5) * gt[5];
    const bool northUp = gt[5] < 0.0;
    b.x0 = (gt[1] > 0 ? xc0 : gt[0] + (nx - 0.5) * gt[1]) - frame.originX;
    b.y0 = (northUp ? yBottom : yTop) - frame.originY;
    b.depth.resize(rows.size());
    bool anyValid = false;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const int srcRow = northUp ? ny - 1 - j : j;
            const int srcCol = gt[1] > 0 ? i : nx - 1 - i;
            float v = rows[std::size_t(srcRow) * nx + srcCol];
            if (!std::isfinite(v)) v = std::nanf("");
            anyValid = anyValid || std::isfinite(v);
            b.depth[std::size_t(j) * nx + i] = v;
        }
    if (!anyValid) throw Error(path + ": every cell of band 1 is nodata");
    return out;
}

void applyBathymetryConventions(Bathymetry &b, const BathymetryConventions &conv,
                                const Shoreline *lake, std::vector<std::string> &notes,
                                const std::string &path) {
    if (!std::isfinite(conv.datumOffset))
        throw Error("--datum-offset: expected a number of metres, found " +
                    std::to_string(conv.datumOffset));
    bool negate = conv.sign == BathymetrySign::Elevation;
    if (conv.sign == BathymetrySign::Auto) {
        std::size_t pos = 0, neg = 0;
        // A vote, so a regular subsample of at most ~250 000 cells is enough for big rasters.
        const int stride =
            std::max(1, int(std::ceil(std::sqrt(double(b.nx) * double(b.ny) / 250000.0))));
        glm::dvec2 lo(0.0), hi(0.0);
        if (lake) lake->bounds(lo, hi);
        for (int j = 0; j < b.ny; j += stride)
            for (int i = 0; i < b.nx; i += stride) {
                const float v = b.at(i, j);
                if (!std::isfinite(v) || v == 0.f) continue;
                const glm::dvec2 q(b.x0 + i * b.dx, b.y0 + j * b.dy);
                if (lake && (q.x < lo.x || q.x > hi.x || q.y < lo.y || q.y > hi.y ||
                             !containsPoint(*lake, q)))
                    continue;
                (v > 0 ? pos : neg) += 1;
            }
        if (pos + neg == 0 && lake)  // no raster cell centre inside the lake: use them all
            for (float v : b.depth)
                if (std::isfinite(v) && v != 0.f) (v > 0 ? pos : neg) += 1;
        if (pos + neg == 0)
            throw Error(path +
                        ": --bathymetry-sign auto: no non-zero value to tell depths from "
                        "elevations; give --bathymetry-sign depth|elevation");
        negate = neg > pos;
        notes.push_back(std::string("sign: ") + (negate ? "elevation" : "depth") + " (auto: " +
                        std::to_string(negate ? neg : pos) + " of " + std::to_string(pos + neg) +
                        " non-zero values " + (lake ? "inside the lake" : "of the raster") +
                        " are " + (negate ? "negative" : "positive") + ")");
    } else {
        notes.push_back(std::string("sign: ") + bathymetrySignName(conv.sign) +
                        (negate ? " (negated to depths)" : " (positive down, as given)"));
    }
    const float offset = float(conv.datumOffset);
    for (float &v : b.depth)
        if (std::isfinite(v)) v = (negate ? -v : v) + offset;
    if (conv.datumOffset != 0.0)
        notes.push_back("datum offset " + num(conv.datumOffset) +
                        " m added (water surface above the raster's datum)");
}

Bathymetry readBathymetry(const std::string &path, const LakeFrame &frame,
                          const BathymetryConventions &conventions,
                          std::vector<std::string> *notes) {
    BathymetryRaster r = readBathymetryRaster(path, frame, conventions);
    applyBathymetryConventions(r.values, conventions, nullptr, r.notes, path);
    if (notes) *notes = r.notes;
    return std::move(r.values);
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

}  // namespace

double rasterOverlapFraction(const Bathymetry &raster, const GridGeometry &grid) {
    bool anyDepth = false;
    for (float h : grid.depth) anyDepth = anyDepth || (std::isfinite(h) && h > 0.f);
    std::size_t water = 0, inside = 0;
    for (int j = 0; j < grid.ny; ++j)
        for (int i = 0; i < grid.nx; ++i) {
            if (!isWaterColumn(grid, grid.columnIndex(i, j), anyDepth)) continue;
            ++water;
            // Inside the raster's extent (its valid cells may be just the lake: land and
            // the area outside a reprojected raster are blank there by design)
            const double x = double(grid.x0) + i * double(grid.dx);
            const double y = double(grid.y0) + j * double(grid.dy);
            const double fx = (x - raster.x0) / raster.dx, fy = (y - raster.y0) / raster.dy;
            if (!raster.empty() && fx >= -0.5 && fx <= raster.nx - 0.5 && fy >= -0.5 &&
                fy <= raster.ny - 0.5)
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
      << std::setprecision(0) << 100.0 * minFraction << " %. Raster extent x " << rb.x0 << " .. "
      << rb.x1 << ", y " << rb.y0 << " .. " << rb.y1 << " m; grid water columns x " << wb.x0
      << " .. " << wb.x1 << ", y " << wb.y0 << " .. " << wb.y1 << " m (lake-local, origin "
      << grid.originX << ", " << grid.originY
      << " in the grid's CRS). Is it the right raster, and in the grid's CRS?";
    throw Error(m.str());
}

}  // namespace lakecast
