// movie_settings.h -- what makes a movie beyond its scene: frames, rate, steps, camera path;
// the scene file's [movie] section and [[camera.keyframe]] tables.
//
// | key              | type      | default            | meaning |
// |------------------|-----------|--------------------|---------|
// | movie.fps        | float     | 24                 | frames per second |
// | movie.frames     | int       | (see below)        | number of frames |
// | movie.duration   | float     | (see below)        | length in seconds (frames = round(duration
// * fps)) | | movie.steps      | string    | all                | time steps A:B (inclusive) | |
// movie.orbit      | float     | 0 (fixed camera)   | turn the camera this many degrees about the
// lake | | movie.format     | string    | png                | frame folder images: png (8-bit
// sRGB) or exr | | camera.keyframe  | tables    | none               | [[camera.keyframe]]: frame
// or time (s), position + target or view, fov |
//
// Without frames or duration a movie spends half a second per time step interval,
// (steps - 1) * fps / 2 + 1 frames (4 seconds for a single step).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "src/movie/camera_path.h"

namespace lakecast {

struct MovieSettings {
    double fps = 24.0;
    std::optional<int> frames;
    std::optional<double> duration;
    std::string steps;  // "" = every step, else "A:B" or "A"
    double orbitDegrees = 0.0;
    std::string format = "png";  // frame folders: png | exr
    std::vector<CameraKeyframe> keyframes;
};

/// Reads the [movie] section and the [[camera.keyframe]] tables of a scene file into
/// `base` (absent keys keep base's values). Other sections are the scene's and are not
/// checked here. Throws lakecast::Error naming the file and key for unknown keys, wrong
/// types and keyframes without a place or a camera.
MovieSettings loadMovieSettings(const std::string &scenePath, MovieSettings base = {});

/// Checks fps, frames / duration (not both), format and orbit; throws lakecast::Error.
void validateMovieSettings(const MovieSettings &m);

/// Parses "A:B" or "A" against `count` steps ("" = 0:count-1); throws lakecast::Error.
void parseStepRange(const std::string &text, int count, int &first, int &last);

/// The number of frames the settings ask for, for `steps` time steps.
int resolveFrameCount(const MovieSettings &m, int steps);

/// The [movie] section and keyframes as TOML (what --dump-scene prints after the scene).
std::string movieSettingsToToml(const MovieSettings &m, int frames, int first, int last);

}  // namespace lakecast
