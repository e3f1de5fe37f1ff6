// crs.cpp -- the file's CRS through GDAL/OSR.
#include "src/io/crs.h"

#include <cpl_conv.h>
#include <gdal_version.h>
#include <ogr_srs_api.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <optional>

#include "geometry/sha256.h"
#include "geometry/shell_cache.h"
#include "src/io/cf_roles.h"
#include "src/version.h"

namespace lakecast {
namespace {

using Params = std::map<std::string, std::vector<double>>;

struct Srs {
    OGRSpatialReferenceH h = OSRNewSpatialReference(nullptr);
    ~Srs() { OSRDestroySpatialReference(h); }
    /// A PROJ string, "EPSG:n" or WKT (never a file name or URL: no file or network use).
    bool set(const std::string &text) {
        OSRSetAxisMappingStrategy(h, OAMS_TRADITIONAL_GIS_ORDER);
        const std::size_t b = text.find_first_not_of(" \t\r\n");
        if (b == std::string::npos) return false;
        const std::string t = text.substr(b);
        if (t[0] == '+') return OSRImportFromProj4(h, t.c_str()) == OGRERR_NONE;
        if (t.size() > 5 && (t.compare(0, 5, "EPSG:") == 0 || t.compare(0, 5, "epsg:") == 0)) {
            char *end = nullptr;
            const long code = std::strtol(t.c_str() + 5, &end, 10);
            return end && *end == '\0' && code > 0 &&
                   OSRImportFromEPSG(h, int(code)) == OGRERR_NONE;
        }
        char *w = const_cast<char *>(t.c_str());
        return OSRImportFromWkt(h, &w) == OGRERR_NONE;
    }
    std::string wkt() const {
        char *w = nullptr;
        std::string r;
        if (OSRExportToWkt(h, &w) == OGRERR_NONE && w) r = w;
        if (w) CPLFree(w);
        return r;
    }
    std::string name() const {
        const char *n = OSRGetName(h);
        std::string r = n ? n : "";
        if (r.empty() || r == "unknown") {
            // A PROJ string of a known CRS (e.g. +proj=utm +zone=33): name it by its match.
            int count = 0;
            int *confidence = nullptr;
            OGRSpatialReferenceH *m = OSRFindMatches(h, nullptr, &count, &confidence);
            std::string matched;
            if (m && count >= 1 && confidence && confidence[0] >= 70) {
                const char *mn = OSRGetName(m[0]);
                const char *auth = OSRGetAuthorityName(m[0], nullptr);
                const char *code = OSRGetAuthorityCode(m[0], nullptr);
                if (mn) matched = mn;
                if (mn && auth && code) matched += std::string(" (") + auth + ":" + code + ")";
            }
            if (m) OSRFreeSRSArray(m);
            if (confidence) CPLFree(confidence);
            if (!matched.empty()) return matched;
        }
        const char *auth = OSRGetAuthorityName(h, nullptr);
        const char *code = OSRGetAuthorityCode(h, nullptr);
        if (auth && code) r += std::string(" (") + auth + ":" + code + ")";
        return r;
    }
};

/// What the CRS code needs to know of one CRS text (a PROJ string, "EPSG:n" or WKT).
struct SrsFacts {
    bool ok = false;  // GDAL could read it
    std::string wkt, name;
    bool geographic = false;
};

SrsFacts computeSrsFacts(const std::string &text) {
    SrsFacts f;
    Srs s;
    f.ok = s.set(text);
    if (f.ok) {
        f.wkt = s.wkt();
        f.name = s.name();
    }
    f.geographic = OSRIsGeographic(s.h) != 0;
    return f;
}

// The facts of a CRS text are kept in the shell cache's folder ("crs-KEY.txt", keyed by the
// text, GDAL's and lakecast's versions): naming a CRS needs GDAL, and loading GDAL with
// its ~100 libraries costs about as much as all else `lakecast info` does (lakecast
// loads it on first use, src/lazy/). Entries that do not parse are recomputed and replaced.
constexpr const char *kSrsCacheMagic = "lakecast-crs-facts 1";

std::string srsCacheKey(const std::string &text) {
    return sha256Hex(std::string(kSrsCacheMagic) + "\n" + GDAL_RELEASE_NAME + "\n" + kVersion +
                     "\n" + text);
}

std::string encodeSrsFacts(const std::string &key, const SrsFacts &f) {
    return std::string(kSrsCacheMagic) + "\n" + key + "\n" + (f.ok ? "1" : "0") +
           (f.geographic ? " 1 " : " 0 ") + std::to_string(f.name.size()) + " " +
           std::to_string(f.wkt.size()) + "\n" + f.name + "\n" + f.wkt + "\n";
}

bool decodeSrsFacts(const std::string &bytes, const std::string &key, SrsFacts &f) {
    const std::string head = std::string(kSrsCacheMagic) + "\n" + key + "\n";
    if (bytes.compare(0, head.size(), head) != 0) return false;
    int ok = -1, geo = -1;
    unsigned long nName = 0, nWkt = 0;
    int used = 0;
    const std::size_t eol = bytes.find('\n', head.size());
    if (eol == std::string::npos) return false;
    const std::string sizes = bytes.substr(head.size(), eol - head.size());
    if (std::sscanf(sizes.c_str(), "%d %d %lu %lu%n", &ok, &geo, &nName, &nWkt, &used) != 4 ||
        std::size_t(used) != sizes.size() || (ok != 0 && ok != 1) || (geo != 0 && geo != 1))
        return false;
    const std::size_t b = eol + 1;
    if (bytes.size() != b + nName + 1 + nWkt + 1 || bytes[b + nName] != '\n' ||
        bytes.back() != '\n')
        return false;
    f.ok = ok == 1;
    f.geographic = geo == 1;
    f.name = bytes.substr(b, nName);
    f.wkt = bytes.substr(b + nName + 1, nWkt);
    return true;
}

/// computeSrsFacts(text) through an in-process table and the disk cache (off as the
/// shell cache is: LAKECAST_NO_CACHE).
SrsFacts srsFacts(const std::string &text) {
    static std::mutex mutex;
    static std::map<std::string, SrsFacts> memo;
    std::lock_guard<std::mutex> lock(mutex);
    if (auto it = memo.find(text); it != memo.end()) return it->second;
    const std::string key = srsCacheKey(text);
    const std::string name = "crs-" + key + ".txt";
    SrsFacts f;
    const std::optional<std::string> bytes = readCacheFile(name);
    if (!bytes || !decodeSrsFacts(*bytes, key, f)) {
        f = computeSrsFacts(text);
        storeCacheFile(name, encodeSrsFacts(key, f));  // not stored: computed again next run
    }
    memo.emplace(text, f);
    return f;
}

std::string num(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.12g", v);
    return b;
}

bool has(const Params &p, const char *k) { return p.count(k) && !p.at(k).empty(); }
double get(const Params &p, const char *k, double dflt) { return has(p, k) ? p.at(k)[0] : dflt; }

std::string ellipsoid(const Params &p, std::string &note) {
    if (has(p, "earth_radius")) return " +R=" + num(get(p, "earth_radius", 0));
    if (has(p, "semi_major_axis") && has(p, "inverse_flattening"))
        return " +a=" + num(get(p, "semi_major_axis", 0)) +
               " +rf=" + num(get(p, "inverse_flattening", 0));
    if (has(p, "semi_major_axis") && has(p, "semi_minor_axis"))
        return " +a=" + num(get(p, "semi_major_axis", 0)) +
               " +b=" + num(get(p, "semi_minor_axis", 0));
    if (has(p, "semi_major_axis")) return " +R=" + num(get(p, "semi_major_axis", 0));
    note = "the grid mapping names no ellipsoid: WGS 84 assumed";
    return " +datum=WGS84";
}

std::string falseOrigin(const Params &p) {
    return " +x_0=" + num(get(p, "false_easting", 0)) + " +y_0=" + num(get(p, "false_northing", 0));
}

std::string parallels(const Params &p) {
    if (!has(p, "standard_parallel")) return {};
    const auto &sp = p.at("standard_parallel");
    return " +lat_1=" + num(sp[0]) + " +lat_2=" + num(sp.size() > 1 ? sp[1] : sp[0]);
}

std::string projFromParams(const std::string &gmn, const Params &p, std::string &why,
                           std::string &note) {
    const std::string lat0 = num(get(p, "latitude_of_projection_origin", 0));
    const std::string lonCm = num(get(p, "longitude_of_central_meridian", 0));
    const std::string lonPo = num(get(p, "longitude_of_projection_origin", 0));
    std::string proj;
    if (gmn == "polar_stereographic") {
        const double lon = has(p, "straight_vertical_longitude_from_pole")
                               ? get(p, "straight_vertical_longitude_from_pole", 0)
                               : get(p, "longitude_of_projection_origin", 0);
        proj = "+proj=stere +lat_0=" + num(get(p, "latitude_of_projection_origin", 90)) +
               " +lon_0=" + num(lon);
        if (has(p, "standard_parallel"))
            proj += " +lat_ts=" + num(get(p, "standard_parallel", 0));
        else
            proj += " +k_0=" + num(get(p, "scale_factor_at_projection_origin", 1));
        proj += falseOrigin(p);
    } else if (gmn == "lambert_conformal_conic") {
        proj = "+proj=lcc" + parallels(p) + " +lat_0=" + lat0 + " +lon_0=" + lonCm + falseOrigin(p);
    } else if (gmn == "transverse_mercator") {
        proj = "+proj=tmerc +lat_0=" + lat0 + " +lon_0=" + lonCm +
               " +k_0=" + num(get(p, "scale_factor_at_central_meridian", 1)) + falseOrigin(p);
    } else if (gmn == "mercator") {
        proj = "+proj=merc +lon_0=" + lonPo;
        if (has(p, "standard_parallel"))
            proj += " +lat_ts=" + num(get(p, "standard_parallel", 0));
        else
            proj += " +k_0=" + num(get(p, "scale_factor_at_projection_origin", 1));
        proj += falseOrigin(p);
    } else if (gmn == "lambert_azimuthal_equal_area") {
        proj = "+proj=laea +lat_0=" + lat0 + " +lon_0=" + lonPo + falseOrigin(p);
    } else if (gmn == "albers_conical_equal_area") {
        proj = "+proj=aea" + parallels(p) + " +lat_0=" + lat0 + " +lon_0=" + lonCm + falseOrigin(p);
    } else if (gmn == "stereographic") {
        proj = "+proj=stere +lat_0=" + lat0 + " +lon_0=" + lonPo +
               " +k_0=" + num(get(p, "scale_factor_at_projection_origin", 1)) + falseOrigin(p);
    } else if (gmn == "rotated_latitude_longitude") {
        if (!has(p, "grid_north_pole_latitude") || !has(p, "grid_north_pole_longitude")) {
            why = "rotated_latitude_longitude without grid_north_pole_latitude/longitude";
            return {};
        }
        proj = "+proj=ob_tran +o_proj=longlat +o_lat_p=" +
               num(get(p, "grid_north_pole_latitude", 90)) +
               " +o_lon_p=" + num(get(p, "north_pole_grid_longitude", 0)) +
               " +lon_0=" + num(180.0 + get(p, "grid_north_pole_longitude", 0));
    } else if (gmn == "latitude_longitude") {
        proj = "+proj=longlat";
    } else {
        why = "grid_mapping_name '" + gmn + "' is not supported";
        return {};
    }
    proj += ellipsoid(p, note);
    if (proj.find("longlat") == std::string::npos) proj += " +units=m";
    return proj + " +no_defs";
}

const char *const kTextAttributes[] = {"crs_wkt",      "spatial_ref", "proj4",
                                       "proj4_string", "proj4text",   "proj4_params"};

/// The CRS from the attributes of v (a grid mapping variable or the globals).
bool fromAttributes(const NcFile &f, const NcVar &v, const std::string &what, FileCrs &out) {
    for (const char *att : kTextAttributes) {
        const std::string text = f.attText(v, att);
        if (text.empty()) continue;
        const SrsFacts s = srsFacts(text);
        if (!s.ok) {
            out.notes.push_back(what + " attribute '" + att + "' is not a CRS GDAL can read");
            continue;
        }
        const bool raw = std::string(att) == "crs_wkt" || std::string(att) == "spatial_ref";
        out.wkt = raw ? text : s.wkt;  // WKT as written, PROJ strings as WKT
        out.name = s.name;
        out.source = what + ": " + att;
        out.geographic = s.geographic;
        return true;
    }
    const std::string epsgAtt = f.attAsText(v, "epsg_code");
    if (!epsgAtt.empty()) {
        const std::string epsg =
            epsgAtt.find(':') == std::string::npos ? "EPSG:" + epsgAtt : epsgAtt;
        const SrsFacts s = srsFacts(epsg);
        out.wkt = epsg;
        out.name = s.ok ? s.name : epsg;
        if (out.name.find(epsg) == std::string::npos) out.name += " (" + epsg + ")";
        out.source = what + ": epsg_code";
        out.geographic = s.geographic;
        return true;
    }
    return false;
}

}  // namespace

std::string projFromCfGridMapping(const std::string &gmn,
                                  const std::vector<std::pair<std::string, double>> &params,
                                  std::string &why) {
    Params p;
    for (const auto &kv : params) p[kv.first].push_back(kv.second);
    std::string note;
    return projFromParams(gmn, p, why, note);
}

FileCrs fileCrs(const NcFile &f, const NcVar &field, bool lonLat) {
    FileCrs out;
    const std::string gm = f.attText(field, "grid_mapping");
    if (!gm.empty()) {
        // "crs" or the CF-1.7 extended form "crs: x y"
        const std::string name = gm.substr(0, gm.find_first_of(": "));
        const NcVar *v = f.find(name);
        if (!v) {
            out.notes.push_back("grid_mapping variable '" + name + "' not found");
        } else {
            const std::string what = "grid_mapping '" + name + "'";
            if (fromAttributes(f, *v, what, out)) return out;
            const std::string gmn = f.attLower(*v, "grid_mapping_name");
            Params p;
            for (const char *k :
                 {"latitude_of_projection_origin", "longitude_of_central_meridian",
                  "longitude_of_projection_origin", "straight_vertical_longitude_from_pole",
                  "standard_parallel", "scale_factor_at_projection_origin",
                  "scale_factor_at_central_meridian", "false_easting", "false_northing",
                  "grid_north_pole_latitude", "grid_north_pole_longitude",
                  "north_pole_grid_longitude", "earth_radius", "semi_major_axis", "semi_minor_axis",
                  "inverse_flattening"}) {
                std::vector<double> d;
                if (f.attDoubles(*v, k, d)) p[k] = d;
            }
            std::string why, note;
            const std::string proj =
                gmn.empty() ? std::string() : projFromParams(gmn, p, why, note);
            SrsFacts s;
            if (!proj.empty()) s = srsFacts(proj);
            if (s.ok) {
                out.wkt = s.wkt;
                out.name = s.name;
                if (out.name.empty() || out.name == "unknown") out.name = gmn + " (" + proj + ")";
                out.source = what + ": CF parameters of " + gmn;
                out.geographic = s.geographic;
                if (!note.empty()) out.notes.push_back(note);
                return out;
            }
            out.notes.push_back(what + " (" + (gmn.empty() ? "no grid_mapping_name" : gmn) +
                                ") has no crs_wkt, spatial_ref, proj4 or epsg_code" +
                                (why.empty() ? std::string() : " and " + why) + ": CRS unknown");
        }
    }
    if (fromAttributes(f, f.globalVariable(), "global attribute", out)) return out;
    if (lonLat) {
        const SrsFacts s = srsFacts("EPSG:4326");
        out.wkt = "EPSG:4326";
        out.name = s.name;
        if (out.name.empty()) out.name = "WGS 84 (EPSG:4326)";
        out.source = "longitude/latitude coordinates (EPSG:4326 assumed: the file names no datum)";
        out.geographic = true;
    }
    return out;
}

}  // namespace lakecast
