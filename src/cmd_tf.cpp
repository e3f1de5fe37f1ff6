// cmd_tf.cpp -- 'lakecast tf' (placeholder until implemented).
#include <CLI/CLI.hpp>

#include "geometry/error.h"
#include "src/commands.h"

namespace lakecast {

void addTfCommand(CLI::App &app) {
    auto *cmd = app.add_subcommand("tf", "(not implemented yet)");
    cmd->callback([] { throw std::runtime_error("'lakecast tf' is not implemented yet"); });
}

}  // namespace lakecast
