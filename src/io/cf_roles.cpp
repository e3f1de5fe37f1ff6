// cf_roles.cpp -- CF axis roles of dimensions and the choice of the field.
#include "src/io/cf_roles.h"

#include <algorithm>
#include <cctype>

#include "geometry/error.h"
#include "src/io/horizontal_grid.h"

namespace lakecast {

const std::vector<RoleNames> kRoleNames = {
    {Role::Time, {"time", "ocean_time", "t", "times", "time_counter", "nt"}, {}},
    {Role::Layer,
     {"sigma", "s_rho", "layer", "layers", "depth", "z", "lev", "level", "levels", "k", "nz",
      "kmax", "nlay", "sigma_layers", "siglay", "zc", "deptht"},
     {}},
    {Role::Y,
     {"y", "eta_rho", "lat", "latitude", "j", "ny", "row", "rows", "eta", "nj", "northing"},
     {}},
    {Role::X,
     {"x", "xi_rho", "lon", "longitude", "i", "nx", "col", "cols", "column", "xi", "ni", "easting"},
     {}},
    // Prefixes last: a listed name wins over a prefix.
    {Role::Y, {}, {"eta_"}},
    {Role::X, {}, {"xi_"}},
    {Role::Layer, {}, {"s_"}},
};

const std::vector<const char *> kMaskNames = {"mask_rho", "mask",        "land_mask",  "landmask",
                                              "lsm",      "wetdry_mask", "mask_water", "watermask",
                                              "tmask",    "mask_u",      "mask_v"};
const std::vector<const char *> kDepthNames = {
    "h",  "depth",        "bathymetry",      "bathy",    "dep",
    "hb", "bottom_depth", "sea_floor_depth", "elevation"};
const std::vector<const char *> kLonLatNames = {"lon_rho",   "lat_rho",  "lon",     "lat",
                                                "longitude", "latitude", "nav_lon", "nav_lat",
                                                "glamt",     "gphit"};

namespace {
// Dimension names that mark a field on the main (rho) grid (scores higher).
const std::vector<const char *> kMainGridDims = {"x",   "y",   "xi_rho",    "eta_rho",
                                                 "lon", "lat", "longitude", "latitude"};
}  // namespace

std::string lowerCase(std::string s) {
    for (char &c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

bool startsWith(const std::string &s, const char *p) { return s.rfind(p, 0) == 0; }

bool inNames(const std::string &s, const std::vector<const char *> &names) {
    for (const char *n : names)
        if (s == n) return true;
    return false;
}

bool isDegreesEast(const std::string &u) {
    return inNames(lowerCase(u),
                   {"degrees_east", "degree_east", "degree_e", "degrees_e", "degreee", "degreese"});
}
bool isDegreesNorth(const std::string &u) {
    return inNames(lowerCase(u), {"degrees_north", "degree_north", "degree_n", "degrees_n",
                                  "degreen", "degreesn"});
}
double metresPerUnit(const std::string &u) {
    const std::string l = lowerCase(u);
    if (inNames(l, {"m", "meter", "meters", "metre", "metres"})) return 1.0;
    if (inNames(l, {"km", "kilometer", "kilometers", "kilometre", "kilometres"})) return 1000.0;
    return 0.0;
}

bool isSigmaLikeName(const std::string &sn) {
    return startsWith(sn, "ocean_sigma") || startsWith(sn, "ocean_s_coordinate") ||
           startsWith(sn, "ocean_double_sigma") || sn == "atmosphere_sigma_coordinate";
}

Role roleOfDim(const NcFile &f, const std::string &dim) {
    if (const NcVar *c = f.coordinateOf(dim)) {
        const std::string axis = f.attLower(*c, "axis");
        if (axis == "t") return Role::Time;
        if (axis == "z") return Role::Layer;
        if (axis == "y") return Role::Y;
        if (axis == "x") return Role::X;
        const std::string sn = f.attLower(*c, "standard_name");
        if (sn == "time") return Role::Time;
        if (isSigmaLikeName(sn) || sn == "depth" || sn == "altitude" || sn == "height" ||
            startsWith(sn, "model_level_number"))
            return Role::Layer;
        if (sn == "projection_y_coordinate" || sn == "latitude" || sn == "grid_latitude")
            return Role::Y;
        if (sn == "projection_x_coordinate" || sn == "longitude" || sn == "grid_longitude")
            return Role::X;
        const std::string units = f.attText(*c, "units");
        if (lowerCase(units).find(" since ") != std::string::npos) return Role::Time;
        if (isDegreesNorth(units)) return Role::Y;
        if (isDegreesEast(units)) return Role::X;
        if (f.hasAtt(*c, "positive")) return Role::Layer;
    }
    const std::string n = lowerCase(dim);
    for (const RoleNames &r : kRoleNames) {
        if (inNames(n, r.names)) return r.role;
        for (const char *p : r.prefixes)
            if (startsWith(n, p)) return r.role;
    }
    return Role::None;
}

std::string FieldChoice::dimOf(Role role) const {
    for (std::size_t d = 0; d < roles.size(); ++d)
        if (roles[d] == role) return field->dims[d];
    return {};
}

std::size_t FieldChoice::lenOf(Role role) const {
    for (std::size_t d = 0; d < roles.size(); ++d)
        if (roles[d] == role) return field->shape[d];
    return 1;
}

namespace {

/// Assigns (time, layer, y, x) to the dims of v; false (and why) if impossible. With
/// `allowMap`, a field without a layer dimension ((time?, y, x): bathymetry, surface
/// elevation, a surface layer) is accepted too, as a map of one layer.
bool assignRoles(const NcFile &f, const NcVar &v, std::vector<Role> &r, std::string &why,
                 bool allowMap = false) {
    r.assign(v.dims.size(), Role::None);
    for (std::size_t d = 0; d < v.dims.size(); ++d) r[d] = roleOfDim(f, v.dims[d]);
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
    if (allowMap && unassigned.size() < missing.size() && !missing.empty() &&
        missing[0] == Role::Layer)
        missing.erase(missing.begin());
    if (unassigned.size() > missing.size()) {
        why = "dimension '" + v.dims[unassigned[0]] + "' is not time, layer, y or x";
        return false;
    }
    // Pair the remaining dims with the missing roles in CF order (T, Z, Y, X), aligned to
    // the right (the CF-recommended order).
    const std::size_t skip = missing.size() - unassigned.size();
    for (std::size_t q = 0; q < unassigned.size(); ++q) r[unassigned[q]] = missing[skip + q];
    const auto has = [&](Role x) { return std::find(r.begin(), r.end(), x) != r.end(); };
    if (!has(Role::X) || !has(Role::Y) || (!has(Role::Layer) && !allowMap)) {
        why = std::string("expected a 3D or 4D field (time?, layer, y, x)") +
              (allowMap ? " or a 2-D map (time?, y, x)" : "") + ", found " +
              std::to_string(v.dims.size()) + " dimension" + (v.dims.size() == 1 ? "" : "s") + " " +
              joinDims(v.dims);
        if (v.dims.size() >= 3 && !has(Role::Layer)) why += " with no layer dimension";
        return false;
    }
    return true;
}

int score(const NcFile &f, const NcVar &v) {
    int s = 0;
    for (const auto &d : v.dims)
        if (inNames(lowerCase(d), kMainGridDims)) ++s;
    if (f.hasAtt(v, "units")) ++s;
    return s;
}

bool isDataVariable(const NcFile &f, const NcVar &v) {
    return v.dims.size() >= 2 && ncIsNumeric(v.type) && !f.coordinateOf(v.name);
}

}  // namespace

std::vector<std::string> dataVariables(const NcFile &f) {
    std::vector<std::string> r;
    for (const auto &v : f.variables())
        if (isDataVariable(f, v)) r.push_back(v.name + joinDims(v.dims));
    return r;
}

std::string availableFields(const NcFile &f) {
    std::string fields, others;
    for (const auto &v : f.variables()) {
        if (!isDataVariable(f, v)) continue;
        std::string &s = v.dims.size() >= 3 ? fields : others;
        s += (s.empty() ? "" : ", ") + v.name + joinDims(v.dims);
    }
    std::string r = fields.empty() ? std::string("(no 3D/4D fields)") : fields;
    if (!others.empty()) r += "; other data variables: " + others;
    return r;
}

std::string unstructuredMesh(const NcFile &f) {
    if (std::string named = namedUnsupportedMesh(f); !named.empty()) return named;
    for (const auto &v : f.variables())
        if (f.attLower(v, "cf_role") == "mesh_topology")
            return "an unstructured UGRID mesh ('" + v.name + "', topology_dimension " +
                   f.attAsText(v, "topology_dimension") + ")";
    // 1-D horizontal positions on a dimension that is not their own (lon(node), x(node)).
    for (const auto &v : f.variables()) {
        if (v.dims.size() != 1 || v.dims[0] == v.name || !ncIsNumeric(v.type)) continue;
        const std::string sn = f.attLower(v, "standard_name");
        const std::string u = f.attText(v, "units");
        const std::string ln = lowerCase(v.name);
        const bool xName = ln == "x" || (ln.size() > 2 && ln.compare(ln.size() - 2, 2, "_x") == 0);
        const bool position = sn == "longitude" || sn == "projection_x_coordinate" ||
                              isDegreesEast(u) || (metresPerUnit(u) > 0 && xName);
        if (!position) continue;
        const std::string &node = v.dims[0];
        // The most field-like variable on those points: with units, floating point, most dims.
        const NcVar *best = nullptr;
        int bestScore = -1;
        for (const auto &d : f.variables()) {
            if (d.dims.size() < 2 || !ncIsNumeric(d.type)) continue;
            if (std::find(d.dims.begin(), d.dims.end(), node) == d.dims.end()) continue;
            const int score =
                4 * f.hasAtt(d, "units") + 2 * ncIsFloating(d.type) + int(d.dims.size());
            if (score > bestScore) {
                bestScore = score;
                best = &d;
            }
        }
        if (best) {
            const NcVar &d = *best;
            std::string kind = "unstructured mesh";
            if (f.find("nv") && f.find("siglay")) kind = "unstructured (triangular, FVCOM) mesh";
            if (startsWith(node, "nSCHISM")) kind = "unstructured (SCHISM) mesh";
            return "an " + kind + ": '" + v.name + "' gives one position per '" + node + "' (" +
                   std::to_string(v.shape[0]) + " points) and fields such as '" + d.name + "' " +
                   joinDims(d.dims) + " live on those points, not on a (y, x) grid";
        }
    }
    return {};
}

FieldChoice chooseField(const NcFile &f, const std::string &name) {
    FieldChoice c;
    if (!name.empty()) {
        const NcVar *v = f.find(name);
        if (!v)
            for (const auto &x : f.variables())
                if (f.attText(x, "standard_name") == name) {
                    v = &x;
                    break;
                }
        if (!v)
            for (const auto &x : f.variables())
                if (lowerCase(x.name) == lowerCase(name)) {
                    v = &x;
                    break;
                }
        if (!v)
            throw Error(f.where() + ": no variable named (or with standard_name) '" + name +
                        "'; available: " + availableFields(f));
        if (!ncIsNumeric(v->type))
            throw Error(f.where(v->name) + ": expected a numeric field, found type " +
                        ncTypeName(v->type));
        std::string why;
        const bool assigned = assignRoles(f, *v, c.roles, why, /*allowMap=*/true);
        // On a mesh lakecast does not read (MPAS, ICON, ...) a field's dimensions may
        // look like (time, y, x) of a map: the mesh is named instead.
        const std::string mesh = unstructuredMesh(f);
        if (!mesh.empty()) {
            if (assigned) why = "its dimensions are mesh dimensions, not a (y, x) grid";
            why += "; the file is " + mesh +
                   ", which lakecast does not support yet (structured grids only)";
        }
        if (!assigned || !mesh.empty()) throw Error(f.where(v->name) + ": " + why);
        c.field = v;
        return c;
    }
    int best = -1;
    for (const auto &x : f.variables()) {
        if (!ncIsNumeric(x.type) || x.dims.size() < 3 || f.coordinateOf(x.name)) continue;
        std::vector<Role> r;
        std::string why;
        if (!assignRoles(f, x, r, why)) continue;
        const int s = score(f, x);
        if (s > best) {
            best = s;
            c.field = &x;
            c.roles = r;
        }
    }
    if (!c.field) {
        const std::string mesh = unstructuredMesh(f);
        if (!mesh.empty())
            throw Error(f.where() + ": expected a structured grid (time?, layer, y, x), found " +
                        mesh + "; unstructured meshes are not supported yet");
        const auto d = dataVariables(f);
        std::string list;
        for (std::size_t i = 0; i < d.size(); ++i) list += (i ? ", " : "") + d[i];
        throw Error(f.where() + ": no 3D or 4D field (time?, layer, y, x) found; data variables: " +
                    (list.empty() ? std::string("(none)") : list));
    }
    return c;
}

}  // namespace lakecast
