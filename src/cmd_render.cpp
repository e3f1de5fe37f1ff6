// cmd_render.cpp -- 'lakecast render [SCENE.toml|DATA.nc] [flags] -o out.png|.exr|.tif',
// and the hidden 'lakecast scene-keys' (the scene-key table for the README).
#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
#include <sstream>

#include "geometry/error.h"
#include "render/image_io.h"
#include "src/commands.h"
#include "src/pipeline.h"
#include "src/render_section.h"
#include "src/scene.h"
#include "src/scene_cli.h"

namespace lakecast {

void addRenderCommand(CLI::App &app) {
    auto *cmd = app.add_subcommand(
        "render", "Render one still image (a bare 'lakecast render' renders the demo lake)");
    auto flags = std::make_shared<SceneFlags>();
    flags->addTo(*cmd);
    auto dump = std::make_shared<bool>(false);
    auto quiet = std::make_shared<bool>(false);
    auto trace = std::make_shared<std::string>();
    cmd->add_option("--trace-pixel", *trace,
                    "re-render pixel X,Y alone and print its ray, intervals, samples and colour "
                    "(no image is written)");
    cmd->add_flag("--dump-scene", *dump, "print the resolved scene as TOML and exit");
    cmd->add_flag_callback(
        "--help-scene",
        [] {
            std::cout << sceneFileHelp();
            throw CLI::Success();
        },
        "print every scene key (type, default, allowed values, flag) and exit");
    cmd->add_flag("-q,--quiet", *quiet, "print nothing but errors");
    auto section = std::make_shared<SectionRequest>();
    addSectionOptions(*cmd, *section);
    cmd->footer(
        "\nA scene file (TOML) can hold every flag's value; flags override it. 'lakecast render "
        "--help-scene' lists the keys.");
    cmd->callback([flags, dump, quiet, trace, section] {
        const SceneConfig scene = flags->resolve();
        if (*dump) {
            std::cout << sceneToToml(scene);
            return;
        }
        if (section->active()) {
            if (!trace->empty())
                throw Error("--trace-pixel: not available with --transect / --slice-*");
            runSectionRequest(scene, *section, *quiet);
            return;
        }
        if (trace->empty()) checkImagePath(scene.output);  // before the work, not after
        const auto t0 = std::chrono::steady_clock::now();
        ScenePipeline pipeline(scene, *quiet ? nullptr : &std::cerr);
        const SceneConfig &resolved = pipeline.scene();
        if (!trace->empty()) {
            int x = -1, y = -1;
            char comma = 0, extra = 0;
            std::istringstream is(*trace);
            if (!(is >> x >> comma >> y) || comma != ',' || (is >> extra))
                throw UsageError("--trace-pixel: expected X,Y (pixel column and row), found '" +
                                 *trace + "'");
            std::cout << pipeline.tracePixel(resolved, x, y);
            return;
        }
        RenderStats stats;
        const Framebuffer fb = pipeline.render(resolved, &stats);
        writeImage(resolved.output, fb, pipeline.metadata(resolved, &stats));
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count();
        if (!*quiet)
            std::cerr << "render    " << resolved.width << " x " << resolved.height << ", "
                      << resolved.tf << " TF, " << stats.totalMs << " ms (" << stats.samples
                      << " samples, " << stats.simdTarget << ")\nwrote     " << resolved.output
                      << " (" << ms << " ms in all)\n";
    });
}

void addSceneKeysCommand(CLI::App &app) {
    auto *cmd = app.add_subcommand("scene-keys", "print the scene-key table");
    cmd->group("");  // hidden: for the README and its test
    auto markdown = std::make_shared<bool>(false);
    cmd->add_flag("--markdown", *markdown, "as the README's Markdown table");
    cmd->callback([markdown] { std::cout << (*markdown ? sceneKeysMarkdown() : sceneFileHelp()); });
}

}  // namespace lakecast
