// palette_data.h -- the embedded 256-entry colour tables (generated, see palette_data.cpp).
#pragma once

namespace lakecast::detail {

struct EmbeddedTable {
    const char *name;       // lakecast palette name
    const char *source;     // "cmocean" or "matplotlib"
    const float (*rgb)[3];  // 256 rows of sRGB in [0, 1]
};
extern const EmbeddedTable kEmbeddedTables[];
extern const int kEmbeddedTableCount;

}  // namespace lakecast::detail
