// cmd_histogram.cpp -- 'lakecast histogram' (placeholder until implemented).
#include <CLI/CLI.hpp>

#include "geometry/error.h"
#include "src/commands.h"

namespace lakecast {

void addHistogramCommand(CLI::App &app) {
    auto *cmd = app.add_subcommand("histogram", "(not implemented yet)");
    cmd->callback([] { throw std::runtime_error("'lakecast histogram' is not implemented yet"); });
}

}  // namespace lakecast
