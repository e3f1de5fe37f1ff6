// cmd_shell.cpp -- 'lakecast shell' (placeholder until implemented).
#include <CLI/CLI.hpp>

#include "geometry/error.h"
#include "src/commands.h"

namespace lakecast {

void addShellCommand(CLI::App &app) {
    auto *cmd = app.add_subcommand("shell", "(not implemented yet)");
    cmd->callback([] { throw std::runtime_error("'lakecast shell' is not implemented yet"); });
}

}  // namespace lakecast
