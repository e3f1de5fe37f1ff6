// grid_columns.cpp -- 2D variables on the field's columns.
#include "src/io/grid_columns.h"

#include <algorithm>
#include <limits>

#include "geometry/error.h"
#include "src/io/cf_roles.h"

namespace lakecast {

bool ColumnFrame::onGrid(const NcVar &v) const {
    int n = 0;
    for (std::size_t d = 0; d < v.dims.size(); ++d) {
        if (v.dims[d] == yDim || v.dims[d] == xDim)
            ++n;
        else if (v.shape[d] != 1)
            return false;
    }
    return n == 2;
}

std::vector<float> ColumnFrame::read(const NcVar &v) const { return read(v, "", 0); }

std::vector<float> ColumnFrame::read(const NcVar &v, const std::string &dim,
                                     std::size_t index) const {
    int yi = -1, xi = -1;
    for (std::size_t d = 0; d < v.dims.size(); ++d) {
        if (v.dims[d] == yDim) yi = int(d);
        if (v.dims[d] == xDim) xi = int(d);
    }
    if (v.dims.size() < 2 || yi < 0 || xi < 0)
        throw Error(file->where(v.name) + ": expected dims (" + yDim + ", " + xDim + "), found " +
                    joinDims(v.dims));
    std::vector<std::size_t> start(v.dims.size(), 0), count(v.dims.size(), 1);
    for (std::size_t d = 0; d < v.dims.size(); ++d)
        if (!dim.empty() && v.dims[d] == dim) start[d] = std::min(index, v.shape[d] - 1);
    count[yi] = v.shape[yi];
    count[xi] = v.shape[xi];
    const auto raw = file->readUnpacked(v, start, count);
    SlabIndex at;
    at.nx = nx;
    at.ny = ny;
    at.sx = xi > yi ? 1 : v.shape[yi];
    at.sy = xi > yi ? v.shape[xi] : 1;
    at.flipX = flipX;
    at.flipY = flipY;
    std::vector<float> out(columnCount());
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) out[columnIndex(i, j)] = float(raw[at(i, j)]);
    return out;
}

bool ColumnFrame::readStaggered(const NcVar &v, std::vector<float> &out, std::string &how) const {
    std::vector<std::size_t> big;
    for (std::size_t d = 0; d < v.dims.size(); ++d)
        if (v.shape[d] != 1) big.push_back(d);
    if (big.size() != 2) return false;
    const Role r0 = roleOfDim(*file, v.dims[big[0]]), r1 = roleOfDim(*file, v.dims[big[1]]);
    const bool yFirst = !(r0 == Role::X && r1 == Role::Y);
    const std::size_t vy = v.shape[yFirst ? big[0] : big[1]],
                      vx = v.shape[yFirst ? big[1] : big[0]];
    const std::size_t gy = std::size_t(ny), gx = std::size_t(nx);
    const int ax = vx == gx + 1 && vy == gy ? 1 : 0, ay = vy == gy + 1 && vx == gx ? 1 : 0;
    if (!((vx == gx && vy == gy) || ax || ay)) return false;
    const auto rawD = file->readAll(v);
    const std::vector<float> raw(rawD.begin(), rawD.end());
    SlabIndex at;
    at.nx = nx;
    at.ny = ny;
    at.sx = yFirst ? 1 : vy;
    at.sy = yFirst ? vx : 1;
    at.flipX = flipX;
    at.flipY = flipY;
    const std::size_t next = std::size_t(ay) * at.sy + std::size_t(ax) * at.sx;
    out.assign(columnCount(), std::numeric_limits<float>::quiet_NaN());
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const std::size_t a = at(i, j);
            out[columnIndex(i, j)] = 0.5f * (raw[a] + raw[a + next]);
        }
    how = ax || ay ? "averaged from the neighbouring " + joinDims(v.dims) + " points"
                   : "taken from " + joinDims(v.dims) + " at the same indices (approximation)";
    return true;
}

const NcVar *ColumnFrame::find(const std::string &explicitName, const char *what,
                               const std::vector<const char *> &names, const char *snPart) const {
    if (!explicitName.empty()) {
        const NcVar *v = file->find(explicitName);
        if (!v)
            throw Error(file->where() + ": " + what + " variable '" + explicitName +
                        "' not found; available: " + availableFields(*file));
        return v;
    }
    for (const char *n : names)
        for (const auto &v : file->variables())
            if (lowerCase(v.name) == n && onGrid(v) && ncIsNumeric(v.type)) return &v;
    if (snPart)
        for (const auto &v : file->variables())
            if (onGrid(v) && file->attLower(v, "standard_name").find(snPart) != std::string::npos)
                return &v;
    return nullptr;
}

}  // namespace lakecast
