// vertical_coord.h -- the layer dimension as depth fractions (ocean sigma, ROMS
// s-coordinate) or fixed depths (z-levels), k = 0 at the surface.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "render/volume_grid.h"
#include "src/io/netcdf_file.h"

namespace lakecast {

/// The layer dimension's coordinate variable and its CF attributes (read before the
/// bathymetry, whose variable the formula_terms may name).
struct VerticalTerms {
    std::string layerDim;
    const NcVar *coord = nullptr;  // nullptr = no coordinate variable
    std::string standardName, positive, units;
    std::vector<float> values;
    std::map<std::string, std::string> formulaTerms;  // e.g. {"sigma": "sigma", "depth": "h"}
    std::string formulaDepth() const;
};

VerticalTerms verticalTerms(const NcFile &file, const std::string &layerDim);

/// ROMS s-coordinate terms in grid order (k = 0 at the surface), for the true layer depths
/// of each column at each time step (docs/method.md, "ROMS s-coordinates").
struct SCoordinate {
    int vtransform = 0;  // 1 or 2; 0 = the layers are not an s-coordinate
    double hc = 0.0;     // critical depth depth_c (m)
    std::vector<double> s, C;
    std::string zetaVariable;  // the free surface (formula term eta); "" = none in the file
    /// Height (m, positive up from the datum) of layer k's centre in a column of bed depth
    /// h (m, positive down) under the free surface zeta (m, positive up).
    double z(int k, double h, double zeta) const;
};

/// One column's values (nk of them, `stride` apart, k = 0 at the surface) given at the
/// true s-layer depths -s.z(k, h, zeta), rewritten in place at the drawn
/// depths levels[k] * h: linear in depth between the two nearest layers, the first or last
/// layer's value beyond them; blank (NaN) layers are skipped.
void resampleColumn(const SCoordinate &s, const std::vector<float> &levels, double h, double zeta,
                    float *values, std::size_t stride);

struct VerticalCoord {
    VerticalKind kind = VerticalKind::Sigma;
    std::vector<float> levels;   // GridGeometry::levels, strictly increasing
    bool flipK = false;          // the file's layers run from the bed up
    bool blankBelowBed = false;  // z-levels: centres below the bed are blank
    std::string description;
    std::vector<std::string> notes;  // approximations (warnings)
    std::vector<std::string> info;   // interpretations for `info` (free surface as 0)
    SCoordinate scoord;              // vtransform != 0: resample each column (readStep)
};

/// The levels of nk layers; medianDepth (m) is used by the ROMS s-coordinate. Throws
/// lakecast::Error for sigma outside [-1, 0] (or [0, 1]), and layer values that are not
/// strictly monotonic.
VerticalCoord verticalCoord(const NcFile &file, const VerticalTerms &terms, int nk,
                            float medianDepth);

/// The nominal column depth used when the file has no bathymetry: 1 m for sigma, the
/// bottom of the deepest layer for z-levels.
float nominalDepth(const VerticalCoord &v);

}  // namespace lakecast
