// fuzz_shoreline.cpp -- a shoreline file (GeoJSON) through OGR, reprojection and validation.
#include "fuzz/fuzz_common.h"
#include "src/io/gis.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    using namespace lakecast;
    const std::string &path = fuzz::inputFile(data, size, ".geojson");
    return fuzz::expectOnlyLakecastErrors([&] {
        LakeFrame frame;
        frame.crsWkt = "EPSG:32650";
        frame.originX = 500000.0;
        frame.originY = 3400000.0;
        (void)readShoreline(path, "", frame);
    });
}
