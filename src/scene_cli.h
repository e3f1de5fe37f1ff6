// scene_cli.h -- command-line flags for the scene keys (generated from the key table in
// scene.cpp, so a flag and its scene key share names, checks and messages); flags
// override the scene file.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "src/scene.h"

namespace CLI {
class App;
}

namespace lakecast {

struct SceneFlagOptions {
    /// What the positional argument is: nothing, a scene file or a NetCDF file (told
    /// apart by content: NetCDF classic / 64-bit / CDF-5 or HDF5 magic bytes), or data.
    enum class Positional { None, SceneOrData, Data };
    Positional positional = Positional::SceneOrData;
    /// The keys that get flags ("section.key"); null = every key.
    std::function<bool(const std::string &key)> keys;
    bool sizeFlag = true;     // --size WxH (render.width and render.height)
    bool frameAlias = false;  // a hidden --frame, the old name of --time
    /// false: -o is the command's own (movie: an .mp4 or a frame folder DIR/), so the
    /// output.file key gets no flag and is not checked as an image name.
    bool imageOutput = true;
};

/// The data argument of the commands that read data: positional DATA and --data (the same).
struct DataArgument {
    std::string positional, flag;
    /// Registers both on a subcommand.
    void addTo(CLI::App &cmd, const std::string &help);
    /// The path given ("" = none); UsageError if the two disagree.
    std::string path() const;
};

/// True if the file starts like a NetCDF file (CDF\x01, CDF\x02, CDF\x05 or \x89HDF).
bool looksLikeNetcdf(const std::string &path);

/// Holds the parsed flag values until the scene is resolved.
class SceneFlags {
  public:
    SceneFlags();
    ~SceneFlags();
    SceneFlags(const SceneFlags &) = delete;
    SceneFlags &operator=(const SceneFlags &) = delete;

    /// Registers the flags (and the positional argument) on a subcommand.
    void addTo(CLI::App &cmd, const SceneFlagOptions &options);
    void addTo(CLI::App &cmd, bool withSceneFile = true);
    /// Defaults <- scene file (if given) <- flags that were given, then validateScene:
    /// every value is checked before any data is read.
    SceneConfig resolve(SceneConfig defaults = {}) const;
    /// The scene file given as the positional argument ("" if none, or if it was data).
    std::string sceneFile() const;
    /// True if a flag that sets the key ("camera.view") was given on the command line.
    bool given(const std::string &key) const;

  private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

}  // namespace lakecast
