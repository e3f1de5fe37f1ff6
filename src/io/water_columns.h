// water_columns.h -- which columns are water (mask) and how deep they are (bathymetry).
#pragma once

#include <string>
#include <vector>

#include "src/io/grid_columns.h"

namespace lakecast {

struct WaterColumns {
    std::vector<unsigned char> water;         // per column, grid order; 0 = land (blank)
    std::vector<float> depth;                 // metres positive down; NaN on land or unknown
    std::string maskVariable, depthVariable;  // "" = none found
    std::vector<std::string> notes;           // approximations (warnings)
    std::vector<std::string> info;            // facts for `info` (land columns, sign convention)
};

/// The mask (maskName, else auto-detected) and the depth (depthName, else the sigma
/// formula's depth term, else auto-detected). Throws lakecast::Error for a depth that
/// leaves no water or has negative depths in water columns.
WaterColumns waterColumns(const ColumnFrame &frame, const std::string &maskName,
                          const std::string &depthName, const std::string &formulaDepth);

/// The median of the finite depths (0 if none).
float medianDepth(const std::vector<float> &depth);

}  // namespace lakecast
