// fuzz_palette.cpp -- the palette file parser ("r g b" in [0,1] or #rrggbb per line).
#include "fuzz/fuzz_common.h"
#include "render/palette.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    using namespace lakecast;
    const std::string text(reinterpret_cast<const char *>(data), size);
    return fuzz::expectOnlyLakecastErrors([&] {
        const Palette p = parsePalette(text, "fuzz.pal");
        (void)p;
    });
}
