// dataset.cpp -- the CF NetCDF reader (netCDF-C stays in this file).
#include "src/io/dataset.h"

#include <cpl_conv.h>
#include <netcdf.h>
#include <ogr_srs_api.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>

#include "geometry/error.h"
#include "src/io/cf_time.h"

namespace lakecast {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr double kEarthRadius = 6371008.8;  // mean Earth radius (m), local equirectangular
constexpr double kPi = 3.14159265358979323846;

enum class Role { None, Time, Layer, Y, X };

std::string lower(std::string s) {
    for (char &c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::string joinDims(const std::vector<std::string> &dims) {
    std::string r = "(";
    for (std::size_t i = 0; i < dims.size(); ++i) r += (i ? ", " : "") + dims[i];
    return r + ")";
}

std::string fmtNum(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
}

const char *typeName(nc_type t) {
    switch (t) {
        case NC_BYTE:
            return "byte";
        case NC_CHAR:
            return "char";
        case NC_SHORT:
            return "short";
        case NC_INT:
            return "int";
        case NC_FLOAT:
            return "float";
        case NC_DOUBLE:
            return "double";
        case NC_UBYTE:
            return "ubyte";
        case NC_USHORT:
            return "ushort";
        case NC_UINT:
            return "uint";
        case NC_INT64:
            return "int64";
        case NC_UINT64:
            return "uint64";
        case NC_STRING:
            return "string";
        default:
            return "other";
    }
}

bool isNumeric(nc_type t) { return t != NC_CHAR && t != NC_STRING && t <= NC_UINT64; }

// ---- attributes -------------------------------------------------------------------

bool hasAtt(int nc, int var, const char *name) {
    return nc_inq_att(nc, var, name, nullptr, nullptr) == NC_NOERR;
}

std::string attText(int nc, int var, const char *name) {
    nc_type t;
    std::size_t len;
    if (nc_inq_att(nc, var, name, &t, &len) != NC_NOERR) return {};
    if (t == NC_CHAR) {
        std::string s(len, '\0');
        if (len) nc_get_att_text(nc, var, name, s.data());
        while (!s.empty() && s.back() == '\0') s.pop_back();
        return s;
    }
    if (t == NC_STRING && len >= 1) {
        std::vector<char *> v(len);
        nc_get_att_string(nc, var, name, v.data());
        std::string s = v[0] ? v[0] : "";
        nc_free_string(len, v.data());
        return s;
    }
    return {};
}

bool attDoubles(int nc, int var, const char *name, std::vector<double> &out,
                nc_type *type = nullptr) {
    nc_type t;
    std::size_t len;
    if (nc_inq_att(nc, var, name, &t, &len) != NC_NOERR || !isNumeric(t) || len == 0) return false;
    out.resize(len);
    if (nc_get_att_double(nc, var, name, out.data()) != NC_NOERR) return false;
    if (type) *type = t;
    return true;
}

std::string attAsText(int nc, int var, const char *name) {
    nc_type t;
    std::size_t len;
    if (nc_inq_att(nc, var, name, &t, &len) != NC_NOERR) return {};
    if (t == NC_CHAR || t == NC_STRING) return attText(nc, var, name);
    std::vector<double> v;
    if (!attDoubles(nc, var, name, v)) return {};
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + fmtNum(v[i]);
    return s;
}

// ---- packing, fill, valid range -----------------------------------------------------

double defaultFill(nc_type t, bool &has) {
    has = true;
    switch (t) {
        case NC_SHORT:
            return NC_FILL_SHORT;
        case NC_INT:
            return NC_FILL_INT;
        case NC_FLOAT:
            return double(NC_FILL_FLOAT);
        case NC_DOUBLE:
            return NC_FILL_DOUBLE;
        case NC_USHORT:
            return NC_FILL_USHORT;
        case NC_UINT:
            return NC_FILL_UINT;
        case NC_INT64:
            return double(NC_FILL_INT64);
        case NC_UINT64:
            return double(NC_FILL_UINT64);
        default:
            has = false;
            return 0.0;  // bytes: no default fill (as netCDF4-python)
    }
}

/// How raw values of one variable become physical values (NaN = invalid).
struct Packing {
    double scale = 1.0, offset = 0.0;
    bool packed = false;
    bool hasFill = false;
    double fill = 0.0;
    std::vector<double> missing;
    bool hasMin = false, hasMax = false;
    double vmin = 0.0, vmax = 0.0;
    bool rangeIsRaw = true;  // valid_* in packed units (same type as the variable)
    std::string note;

    double unpackDouble(double raw) const {
        constexpr double nan = std::numeric_limits<double>::quiet_NaN();
        if (std::isnan(raw)) return nan;
        if (hasFill && raw == fill) return nan;
        for (double m : missing)
            if (raw == m) return nan;
        const double v = raw * scale + offset;
        const double cmp = rangeIsRaw ? raw : v;
        if (hasMin && cmp < vmin) return nan;
        if (hasMax && cmp > vmax) return nan;
        if (!std::isfinite(v)) return nan;
        return v;
    }
    float unpack(double raw) const { return float(unpackDouble(raw)); }
};

Packing readPacking(int nc, int var, nc_type varType) {
    Packing p;
    std::vector<double> v;
    nc_type packType = varType;
    if (attDoubles(nc, var, "scale_factor", v, &packType)) {
        p.scale = v[0];
        p.packed = true;
    }
    nc_type offType = varType;
    if (attDoubles(nc, var, "add_offset", v, &offType)) {
        p.offset = v[0];
        p.packed = true;
        if (packType == varType) packType = offType;
    }
    nc_type ft;
    if (attDoubles(nc, var, "_FillValue", v, &ft)) {
        if (ft == varType) {
            p.hasFill = true;
            p.fill = v[0];
        } else {
            // ROMS writes a float _FillValue on short variables; it cannot apply to the
            // stored values, so (like netCDF4-python) it is ignored.
            p.note = std::string("_FillValue (") + typeName(ft) + " " + fmtNum(v[0]) +
                     ") ignored: it cannot apply to a " + typeName(varType) + " variable";
        }
    } else {
        p.fill = defaultFill(varType, p.hasFill);
    }
    if (attDoubles(nc, var, "missing_value", v, &ft)) {
        if (ft == varType || !p.packed)
            p.missing = v;
        else
            for (double m : v) p.missing.push_back((m - p.offset) / p.scale);
    }
    // CF: valid_* are in packed units when they have the variable's type, else unpacked.
    nc_type rt = varType;
    if (attDoubles(nc, var, "valid_range", v, &rt) && v.size() >= 2) {
        p.hasMin = p.hasMax = true;
        p.vmin = v[0];
        p.vmax = v[1];
    } else {
        nc_type t1 = varType, t2 = varType;
        if (attDoubles(nc, var, "valid_min", v, &t1)) {
            p.hasMin = true;
            p.vmin = v[0];
            rt = t1;
        }
        if (attDoubles(nc, var, "valid_max", v, &t2)) {
            p.hasMax = true;
            p.vmax = v[0];
            rt = t2;
        }
    }
    p.rangeIsRaw = !p.packed || rt == varType;
    return p;
}

// ---- the open file ------------------------------------------------------------------

struct NcVar {
    int id = -1;
    std::string name;
    nc_type type = NC_NAT;
    std::vector<int> dimIds;
    std::vector<std::string> dims;
    std::vector<std::size_t> shape;
};

bool isDegreesEast(const std::string &u) {
    const std::string l = lower(u);
    return l == "degrees_east" || l == "degree_east" || l == "degree_e" || l == "degrees_e" ||
           l == "degreee" || l == "degreese";
}
bool isDegreesNorth(const std::string &u) {
    const std::string l = lower(u);
    return l == "degrees_north" || l == "degree_north" || l == "degree_n" || l == "degrees_n" ||
           l == "degreen" || l == "degreesn";
}
double metresPerUnit(const std::string &u) {
    const std::string l = lower(u);
    if (l == "m" || l == "meter" || l == "meters" || l == "metre" || l == "metres") return 1.0;
    if (l == "km" || l == "kilometer" || l == "kilometers" || l == "kilometre" || l == "kilometres")
        return 1000.0;
    return 0.0;
}

bool inList(const std::string &s, std::initializer_list<const char *> names) {
    for (const char *n : names)
        if (s == n) return true;
    return false;
}

bool startsWith(const std::string &s, const char *p) { return s.rfind(p, 0) == 0; }

// Sigma/s-coordinate standard names (CF Appendix D).
bool isSigmaLikeName(const std::string &sn) {
    return startsWith(sn, "ocean_sigma") || startsWith(sn, "ocean_s_coordinate") ||
           startsWith(sn, "ocean_double_sigma") || sn == "atmosphere_sigma_coordinate";
}

}  // namespace

struct Dataset::Impl {
    std::string path;
    int nc = -1;
    std::vector<NcVar> vars;
    std::vector<DimensionSummary> dims;
    std::vector<AttributeSummary> globals;

    const NcVar *field = nullptr;
    VariableSummary summary;
    Packing pack;
    GridGeometry grid;
    FieldLayout layout;
    std::vector<Role> roles;  // per field dim
    int nt = 1;
    std::vector<double> times;
    std::vector<std::string> labels;
    std::vector<double> timeValues;      // the time coordinate as stored (unpacked)
    std::optional<CfTimeAxis> timeAxis;  // empty without a time coordinate
    std::vector<unsigned char> water;    // per column, grid order
    bool blankBelowBed = false;

    ~Impl() {
        if (nc >= 0) nc_close(nc);
    }
    /// Opens the file and reads dimensions, global attributes and the variable list.
    void openHeader(const std::string &path);

    std::string where(const std::string &var = {}) const {
        return var.empty() ? "'" + path + "'" : "'" + path + "': variable '" + var + "'";
    }
    void check(int status, const std::string &what) const {
        if (status != NC_NOERR) throw Error(where() + ": " + what + ": " + nc_strerror(status));
    }
    const NcVar *find(const std::string &name) const {
        for (const auto &v : vars)
            if (v.name == name) return &v;
        return nullptr;
    }
    /// The 1D coordinate variable of a dimension (same name), or nullptr.
    const NcVar *coordinateOf(const std::string &dim) const {
        const NcVar *v = find(dim);
        return (v && v->dims.size() == 1 && v->dims[0] == dim) ? v : nullptr;
    }
    std::vector<std::string> dataVariables() const {
        std::vector<std::string> r;
        for (const auto &v : vars) {
            if (v.dims.size() < 2 || !isNumeric(v.type) || coordinateOf(v.name)) continue;
            r.push_back(v.name + joinDims(v.dims));
        }
        return r;
    }
    /// "fields: a(...), b(...); other data variables: ..." (3D/4D fields first).
    std::string availableList() const {
        std::string fields, others;
        for (const auto &v : vars) {
            if (v.dims.size() < 2 || !isNumeric(v.type) || coordinateOf(v.name)) continue;
            std::string &s = v.dims.size() >= 3 ? fields : others;
            s += (s.empty() ? "" : ", ") + v.name + joinDims(v.dims);
        }
        std::string r = fields.empty() ? std::string("(no 3D/4D fields)") : fields;
        if (!others.empty()) r += "; other data variables: " + others;
        return r;
    }

    /// Reads a whole variable (or the hyperslab start/count) unpacked, NaN invalid.
    std::vector<double> readUnpackedDouble(const NcVar &v, const std::vector<std::size_t> &start,
                                           const std::vector<std::size_t> &count) const {
        std::size_t n = 1;
        for (auto c : count) n *= c;
        std::vector<double> raw(n);
        if (n)
            check(nc_get_vara_double(nc, v.id, start.data(), count.data(), raw.data()),
                  "reading variable '" + v.name + "'");
        const Packing p = readPacking(nc, v.id, v.type);
        for (double &r : raw) r = p.unpackDouble(r);
        return raw;
    }
    std::vector<float> readUnpacked(const NcVar &v, const std::vector<std::size_t> &start,
                                    const std::vector<std::size_t> &count) const {
        const auto d = readUnpackedDouble(v, start, count);
        return std::vector<float>(d.begin(), d.end());
    }
    std::vector<float> readAll(const NcVar &v) const {
        std::vector<std::size_t> start(v.shape.size(), 0);
        return readUnpacked(v, start, v.shape);
    }
    /// Coordinates: doubles (UTM northings do not fit a float to the metre).
    std::vector<double> readAllDouble(const NcVar &v) const {
        std::vector<std::size_t> start(v.shape.size(), 0);
        return readUnpackedDouble(v, start, v.shape);
    }
    double readScalar(const NcVar &v) const {
        std::vector<std::size_t> start(v.shape.size(), 0), count(v.shape.size(), 1);
        const auto r = readUnpacked(v, start, count);
        return r.empty() ? std::nan("") : r[0];
    }

    Role roleOfDim(const std::string &dim) const {
        if (const NcVar *c = coordinateOf(dim)) {
            const std::string axis = lower(attText(nc, c->id, "axis"));
            if (axis == "t") return Role::Time;
            if (axis == "z") return Role::Layer;
            if (axis == "y") return Role::Y;
            if (axis == "x") return Role::X;
            const std::string sn = lower(attText(nc, c->id, "standard_name"));
            if (sn == "time") return Role::Time;
            if (isSigmaLikeName(sn) || sn == "depth" || sn == "altitude" || sn == "height" ||
                startsWith(sn, "model_level_number"))
                return Role::Layer;
            if (sn == "projection_y_coordinate" || sn == "latitude" || sn == "grid_latitude")
                return Role::Y;
            if (sn == "projection_x_coordinate" || sn == "longitude" || sn == "grid_longitude")
                return Role::X;
            const std::string units = attText(nc, c->id, "units");
            if (lower(units).find(" since ") != std::string::npos) return Role::Time;
            if (isDegreesNorth(units)) return Role::Y;
            if (isDegreesEast(units)) return Role::X;
            if (hasAtt(nc, c->id, "positive")) return Role::Layer;
        }
        const std::string n = lower(dim);
        if (inList(n, {"time", "ocean_time", "t", "times", "time_counter", "nt"}))
            return Role::Time;
        if (inList(n, {"sigma", "s_rho", "layer", "layers", "depth", "z", "lev", "level", "levels",
                       "k", "nz", "kmax", "nlay", "sigma_layers", "siglay", "zc", "deptht"}))
            return Role::Layer;
        if (inList(n, {"y", "eta_rho", "lat", "latitude", "j", "ny", "row", "rows", "eta", "nj",
                       "northing"}))
            return Role::Y;
        if (inList(n, {"x", "xi_rho", "lon", "longitude", "i", "nx", "col", "cols", "column", "xi",
                       "ni", "easting"}))
            return Role::X;
        if (startsWith(n, "eta_")) return Role::Y;
        if (startsWith(n, "xi_")) return Role::X;
        if (startsWith(n, "s_")) return Role::Layer;
        return Role::None;
    }

    /// Assigns (time, layer, y, x) to the dims of v; empty roles if impossible.
    bool assignRoles(const NcVar &v, std::vector<Role> &r, std::string &why) const {
        r.assign(v.dims.size(), Role::None);
        for (std::size_t d = 0; d < v.dims.size(); ++d) r[d] = roleOfDim(v.dims[d]);
        // Duplicates: keep the first, re-assign the others later.
        for (std::size_t d = 0; d < r.size(); ++d)
            for (std::size_t e = 0; e < d; ++e)
                if (r[d] != Role::None && r[d] == r[e]) r[d] = Role::None;
        std::vector<Role> missing;
        for (Role want : {Role::Time, Role::Layer, Role::Y, Role::X})
            if (std::find(r.begin(), r.end(), want) == r.end()) missing.push_back(want);
        std::vector<std::size_t> unassigned;
        for (std::size_t d = 0; d < r.size(); ++d)
            if (r[d] == Role::None && v.shape[d] != 1) unassigned.push_back(d);
        if (unassigned.size() < missing.size() && !missing.empty() && missing[0] == Role::Time)
            missing.erase(missing.begin());
        if (unassigned.size() > missing.size()) {
            why = "dimension '" + v.dims[unassigned[0]] + "' is not time, layer, y or x";
            return false;
        }
        // Pair the remaining dims with the missing roles in CF order (T, Z, Y, X),
        // aligned to the right (the CF-recommended order).
        const std::size_t skip = missing.size() - unassigned.size();
        for (std::size_t q = 0; q < unassigned.size(); ++q) r[unassigned[q]] = missing[skip + q];
        const auto has = [&](Role x) { return std::find(r.begin(), r.end(), x) != r.end(); };
        if (!has(Role::X) || !has(Role::Y) || !has(Role::Layer)) {
            why = "expected a 3D or 4D field (time?, layer, y, x), found " +
                  std::to_string(v.dims.size()) + " dimension" + (v.dims.size() == 1 ? "" : "s") +
                  " " + joinDims(v.dims);
            if (v.dims.size() >= 3 && !has(Role::Layer)) why += " with no layer dimension";
            return false;
        }
        return true;
    }

    int score(const NcVar &v) const {
        // Prefer fields on the main (rho) grid with units.
        int s = 0;
        for (const auto &d : v.dims)
            if (inList(lower(d),
                       {"x", "y", "xi_rho", "eta_rho", "lon", "lat", "longitude", "latitude"}))
                ++s;
        if (hasAtt(nc, v.id, "units")) ++s;
        return s;
    }

    void chooseField(const DatasetOptions &o) {
        if (!o.variable.empty()) {
            const NcVar *v = find(o.variable);
            if (!v)
                for (const auto &c : vars)
                    if (attText(nc, c.id, "standard_name") == o.variable) {
                        v = &c;
                        break;
                    }
            if (!v)
                for (const auto &c : vars)
                    if (lower(c.name) == lower(o.variable)) {
                        v = &c;
                        break;
                    }
            if (!v)
                throw Error(where() + ": no variable named (or with standard_name) '" + o.variable +
                            "'; available: " + availableList());
            std::string why;
            if (!isNumeric(v->type))
                throw Error(where(v->name) + ": expected a numeric field, found type " +
                            typeName(v->type));
            if (!assignRoles(*v, roles, why)) throw Error(where(v->name) + ": " + why);
            field = v;
            return;
        }
        int best = -1;
        for (const auto &c : vars) {
            if (!isNumeric(c.type) || c.dims.size() < 3 || coordinateOf(c.name)) continue;
            std::vector<Role> r;
            std::string why;
            if (!assignRoles(c, r, why)) continue;
            const int s = score(c);
            if (s > best) {
                best = s;
                field = &c;
                roles = r;
            }
        }
        if (!field) {
            const auto d = dataVariables();
            std::string list;
            for (std::size_t i = 0; i < d.size(); ++i) list += (i ? ", " : "") + d[i];
            throw Error(where() +
                        ": no 3D or 4D field (time?, layer, y, x) found; data variables: " +
                        (list.empty() ? std::string("(none)") : list));
        }
    }

    std::string dimOf(Role role) const {
        for (std::size_t d = 0; d < roles.size(); ++d)
            if (roles[d] == role) return field->dims[d];
        return {};
    }
    std::size_t lenOf(Role role) const {
        for (std::size_t d = 0; d < roles.size(); ++d)
            if (roles[d] == role) return field->shape[d];
        return 1;
    }

    /// A 2D variable on (y, x) in either order, read into grid order (flips applied).
    std::vector<float> readColumns(const NcVar &v) const {
        const std::string yd = layout.yDim, xd = layout.xDim;
        if (v.dims.size() < 2)
            throw Error(where(v.name) + ": expected dims (" + yd + ", " + xd + "), found " +
                        joinDims(v.dims));
        // Allow leading singleton/time dims (take index 0).
        int yi = -1, xi = -1;
        for (std::size_t d = 0; d < v.dims.size(); ++d) {
            if (v.dims[d] == yd) yi = int(d);
            if (v.dims[d] == xd) xi = int(d);
        }
        if (yi < 0 || xi < 0)
            throw Error(where(v.name) + ": expected dims (" + yd + ", " + xd + "), found " +
                        joinDims(v.dims));
        std::vector<std::size_t> start(v.dims.size(), 0), count(v.dims.size(), 1);
        count[yi] = v.shape[yi];
        count[xi] = v.shape[xi];
        const auto raw = readUnpacked(v, start, count);
        const std::size_t sx = xi > yi ? 1 : v.shape[yi];
        const std::size_t sy = xi > yi ? v.shape[xi] : 1;
        std::vector<float> out(grid.columnCount());
        for (int j = 0; j < grid.ny; ++j)
            for (int i = 0; i < grid.nx; ++i) {
                const int jf = layout.flippedY ? grid.ny - 1 - j : j;
                const int iff = layout.flippedX ? grid.nx - 1 - i : i;
                out[grid.columnIndex(i, j)] = raw[std::size_t(jf) * sy + std::size_t(iff) * sx];
            }
        return out;
    }

    /// A variable on the field's (y, x) dimensions (plus singleton dims).
    bool onFieldGrid(const NcVar &v) const {
        int n = 0;
        for (std::size_t d = 0; d < v.dims.size(); ++d) {
            if (v.dims[d] == layout.yDim || v.dims[d] == layout.xDim)
                ++n;
            else if (v.shape[d] != 1)
                return false;
        }
        return n == 2;
    }

    /// A 2D variable on a neighbouring (staggered, e.g. ROMS rho vs u/v) grid: used as is
    /// when it has the same shape, averaged over neighbours when it has one more row or
    /// column. Returns false (and leaves out empty) when it does not fit.
    bool readStaggered(const NcVar &v, std::vector<float> &out, std::string &how) const {
        std::vector<std::size_t> big;
        for (std::size_t d = 0; d < v.dims.size(); ++d)
            if (v.shape[d] != 1) big.push_back(d);
        if (big.size() != 2) return false;
        const Role r0 = roleOfDim(v.dims[big[0]]), r1 = roleOfDim(v.dims[big[1]]);
        const bool yFirst = !(r0 == Role::X && r1 == Role::Y);
        const std::size_t vy = v.shape[yFirst ? big[0] : big[1]],
                          vx = v.shape[yFirst ? big[1] : big[0]];
        const std::size_t ny = std::size_t(grid.ny), nx = std::size_t(grid.nx);
        const int ax = vx == nx + 1 && vy == ny ? 1 : 0, ay = vy == ny + 1 && vx == nx ? 1 : 0;
        if (!((vx == nx && vy == ny) || ax || ay)) return false;
        const auto raw = readAll(v);
        const auto at = [&](std::size_t j, std::size_t i) {
            return yFirst ? raw[j * vx + i] : raw[i * vy + j];
        };
        out.assign(grid.columnCount(), kNaN);
        for (int j = 0; j < grid.ny; ++j)
            for (int i = 0; i < grid.nx; ++i) {
                const std::size_t jf = std::size_t(layout.flippedY ? grid.ny - 1 - j : j);
                const std::size_t iff = std::size_t(layout.flippedX ? grid.nx - 1 - i : i);
                out[grid.columnIndex(i, j)] = 0.5f * (at(jf, iff) + at(jf + ay, iff + ax));
            }
        how = ax || ay ? "averaged from the neighbouring " + joinDims(v.dims) + " points"
                       : "taken from " + joinDims(v.dims) + " at the same indices (approximation)";
        return true;
    }

    const NcVar *find2D(const std::string &explicitName, const char *what,
                        std::initializer_list<const char *> names, const char *snPart) const {
        if (!explicitName.empty()) {
            const NcVar *v = find(explicitName);
            if (!v)
                throw Error(where() + ": " + what + " variable '" + explicitName +
                            "' not found; available: " + availableList());
            return v;
        }
        const auto onGrid = [&](const NcVar &v) { return onFieldGrid(v); };
        for (const char *n : names)
            for (const auto &v : vars)
                if (lower(v.name) == n && onGrid(v) && isNumeric(v.type)) return &v;
        if (snPart)
            for (const auto &v : vars)
                if (onGrid(v) &&
                    lower(attText(nc, v.id, "standard_name")).find(snPart) != std::string::npos)
                    return &v;
        return nullptr;
    }

    void setupHorizontal() {
        grid.nx = int(lenOf(Role::X));
        grid.ny = int(lenOf(Role::Y));
        const NcVar *cx = coordinateOf(layout.xDim);
        const NcVar *cy = coordinateOf(layout.yDim);
        const auto spacing = [&](const std::vector<double> &c, double scale, const char *axis,
                                 bool &flip) {
            const std::size_t n = c.size();
            if (n < 2) return 1.0;
            for (double v : c)
                if (!std::isfinite(v))
                    throw Error(where(axis) + ": coordinate values contain fill/NaN");
            const double d = (double(c[n - 1]) - double(c[0])) / double(n - 1) * scale;
            flip = d < 0;
            double worst = 0;
            for (std::size_t i = 1; i < n; ++i)
                worst = std::max(worst, std::abs((double(c[i]) - double(c[i - 1])) * scale - d));
            if (worst > 0.01 * std::abs(d))
                layout.notes.push_back(std::string("coordinate '") + axis +
                                       "' is not evenly spaced (deviation up to " + fmtNum(worst) +
                                       " m); using the mean spacing " + fmtNum(std::abs(d)) + " m");
            return std::abs(d);
        };
        if (cx && cy) {
            const std::string ux = attText(nc, cx->id, "units"), uy = attText(nc, cy->id, "units");
            const auto xs = readAllDouble(*cx), ys = readAllDouble(*cy);
            const double mx = metresPerUnit(ux), my = metresPerUnit(uy);
            if (mx > 0 && my > 0) {
                const double dx = spacing(xs, mx, cx->name.c_str(), layout.flippedX);
                const double dy = spacing(ys, my, cy->name.c_str(), layout.flippedY);
                grid.dx = float(dx);
                grid.dy = float(dy);
                grid.originX = 0.5 * (double(xs.front()) + double(xs.back())) * mx;
                grid.originY = 0.5 * (double(ys.front()) + double(ys.back())) * my;
                grid.x0 = float(-0.5 * (grid.nx - 1) * dx);
                grid.y0 = float(-0.5 * (grid.ny - 1) * dy);
                layout.horizontalDescription = "projected x/y ('" + cx->name + "', '" + cy->name +
                                               "', " + (mx == 1.0 ? "m" : "km") + ")";
                return;
            }
            if (isDegreesEast(ux) || isDegreesNorth(uy) ||
                lower(attText(nc, cx->id, "standard_name")) == "longitude") {
                // Regular lon/lat: local equirectangular about the grid centre.
                const double lon0 = 0.5 * (double(xs.front()) + double(xs.back()));
                const double lat0 = 0.5 * (double(ys.front()) + double(ys.back()));
                const double k = kPi / 180.0 * kEarthRadius;
                grid.dx = float(spacing(xs, k * std::cos(lat0 * kPi / 180.0), cx->name.c_str(),
                                        layout.flippedX));
                grid.dy = float(spacing(ys, k, cy->name.c_str(), layout.flippedY));
                grid.x0 = float(-0.5 * (grid.nx - 1) * grid.dx);
                grid.y0 = float(-0.5 * (grid.ny - 1) * grid.dy);
                setLocalEquirectangular(lon0, lat0);
                layout.geographic = true;
                layout.horizontalDescription =
                    "regular lon/lat ('" + cx->name + "', '" + cy->name + "', degrees)";
                layout.notes.push_back(
                    "lon/lat degrees converted to metres with a local "
                    "equirectangular projection about lon " +
                    fmtNum(lon0) + ", lat " + fmtNum(lat0) + " (approximation)");
                return;
            }
        }
        // 2D lon/lat (curvilinear), from the `coordinates` attribute or common names.
        const NcVar *lon = nullptr, *lat = nullptr;
        std::istringstream coords(attText(nc, field->id, "coordinates"));
        std::vector<std::string> candidates;
        for (std::string w; coords >> w;) candidates.push_back(w);
        for (const char *n : {"lon_rho", "lat_rho", "lon", "lat", "longitude", "latitude",
                              "nav_lon", "nav_lat", "glamt", "gphit"})
            candidates.push_back(n);
        for (const auto &c : candidates) {
            const NcVar *v = find(c);
            if (!v || v->dims.size() != 2) continue;
            const bool onGrid = (v->dims[0] == layout.yDim && v->dims[1] == layout.xDim) ||
                                (v->dims[1] == layout.yDim && v->dims[0] == layout.xDim);
            if (!onGrid) continue;
            const std::string sn = lower(attText(nc, v->id, "standard_name"));
            const std::string u = attText(nc, v->id, "units");
            const std::string ln = lower(v->name);
            if (!lon && (sn == "longitude" || isDegreesEast(u) || startsWith(ln, "lon")))
                lon = v;
            else if (!lat && (sn == "latitude" || isDegreesNorth(u) || startsWith(ln, "lat")))
                lat = v;
        }
        const auto degenerate = [](const std::vector<float> &v) {
            float lo = INFINITY, hi = -INFINITY;
            for (float x : v)
                if (std::isfinite(x)) {
                    lo = std::min(lo, x);
                    hi = std::max(hi, x);
                }
            return !(hi > lo);
        };
        if (lon && lat) {
            auto lo = readColumns(*lon), la = readColumns(*lat);
            if (!degenerate(lo) && !degenerate(la)) {
                setupCurvilinear(lo, la, lon->name, lat->name);
                return;
            }
            layout.notes.push_back("'" + lon->name + "'/'" + lat->name +
                                   "' are constant (cut from a larger grid?): not usable");
        }
        // Staggered fields (ROMS u/v): fall back to the rho-point lon/lat.
        const NcVar *lr = find("lon_rho"), *ar = find("lat_rho");
        if (lr && ar && lr != lon) {
            std::vector<float> lo, la;
            std::string how;
            if (readStaggered(*lr, lo, how) && readStaggered(*ar, la, how) && !degenerate(lo) &&
                !degenerate(la)) {
                layout.notes.push_back("horizontal positions from 'lon_rho'/'lat_rho', " + how);
                setupCurvilinear(lo, la, lr->name, ar->name);
                return;
            }
        }
        grid.dx = grid.dy = 1.f;
        grid.x0 = float(-0.5 * (grid.nx - 1));
        grid.y0 = float(-0.5 * (grid.ny - 1));
        layout.horizontalDescription = "no horizontal coordinates (grid indices)";
        layout.notes.push_back("no x/y or lon/lat coordinates found: unit spacing (1 m) assumed");
    }

    void setLocalEquirectangular(double lon0, double lat0) {
        char proj[256];
        std::snprintf(proj, sizeof proj,
                      "+proj=eqc +lat_ts=%.8f +lat_0=%.8f +lon_0=%.8f +x_0=0 +y_0=0 +R=%.1f "
                      "+units=m +no_defs",
                      lat0, lat0, lon0, kEarthRadius);
        OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
        char *wkt = nullptr;
        if (OSRImportFromProj4(srs, proj) == OGRERR_NONE &&
            OSRExportToWkt(srs, &wkt) == OGRERR_NONE && wkt)
            grid.crsWkt = wkt;
        else
            grid.crsWkt = proj;
        if (wkt) CPLFree(wkt);
        OSRDestroySpatialReference(srs);
        layout.crsName =
            "local equirectangular about lon " + fmtNum(lon0) + ", lat " + fmtNum(lat0);
        grid.originX = grid.originY = 0.0;
    }

    void setupCurvilinear(const std::vector<float> &lon, const std::vector<float> &lat,
                          const std::string &lonName, const std::string &latName) {
        // lon, lat: grid order, no flips yet
        const int nx = grid.nx, ny = grid.ny;
        double lon0 = 0, lat0 = 0;
        std::size_t n = 0;
        for (std::size_t c = 0; c < lon.size(); ++c)
            if (std::isfinite(lon[c]) && std::isfinite(lat[c])) {
                lon0 += lon[c];
                lat0 += lat[c];
                ++n;
            }
        if (n == 0) throw Error(where(lonName) + ": no valid longitude values");
        lon0 /= double(n);
        lat0 /= double(n);
        const double k = kPi / 180.0 * kEarthRadius, cl = std::cos(lat0 * kPi / 180.0);
        const auto px = [&](int i, int j) { return (lon[grid.columnIndex(i, j)] - lon0) * k * cl; };
        const auto py = [&](int i, int j) { return (lat[grid.columnIndex(i, j)] - lat0) * k; };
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
            layout.notes.push_back("lon/lat '" + lonName + "'/'" + latName +
                                   "' give no usable spacing: unit spacing (1 m) assumed");
            dx = dx > 0 && std::isfinite(dx) ? dx : 1.0;
            dy = dy > 0 && std::isfinite(dy) ? dy : 1.0;
        }
        const double angle = std::atan2(ay, ax) * 180.0 / kPi;
        // Is the j direction to the left of the i direction (counter-clockwise)?
        const double cross = ax * by - ay * bx;
        layout.flippedY = cross < 0;
        grid.dx = float(dx);
        grid.dy = float(dy);
        grid.x0 = float(-0.5 * (nx - 1) * dx);
        grid.y0 = float(-0.5 * (ny - 1) * dy);
        setLocalEquirectangular(lon0, lat0);
        layout.curvilinear = true;
        layout.horizontalDescription =
            "curvilinear 2D lon/lat ('" + lonName + "', '" + latName + "')";
        layout.notes.push_back(
            "curvilinear lon/lat grid approximated by a regular grid of mean spacing dx = " +
            fmtNum(dx) + " m, dy = " + fmtNum(dy) +
            " m (local equirectangular projection about lon " + fmtNum(lon0) + ", lat " +
            fmtNum(lat0) + "); the grid's x axis runs " + fmtNum(angle) +
            " deg from east, drawn as if it ran east; cell sizes that vary are not represented");
    }

    void setupCrs() {
        const std::string gm = attText(nc, field->id, "grid_mapping");
        if (gm.empty()) return;
        // "crs" or the CF-1.7 extended form "crs: x y"
        std::string name = gm.substr(0, gm.find_first_of(": "));
        const NcVar *v = find(name);
        if (!v) {
            layout.notes.push_back("grid_mapping variable '" + name + "' not found");
            return;
        }
        std::string wkt = attText(nc, v->id, "crs_wkt");
        if (wkt.empty()) wkt = attText(nc, v->id, "spatial_ref");
        if (wkt.empty()) {
            std::string epsg = attAsText(nc, v->id, "epsg_code");
            if (!epsg.empty()) {
                if (epsg.find(':') == std::string::npos) epsg = "EPSG:" + epsg;
                wkt = epsg;
            }
        }
        if (wkt.empty()) {
            layout.notes.push_back("grid_mapping '" + name + "' (" +
                                   attText(nc, v->id, "grid_mapping_name") +
                                   ") has no crs_wkt, spatial_ref or epsg_code: CRS unknown");
            return;
        }
        grid.crsWkt = wkt;
        const auto q = wkt.find('"');
        if (q != std::string::npos) {
            const auto e = wkt.find('"', q + 1);
            layout.crsName = wkt.substr(q + 1, e - q - 1);
        } else {
            layout.crsName = wkt;
        }
        const std::string epsg = attAsText(nc, v->id, "epsg_code");
        if (!epsg.empty() && layout.crsName != epsg)
            layout.crsName +=
                " (" + (epsg.find(':') == std::string::npos ? "EPSG:" + epsg : epsg) + ")";
    }

    std::map<std::string, std::string> formulaTerms(const NcVar &c) const {
        std::map<std::string, std::string> m;
        std::istringstream in(attText(nc, c.id, "formula_terms"));
        std::string key;
        for (std::string w; in >> w;) {
            if (w.back() == ':')
                key = w.substr(0, w.size() - 1);
            else if (!key.empty()) {
                m[key] = w;
                key.clear();
            }
        }
        return m;
    }

    void setupDepthAndMask(const DatasetOptions &o, const std::string &formulaDepth) {
        const std::size_t nc2 = grid.columnCount();
        water.assign(nc2, 1);
        const NcVar *mask =
            find2D(o.maskVariable, "mask",
                   {"mask_rho", "mask", "land_mask", "landmask", "lsm", "wetdry_mask", "mask_water",
                    "watermask", "tmask", "mask_u", "mask_v"},
                   nullptr);
        if (mask) {
            const auto m = readColumns(*mask);
            const bool inverted =
                startsWith(lower(attText(nc, mask->id, "flag_meanings")), "water");
            std::size_t land = 0;
            for (std::size_t c = 0; c < nc2; ++c) {
                const bool isWater = std::isfinite(m[c]) && (inverted ? m[c] < 0.5f : m[c] >= 0.5f);
                if (!isWater) {
                    water[c] = 0;
                    ++land;
                }
            }
            layout.maskVariable = mask->name;
            layout.notes.push_back("mask '" + mask->name + "': " + std::to_string(land) + " of " +
                                   std::to_string(nc2) + " columns are land (blank)");
        }
        std::string depthName = o.depthVariable;
        if (depthName.empty() && !formulaDepth.empty() && find(formulaDepth))
            depthName = formulaDepth;
        const NcVar *dv = nullptr;
        if (!depthName.empty()) {
            dv = find2D(depthName, "depth", {}, nullptr);
        } else {
            dv = find2D({}, "depth",
                        {"h", "depth", "bathymetry", "bathy", "dep", "hb", "bottom_depth",
                         "sea_floor_depth", "elevation"},
                        "sea_floor_depth");
        }
        grid.depth.assign(nc2, kNaN);
        std::vector<float> h;
        if (dv && !onFieldGrid(*dv) && o.depthVariable.empty()) {
            // e.g. ROMS u/v fields: 'h' lives on the rho grid.
            std::string how;
            if (readStaggered(*dv, h, how)) {
                layout.notes.push_back("depth '" + dv->name + "' is on another grid: " + how);
            } else {
                layout.notes.push_back("depth '" + dv->name + "' " + joinDims(dv->dims) +
                                       " does not fit the field's grid: not used");
                dv = nullptr;
            }
        } else if (dv) {
            h = readColumns(*dv);
        }
        if (dv) {
            const std::string positive = lower(attText(nc, dv->id, "positive"));
            std::vector<float> finite;
            for (std::size_t c = 0; c < nc2; ++c)
                if (water[c] && std::isfinite(h[c])) finite.push_back(h[c]);
            bool negate = positive == "up";
            if (positive.empty() && !finite.empty()) {
                std::nth_element(finite.begin(), finite.begin() + finite.size() / 2, finite.end());
                negate = finite[finite.size() / 2] < 0;
            }
            if (negate) layout.notes.push_back("depth '" + dv->name + "' is positive up: negated");
            for (std::size_t c = 0; c < nc2; ++c) {
                const float v = negate ? -h[c] : h[c];
                if (water[c] && std::isfinite(v))
                    grid.depth[c] = v;
                else
                    water[c] = 0;
            }
            layout.depthVariable = dv->name;
        }
    }

    float medianDepth() const {
        std::vector<float> d;
        for (float h : grid.depth)
            if (std::isfinite(h)) d.push_back(h);
        if (d.empty()) return 0.f;
        std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
        return d[d.size() / 2];
    }

    void setupVertical(const DatasetOptions &o) {
        grid.nk = int(lenOf(Role::Layer));
        const NcVar *c = coordinateOf(layout.layerDim);
        std::string sn, positive, units;
        std::vector<float> vals;
        std::map<std::string, std::string> ft;
        if (c) {
            sn = lower(attText(nc, c->id, "standard_name"));
            positive = lower(attText(nc, c->id, "positive"));
            units = attText(nc, c->id, "units");
            vals = readAll(*c);
            ft = formulaTerms(*c);
        }
        std::string formulaDepth = ft.count("depth") ? ft["depth"] : std::string();
        setupDepthAndMask(o, formulaDepth);
        const int nk = grid.nk;
        std::vector<double> frac(nk);
        const auto uniform = [&](const std::string &why) {
            grid.vertical = VerticalKind::Sigma;
            for (int k = 0; k < nk; ++k) frac[k] = (k + 0.5) / nk;
            layout.verticalDescription =
                "sigma, " + std::to_string(nk) + " uniform layers (assumed)";
            layout.notes.push_back(why + ": layers taken as uniform sigma, k = 0 at the surface");
        };
        const bool allFinite =
            c && std::all_of(vals.begin(), vals.end(), [](float v) { return std::isfinite(v); });
        const NcVar *vtransform = find("Vtransform");
        if (c && allFinite &&
            (startsWith(sn, "ocean_s_coordinate_g") ||
             (sn.empty() && vtransform && startsWith(lower(c->name), "s_")))) {
            int g = sn == "ocean_s_coordinate_g1" ? 1 : 2;
            if (sn.empty()) g = int(std::lround(readScalar(*vtransform)));
            const NcVar *cv = ft.count("C") ? find(ft["C"]) : find("Cs_r");
            const NcVar *hcv = ft.count("depth_c") ? find(ft["depth_c"]) : find("hc");
            const float hmed = medianDepth();
            if (!cv || !hcv || !(hmed > 0)) {
                uniform("s-coordinate '" + c->name + "' without C/depth_c terms or depth");
            } else {
                const auto C = readAll(*cv);
                const double hc = readScalar(*hcv);
                const double H = hmed;
                for (int k = 0; k < nk; ++k) {
                    const double s = vals[k];
                    const double z =
                        g == 1 ? hc * s + (H - hc) * C[k] : H * (hc * s + H * C[k]) / (hc + H);
                    frac[k] = -z / H;
                }
                grid.vertical = VerticalKind::Sigma;
                layout.verticalDescription = sn.empty() ? "ROMS s-coordinate" : sn;
                layout.verticalDescription += " '" + c->name + "', Vtransform " +
                                              std::to_string(g) + ", " + std::to_string(nk) +
                                              " levels";
                layout.notes.push_back(
                    "s-coordinate (Vtransform " + std::to_string(g) + ", hc = " + fmtNum(hc) +
                    " m): layer depth fractions computed at the median water depth H = " +
                    fmtNum(H) +
                    " m with zeta = 0 and used for every column (approximation: the "
                    "true fractions vary with H)");
            }
        } else if (c && allFinite &&
                   (sn == "ocean_sigma_coordinate" ||
                    (sn.empty() &&
                     inList(lower(c->name), {"sigma", "sig", "siglay", "sigma_layers"})))) {
            const bool neg =
                std::all_of(vals.begin(), vals.end(), [](float v) { return v <= 0.f; });
            for (int k = 0; k < nk; ++k) frac[k] = neg ? -vals[k] : vals[k];
            grid.vertical = VerticalKind::Sigma;
            layout.verticalDescription =
                "ocean_sigma_coordinate '" + c->name + "', " + std::to_string(nk) + " layers";
            if (ft.count("eta"))
                layout.notes.push_back("sigma: the free surface '" + ft["eta"] +
                                       "' is taken as 0 (depth fraction = -sigma)");
        } else if (c && allFinite && !sn.empty() && isSigmaLikeName(sn)) {
            uniform("vertical coordinate '" + c->name + "' (" + sn + ") is not supported");
        } else if (c && allFinite &&
                   (sn == "depth" || sn == "altitude" || sn == "height" ||
                    (metresPerUnit(units) > 0 &&
                     (!positive.empty() ||
                      inList(lower(c->name), {"depth", "z", "lev", "level", "deptht"}))))) {
            const double m = metresPerUnit(units) > 0 ? metresPerUnit(units) : 1.0;
            bool up = positive == "up" || sn == "altitude" || sn == "height";
            if (positive.empty() && sn != "altitude" && sn != "height")
                up = std::all_of(vals.begin(), vals.end(), [](float v) { return v <= 0.f; });
            for (int k = 0; k < nk; ++k) frac[k] = (up ? -vals[k] : vals[k]) * m;
            grid.vertical = VerticalKind::ZLevel;
            blankBelowBed = true;
            layout.verticalDescription =
                "z-levels '" + c->name + "' (" + std::to_string(nk) + " fixed depths, m)";
        } else {
            uniform(c ? "vertical coordinate '" + c->name + "' not recognised (standard_name '" +
                            sn + "', units '" + units + "')"
                      : "no coordinate variable for the layer dimension '" + layout.layerDim + "'");
        }
        // k = 0 at the surface: flip if the file's layers run from the bed up.
        if (nk > 1 && frac.front() > frac.back()) {
            layout.flippedK = true;
            std::reverse(frac.begin(), frac.end());
        }
        grid.levels.assign(frac.begin(), frac.end());
        if (grid.vertical == VerticalKind::Sigma)
            for (float &l : grid.levels) l = std::clamp(l, 1e-6f, 1.f);
        // No bathymetry: give water columns a nominal depth so the geometry is usable.
        if (layout.depthVariable.empty()) {
            float h = 1.f;
            if (grid.vertical == VerticalKind::ZLevel && nk > 0)
                h = grid.levels.back() + (nk > 1
                                              ? 0.5f * (grid.levels[nk - 1] - grid.levels[nk - 2])
                                              : grid.levels.back());
            for (std::size_t col = 0; col < grid.depth.size(); ++col)
                grid.depth[col] = water[col] ? h : kNaN;
            layout.notes.push_back("no bathymetry variable found: every water column is " +
                                   fmtNum(h) + " m deep (nominal)");
        }
    }

    /// Steps are read one at a time and never again, so the HDF5 chunk cache only needs the
    /// chunk being read: cap it at one chunk (at least 1 MiB). Otherwise it fills towards the
    /// library default (16 MiB per variable) over a long series and memory grows with it.
    void limitChunkCache() {
        int storage = 0;
        std::vector<std::size_t> chunk(field->shape.size(), 0);
        if (chunk.empty() ||
            nc_inq_var_chunking(nc, field->id, &storage, chunk.data()) != NC_NOERR ||
            storage != NC_CHUNKED)
            return;  // classic files and contiguous variables have no chunk cache
        std::size_t typeSize = 0;
        if (nc_inq_type(nc, field->type, nullptr, &typeSize) != NC_NOERR) return;
        std::size_t bytes = typeSize;
        for (std::size_t c : chunk) bytes *= std::max<std::size_t>(c, 1);
        const std::size_t cache = std::max<std::size_t>(std::size_t(1) << 20, bytes + bytes / 8);
        nc_set_var_chunk_cache(nc, field->id, cache, 101, 0.75f);
    }

    void setupTime() {
        nt = int(lenOf(Role::Time));
        times.assign(nt, 0.0);
        labels.assign(nt, std::string());
        timeValues.resize(nt);
        for (int t = 0; t < nt; ++t) timeValues[t] = t;
        if (layout.timeDim.empty()) return;
        const NcVar *c = coordinateOf(layout.timeDim);
        if (!c) {
            for (int t = 0; t < nt; ++t) labels[t] = "step " + std::to_string(t);
            layout.notes.push_back("time dimension '" + layout.timeDim +
                                   "' has no coordinate variable: steps are numbered");
            return;
        }
        layout.timeUnits = attText(nc, c->id, "units");
        layout.calendar = attText(nc, c->id, "calendar");
        const CfTimeAxis axis(layout.timeUnits, layout.calendar, where(c->name));
        const auto v = readAll(*c);
        std::vector<double> raw(nt);
        // Read as double (float unpacking would lose seconds over decades).
        std::vector<std::size_t> s{0}, n{std::size_t(nt)};
        check(nc_get_vara_double(nc, c->id, s.data(), n.data(), raw.data()), "reading time");
        const Packing p = readPacking(nc, c->id, c->type);
        for (int t = 0; t < nt; ++t) {
            const double val = raw[t] * p.scale + p.offset;
            if (!std::isfinite(v[t]))
                throw Error(where(c->name) + ": time value " + std::to_string(t) + " is fill/NaN");
            times[t] = axis.secondsSince1970(val);
            labels[t] = axis.isoLabel(val);
            timeValues[t] = val;
        }
        timeAxis = axis;
        if (layout.calendar.empty()) layout.calendar = "standard (default)";
    }

    VariableSummary summarize(const NcVar &v) const {
        VariableSummary s;
        s.name = v.name;
        s.standardName = attText(nc, v.id, "standard_name");
        s.longName = attText(nc, v.id, "long_name");
        s.units = attText(nc, v.id, "units");
        s.type = typeName(v.type);
        s.dims = v.dims;
        s.shape = v.shape;
        if (isNumeric(v.type)) {
            const Packing p = readPacking(nc, v.id, v.type);
            s.packed = p.packed;
            s.note = p.note;
        }
        return s;
    }

    void computeRange(const NcVar &v, VariableSummary &s) const {
        if (!isNumeric(v.type)) return;
        std::size_t total = 1;
        for (auto n : v.shape) total *= n;
        s.totalCount = total;
        if (total == 0) return;
        const Packing p = readPacking(nc, v.id, v.type);
        std::vector<std::size_t> start(v.shape.size(), 0), count = v.shape;
        std::size_t slabs = 1;
        if (!v.shape.empty() && total > (1u << 20)) {
            slabs = v.shape[0];
            count[0] = 1;
        }
        const std::size_t per = total / slabs;
        std::vector<double> raw(per);
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        std::size_t valid = 0;
        for (std::size_t sl = 0; sl < slabs; ++sl) {
            if (!v.shape.empty()) start[0] = slabs > 1 ? sl : 0;
            check(nc_get_vara_double(nc, v.id, start.data(), count.data(), raw.data()),
                  "reading variable '" + v.name + "'");
            for (double r : raw) {
                const double x = p.unpackDouble(r);
                if (std::isnan(x)) continue;
                ++valid;
                lo = std::min(lo, double(x));
                hi = std::max(hi, double(x));
            }
        }
        s.validCount = valid;
        if (valid) {
            s.hasRange = true;
            s.minValue = lo;
            s.maxValue = hi;
        }
    }
};

// ---- Dataset --------------------------------------------------------------------------

Dataset::Dataset() : m_impl(std::make_unique<Impl>()) {}
Dataset::~Dataset() = default;
Dataset::Dataset(Dataset &&) noexcept = default;
Dataset &Dataset::operator=(Dataset &&) noexcept = default;

void Dataset::Impl::openHeader(const std::string &filePath) {
    Impl &m = *this;
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::exists(filePath, ec))
        throw Error("'" + filePath + "': file not found (expected a NetCDF dataset)");
    if (fs::is_directory(filePath, ec))
        throw Error("'" + filePath + "': is a directory (expected a NetCDF file)");
    {
        std::ifstream probe(filePath, std::ios::binary);
        if (!probe) throw Error("'" + filePath + "': cannot be read (permission denied?)");
    }
    m.path = filePath;
    const int st = nc_open(filePath.c_str(), NC_NOWRITE, &m.nc);
    if (st != NC_NOERR) {
        m.nc = -1;
        if (st == NC_EHDFERR)
            throw Error("'" + filePath +
                        "': not a readable NetCDF file (the HDF5 layer failed: a "
                        "damaged or truncated netCDF-4 file?)");
        if (st == NC_ENOTNC || st == NC_ENOTBUILT)
            throw Error("'" + filePath +
                        "': not a NetCDF file (expected netCDF-3 or netCDF-4/HDF5; "
                        "netCDF-C says: " +
                        nc_strerror(st) + ")");
        throw Error("'" + filePath + "': cannot open as NetCDF: " + nc_strerror(st));
    }
    // Dimensions, global attributes, variables.
    int ndims = 0, nvars = 0, ngatts = 0, unlim = -1;
    m.check(nc_inq(m.nc, &ndims, &nvars, &ngatts, &unlim), "reading the header");
    std::vector<int> unlimIds(NC_MAX_DIMS);
    int nunlim = 0;
    nc_inq_unlimdims(m.nc, &nunlim, unlimIds.data());
    std::vector<int> dimIds(std::max(ndims, 1));
    nc_inq_dimids(m.nc, &ndims, dimIds.data(), 0);
    std::map<int, std::pair<std::string, std::size_t>> dimInfo;
    for (int d = 0; d < ndims; ++d) {
        char name[NC_MAX_NAME + 1];
        std::size_t len = 0;
        m.check(nc_inq_dim(m.nc, dimIds[d], name, &len), "reading dimensions");
        DimensionSummary s{name, len, false};
        for (int u = 0; u < nunlim; ++u) s.unlimited |= unlimIds[u] == dimIds[d];
        dimInfo[dimIds[d]] = {name, len};
        m.dims.push_back(s);
    }
    for (int a = 0; a < ngatts; ++a) {
        char name[NC_MAX_NAME + 1];
        nc_inq_attname(m.nc, NC_GLOBAL, a, name);
        m.globals.push_back({name, attAsText(m.nc, NC_GLOBAL, name)});
    }
    for (int v = 0; v < nvars; ++v) {
        NcVar var;
        var.id = v;
        char name[NC_MAX_NAME + 1];
        int nd = 0;
        m.check(nc_inq_var(m.nc, v, name, &var.type, &nd, nullptr, nullptr), "reading variables");
        var.name = name;
        var.dimIds.resize(nd);
        if (nd) nc_inq_vardimid(m.nc, v, var.dimIds.data());
        for (int id : var.dimIds) {
            var.dims.push_back(dimInfo[id].first);
            var.shape.push_back(dimInfo[id].second);
        }
        m.vars.push_back(std::move(var));
    }
}

Dataset Dataset::open(const std::string &path, const DatasetOptions &options) {
    Dataset ds;
    Impl &m = *ds.m_impl;
    m.openHeader(path);
    m.chooseField(options);
    m.summary = m.summarize(*m.field);
    m.pack = readPacking(m.nc, m.field->id, m.field->type);
    if (!m.pack.note.empty()) m.layout.notes.push_back("'" + m.field->name + "': " + m.pack.note);
    m.layout.timeDim = m.dimOf(Role::Time);
    m.layout.layerDim = m.dimOf(Role::Layer);
    m.layout.yDim = m.dimOf(Role::Y);
    m.layout.xDim = m.dimOf(Role::X);
    for (std::size_t d = 0; d < m.roles.size(); ++d)
        if (m.roles[d] == Role::None && m.field->shape[d] == 1)
            m.layout.notes.push_back("singleton dimension '" + m.field->dims[d] + "' ignored");
    m.setupHorizontal();
    m.setupCrs();
    m.setupVertical(options);
    m.setupTime();
    m.limitChunkCache();
    return ds;
}

const std::string &Dataset::path() const { return m_impl->path; }
const VariableSummary &Dataset::variable() const { return m_impl->summary; }
const GridGeometry &Dataset::grid() const { return m_impl->grid; }
int Dataset::timeCount() const { return m_impl->nt; }
const FieldLayout &Dataset::layout() const { return m_impl->layout; }
const std::vector<DimensionSummary> &Dataset::dimensions() const { return m_impl->dims; }
const std::vector<AttributeSummary> &Dataset::globalAttributes() const { return m_impl->globals; }

double Dataset::timeSeconds(int t) const {
    if (t < 0 || t >= m_impl->nt)
        throw Error(m_impl->where(m_impl->field->name) + ": time step " + std::to_string(t) +
                    " out of range (0.." + std::to_string(m_impl->nt - 1) + ")");
    return m_impl->times[t];
}

std::string Dataset::timeLabel(int t) const {
    timeSeconds(t);
    return m_impl->labels[t];
}

double Dataset::timeValue(int t) const {
    timeSeconds(t);  // range check
    return m_impl->timeValues[t];
}

std::string Dataset::timeLabelAt(double value) const {
    if (m_impl->timeAxis) return m_impl->timeAxis->isoLabel(value);
    std::ostringstream os;
    os << "step " << value;
    return os.str();
}

std::vector<float> Dataset::readStep(int t) const {
    const Impl &m = *m_impl;
    timeSeconds(t);  // range check
    const NcVar &v = *m.field;
    const std::size_t rank = v.shape.size();
    std::vector<std::size_t> start(rank, 0), count = v.shape;
    std::size_t sK = 0, sY = 0, sX = 0, stride = 1;
    for (std::size_t d = rank; d-- > 0;) {
        switch (m.roles[d]) {
            case Role::Time:
                start[d] = std::size_t(t);
                count[d] = 1;
                break;
            case Role::Layer:
                sK = stride;
                break;
            case Role::Y:
                sY = stride;
                break;
            case Role::X:
                sX = stride;
                break;
            case Role::None:
                count[d] = 1;
                break;
        }
        stride *= count[d];
    }
    const GridGeometry &g = m.grid;
    std::vector<double> raw(stride);
    m.check(nc_get_vara_double(m.nc, v.id, start.data(), count.data(), raw.data()),
            "reading variable '" + v.name + "' at time step " + std::to_string(t));
    std::vector<float> out(g.voxelCount(), kNaN);
    for (int k = 0; k < g.nk; ++k) {
        const std::size_t kf = std::size_t(m.layout.flippedK ? g.nk - 1 - k : k);
        const float level = g.levels[k];
        for (int j = 0; j < g.ny; ++j) {
            const std::size_t jf = std::size_t(m.layout.flippedY ? g.ny - 1 - j : j);
            for (int i = 0; i < g.nx; ++i) {
                const std::size_t col = g.columnIndex(i, j);
                if (!m.water[col]) continue;
                if (m.blankBelowBed && level > g.depth[col]) continue;
                const std::size_t iff = std::size_t(m.layout.flippedX ? g.nx - 1 - i : i);
                out[g.voxelIndex(i, j, k)] = m.pack.unpack(raw[kf * sK + jf * sY + iff * sX]);
            }
        }
    }
    return out;
}

VolumeGrid Dataset::readVolume(int t) const {
    VolumeGrid v;
    v.values = readStep(t);
    v.geometry = m_impl->grid;
    v.timeSeconds = m_impl->times[t];
    v.timeLabel = m_impl->labels[t];
    return v;
}

std::vector<VariableSummary> Dataset::variables(bool withRanges) const {
    std::vector<VariableSummary> r;
    for (const auto &v : m_impl->vars) {
        VariableSummary s = m_impl->summarize(v);
        if (withRanges) m_impl->computeRange(v, s);
        r.push_back(std::move(s));
    }
    return r;
}

std::vector<std::string> Dataset::dataVariableNames() const { return m_impl->dataVariables(); }

FileSummary Dataset::summarizeFile(const std::string &path, bool withRanges) {
    Impl m;
    m.openHeader(path);
    FileSummary f;
    f.path = path;
    f.dimensions = m.dims;
    f.globalAttributes = m.globals;
    for (const auto &v : m.vars) {
        VariableSummary s = m.summarize(v);
        if (withRanges) m.computeRange(v, s);
        f.variables.push_back(std::move(s));
    }
    return f;
}

}  // namespace lakecast
