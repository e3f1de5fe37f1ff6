// cmd_movie.cpp -- 'lakecast movie [SCENE.toml] [flags] -o lake.mp4 | -o frames/': a time-series
// movie (H.264 through ffmpeg, or a numbered PNG / EXR frame folder that shards can fill in
// parallel and --resume can complete), and 'lakecast movie --encode frames/ -o lake.mp4'.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "geometry/error.h"
#include "render/image_io.h"
#include "src/commands.h"
#include "src/movie/encoder.h"
#include "src/movie/frame_store.h"
#include "src/movie/movie_renderer.h"
#include "src/movie/movie_settings.h"
#include "src/movie/progress.h"
#include "src/pipeline.h"
#include "src/scene.h"
#include "src/scene_cli.h"

namespace lakecast {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct MovieFlags {
    std::string scenePath;  // copy of the positional, for [movie] and keyframes
    std::string output;     // -o: lake.mp4 or frames/ (not an image, so not the scene key)
    double fps = 24.0;
    int frames = 0;
    double duration = 0.0;
    std::string steps;
    double orbit = 0.0;
    std::string format;
    std::string shard;
    bool resume = false;
    std::string encode;
    std::string ffmpeg = "ffmpeg";
    int crf = 18;
    bool noCache = false;
    bool dump = false;
    bool quiet = false;
    CLI::Option *fpsOpt = nullptr, *framesOpt = nullptr, *durationOpt = nullptr,
                *stepsOpt = nullptr, *orbitOpt = nullptr, *formatOpt = nullptr;
};

const char *kMovieHelp = R"(
Movies:
  lakecast movie -o lake.mp4                 the demo lake, every step, fixed camera
  lakecast movie scene.toml --steps 0:7 --fps 24 --duration 6 -o lake.mp4
  lakecast movie --frames 24 --fps 12 --size 640x360 --orbit 90 -o m.mp4
  lakecast movie --shard 0/4 -o frames/      every 4th frame, starting at 0, into frames/
  lakecast movie --resume -o frames/         render only the frames not yet complete
  lakecast movie --encode frames/ -o lake.mp4   assemble a complete frame folder

Frames are spread evenly in model time from step A to step B; between two steps the field is
interpolated linearly per voxel (a voxel blank in one of the two steps takes the value of the
nearer step in time, blank if that one is blank), and the time stamp shows the interpolated
time. One transfer function (range and histogram over all steps) colours every frame.
Without --frames or --duration a movie spends half a second per step interval.
Scene files may hold a [movie] section (fps, frames, duration, steps, orbit, format) and
[[camera.keyframe]] tables (frame or time; position + target or view; fov).
MP4: libx264, yuv420p, crf 18, BT.709, +faststart (needs the ffmpeg program).
)";

bool isFrameFolder(const std::string &out) {
    return !out.empty() && (out.back() == '/' || fs::is_directory(out));
}

bool endsWithMp4(const std::string &out) {
    std::string ext = fs::path(out).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext == ".mp4";
}

void parseShard(const std::string &text, int &index, int &count) {
    index = 0;
    count = 1;
    if (text.empty()) return;
    char slash = 0, extra = 0;
    std::istringstream is(text);
    if (!(is >> index >> slash >> count) || slash != '/' || (is >> extra) || count < 1 ||
        index < 0 || index >= count)
        throw Error("--shard: expected I/N with 0 <= I < N (e.g. 0/4), found '" + text + "'");
}

/// Frames of a complete folder piped to ffmpeg.
void encodeFolder(const MovieFlags &f, const std::string &output) {
    const FrameFolder folder(f.encode);
    const FrameManifest m = folder.readManifest();
    std::vector<int> missing;
    for (int i = 0; i < m.frames; ++i)
        if (!folder.hasFrame(i, m.format)) missing.push_back(i);
    if (!missing.empty()) {
        std::string list;
        for (std::size_t k = 0; k < missing.size() && k < 10; ++k)
            list += (k ? ", " : "") + std::to_string(missing[k]);
        if (missing.size() > 10) list += ", ...";
        throw Error(folder.path() + "/: " + std::to_string(missing.size()) + " of " +
                    std::to_string(m.frames) + " frames missing (" + list +
                    "); render them with 'lakecast movie ... --resume -o " + folder.path() + "/'");
    }
    EncoderOptions eo;
    eo.program = f.ffmpeg;
    eo.width = m.width;
    eo.height = m.height;
    eo.fps = f.fpsOpt && f.fpsOpt->count() ? f.fps : m.fps;
    eo.crf = f.crf;
    std::ostream *log = f.quiet ? nullptr : &std::cerr;
    MovieProgress progress(m.frames, log, MovieProgress::stderrIsTty());
    FfmpegEncoder enc(output, eo);
    std::vector<std::uint8_t> rgb;
    for (int i = 0; i < m.frames; ++i) {
        const auto t0 = Clock::now();
        folder.readFrameRgb8(i, m.format, m.width, m.height, rgb);
        enc.writeFrame(rgb.data());
        progress.frameDone(i, std::chrono::duration<double, std::milli>(Clock::now() - t0).count(),
                           0.0, false);
    }
    enc.finish();
    if (log) {
        progress.finish(0);
        *log << "wrote     " << output << " (" << m.frames << " frames, " << eo.fps
             << " fps, H.264 yuv420p)\n";
    }
}

void runMovie(const SceneFlags &flags, const MovieFlags &f) {
    // Resolve the scene (flags over the file) and the movie settings ([movie] + keyframes, then
    // flags)
    SceneConfig defaults;
    defaults.output = "lakecast.mp4";
    SceneConfig scene = flags.resolve(defaults);
    if (!f.output.empty()) scene.output = f.output;
    MovieSettings ms;
    if (!f.scenePath.empty()) ms = loadMovieSettings(f.scenePath, ms);
    if (f.fpsOpt->count()) ms.fps = f.fps;
    if (f.framesOpt->count()) {
        ms.frames = f.frames;
        if (!f.durationOpt->count()) ms.duration.reset();
    }
    if (f.durationOpt->count()) {
        ms.duration = f.duration;
        if (!f.framesOpt->count()) ms.frames.reset();
    }
    if (f.stepsOpt->count()) ms.steps = f.steps;
    if (f.orbitOpt->count()) ms.orbitDegrees = f.orbit;
    if (f.formatOpt->count()) ms.format = f.format;
    validateMovieSettings(ms);

    if (!f.encode.empty()) {
        if (!endsWithMp4(scene.output))
            throw Error("--encode " + f.encode + ": -o must name an .mp4 file, found '" +
                        scene.output + "'");
        encodeFolder(f, scene.output);
        return;
    }

    const std::string output = scene.output;
    const bool folderOut = isFrameFolder(output);
    if (!f.dump && !folderOut && !endsWithMp4(output))
        throw Error("-o " + output +
                    ": a movie is written as .mp4 or into a frame folder (end the name with '/', "
                    "e.g. -o frames/)");
    int shardIndex = 0, shardCount = 1;
    parseShard(f.shard, shardIndex, shardCount);
    if (!folderOut && !f.dump && (shardCount > 1 || f.resume))
        throw Error(std::string(shardCount > 1 ? "--shard" : "--resume") +
                    " renders into a frame folder: use -o DIR/ (then 'lakecast movie --encode "
                    "DIR/ -o movie.mp4')");

    scene = movieScene(scene, ms, !f.quiet);
    // Build the pipeline on the movie's first step (not data.time); planMovie checks the range
    scene.timeStep = 0;
    if (!ms.steps.empty()) {
        std::istringstream is(ms.steps);
        int first = 0;
        if (is >> first && first >= 0) scene.timeStep = first;
    }
    std::ostream *log = f.quiet || f.dump ? nullptr : &std::cerr;
    ScenePipeline pipeline(scene, log);
    const MoviePlan plan = planMovie(pipeline, scene, ms);
    if (f.dump) {
        std::cout << describePlan(pipeline, plan);
        return;
    }

    // Which frames this run renders
    std::unique_ptr<FrameFolder> folder;
    std::vector<int> todo;
    int skipped = 0;
    if (folderOut) {
        folder = std::make_unique<FrameFolder>(output);
        if (folder->hasManifest()) {
            const FrameManifest old = folder->readManifest();
            if (old.key != plan.key) {
                if (f.resume)
                    throw Error(folder->path() + "/ holds frames of a different movie (" +
                                old.description +
                                "); --resume needs the same scene and movie "
                                "settings, or use a new folder");
                if (log)
                    *log << "lakecast: warning: " << folder->path()
                         << "/ held frames of another movie; they are replaced\n";
            }
        }
        FrameManifest m;
        m.frames = plan.frames;
        m.fps = ms.fps;
        m.width = scene.width;
        m.height = scene.height;
        m.format = ms.format;
        m.key = plan.key;
        m.description = plan.description;
        folder->writeManifest(m);
    }
    for (int i = shardIndex; i < plan.frames; i += shardCount) {
        if (folder && f.resume && folder->hasFrame(i, ms.format)) {
            ++skipped;
            continue;
        }
        todo.push_back(i);
    }
    if (folder && f.resume) {
        const int stale = folder->removeStaleTemporaries(todo, ms.format);
        if (log && stale > 0)
            *log << "lakecast: removed " << stale << " partial frame" << (stale == 1 ? "" : "s")
                 << " a killed run left in " << folder->path() << "/\n";
    }

    std::unique_ptr<FfmpegEncoder> enc;
    if (!folderOut) {
        EncoderOptions eo;
        eo.program = f.ffmpeg;
        eo.width = scene.width;
        eo.height = scene.height;
        eo.fps = ms.fps;
        eo.crf = f.crf;
        enc = std::make_unique<FfmpegEncoder>(output, eo);  // fails now if there is no ffmpeg
        if (log && ((scene.width | scene.height) & 1))
            *log << "lakecast: warning: H.264 yuv420p needs an even size: " << scene.width << "x"
                 << scene.height << " is encoded as " << (scene.width & ~1) << "x"
                 << (scene.height & ~1) << "\n";
    }
    if (log) {
        *log << "movie     " << plan.description;
        if (shardCount > 1) *log << ", shard " << shardIndex << "/" << shardCount;
        *log << ", " << todo.size() << " frames to render";
        if (skipped) *log << " (" << skipped << " already complete)";
        *log << "\n";
    }

    MovieFrameRenderer renderer(pipeline, plan, !f.noCache);
    MovieProgress progress(int(todo.size()), log, MovieProgress::stderrIsTty());
    std::vector<std::uint8_t> rgb;
    for (int i : todo) {
        const auto t0 = Clock::now();
        RenderStats stats;
        const Framebuffer fb = renderer.render(i, &stats);
        if (folder) {
            folder->writeFrame(i, ms.format, fb, renderer.metadata(i));
        } else {
            framebufferToRgb8(fb, rgb);
            enc->writeFrame(rgb.data());
        }
        progress.frameDone(i, std::chrono::duration<double, std::milli>(Clock::now() - t0).count(),
                           stats.totalMs, stats.cachedRays);
    }
    if (enc) enc->finish();
    if (log) {
        progress.finish(skipped);
        *log << "steps     " << renderer.stepsRead()
             << " time steps read for the frames (at most 2 held at once)\n";
        if (enc)
            *log << "wrote     " << output << " (" << plan.frames << " frames, " << ms.fps
                 << " fps, H.264 yuv420p)\n";
        else
            *log << "wrote     " << folder->path() << "/ (" << todo.size() << " frames"
                 << (shardCount > 1 ? " of this shard" : "") << "; 'lakecast movie --encode "
                 << folder->path() << "/ -o movie.mp4' assembles them)\n";
    }
}

}  // namespace

void addMovieCommand(CLI::App &app) {
    auto *cmd = app.add_subcommand(
        "movie", "Render a time-series movie (.mp4 through ffmpeg, or a frame folder DIR/)");
    auto flags = std::make_shared<SceneFlags>();
    SceneFlagOptions so;
    so.imageOutput = false;
    flags->addTo(*cmd, so);
    auto f = std::make_shared<MovieFlags>();
    cmd->add_option("-o,--output", f->output,
                    "the movie: NAME.mp4 (default lakecast.mp4), or a frame folder DIR/");
    f->stepsOpt = cmd->add_option("--steps", f->steps, "time steps A:B (inclusive; default all)");
    f->fpsOpt = cmd->add_option("--fps", f->fps, "frames per second (default 24)");
    f->framesOpt = cmd->add_option("--frames", f->frames, "number of frames");
    f->durationOpt =
        cmd->add_option("--duration", f->duration, "length in seconds (frames = duration * fps)");
    f->orbitOpt = cmd->add_option("--orbit", f->orbit,
                                  "turn the camera DEGREES about the lake over the movie");
    f->formatOpt =
        cmd->add_option("--format", f->format, "frame folder images: png (default) or exr");
    cmd->add_option("--shard", f->shard,
                    "render frames I, I+N, I+2N, ... into the frame folder (I/N, 0-based)");
    cmd->add_flag("--resume", f->resume, "skip the frames already complete in the frame folder");
    cmd->add_option("--encode", f->encode,
                    "assemble the complete frame folder DIR/ into the .mp4 given by -o");
    cmd->add_option("--ffmpeg", f->ffmpeg, "the ffmpeg program (default: ffmpeg on PATH)");
    cmd->add_option("--crf", f->crf, "x264 constant rate factor (default 18)")
        ->check(CLI::Range(0, 51));
    cmd->add_flag("--no-cache", f->noCache,
                  "re-trace rays and intervals every frame (to measure the FrameCache)");
    cmd->add_flag("--dump-scene", f->dump,
                  "print the resolved scene, movie settings and camera path, and exit");
    cmd->add_flag("-q,--quiet", f->quiet, "print nothing but errors");
    cmd->footer(std::string(kMovieHelp) + "\n" + sceneFileHelp());
    cmd->callback([flags, f] {
        // The positional scene file, for the [movie] section and the keyframes
        f->scenePath = flags->sceneFile();
        runMovie(*flags, *f);
    });
}

}  // namespace lakecast
