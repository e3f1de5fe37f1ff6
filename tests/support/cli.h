// cli.h -- running the real lakecast binary from tests (exit status and what it printed).
#pragma once

#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <string>

namespace lakecast::test {

struct CliRun {
    int status = -1;  // exit status, -1 if the process did not exit normally
    std::string out;  // what it printed: stdout and stderr together, or stderr alone
};

/// Runs `lakecast <args>` (LAKECAST_BINARY_PATH). By default `out` holds stdout and
/// stderr merged (2>&1); with stderrOnly, stdout is discarded and `out` is stderr.
inline CliRun runLakecast(const std::string &args, bool stderrOnly = false) {
    CliRun r;
    const std::string cmd = std::string("\"") + LAKECAST_BINARY_PATH + "\" " + args +
                            (stderrOnly ? " 2>&1 >/dev/null" : " 2>&1");
    FILE *p = popen(cmd.c_str(), "r");
    REQUIRE(p != nullptr);
    char buf[4096];
    while (std::fgets(buf, sizeof buf, p)) r.out += buf;
    const int st = pclose(p);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return r;
}

}  // namespace lakecast::test
