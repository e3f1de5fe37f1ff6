// cmd_synth.cpp -- 'lakecast synth' (placeholder until implemented).
#include <CLI/CLI.hpp>

#include "geometry/error.h"
#include "src/commands.h"

namespace lakecast {

void addSynthCommand(CLI::App &app) {
    auto *cmd = app.add_subcommand("synth", "(not implemented yet)");
    cmd->callback([] { throw std::runtime_error("'lakecast synth' is not implemented yet"); });
}

}  // namespace lakecast
