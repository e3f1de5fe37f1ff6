// cmd_render.cpp -- 'lakecast render' (placeholder until implemented).
#include <CLI/CLI.hpp>

#include "geometry/error.h"
#include "src/commands.h"

namespace lakecast {

void addRenderCommand(CLI::App &app) {
    auto *cmd = app.add_subcommand("render", "(not implemented yet)");
    cmd->callback([] { throw std::runtime_error("'lakecast render' is not implemented yet"); });
}

}  // namespace lakecast
