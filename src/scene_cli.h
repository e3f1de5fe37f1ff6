// scene_cli.h -- command-line flags for every scene key; flags override the scene file.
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

/// Holds the parsed flag values until the scene is resolved.
class SceneFlags {
  public:
    SceneFlags();
    ~SceneFlags();
    SceneFlags(const SceneFlags &) = delete;
    SceneFlags &operator=(const SceneFlags &) = delete;

    /// Registers the scene flags (and the optional positional SCENE.toml when
    /// `withSceneFile`) on a subcommand.
    void addTo(CLI::App &cmd, bool withSceneFile = true);
    /// Defaults <- scene file (if given) <- flags that were given. Validated.
    SceneConfig resolve(SceneConfig defaults = {}) const;
    /// True if the flag (long name, without dashes) was given on the command line.
    bool given(const std::string &name) const;

  private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

}  // namespace lakecast
