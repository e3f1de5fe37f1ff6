// cmd_bench.cpp -- 'lakecast bench' (placeholder until implemented).
#include <CLI/CLI.hpp>

#include "geometry/error.h"
#include "src/commands.h"

namespace lakecast {

void addBenchCommand(CLI::App &app) {
    auto *cmd = app.add_subcommand("bench", "(not implemented yet)");
    cmd->callback([] { throw std::runtime_error("'lakecast bench' is not implemented yet"); });
}

}  // namespace lakecast
