// cmd_bench.cpp -- 'lakecast bench': renders a named scene several times and prints JSON
// (docs/method.md §5): median ms/frame, samples/frame, rays, interval time, march time, Msamples/s,
// threads, SIMD target, for the SIMD and/or the scalar marcher.
//
// Scenes:
//   reference  the demo lake, time step 0, 1920x1080, camera from the south turned 15 deg to
//              the east, 40 deg above the horizon, the grid's box filling ~90 % of the width,
//              exaggeration 100, step = half the smallest exaggerated spacing, frequency TF,
//              no shading (docs/method.md §5)
//   FILE.toml  any scene file (see 'lakecast render --help')
// Only the volume is timed (no overlays, no image output). interval_ms and march_ms are
// summed over the worker threads; ms_per_frame is wall time, cpu_ms_per_frame the process's
// CPU time (less sensitive to other load on a shared machine). --cached renders a movie:
// successive time steps through one FrameCache (fixed camera: rays, intervals, surface hits
// and the edge anti-aliasing's extra rays reused; "rays" is then 0, nothing is traced).
#include <tbb/global_control.h>
#include <time.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "geometry/atomic_file.h"
#include "geometry/error.h"
#include "render/marcher.h"
#include "render/render_frame.h"
#include "render/transfer_function.h"
#include "src/commands.h"
#include "src/pipeline.h"
#include "src/scene.h"

namespace lakecast {

namespace {

struct BenchOptions {
    std::string scene = "reference";
    int frames = 5;
    int warmup = 1;
    std::string marcher = "both";
    int width = 0, height = 0;
    bool cached = false;
    int threads = 0;
    std::string output;
};

/// CPU time of the whole process (all threads), ms.
double processCpuMs() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return 1e3 * double(ts.tv_sec) + 1e-6 * double(ts.tv_nsec);
}

SceneConfig referenceScene() {
    SceneConfig s;
    s.timeStep = 0;
    s.width = 1920;
    s.height = 1080;
    s.view = "reference";
    s.exaggeration = 100.0;
    s.step = 0.5;
    s.tf = "frequency";
    s.shading = false;
    return s;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n == 0 ? 0.0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

std::string num(double x) {
    std::ostringstream os;
    os.precision(6);
    os << x;
    return os.str();
}

}  // namespace

void addBenchCommand(CLI::App &app) {
    auto *cmd = app.add_subcommand(
        "bench", "Render a named scene several times and print timings as JSON (docs/method.md §5)");
    auto opt = std::make_shared<BenchOptions>();
    cmd->add_option("--scene", opt->scene, "'reference' or a scene file (.toml)")
        ->capture_default_str();
    cmd->add_option("--frames", opt->frames, "timed frames per marcher")->capture_default_str();
    cmd->add_option("--warmup", opt->warmup, "untimed frames first")->capture_default_str();
    cmd->add_option("--marcher", opt->marcher, "simd | scalar | both")->capture_default_str();
    cmd->add_option("--width", opt->width, "override the scene's width");
    cmd->add_option("--height", opt->height, "override the scene's height");
    cmd->add_option("--threads", opt->threads, "worker threads (0 = all cores)");
    cmd->add_flag("--cached", opt->cached,
                  "movie mode: one FrameCache across the frames (fixed camera), each frame the "
                  "next time step; the warm-up frames fill the cache");
    cmd->add_option("-o,--output", opt->output, "write the JSON here instead of stdout");
    cmd->callback([opt] {
        if (opt->frames < 1 || opt->frames > 1000)
            throw Error("--frames: expected 1..1000, found " + std::to_string(opt->frames));
        if (opt->warmup < 0 || opt->warmup > 100)
            throw Error("--warmup: expected 0..100, found " + std::to_string(opt->warmup));
        std::vector<std::string> marchers;
        if (opt->marcher == "both")
            marchers = {"simd", "scalar"};
        else if (opt->marcher == "simd" || opt->marcher == "scalar")
            marchers = {opt->marcher};
        else
            throw Error("--marcher '" + opt->marcher + "': expected simd, scalar or both");
        SceneConfig scene;
        if (opt->scene == "reference")
            scene = referenceScene();
        else if (opt->scene.size() > 5 && opt->scene.substr(opt->scene.size() - 5) == ".toml")
            scene = loadSceneFile(opt->scene);
        else
            throw Error("--scene '" + opt->scene + "': expected 'reference' or a .toml scene file");
        if (opt->width > 0) scene.width = opt->width;
        if (opt->height > 0) scene.height = opt->height;
        validateScene(scene);

        if (opt->threads < 0 || opt->threads > 256)
            throw Error("--threads: expected 0..256, found " + std::to_string(opt->threads));
        std::unique_ptr<tbb::global_control> threadLimit;
        if (opt->threads > 0)
            threadLimit = std::make_unique<tbb::global_control>(
                tbb::global_control::max_allowed_parallelism, std::size_t(opt->threads));
        const auto t0 = std::chrono::steady_clock::now();
        ScenePipeline pipeline(scene, &std::cerr);
        const TransferFunction tf = pipeline.transferFunction(scene);
        const double setupMs =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count();

        std::ostringstream js;
        js << "{\n  \"scene\": \"" << opt->scene << "\",\n  \"width\": " << scene.width
           << ",\n  \"height\": " << scene.height << ",\n  \"frames\": " << opt->frames
           << ",\n  \"exaggeration\": " << num(pipeline.exaggeration())
           << ",\n  \"setup_ms\": " << num(setupMs) << ",\n  \"compiled_simd_targets\": [";
        const auto compiled = compiledSimdTargets();
        for (std::size_t i = 0; i < compiled.size(); ++i)
            js << (i ? ", " : "") << "\"" << compiled[i] << "\"";
        js << "],\n  \"results\": [";
        for (std::size_t m = 0; m < marchers.size(); ++m) {
            SceneConfig s = scene;
            s.marcher = marchers[m];
            FrameCache cache;
            FrameCache *useCache = opt->cached ? &cache : nullptr;
            const int steps = pipeline.timeCount();
            int step = scene.timeStep;
            auto nextStep = [&] {  // movie mode: every frame shows the next time step
                if (!opt->cached || steps < 2) return;
                step = (step + 1) % steps;
                pipeline.setTimeStep(step);
            };
            for (int w = 0; w < std::max(opt->warmup, opt->cached ? 1 : 0); ++w)
                pipeline.renderVolume(s, tf, nullptr, useCache);
            std::vector<double> total, interval, march, cpu;
            RenderStats last;
            for (int f = 0; f < opt->frames; ++f) {
                nextStep();
                RenderStats st;
                const double c0 = processCpuMs();
                pipeline.renderVolume(s, tf, &st, useCache);
                cpu.push_back(processCpuMs() - c0);
                total.push_back(st.totalMs);
                interval.push_back(st.intervalMs);
                march.push_back(st.marchMs);
                last = st;
            }
            if (opt->cached && steps >= 2) pipeline.setTimeStep(scene.timeStep);
            const double ms = median(total), marchMs = median(march);
            js << (m ? "," : "") << "\n    {\"marcher\": \"" << marchers[m]
               << "\", \"simd_target\": \"" << last.simdTarget
               << "\", \"ms_per_frame_median\": " << num(ms)
               << ", \"ms_per_frame_min\": " << num(*std::min_element(total.begin(), total.end()))
               << ", \"ms_per_frame_max\": " << num(*std::max_element(total.begin(), total.end()))
               << ", \"cpu_ms_per_frame_median\": " << num(median(cpu))
               << ", \"cached\": " << (opt->cached ? "true" : "false")
               << ", \"cache_hit\": " << (last.cachedRays ? "true" : "false")
               << ", \"samples_per_frame\": " << last.samples << ", \"rays\": " << last.rays
               << ", \"rays_in_water\": " << last.raysInWater
               << ", \"edge_pixels\": " << last.edgePixels
               << ", \"interval_ms\": " << num(median(interval))
               << ", \"march_ms\": " << num(marchMs)
               << ", \"msamples_per_s\": " << num(ms > 0 ? double(last.samples) / (ms * 1e3) : 0.0)
               << ", \"msamples_per_s_per_thread_march\": "
               << num(marchMs > 0 ? double(last.samples) / (marchMs * 1e3) : 0.0)
               << ", \"threads\": " << last.threads << "}";
        }
        js << "\n  ]\n}\n";
        if (opt->output.empty()) {
            std::cout << js.str();
        } else {
            writeFileAtomically(opt->output, js.str());
        }
    });
}

}  // namespace lakecast
