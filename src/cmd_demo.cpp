// cmd_demo.cpp -- 'lakecast demo' (placeholder until implemented).
#include <CLI/CLI.hpp>

#include "geometry/error.h"
#include "src/commands.h"

namespace lakecast {

void addDemoCommand(CLI::App &app) {
    auto *cmd = app.add_subcommand("demo", "(not implemented yet)");
    cmd->callback([] { throw std::runtime_error("'lakecast demo' is not implemented yet"); });
}

}  // namespace lakecast
