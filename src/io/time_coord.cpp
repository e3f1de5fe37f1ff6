// time_coord.cpp -- CF time coordinate of the field.
#include "src/io/time_coord.h"

#include <cmath>

#include "geometry/error.h"
#include "src/io/cf_time.h"

namespace lakecast {

TimeCoord timeCoord(const NcFile &f, const std::string &timeDim, int nt) {
    TimeCoord tc;
    tc.seconds.assign(std::size_t(nt), 0.0);
    tc.labels.assign(std::size_t(nt), std::string());
    if (timeDim.empty()) return tc;
    const NcVar *c = f.coordinateOf(timeDim);
    if (!c) {
        for (int t = 0; t < nt; ++t) tc.labels[t] = "step " + std::to_string(t);
        tc.notes.push_back("time dimension '" + timeDim +
                           "' has no coordinate variable: steps are numbered");
        return tc;
    }
    tc.units = f.attText(*c, "units");
    tc.calendar = f.attText(*c, "calendar");
    const CfTimeAxis axis(tc.units, tc.calendar, f.where(c->name));
    const auto valid = f.readAll(*c);  // unpacked, NaN for fill
    // Raw doubles then scale/offset: float unpacking would lose seconds over decades.
    std::vector<double> raw(static_cast<std::size_t>(nt));
    f.readRaw(*c, {0}, {std::size_t(nt)}, raw.data(), "reading time");
    const Packing p = f.packing(*c);
    for (int t = 0; t < nt; ++t) {
        const double val = raw[t] * p.scale + p.offset;
        if (!std::isfinite(float(valid[t])))
            throw Error(f.where(c->name) + ": time value " + std::to_string(t) + " is fill/NaN");
        tc.seconds[t] = axis.secondsSince1970(val);
        tc.labels[t] = axis.isoLabel(val);
    }
    if (tc.calendar.empty()) tc.calendar = "standard (default)";
    return tc;
}

}  // namespace lakecast
