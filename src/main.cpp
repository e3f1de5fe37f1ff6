// main.cpp -- the lakecast command line: subcommands, and the one place that catches.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include "geometry/error.h"
#include "src/commands.h"
#include "src/scene.h"
#include "src/version.h"

namespace {

/// "lakecast render --help" for the subcommand on the command line, else "lakecast --help".
std::string helpCommand(const CLI::App &app, int argc, char **argv) {
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a.empty() || a[0] == '-') continue;
        for (const CLI::App *sub : app.get_subcommands([](const CLI::App *) { return true; }))
            if (sub->get_name() == a) {
                std::string help = "lakecast " + a + " --help";
                if (a == "render") help += "' or 'lakecast render --help-scene";
                return help;
            }
        break;
    }
    return "lakecast --help";
}

}  // namespace

int main(int argc, char **argv) {
    CLI::App app{"lakecast -- volume rendering of 3D lake water-quality model output"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("lakecast ") + lakecast::kVersion);
    lakecast::addInfoCommand(app);
    lakecast::addSynthCommand(app);
    lakecast::addShellCommand(app);
    lakecast::addHistogramCommand(app);
    lakecast::addTfCommand(app);
    lakecast::addRenderCommand(app);
    lakecast::addMovieCommand(app);
    lakecast::addDemoCommand(app);
    lakecast::addBenchCommand(app);
    lakecast::addSceneKeysCommand(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp &e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp &e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion &e) {
        return app.exit(e);
    } catch (const CLI::Success &) {
        return 0;  // e.g. render --help-scene, which printed what was asked
    } catch (const CLI::ParseError &e) {
        // Usage errors: one message, exit status 2.
        std::fprintf(stderr, "lakecast: error: %s\nRun '%s' for usage.\n", e.what(),
                     helpCommand(app, argc, argv).c_str());
        return 2;
    } catch (const lakecast::UsageError &e) {
        std::fprintf(stderr, "lakecast: error: %s\nRun '%s' for usage.\n", e.what(),
                     helpCommand(app, argc, argv).c_str());
        return 2;
    } catch (const lakecast::Error &e) {
        std::fprintf(stderr, "lakecast: error: %s\n", e.what());
        return 2;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "lakecast: internal error: %s\n", e.what());
        return 1;
    }
    return 0;
}
