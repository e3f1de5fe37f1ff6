// commands.h -- the subcommands of the lakecast executable, one .cpp each.
#pragma once

namespace CLI {
class App;
}

namespace lakecast {

void addInfoCommand(CLI::App &app);       // cmd_info.cpp
void addSynthCommand(CLI::App &app);      // cmd_synth.cpp
void addShellCommand(CLI::App &app);      // cmd_shell.cpp
void addHistogramCommand(CLI::App &app);  // cmd_histogram.cpp
void addTfCommand(CLI::App &app);         // cmd_tf.cpp
void addRenderCommand(CLI::App &app);     // cmd_render.cpp
void addSceneKeysCommand(CLI::App &app);  // cmd_render.cpp (hidden)
void addDemoCommand(CLI::App &app);       // cmd_demo.cpp
void addBenchCommand(CLI::App &app);      // cmd_bench.cpp
void addMovieCommand(CLI::App &app);      // cmd_movie.cpp

}  // namespace lakecast
