// unstructured_field.cpp -- FVCOM / SCHISM-UGRID meshes: the mesh, its boundary, the grid
// it is resampled onto, the sigma (or z) mapping per node and one time step at a time.
#include "src/io/unstructured_field.h"

#include <cpl_conv.h>
#include <gdal.h>
#include <ogr_srs_api.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numeric>

#include "geometry/error.h"
#include "geometry/math_constants.h"
#include "src/io/cf_roles.h"
#include "src/io/crs.h"
#include "src/io/dataset.h"
#include "src/io/horizontal_grid.h"
#include "src/io/unstructured_mesh.h"

namespace lakecast {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr double kEarthRadius = 6371008.8;  // as the structured lon/lat grids use
/// Columns of the resampling grid at most (a mesh finer than this gets larger cells).
constexpr std::size_t kMaxColumns = 4000000;

std::string fmt(double v, int digits = 6) {
    char b[64];
    std::snprintf(b, sizeof b, "%.*g", digits, v);
    return b;
}

bool hasDim(const NcVar &v, const std::string &d) {
    return std::find(v.dims.begin(), v.dims.end(), d) != v.dims.end();
}

std::vector<std::string> splitWords(const std::string &s) {
    std::vector<std::string> w;
    std::string cur;
    for (char c : s) {
        if (c == ' ' || c == '\t' || c == ',') {
            if (!cur.empty()) w.push_back(cur);
            cur.clear();
        } else {
            cur += c;
        }
    }
    if (!cur.empty()) w.push_back(cur);
    return w;
}

const NcVar *meshTopology(const NcFile &f) {
    for (const auto &v : f.variables())
        if (f.attLower(v, "cf_role") == "mesh_topology") return &v;
    return nullptr;
}

bool isLongitude(const NcFile &f, const NcVar &v) {
    return f.attLower(v, "standard_name") == "longitude" || isDegreesEast(f.attText(v, "units"));
}

/// The 1-D variable on `dim` whose lower-case name is one of `names`, or with `sn`.
const NcVar *onDim(const NcFile &f, const std::string &dim, std::vector<const char *> names,
                   const char *sn) {
    for (const auto &v : f.variables())
        if (v.dims.size() == 1 && v.dims[0] == dim && inNames(lowerCase(v.name), names)) return &v;
    if (sn)
        for (const auto &v : f.variables())
            if (v.dims.size() == 1 && v.dims[0] == dim && f.attLower(v, "standard_name") == sn)
                return &v;
    return nullptr;
}

std::string timeDimOf(const NcFile &f, const NcVar &v) {
    for (const auto &d : v.dims) {
        if (roleOfDim(f, d) == Role::Time) return d;
        for (const auto &fd : f.dimensions())
            if (fd.name == d && fd.unlimited) return d;
    }
    return {};
}

std::string sibling(const std::string &path, const std::string &prefix) {
    namespace fs = std::filesystem;
    const fs::path p(path);
    const std::string stem = p.filename().string();
    const auto us = stem.rfind('_');
    if (us == std::string::npos) return {};
    return (p.parent_path() / (prefix + stem.substr(us))).string();
}

}  // namespace

struct UnstructuredField::Impl {
    const NcFile *file = nullptr;               // the field's file
    std::unique_ptr<NcFile> meshOwned, zOwned;  // SCHISM sibling files
    const NcFile *meshFile = nullptr;
    const NcVar *fieldVar = nullptr;
    Packing pack;
    bool element = false;    // values per face (element), constant over it
    bool levelLast = false;  // (time, point, level) -- SCHISM
    std::size_t timeAxis = std::size_t(-1), pointAxis = 0, layerAxis = 0;
    std::size_t npoints = 0;  // nodes or faces
    int nkFile = 1;
    int nt = 1;
    UnstructuredMesh mesh;
    MeshRaster raster;
    Shoreline shoreline;
    GridGeometry grid;
    int blankTop = 0;           // an extra blank layer k = 0 above the file's top interface
    std::vector<float> levels;  // the file layers' target fractions (grid.levels minus blank)
    // Sigma per point (npoints x nkFile, depth fractions 0 = surface .. 1 = bed); empty when
    // uniform (then levels[k] is layer k's fraction at every point, after flipK).
    std::vector<float> fractions;
    bool flipK = false;
    // SCHISM: z of every level per node and time step, in zOwned.
    const NcVar *zVar = nullptr;
    Packing zPack;

    void columnsAt(int t, std::vector<float> &vals) const;
};

UnstructuredField::UnstructuredField(std::unique_ptr<Impl> impl) : m_impl(std::move(impl)) {}
UnstructuredField::~UnstructuredField() = default;
const NcVar &UnstructuredField::field() const { return *m_impl->fieldVar; }
int UnstructuredField::timeCount() const { return m_impl->nt; }
const Shoreline &UnstructuredField::shoreline() const { return m_impl->shoreline; }

bool UnstructuredField::detect(const NcFile &f) {
    if (meshTopology(f)) return true;
    // FVCOM: an integer nv(three, nele) (or (nele, three)) beside node positions.
    if (const NcVar *nv = f.find("nv"))
        if (nv->shape.size() == 2 && !ncIsFloating(nv->type) &&
            (nv->shape[0] == 3 || nv->shape[1] == 3) &&
            (f.find("siglay") || f.find("lon") || f.find("x")))
            return true;
    for (const auto &d : f.dimensions())
        if (startsWith(d.name, "nSCHISM_hgrid_node")) return true;
    return false;
}

namespace {

struct MeshSource {
    const NcVar *x = nullptr, *y = nullptr;  // node coordinates
    const NcVar *conn = nullptr;             // face-node connectivity
    std::string nodeDim, faceDim;
    std::string kind;  // "FVCOM", "UGRID", "SCHISM (UGRID)"
};

MeshSource findMesh(const NcFile &f) {
    MeshSource s;
    if (const NcVar *topo = meshTopology(f)) {
        s.kind = f.find("SCHISM_hgrid") ? "SCHISM (UGRID)" : "UGRID";
        const std::string dimAtt = f.attAsText(*topo, "topology_dimension");
        if (!dimAtt.empty() && dimAtt != "2")
            throw Error(f.where(topo->name) + ": a UGRID mesh of topology_dimension " + dimAtt +
                        " is not supported (expected 2: a 2-D mesh of faces with 3-D data at "
                        "nodes)");
        const auto coords = splitWords(f.attText(*topo, "node_coordinates"));
        for (const auto &c : coords) {
            const NcVar *v = f.find(c);
            if (!v) continue;
            const std::string sn = f.attLower(*v, "standard_name");
            const bool isX = isLongitude(f, *v) || sn == "projection_x_coordinate" ||
                             f.attLower(*v, "axis") == "x";
            (isX ? s.x : s.y) = v;
        }
        const std::string cn = f.attText(*topo, "face_node_connectivity");
        s.conn = f.find(cn);
        if (!s.x || !s.y || !s.conn)
            throw Error(f.where(topo->name) + ": " + unstructuredMesh(f) +
                        " that lakecast cannot read: expected the UGRID attributes "
                        "node_coordinates (x and y) and "
                        "face_node_connectivity to name variables of the file, found "
                        "node_coordinates = \"" +
                        f.attText(*topo, "node_coordinates") + "\", face_node_connectivity = \"" +
                        cn + "\"");
        s.nodeDim = s.x->dims.empty() ? "" : s.x->dims[0];
        return s;
    }
    if (const NcVar *nv = f.find("nv")) {
        s.kind = "FVCOM";
        s.conn = nv;
        // Node positions: lon/lat (not quantised in NOAA's files) before x/y.
        for (const auto &v : f.variables()) {
            if (v.dims.size() != 1 || !ncIsNumeric(v.type)) continue;
            const std::string ln = lowerCase(v.name);
            if (ln == "lon" && !s.x) s.x = &v;
        }
        if (s.x) s.y = f.find("lat");
        // FVCOM run in Cartesian coordinates writes lon = lat = 0 at every node.
        const auto spread = [&](const NcVar *v) {
            const std::vector<double> a = f.readAll(*v);
            double lo = INFINITY, hi = -INFINITY;
            for (double x : a)
                if (std::isfinite(x)) {
                    lo = std::min(lo, x);
                    hi = std::max(hi, x);
                }
            return hi > lo;
        };
        if (s.x && s.y && f.find("x") && f.find("y") && !(spread(s.x) && spread(s.y)))
            s.x = s.y = nullptr;
        if (!s.x || !s.y) {
            s.x = f.find("x");
            s.y = f.find("y");
        }
        if (!s.x || !s.y || s.x->dims.size() != 1)
            throw Error(f.where("nv") +
                        ": an FVCOM mesh needs node positions: expected lon/lat or x/y on the "
                        "node dimension, found neither");
        s.nodeDim = s.x->dims[0];
        return s;
    }
    throw Error(f.where() + ": the file is " + unstructuredMesh(f) +
                "; lakecast reads FVCOM meshes (nv, lon/lat or x/y per node) and UGRID "
                "2-D meshes (a mesh_topology variable), and found neither connectivity");
}

/// Triangles (0-based, faces split into fans) from a connectivity variable.
void readConnectivity(const NcFile &f, const MeshSource &s, std::size_t nodes, UnstructuredMesh &m,
                      std::string &faceDim, std::vector<std::string> &info) {
    const NcVar &c = *s.conn;
    if (c.shape.size() != 2)
        throw Error(f.where(c.name) + ": expected a 2-D face-node connectivity, found " +
                    std::to_string(c.shape.size()) + " dimensions");
    // Which dimension holds the corners: by name (FVCOM's 'three', UGRID's nMax*), else the
    // short one (3 or 4), else the convention ((three, nele) FVCOM, (face, corner) UGRID).
    const auto cornerName = [](std::string d) {
        d = lowerCase(d);
        return d == "three" || d == "four" || d.find("max") != std::string::npos ||
               d.find("corner") != std::string::npos;
    };
    bool cornersFirst = s.kind == "FVCOM";
    if (cornerName(c.dims[0]) != cornerName(c.dims[1]))
        cornersFirst = cornerName(c.dims[0]);
    else if ((c.shape[0] <= 8) != (c.shape[1] <= 8))
        cornersFirst = c.shape[0] <= 8;
    const std::size_t corners = cornersFirst ? c.shape[0] : c.shape[1];
    const std::size_t faces = cornersFirst ? c.shape[1] : c.shape[0];
    faceDim = cornersFirst ? c.dims[1] : c.dims[0];
    if (corners < 3)
        throw Error(f.where(c.name) + ": expected at least 3 nodes per face, found " +
                    std::to_string(corners));
    std::vector<double> raw(c.valueCount());
    f.readRaw(c, {0, 0}, c.shape, raw.data(), "reading the connectivity");
    std::vector<double> fill;
    int type = 0;
    f.attDoubles(c, "_FillValue", fill, &type);
    std::vector<double> startAtt;
    double minIndex = std::numeric_limits<double>::infinity();
    for (double v : raw)
        if (v >= 0 && (fill.empty() || v != fill[0])) minIndex = std::min(minIndex, v);
    int base = 0;
    if (f.attDoubles(c, "start_index", startAtt) && !startAtt.empty()) {
        base = int(startAtt[0]);
    } else if (s.kind == "FVCOM") {
        base = minIndex >= 1 ? 1 : 0;  // FVCOM writes 1-based indices
    } else {
        base = 0;  // UGRID's default
    }
    m.faceCount = faces;
    std::size_t quads = 0, tris = 0;
    for (std::size_t e = 0; e < faces; ++e) {
        std::vector<int> nodesOf;
        for (std::size_t q = 0; q < corners; ++q) {
            const double v = raw[cornersFirst ? q * faces + e : e * corners + q];
            if ((!fill.empty() && v == fill[0]) || v < base || !std::isfinite(v)) continue;
            const double idx = v - base;
            if (idx >= double(nodes))
                throw Error(f.where(c.name) + ": face " + std::to_string(e) + " names node " +
                            fmt(v) + " (" + std::to_string(base) + "-based), but the mesh has " +
                            std::to_string(nodes) + " nodes");
            nodesOf.push_back(int(idx));
        }
        if (nodesOf.size() < 3)
            throw Error(f.where(c.name) + ": face " + std::to_string(e) + " has " +
                        std::to_string(nodesOf.size()) + " valid nodes (expected at least 3)");
        (nodesOf.size() == 3 ? tris : quads)++;
        for (std::size_t q = 1; q + 1 < nodesOf.size(); ++q) {
            m.triangles.push_back({nodesOf[0], nodesOf[q], nodesOf[q + 1]});
            m.triangleFace.push_back(int(e));
        }
    }
    info.push_back("connectivity '" + c.name + "' " + joinDims(c.dims) + ", " +
                   std::to_string(base) + "-based: " + std::to_string(tris) + " triangles" +
                   (quads ? ", " + std::to_string(quads) + " quads (split in two)" : ""));
}

}  // namespace

std::unique_ptr<UnstructuredField> UnstructuredField::open(const NcFile &f,
                                                           const DatasetOptions &options,
                                                           GridGeometry &g, UnstructuredLayout &l) {
    auto impl = std::make_unique<Impl>();
    Impl &m = *impl;
    m.file = &f;
    m.meshFile = &f;
    // SCHISM writes one file per 3-D variable and the mesh in out2d_*.nc, the z of every
    // level in zCoordinates_*.nc: found beside the field's file by its suffix.
    bool schism = false;
    for (const auto &d : f.dimensions())
        schism = schism || startsWith(d.name, "nSCHISM_hgrid_node");
    if (schism && !meshTopology(f)) {
        const std::string meshPath = sibling(f.path(), "out2d");
        if (meshPath.empty() || !std::filesystem::exists(meshPath))
            throw Error(f.where() +
                        ": a SCHISM field file without its mesh (an unstructured SCHISM mesh): "
                        "expected the mesh in the sibling file " +
                        (meshPath.empty() ? std::string("out2d_N.nc") : "'" + meshPath + "'") +
                        ", which does not exist");
        m.meshOwned = std::make_unique<NcFile>(meshPath);
        m.meshFile = m.meshOwned.get();
        l.notes.push_back("mesh read from the sibling file '" + meshPath + "'");
    }
    const NcFile &mf = *m.meshFile;
    const MeshSource src = findMesh(mf);
    const std::size_t nodes = src.x->shape.empty() ? 0 : src.x->shape[0];

    // -- the field ------------------------------------------------------------------
    std::string faceDim;
    readConnectivity(mf, src, nodes, m.mesh, faceDim, l.notes);
    const auto usable = [&](const NcVar &v) {
        // Floating-point data (not the integer connectivity / neighbour tables) that is not
        // a coordinate (siglay(siglay, node)).
        if (!ncIsFloating(v.type) || v.dims.size() < 2 || &v == src.conn || hasDim(v, v.name))
            return false;
        if (!hasDim(v, src.nodeDim) && !hasDim(v, faceDim)) return false;
        const std::string t = timeDimOf(f, v);
        const std::size_t spatial = v.dims.size() - (t.empty() ? 0 : 1);
        return spatial == 2;  // (layer, point) or (point, layer)
    };
    const NcVar *fv = nullptr;
    if (!options.variable.empty()) {
        const std::string &n = options.variable;
        fv = f.find(n);
        if (!fv)
            for (const auto &v : f.variables())
                if (f.attText(v, "standard_name") == n || lowerCase(v.name) == lowerCase(n)) {
                    fv = &v;
                    break;
                }
    } else {
        int best = -1;
        for (const auto &v : f.variables()) {
            if (!usable(v) || v.name == "siglay" || v.name == "siglev" ||
                v.name == "zCoordinates" || startsWith(lowerCase(v.name), "sig"))
                continue;
            int score = 16 * hasDim(v, src.nodeDim) + 8 * f.hasAtt(v, "units") +
                        4 * !timeDimOf(f, v).empty();
            // A field that varies (LEOFS's salinity is 0 everywhere): judged on the first
            // step when that is small enough to read in passing.
            const std::string td = timeDimOf(f, v);
            const std::size_t ta =
                td.empty()
                    ? v.dims.size()
                    : std::size_t(std::find(v.dims.begin(), v.dims.end(), td) - v.dims.begin());
            const std::size_t steps = ta < v.dims.size() ? v.shape[ta] : 1;
            if (steps > 0 && v.valueCount() / steps <= (std::size_t(1) << 22)) {
                std::vector<std::size_t> start(v.dims.size(), 0), count = v.shape;
                if (ta < v.dims.size()) count[ta] = 1;
                const std::vector<double> first = f.readUnpacked(v, start, count);
                double lo = INFINITY, hi = -INFINITY;
                for (double x : first)
                    if (std::isfinite(x)) {
                        lo = std::min(lo, x);
                        hi = std::max(hi, x);
                    }
                score += 2 * (hi > lo);
            }
            if (score > best) {
                best = score;
                fv = &v;
            }
        }
    }
    if (!fv || !usable(*fv)) {
        std::string list;
        for (const auto &v : f.variables())
            if (usable(v)) list += (list.empty() ? "" : ", ") + v.name + joinDims(v.dims);
        const std::string what =
            options.variable.empty()
                ? std::string("no 3-D field on the mesh")
                : (fv ? "variable '" + fv->name + "' " + joinDims(fv->dims) +
                            " is not a 3-D field on the mesh"
                      : "no variable named (or with standard_name) '" + options.variable + "'");
        throw Error(f.where() + ": the file is an unstructured " + src.kind + " mesh ('" +
                    src.nodeDim + "' nodes, '" + faceDim + "' faces): " + what +
                    " (expected (time?, layer, " + src.nodeDim + " | " + faceDim + ") or (time?, " +
                    src.nodeDim + ", level)); 3-D fields: " +
                    (list.empty() ? std::string("(none") +
                                        (schism ? ": SCHISM keeps each 3-D variable in its own "
                                                  "file, e.g. salinity_N.nc beside out2d_N.nc)"
                                                : ")")
                                  : list));
    }
    m.fieldVar = fv;
    m.pack = f.packing(*fv);
    m.element = !hasDim(*fv, src.nodeDim);
    l.timeDim = timeDimOf(f, *fv);
    for (std::size_t d = 0; d < fv->dims.size(); ++d) {
        if (fv->dims[d] == l.timeDim) {
            m.timeAxis = d;
        } else if (fv->dims[d] == src.nodeDim || fv->dims[d] == faceDim) {
            m.pointAxis = d;
        } else {
            m.layerAxis = d;
            l.layerDim = fv->dims[d];
        }
    }
    l.pointDim = fv->dims[m.pointAxis];
    m.levelLast = m.layerAxis > m.pointAxis;
    m.npoints = fv->shape[m.pointAxis];
    m.nkFile = int(fv->shape[m.layerAxis]);
    m.nt = m.timeAxis == std::size_t(-1) ? 1 : int(fv->shape[m.timeAxis]);
    if (m.npoints != (m.element ? m.mesh.faceCount : nodes))
        throw Error(f.where(fv->name) + ": expected " +
                    std::to_string(m.element ? m.mesh.faceCount : nodes) + " values along '" +
                    l.pointDim + "' (the mesh's), found " + std::to_string(m.npoints));
    if (m.nkFile < 1 || m.nt < 1)
        throw Error(f.where(fv->name) + ": expected at least one layer and one time step");

    // -- node positions in the lake-local frame ---------------------------------------
    std::vector<double> xs = mf.readAll(*src.x), ys = mf.readAll(*src.y);
    for (std::size_t n = 0; n < nodes; ++n)
        if (!std::isfinite(xs[n]) || !std::isfinite(ys[n]))
            throw Error(mf.where(src.x->name) + ": node " + std::to_string(n) +
                        " has no valid position (expected finite coordinates at every node)");
    m.mesh.nodes.resize(nodes);
    if (isLongitude(mf, *src.x)) {
        bool shifted = false;
        double lon0 = 0, lat0 = 0;
        for (std::size_t n = 0; n < nodes; ++n) {
            if (xs[n] > 180.0) {
                xs[n] -= 360.0;
                shifted = true;
            }
            lon0 += xs[n];
            lat0 += ys[n];
        }
        lon0 /= double(nodes);
        lat0 /= double(nodes);
        const double k = kPi / 180.0 * kEarthRadius, cl = std::cos(lat0 * kPi / 180.0);
        for (std::size_t n = 0; n < nodes; ++n)
            m.mesh.nodes[n] = {(xs[n] - lon0) * k * cl, (ys[n] - lat0) * k};
        g.crsWkt = localEquirectangularWkt(lon0, lat0);
        g.originX = g.originY = 0.0;
        l.geographic = true;
        l.crsName = "local equirectangular about lon " + fmt(lon0) + ", lat " + fmt(lat0);
        l.fileCrsName = "WGS 84 (EPSG:4326)";
        l.crsSource = "node longitudes/latitudes ('" + src.x->name + "', '" + src.y->name + "')";
        if (shifted) l.notes.push_back("0-360 longitudes converted to -180..180");
        l.horizontalDescription = "lon/lat nodes";
    } else {
        double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
        for (std::size_t n = 0; n < nodes; ++n) {
            lo[0] = std::min(lo[0], xs[n]);
            hi[0] = std::max(hi[0], xs[n]);
            lo[1] = std::min(lo[1], ys[n]);
            hi[1] = std::max(hi[1], ys[n]);
        }
        const double mx = metresPerUnit(mf.attText(*src.x, "units")) > 0
                              ? metresPerUnit(mf.attText(*src.x, "units"))
                              : 1.0;
        g.originX = std::round(0.5 * (lo[0] + hi[0]) * mx);
        g.originY = std::round(0.5 * (lo[1] + hi[1]) * mx);
        for (std::size_t n = 0; n < nodes; ++n)
            m.mesh.nodes[n] = {xs[n] * mx - g.originX, ys[n] * mx - g.originY};
        l.horizontalDescription = "projected x/y nodes";
        try {
            const FileCrs crs = fileCrs(mf, *src.x, false);
            if (!crs.wkt.empty() && !crs.geographic) {
                g.crsWkt = crs.wkt;
                l.crsName = l.fileCrsName = crs.name;
                l.crsSource = crs.source;
            }
            for (const auto &n : crs.notes) l.warnings.push_back(n);
        } catch (const Error &e) {
            l.warnings.push_back(std::string("CRS not read: ") + e.what());
        }
        if (g.crsWkt.empty())
            l.warnings.push_back(
                "the mesh's x/y metres have no CRS the file states: a --shoreline or "
                "--bathymetry file cannot be reprojected onto it");
    }

    // -- depth per node -----------------------------------------------------------------
    const NcVar *h = nullptr;
    if (!options.depthVariable.empty()) {
        h = mf.find(options.depthVariable);
        if (!h) throw Error(mf.where() + ": --depth: no variable '" + options.depthVariable + "'");
    }
    if (!h) {
        // The sigma coordinate's formula_terms depth, else h / depth on the nodes.
        if (const NcVar *sig = f.find(l.layerDim)) {
            const auto words = splitWords(f.attText(*sig, "formula_terms"));
            for (std::size_t w = 0; w + 1 < words.size(); ++w)
                if (words[w] == "depth:") h = mf.find(words[w + 1]);
        }
        if (!h)
            h = onDim(mf, src.nodeDim, {"h", "depth", "bathymetry"}, "sea_floor_depth_below_geoid");
    }
    if (!h || h->dims.size() != 1 || h->dims[0] != src.nodeDim)
        throw Error(mf.where() + ": expected the water depth per node (h(" + src.nodeDim +
                    ") or depth(" + src.nodeDim + ")), found " +
                    (h ? "'" + h->name + "' " + joinDims(h->dims) : std::string("none")) +
                    "; name it with --depth");
    l.depthVariable = h->name;
    std::vector<double> hn = mf.readAll(*h);
    if (lowerCase(mf.attText(*h, "positive")) == "up")
        for (double &v : hn) v = -v;
    std::size_t dryNodes = 0;
    for (double v : hn) dryNodes += !(v > 0);
    if (dryNodes) {
        // Triangles with a node at or above the datum are dry at z = 0: left out, so the
        // shoreline runs along the wet part of the mesh.
        std::vector<std::array<int, 3>> wet;
        std::vector<int> faces;
        for (std::size_t t = 0; t < m.mesh.triangles.size(); ++t) {
            const auto &tri = m.mesh.triangles[t];
            if (hn[tri[0]] > 0 && hn[tri[1]] > 0 && hn[tri[2]] > 0) {
                wet.push_back(tri);
                faces.push_back(m.mesh.triangleFace[t]);
            }
        }
        l.warnings.push_back(std::to_string(dryNodes) + " of " + std::to_string(nodes) +
                             " nodes have a depth <= 0 (above the datum): the " +
                             std::to_string(m.mesh.triangles.size() - wet.size()) +
                             " triangles touching them are left out as land, and the shoreline "
                             "follows the wet part of the mesh");
        if (wet.empty())
            throw Error(mf.where(h->name) +
                        ": every triangle has a node with depth <= 0 "
                        "(expected water: a positive depth, positive down)");
        m.mesh.triangles = std::move(wet);
        m.mesh.triangleFace = std::move(faces);
    }
    // -- boundary and grid --------------------------------------------------------------
    std::size_t degenerate = 0;
    const std::size_t clockwise = orientCounterClockwise(m.mesh, &degenerate);
    if (clockwise)
        l.notes.push_back(std::to_string(clockwise) + " of " +
                          std::to_string(m.mesh.triangles.size()) +
                          " triangles are clockwise in the file (reoriented)");
    if (degenerate)
        l.warnings.push_back(std::to_string(degenerate) +
                             " degenerate (zero-area) triangles skipped when resampling");
    std::string pinch;
    try {
        m.shoreline = meshBoundary(m.mesh, &pinch);
    } catch (const Error &e) {
        // Still renderable: the shell then takes the outline of the resampled columns.
        m.shoreline = Shoreline{};
        l.warnings.push_back(std::string("the mesh boundary cannot be the shoreline (") + e.what() +
                             "): the outline of the resampled water columns is used");
    }
    if (!pinch.empty()) l.warnings.push_back(pinch);
    std::size_t holes = 0;
    for (const auto &p : m.shoreline.polygons) holes += p.holes.size();
    if (!m.shoreline.polygons.empty())
        l.notes.push_back("shoreline: the mesh boundary, " +
                          std::to_string(m.shoreline.polygons.size()) + " outer ring(s) and " +
                          std::to_string(holes) + " island(s), " +
                          std::to_string(m.shoreline.vertexCount()) + " boundary nodes");
    std::string why;
    m.raster = meshGrid(m.mesh, 0.0, kMaxColumns, &why);
    rasterizeMesh(m.mesh, m.raster);
    g.nx = m.raster.nx;
    g.ny = m.raster.ny;
    g.dx = g.dy = float(m.raster.dx);
    g.x0 = float(m.raster.x0);
    g.y0 = float(m.raster.y0);
    l.horizontalDescription = "unstructured " + src.kind + " mesh (" + l.horizontalDescription +
                              ", " + std::to_string(nodes) + " nodes, " +
                              std::to_string(m.mesh.faceCount) +
                              " faces) resampled onto a regular grid: " + why +
                              "; barycentric in each triangle, blank outside the mesh";
    if (m.element)
        l.notes.push_back("'" + fv->name + "' is element-centred ('" + l.pointDim +
                          "'): each column takes the value of the element containing it");

    g.depth.assign(std::size_t(g.nx) * g.ny, kNaN);
    for (std::size_t c = 0; c < g.depth.size(); ++c) {
        const int t = m.raster.triangle[c];
        if (t < 0) continue;
        const auto &tri = m.mesh.triangles[t];
        double d = 0;
        bool ok = true;
        for (int q = 0; q < 3; ++q) {
            ok = ok && hn[tri[q]] > 0;
            d += m.raster.weights[c][q] * hn[tri[q]];
        }
        if (ok && d > 0) g.depth[c] = float(d);
    }

    // -- vertical -----------------------------------------------------------------------
    g.vertical = VerticalKind::Sigma;
    const int K = m.nkFile;
    if (schism || !f.find(l.layerDim)) {
        // SCHISM: the z of every level per node and step, from zCoordinates_N.nc.
        const std::string zPath =
            f.find("zCoordinates") ? f.path() : sibling(f.path(), "zCoordinates");
        if (zPath.empty() || !std::filesystem::exists(zPath))
            throw Error(f.where(fv->name) + ": the layer dimension '" + l.layerDim +
                        "' has no sigma coordinate, and no per-node z levels were found "
                        "(expected a sibling zCoordinates_N.nc, as SCHISM writes)");
        if (zPath != f.path()) m.zOwned = std::make_unique<NcFile>(zPath);
        const NcFile &zf = m.zOwned ? *m.zOwned : f;
        m.zVar = zf.find("zCoordinates");
        if (!m.zVar || m.zVar->dims != fv->dims || m.zVar->shape != fv->shape)
            throw Error(zf.where("zCoordinates") + ": expected the same dimensions as '" +
                        fv->name + "' " + joinDims(fv->dims) + ", found " +
                        (m.zVar ? joinDims(m.zVar->dims) : std::string("no such variable")));
        m.zPack = zf.packing(*m.zVar);
        // Levels: as many as the most wet levels of any node at step 0, evenly spread.
        std::vector<float> z0;
        {
            std::vector<std::size_t> start(fv->dims.size(), 0), count = fv->shape;
            if (m.timeAxis != std::size_t(-1)) count[m.timeAxis] = 1;
            std::vector<double> raw(m.npoints * K);
            zf.readRaw(*m.zVar, start, count, raw.data(), "reading zCoordinates");
            int most = 1;
            for (std::size_t p = 0; p < m.npoints; ++p) {
                int wet = 0;
                for (int q = 0; q < K; ++q)
                    wet += std::isfinite(m.zPack.unpackDouble(
                        raw[m.levelLast ? p * K + q : std::size_t(q) * m.npoints + p]));
                most = std::max(most, wet);
            }
            m.levels.resize(most);
            for (int k = 0; k < most; ++k) m.levels[k] = (float(k) + 0.5f) / float(most);
        }
        l.verticalDescription = "per-node z levels ('zCoordinates' in '" + zf.path() +
                                "', bottom-up, free surface to bed) remapped per step onto " +
                                std::to_string(m.levels.size()) + " evenly spaced depth fractions";
        l.notes.push_back(
            "each node's levels become depth fractions (eta - z) / (eta - z_bed) "
            "per time step, then linear in that fraction onto the grid's layers");
        l.warnings.push_back(
            "the free surface (eta) is drawn at z = 0 and the bed at the "
            "depth variable's value: the water level's rise and fall is not "
            "drawn");
    } else {
        const NcVar &sig = *f.find(l.layerDim);
        std::vector<double> s = f.readAll(sig);
        const bool perNode = sig.dims.size() == 2 && hasDim(sig, src.nodeDim);
        if (!(sig.dims.size() == 1 || perNode) ||
            s.size() != (perNode ? nodes * K : std::size_t(K)))
            throw Error(f.where(sig.name) + ": expected the sigma of each layer as (" + l.layerDim +
                        ") or (" + l.layerDim + ", " + src.nodeDim + "), found " +
                        joinDims(sig.dims));
        bool negative = true;
        for (double v : s) negative = negative && v <= 1e-6;
        for (double &v : s) {
            if (!std::isfinite(v) || v < -1.0 - 1e-4 || v > 1.0 + 1e-4)
                throw Error(f.where(sig.name) +
                            ": expected sigma values in [-1, 0] (or [0, 1]), found " + fmt(v));
            v = negative ? -v : v;  // depth fraction
        }
        const std::size_t stride = perNode ? nodes : 1;
        // Point fractions (nodes, or faces as the mean of their nodes).
        const std::size_t np = m.npoints;
        std::vector<float> frac(np * K);
        for (int k = 0; k < K; ++k)
            for (std::size_t p = 0; p < np; ++p) {
                double v = 0;
                if (!perNode) {
                    v = s[k];
                } else if (!m.element) {
                    v = s[std::size_t(k) * stride + p];
                } else {
                    v = kNaN;  // an element's sigma: the mean of its nodes', below
                }
                frac[p * K + k] = float(v);
            }
        const NcVar *centre = f.find(l.layerDim + "_center");
        if (m.element && perNode && centre && centre->dims.size() == 2 &&
            centre->dims[0] == l.layerDim && centre->dims[1] == l.pointDim) {
            // FVCOM's own element sigma (siglay_center(siglay, nele)).
            const std::vector<double> sc = f.readAll(*centre);
            for (int k = 0; k < K; ++k)
                for (std::size_t p = 0; p < np; ++p) {
                    const double v = sc[std::size_t(k) * np + p];
                    frac[p * K + k] = float(negative ? -v : v);
                }
            l.notes.push_back("element sigma from '" + centre->name + "'");
        } else if (m.element && perNode) {
            std::vector<double> sum(np * K, 0.0);
            std::vector<int> n(np, 0);
            std::vector<char> seen(np, 0);
            for (std::size_t t = 0; t < m.mesh.triangles.size(); ++t) {
                const int face = m.mesh.triangleFace[t];
                if (seen[face]) continue;  // the first triangle of a face
                seen[face] = 1;
                for (int q = 0; q < 3; ++q) {
                    ++n[face];
                    for (int k = 0; k < K; ++k)
                        sum[face * K + k] += s[std::size_t(k) * stride + m.mesh.triangles[t][q]];
                }
            }
            for (std::size_t p = 0; p < np; ++p)
                for (int k = 0; k < K; ++k)
                    frac[p * K + k] = n[p] ? float(sum[p * K + k] / n[p]) : kNaN;
        }
        // Global levels: the mean fraction of each layer; uniform if every point matches.
        m.levels.assign(K, 0.f);
        double dev = 0;
        for (int k = 0; k < K; ++k) {
            double acc = 0;
            for (std::size_t p = 0; p < np; ++p) acc += frac[p * K + k];
            m.levels[k] = float(acc / double(np));
        }
        for (int k = 0; k < K; ++k)
            for (std::size_t p = 0; p < np; ++p)
                dev = std::max(dev, std::abs(double(frac[p * K + k]) - m.levels[k]));
        if (K > 1 && m.levels[0] > m.levels[K - 1]) {
            m.flipK = true;
            std::reverse(m.levels.begin(), m.levels.end());
        }
        for (int k = 1; k < K; ++k)
            if (!(m.levels[k] > m.levels[k - 1]))
                throw Error(f.where(sig.name) +
                            ": expected the layers' sigma to be strictly monotonic, found "
                            "mean depth fractions " +
                            fmt(m.levels[k - 1]) + " and " + fmt(m.levels[k]));
        if (dev > 1e-4) {
            m.fractions = std::move(frac);
            l.notes.push_back("sigma varies between nodes (by up to " + fmt(dev, 3) +
                              "): each node's column is remapped, linear in sigma, onto the "
                              "layers' mean depth fractions");
        }
        l.verticalDescription = std::string("ocean_sigma_coordinate '") + sig.name + "' " +
                                joinDims(sig.dims) + (perNode ? " (per node)" : "");
        // The water above the file's top interface (e.g. a file that keeps only the bottom
        // layers): an extra blank layer, so only the layers given are drawn.
        double top = 1.5 * m.levels[0] - (K > 1 ? 0.5 * m.levels[1] : 0.5 * m.levels[0]);
        if (const NcVar *lev = f.find("siglev")) {
            const std::vector<double> sv = f.readAll(*lev);
            if (!sv.empty()) {
                double mn = INFINITY, mx = -INFINITY;
                for (double v : sv) {
                    mn = std::min(mn, std::abs(v));
                    mx = std::max(mx, std::abs(v));
                }
                (void)mx;
                top = mn;
            }
        }
        if (top > 0.02) {
            m.blankTop = 1;
            const float at = float(std::max(0.0, top - 0.005));
            l.notes.push_back("the file's layers cover depth fractions " + fmt(top, 4) +
                              " .. 1 only: the water above is blank (an extra blank layer k = 0 "
                              "at depth fraction " +
                              fmt(at, 4) + ")");
            g.levels.push_back(at);
        }
        l.warnings.push_back(
            "the free surface (zeta) is not applied: layers are at sigma * h below z = 0");
    }
    g.levels.insert(g.levels.end(), m.levels.begin(), m.levels.end());
    g.nk = int(g.levels.size());
    m.grid = g;
    return std::unique_ptr<UnstructuredField>(new UnstructuredField(std::move(impl)));
}

/// vals: npoints x levels.size(), the file's layers at the grid's target fractions.
void UnstructuredField::Impl::columnsAt(int t, std::vector<float> &vals) const {
    const NcVar &v = *fieldVar;
    std::vector<std::size_t> start(v.dims.size(), 0), count = v.shape;
    if (timeAxis != std::size_t(-1)) {
        start[timeAxis] = std::size_t(t);
        count[timeAxis] = 1;
    }
    const int K = nkFile, L = int(levels.size());
    const std::size_t np = npoints;
    std::vector<float> raw(np * K);
    const std::string what = "reading variable '" + v.name + "' at time step " + std::to_string(t);
    file->readRaw(v, start, count, raw.data(), what);
    const auto at = [&](std::size_t p, int q) {
        return levelLast ? p * K + q : std::size_t(q) * np + p;
    };
    vals.assign(np * L, kNaN);
    if (!zVar && fractions.empty()) {
        for (std::size_t p = 0; p < np; ++p)
            for (int k = 0; k < L; ++k)
                vals[p * L + k] = pack.unpack(double(raw[at(p, flipK ? K - 1 - k : k)]));
        return;
    }
    std::vector<float> z;
    if (zVar) {
        z.resize(np * K);
        (zOwned ? *zOwned : *file).readRaw(*zVar, start, count, z.data(), "reading zCoordinates");
    }
    std::vector<std::pair<float, float>> col(K);
    std::vector<float> from(K), value(K);
    for (std::size_t p = 0; p < np; ++p) {
        int n = 0;
        if (zVar) {
            float eta = -INFINITY, bed = INFINITY;
            for (int q = 0; q < K; ++q) {
                const float zq = zPack.unpack(double(z[at(p, q)]));
                if (!std::isfinite(zq)) continue;
                eta = std::max(eta, zq);
                bed = std::min(bed, zq);
            }
            const float span = eta - bed;
            for (int q = 0; q < K; ++q) {
                const float zq = zPack.unpack(double(z[at(p, q)]));
                const float val = pack.unpack(double(raw[at(p, q)]));
                if (!std::isfinite(zq) || !std::isfinite(val)) continue;
                col[n++] = {span > 1e-3f ? (eta - zq) / span : 0.5f, val};
            }
        } else {
            for (int q = 0; q < K; ++q) {
                const float val = pack.unpack(double(raw[at(p, q)]));
                const float fr = fractions[p * K + q];
                if (std::isfinite(val) && std::isfinite(fr)) col[n++] = {fr, val};
            }
        }
        std::sort(col.begin(), col.begin() + n);
        for (int q = 0; q < n; ++q) {
            from[q] = col[q].first;
            value[q] = col[q].second;
        }
        remapColumn(from.data(), value.data(), n, levels.data(), &vals[p * L], L);
    }
}

void UnstructuredField::readStep(int t, std::vector<float> &out) const {
    const Impl &m = *m_impl;
    const GridGeometry &g = m.grid;
    std::vector<float> vals;
    m.columnsAt(t, vals);
    const int L = int(m.levels.size());
    out.assign(g.voxelCount(), kNaN);
    for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
            const std::size_t c = g.columnIndex(i, j);
            const int tri = m.raster.triangle[c];
            if (tri < 0 || !std::isfinite(g.depth[c])) continue;
            if (m.element) {
                const std::size_t face = std::size_t(m.mesh.triangleFace[tri]);
                for (int k = 0; k < L; ++k)
                    out[g.voxelIndex(i, j, k + m.blankTop)] = vals[face * L + k];
                continue;
            }
            const auto &nodes = m.mesh.triangles[tri];
            const auto &w = m.raster.weights[c];
            for (int k = 0; k < L; ++k) {
                // Barycentric, renormalised over the corners with a value.
                float sum = 0.f, wsum = 0.f;
                for (int q = 0; q < 3; ++q) {
                    const float v = vals[std::size_t(nodes[q]) * L + k];
                    if (std::isnan(v)) continue;
                    sum += w[q] * v;
                    wsum += w[q];
                }
                if (wsum > 1e-6f) out[g.voxelIndex(i, j, k + m.blankTop)] = sum / wsum;
            }
        }
}

}  // namespace lakecast
