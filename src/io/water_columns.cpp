// water_columns.cpp -- mask and bathymetry of the field's columns.
#include "src/io/water_columns.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "geometry/error.h"
#include "src/io/cf_roles.h"

namespace lakecast {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

/// An explicitly named mask/depth variable must lie on the field's columns.
void requireOnGrid(const ColumnFrame &frame, const NcVar &v, const char *what) {
    if (frame.onGrid(v)) return;
    int big = 0;
    for (auto s : v.shape) big += s != 1;
    throw Error(frame.file->where(v.name) + ": expected a 2D " + what + " variable on (" +
                frame.yDim + ", " + frame.xDim + "), found " + std::to_string(big) +
                " non-singleton dimension" + (big == 1 ? "" : "s") + " " + joinDims(v.dims));
}

}  // namespace

float medianDepth(const std::vector<float> &depth) {
    std::vector<float> d;
    for (float h : depth)
        if (std::isfinite(h)) d.push_back(h);
    if (d.empty()) return 0.f;
    std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
    return d[d.size() / 2];
}

WaterColumns waterColumns(const ColumnFrame &frame, const std::string &maskName,
                          const std::string &depthName, const std::string &formulaDepth) {
    const NcFile &f = *frame.file;
    WaterColumns w;
    const std::size_t n = frame.columnCount();
    w.water.assign(n, 1);
    const NcVar *mask = frame.find(maskName, "mask", kMaskNames, nullptr);
    if (mask) {
        if (!maskName.empty()) requireOnGrid(frame, *mask, "mask");
        const auto m = frame.read(*mask);
        const bool inverted = startsWith(f.attLower(*mask, "flag_meanings"), "water");
        std::size_t land = 0;
        for (std::size_t c = 0; c < n; ++c) {
            const bool isWater = std::isfinite(m[c]) && (inverted ? m[c] < 0.5f : m[c] >= 0.5f);
            if (!isWater) {
                w.water[c] = 0;
                ++land;
            }
        }
        w.maskVariable = mask->name;
        w.info.push_back("mask '" + mask->name + "': " + std::to_string(land) + " of " +
                         std::to_string(n) + " columns are land (blank)");
    }
    std::string name = depthName;
    if (name.empty() && !formulaDepth.empty() && f.find(formulaDepth)) name = formulaDepth;
    const NcVar *dv = !name.empty() ? frame.find(name, "depth", {}, nullptr)
                                    : frame.find({}, "depth", kDepthNames, "sea_floor_depth");
    if (dv && !depthName.empty()) requireOnGrid(frame, *dv, "depth");
    w.depth.assign(n, kNaN);
    std::vector<float> h;
    if (dv && !frame.onGrid(*dv) && depthName.empty()) {
        // e.g. ROMS u/v fields: 'h' lives on the rho grid.
        std::string how;
        if (frame.readStaggered(*dv, h, how)) {
            w.notes.push_back("depth '" + dv->name + "' is on another grid: " + how);
        } else {
            w.notes.push_back("depth '" + dv->name + "' " + joinDims(dv->dims) +
                              " does not fit the field's grid: not used");
            dv = nullptr;
        }
    } else if (dv) {
        h = frame.read(*dv);
    }
    if (!dv) return w;
    const std::string positive = f.attLower(*dv, "positive");
    std::vector<float> finite;
    for (std::size_t c = 0; c < n; ++c)
        if (w.water[c] && std::isfinite(h[c])) finite.push_back(h[c]);
    bool negate = positive == "up";
    if (positive.empty() && !finite.empty()) {
        std::nth_element(finite.begin(), finite.begin() + finite.size() / 2, finite.end());
        negate = finite[finite.size() / 2] < 0;
    }
    if (negate) w.info.push_back("depth '" + dv->name + "' is positive up: negated");
    std::size_t wet = 0, negative = 0, firstNegative = 0;
    for (std::size_t c = 0; c < n; ++c) {
        const float v = negate ? -h[c] : h[c];
        if (w.water[c] && std::isfinite(v)) {
            w.depth[c] = v;
            wet += v > 0.f;
            if (v < 0.f && negative++ == 0) firstNegative = c;
        } else {
            w.water[c] = 0;
        }
    }
    const std::string sense = negate ? "positive up, as read" : "positive down";
    if (wet == 0)
        throw Error(f.where(dv->name) + ": expected water depths > 0 (" + sense +
                    "), found none: every water column has a depth <= 0 or no value (an "
                    "empty lake)");
    if (negative > 0) {
        const float v = w.depth[firstNegative];
        throw Error(f.where(dv->name) + ": expected depths >= 0 (" + sense +
                    ") in water columns, found " + std::to_string(negative) + " of " +
                    std::to_string(finite.size()) + " negative (e.g. " + fmtNum(negate ? -v : v) +
                    " at column i = " + std::to_string(firstNegative % std::size_t(frame.nx)) +
                    ", j = " + std::to_string(firstNegative / std::size_t(frame.nx)) +
                    "); mask land columns or set them to _FillValue");
    }
    w.depthVariable = dv->name;
    return w;
}

}  // namespace lakecast
