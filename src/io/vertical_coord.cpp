// vertical_coord.cpp -- sigma, ROMS s-coordinate and z-levels.
#include "src/io/vertical_coord.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "geometry/error.h"
#include "src/io/cf_roles.h"

namespace lakecast {

std::string VerticalTerms::formulaDepth() const {
    const auto it = formulaTerms.find("depth");
    return it == formulaTerms.end() ? std::string() : it->second;
}

VerticalTerms verticalTerms(const NcFile &f, const std::string &layerDim) {
    VerticalTerms t;
    t.layerDim = layerDim;
    t.coord = f.coordinateOf(layerDim);
    if (!t.coord) return t;
    t.standardName = f.attLower(*t.coord, "standard_name");
    t.positive = f.attLower(*t.coord, "positive");
    t.units = f.attText(*t.coord, "units");
    t.values = f.readAllFloat(*t.coord);
    std::istringstream in(f.attText(*t.coord, "formula_terms"));
    std::string key;
    for (std::string w; in >> w;) {
        if (w.back() == ':')
            key = w.substr(0, w.size() - 1);
        else if (!key.empty()) {
            t.formulaTerms[key] = w;
            key.clear();
        }
    }
    return t;
}

namespace {

/// Values of a sigma-like coordinate must lie in [lo, hi].
void requireRange(const NcFile &f, const NcVar &c, const std::vector<float> &v, double lo,
                  double hi, const char *what) {
    for (std::size_t k = 0; k < v.size(); ++k)
        if (!(v[k] >= lo - 1e-6 && v[k] <= hi + 1e-6))
            throw Error(f.where(c.name) + ": expected " + what + " values in [" + fmtNum(lo) +
                        ", " + fmtNum(hi) + "], found " + fmtNum(v[k]) + " at index " +
                        std::to_string(k));
}

/// Depth fractions or depths, in file order, must be strictly monotonic.
void requireMonotonic(const NcFile &f, const NcVar &c, const std::vector<float> &vals,
                      const std::vector<double> &frac) {
    if (frac.size() < 2) return;
    const bool up = frac.back() > frac.front();
    for (std::size_t k = 1; k < frac.size(); ++k)
        if (!(up ? frac[k] > frac[k - 1] : frac[k] < frac[k - 1]))
            throw Error(f.where(c.name) + ": expected layer values that are strictly monotonic (" +
                        (up ? "increasing" : "decreasing") + " depth), found " +
                        (vals[k] == vals[k - 1] ? "a duplicate: " : "") + c.name + "[" +
                        std::to_string(k) + "] = " + fmtNum(vals[k]) + " after " + c.name + "[" +
                        std::to_string(k - 1) + "] = " + fmtNum(vals[k - 1]));
}

}  // namespace

VerticalCoord verticalCoord(const NcFile &f, const VerticalTerms &t, int nk, float hmed) {
    VerticalCoord out;
    const NcVar *c = t.coord;
    const std::string &sn = t.standardName;
    const std::vector<float> &vals = t.values;
    std::vector<double> frac(std::size_t(std::max(nk, 0)));
    const auto uniform = [&](const std::string &why) {
        out.kind = VerticalKind::Sigma;
        for (int k = 0; k < nk; ++k) frac[k] = (k + 0.5) / nk;
        out.description = "sigma, " + std::to_string(nk) + " uniform layers (assumed)";
        out.notes.push_back(why + ": layers taken as uniform sigma, k = 0 at the surface");
    };
    const bool allFinite =
        c && std::all_of(vals.begin(), vals.end(), [](float v) { return std::isfinite(v); });
    const NcVar *vtransform = f.find("Vtransform");
    bool checkMonotonic = c && allFinite;
    if (c && allFinite &&
        (startsWith(sn, "ocean_s_coordinate_g") ||
         (sn.empty() && vtransform && startsWith(lowerCase(c->name), "s_")))) {
        int g = sn == "ocean_s_coordinate_g1" ? 1 : 2;
        if (sn.empty()) g = int(std::lround(f.readScalar(*vtransform)));
        const auto term = [&](const char *key, const char *fallback) {
            const auto it = t.formulaTerms.find(key);
            return it != t.formulaTerms.end() ? f.find(it->second) : f.find(fallback);
        };
        const NcVar *cv = term("C", "Cs_r");
        const NcVar *hcv = term("depth_c", "hc");
        if (!cv || !hcv || !(hmed > 0)) {
            uniform("s-coordinate '" + c->name + "' without C/depth_c terms or depth");
            checkMonotonic = false;
        } else {
            requireRange(f, *c, vals, -1.0, 0.0, "s-coordinate");
            const auto C = f.readAllFloat(*cv);
            if (C.size() < std::size_t(nk))
                throw Error(f.where(cv->name) + ": expected " + std::to_string(nk) +
                            " stretching values (one per layer of '" + c->name + "'), found " +
                            std::to_string(C.size()));
            const double hc = f.readScalar(*hcv);
            const double H = hmed;
            for (int k = 0; k < nk; ++k) {
                const double s = vals[k];
                const double z =
                    g == 1 ? hc * s + (H - hc) * C[k] : H * (hc * s + H * C[k]) / (hc + H);
                frac[k] = -z / H;
            }
            out.kind = VerticalKind::Sigma;
            out.description = sn.empty() ? "ROMS s-coordinate" : sn;
            out.description += " '" + c->name + "', Vtransform " + std::to_string(g) + ", " +
                               std::to_string(nk) + " levels";
            SCoordinate &sc = out.scoord;
            sc.vtransform = g;
            sc.hc = hc;
            sc.s.assign(vals.begin(), vals.begin() + nk);
            sc.C.assign(C.begin(), C.begin() + nk);
            const auto eta = t.formulaTerms.find("eta");
            const std::string zeta = eta != t.formulaTerms.end() ? eta->second : "zeta";
            if (f.find(zeta)) sc.zetaVariable = zeta;
            out.info.push_back(
                "s-coordinate (Vtransform " + std::to_string(g) + ", hc = " + fmtNum(hc) +
                " m): each column's layer depths come from its own depth and " +
                (sc.zetaVariable.empty()
                     ? std::string("a free surface of 0 (no 'zeta' found)")
                     : "the free surface '" + sc.zetaVariable + "' of each time step") +
                "; its values are interpolated (linear in depth) onto the drawn layers, the "
                "depth fractions at the median depth H = " +
                fmtNum(H) + " m");
            if (sc.zetaVariable.empty())
                out.notes.push_back("s-coordinate: no free-surface variable '" + zeta +
                                    "': zeta taken as 0");
        }
    } else if (c && allFinite &&
               (sn == "ocean_sigma_coordinate" ||
                (sn.empty() &&
                 inNames(lowerCase(c->name), {"sigma", "sig", "siglay", "sigma_layers"})))) {
        const bool neg = std::all_of(vals.begin(), vals.end(), [](float v) { return v <= 0.f; });
        requireRange(f, *c, vals, neg ? -1.0 : 0.0, neg ? 0.0 : 1.0, "sigma");
        // Sigma in [0, 1] with positive = "up" grows upwards: counted from the bed (EFDC).
        const bool fromBed = !neg && t.positive == "up";
        for (int k = 0; k < nk; ++k) frac[k] = neg ? -vals[k] : fromBed ? 1.0 - vals[k] : vals[k];
        out.kind = VerticalKind::Sigma;
        out.description =
            "ocean_sigma_coordinate '" + c->name + "', " + std::to_string(nk) + " layers";
        if (fromBed) {
            out.description += ", counted from the bed";
            out.info.push_back("sigma '" + c->name +
                               "' in [0, 1] with positive = \"up\": counted from the bed (0 = "
                               "bed, 1 = surface, as EFDC writes it): depth fraction = 1 - sigma");
        } else if (!neg) {
            out.info.push_back("sigma '" + c->name +
                               "' in [0, 1] counted from the surface (0 = surface, 1 = bed); a "
                               "file counting from the bed says positive = \"up\"");
        }
        const auto eta = t.formulaTerms.find("eta");
        if (eta != t.formulaTerms.end())
            out.info.push_back("sigma: the free surface '" + eta->second +
                               "' is taken as 0 (depth fraction = -sigma)");
    } else if (c && allFinite && !sn.empty() && isSigmaLikeName(sn)) {
        uniform("vertical coordinate '" + c->name + "' (" + sn + ") is not supported");
        checkMonotonic = false;
    } else if (c && allFinite &&
               (sn == "depth" || sn == "altitude" || sn == "height" ||
                (metresPerUnit(t.units) > 0 &&
                 (!t.positive.empty() ||
                  inNames(lowerCase(c->name), {"depth", "z", "lev", "level", "deptht"}))))) {
        const double m = metresPerUnit(t.units) > 0 ? metresPerUnit(t.units) : 1.0;
        bool up = t.positive == "up" || sn == "altitude" || sn == "height";
        if (t.positive.empty() && sn != "altitude" && sn != "height")
            up = std::all_of(vals.begin(), vals.end(), [](float v) { return v <= 0.f; });
        for (int k = 0; k < nk; ++k) frac[k] = (up ? -vals[k] : vals[k]) * m;
        out.kind = VerticalKind::ZLevel;
        out.blankBelowBed = true;
        out.description = "z-levels '" + c->name + "' (" + std::to_string(nk) + " fixed depths, m)";
    } else {
        uniform(c ? "vertical coordinate '" + c->name + "' not recognised (standard_name '" + sn +
                        "', units '" + t.units + "')"
                  : "no coordinate variable for the layer dimension '" + t.layerDim + "'");
        checkMonotonic = false;
    }
    if (checkMonotonic) requireMonotonic(f, *c, vals, frac);
    // k = 0 at the surface: flip if the file's layers run from the bed up.
    if (nk > 1 && frac.front() > frac.back()) {
        out.flipK = true;
        std::reverse(frac.begin(), frac.end());
        std::reverse(out.scoord.s.begin(), out.scoord.s.end());
        std::reverse(out.scoord.C.begin(), out.scoord.C.end());
    }
    out.levels.assign(frac.begin(), frac.end());
    if (out.kind == VerticalKind::Sigma)
        for (float &l : out.levels) l = std::clamp(l, 1e-6f, 1.f);
    for (int k = 1; k < nk; ++k)
        if (!(out.levels[k] > out.levels[k - 1]))
            throw Error(f.where(c ? c->name : t.layerDim) +
                        ": expected layers at distinct depths, found layers " +
                        std::to_string(k - 1) + " and " + std::to_string(k) +
                        " (from the surface) both at depth fraction " + fmtNum(out.levels[k]) +
                        " (sigma values closer to 0 than 1e-6?)");
    return out;
}

double SCoordinate::z(int k, double h, double zeta) const {
    if (vtransform == 1) {
        const double z0 = hc * s[k] + (h - hc) * C[k];
        return z0 + zeta * (1.0 + z0 / h);
    }
    const double z0 = (hc * s[k] + h * C[k]) / (hc + h);
    return zeta + (zeta + h) * z0;
}

void resampleColumn(const SCoordinate &sc, const std::vector<float> &levels, double h, double zeta,
                    float *values, std::size_t stride) {
    const int nk = int(levels.size());
    if (nk == 0 || !(h > 0)) return;
    // The valid layers at their true depths (positive down), increasing with k.
    double depth[512], value[512];
    std::vector<double> depthBig, valueBig;
    double *d = depth, *v = value;
    if (nk > 512) {
        depthBig.resize(std::size_t(nk));
        valueBig.resize(std::size_t(nk));
        d = depthBig.data();
        v = valueBig.data();
    }
    int n = 0;
    for (int k = 0; k < nk; ++k) {
        const float x = values[std::size_t(k) * stride];
        if (std::isnan(x)) continue;
        d[n] = -sc.z(k, h, zeta);
        v[n] = x;
        ++n;
    }
    if (n == 0) return;
    int q = 0;
    for (int k = 0; k < nk; ++k) {
        const double at = double(levels[k]) * h;
        float r;
        if (at <= d[0])
            r = float(v[0]);
        else if (at >= d[n - 1])
            r = float(v[n - 1]);
        else {
            while (q + 1 < n - 1 && d[q + 1] < at) ++q;
            while (q > 0 && d[q] > at) --q;
            const double w = (at - d[q]) / (d[q + 1] - d[q]);
            r = float(v[q] + w * (v[q + 1] - v[q]));
        }
        values[std::size_t(k) * stride] = r;
    }
}

float nominalDepth(const VerticalCoord &v) {
    const int nk = int(v.levels.size());
    if (v.kind != VerticalKind::ZLevel || nk == 0) return 1.f;
    return v.levels.back() +
           (nk > 1 ? 0.5f * (v.levels[nk - 1] - v.levels[nk - 2]) : v.levels.back());
}

}  // namespace lakecast
