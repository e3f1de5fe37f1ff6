// fuzz_common.h -- shared by the libFuzzer targets: input bytes to a private file, and the
// rule that bad input may only end in lakecast::Error (exit 2), never another exception,
// a crash, a hang or a sanitizer report.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "geometry/error.h"

namespace lakecast::fuzz {

/// Writes the input to one file per process (reused) and returns its path.
inline const std::string &inputFile(const uint8_t *data, size_t size, const char *ext) {
    static const std::string path = [ext] {
        const char *dir = std::getenv("TMPDIR");
        return std::string(dir && *dir ? dir : "/tmp") + "/lakecast_fuzz_" +
               std::to_string(::getpid()) + ext;
    }();
    FILE *f = std::fopen(path.c_str(), "wb");
    if (!f) std::abort();
    if (size && std::fwrite(data, 1, size, f) != size) std::abort();
    std::fclose(f);
    return path;
}

/// Runs body; lakecast::Error is the expected outcome for bad input, anything else is a
/// finding (abort so libFuzzer saves the input).
template <class F>
int expectOnlyLakecastErrors(F body) {
    try {
        body();
    } catch (const Error &) {
    } catch (const std::exception &e) {
        std::fprintf(stderr, "FINDING: non-lakecast exception: %s\n", e.what());
        std::abort();
    }
    return 0;
}

}  // namespace lakecast::fuzz
