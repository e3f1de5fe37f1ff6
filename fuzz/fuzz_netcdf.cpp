// fuzz_netcdf.cpp -- a small NetCDF file through the reader: header, variable choice,
// grid, time axis, and the first time step.
#include "fuzz/fuzz_common.h"
#include "src/io/dataset.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    using namespace lakecast;
    const std::string &path = fuzz::inputFile(data, size, ".nc");
    return fuzz::expectOnlyLakecastErrors([&] {
        (void)Dataset::summarizeFile(path, true);
        const Dataset ds = Dataset::open(path);
        for (int t = 0; t < ds.timeCount() && t < 2; ++t) (void)ds.timeLabel(t);
        if (ds.timeCount() > 0) (void)ds.readStep(0);
    });
}
