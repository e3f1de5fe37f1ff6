// time_coord.h -- the field's time dimension as instants (CF units + calendar).
#pragma once

#include <string>
#include <vector>

#include "src/io/netcdf_file.h"

namespace lakecast {

struct TimeCoord {
    std::vector<double> seconds;      // since 1970-01-01T00:00:00Z, one per step
    std::vector<std::string> labels;  // ISO 8601, or "step n" without a coordinate
    std::string units, calendar;
    std::vector<std::string> notes;
};

/// nt steps of the dimension timeDim ("" = no time dimension: one step at 0). Throws
/// lakecast::Error for bad units / calendars and fill or NaN time values.
TimeCoord timeCoord(const NcFile &file, const std::string &timeDim, int nt);

}  // namespace lakecast
