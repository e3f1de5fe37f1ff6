// cmd_info.cpp -- 'lakecast info' (placeholder until implemented).
#include <CLI/CLI.hpp>

#include "geometry/error.h"
#include "src/commands.h"

namespace lakecast {

void addInfoCommand(CLI::App &app) {
    auto *cmd = app.add_subcommand("info", "(not implemented yet)");
    cmd->callback([] { throw std::runtime_error("'lakecast info' is not implemented yet"); });
}

}  // namespace lakecast
