// grid_columns.h -- file order vs grid order (the one axis-flip helper) and 2D variables
// on the field's (y, x) columns: read, found by name, or taken from a staggered grid.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "src/io/netcdf_file.h"

namespace lakecast {

/// Grid indices (i east, j north, k = 0 at the surface) -> offset in a slab read from the
/// file, whose axes may run the other way (flip*) and have any strides (s*).
struct SlabIndex {
    int nx = 1, ny = 1, nk = 1;
    std::size_t sx = 0, sy = 0, sk = 0;
    bool flipX = false, flipY = false, flipK = false;

    std::size_t operator()(int i, int j, int k = 0) const {
        const std::size_t fi = std::size_t(flipX ? nx - 1 - i : i);
        const std::size_t fj = std::size_t(flipY ? ny - 1 - j : j);
        const std::size_t fk = std::size_t(flipK ? nk - 1 - k : k);
        return fk * sk + fj * sy + fi * sx;
    }
};

/// The field's columns: its (y, x) dimensions, sizes and flips.
struct ColumnFrame {
    const NcFile *file = nullptr;
    std::string yDim, xDim;
    int nx = 0, ny = 0;
    bool flipX = false, flipY = false;

    std::size_t columnCount() const { return std::size_t(nx) * std::size_t(ny); }
    std::size_t columnIndex(int i, int j) const { return std::size_t(j) * nx + i; }

    /// v has the (y, x) dimensions (plus singleton dims only).
    bool onGrid(const NcVar &v) const;
    /// A variable with the (y, x) dims (any others: index 0), in grid order (x fastest,
    /// j northward). Throws lakecast::Error when v lacks them.
    std::vector<float> read(const NcVar &v) const;
    /// The same with dimension `dim` (e.g. time) at `index` instead of 0.
    std::vector<float> read(const NcVar &v, const std::string &dim, std::size_t index) const;
    /// A 2D variable on a neighbouring (staggered, e.g. ROMS rho vs u/v) grid: used as is
    /// when of the same shape, averaged over neighbours when one row or column larger.
    /// False (out untouched) when it does not fit; how says what was done.
    bool readStaggered(const NcVar &v, std::vector<float> &out, std::string &how) const;
    /// explicitName (must exist), else the first of names (lower case) on the grid, else
    /// one whose standard_name contains snPart (if given); nullptr if none.
    const NcVar *find(const std::string &explicitName, const char *what,
                      const std::vector<const char *> &names, const char *snPart) const;
};

}  // namespace lakecast
