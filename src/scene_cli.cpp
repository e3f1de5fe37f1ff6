#include "src/scene_cli.h"

#include <CLI/CLI.hpp>
#include <deque>
#include <filesystem>
#include <fstream>

#include "geometry/error.h"

namespace lakecast {

struct SceneFlags::Impl {
    SceneFlagOptions options;
    std::string positional;
    CLI::Option *positionalOption = nullptr;
    struct Bound {
        CLI::Option *option = nullptr;
        std::string key;   // the scene key it sets ("" for --size)
        std::string text;  // the value as given
        bool isSwitch = false, value = false, stored = false;
        bool size = false;
    };
    std::deque<Bound> bound;  // stable addresses: CLI11 stores into them
};

SceneFlags::SceneFlags() : m_impl(std::make_unique<Impl>()) {}
SceneFlags::~SceneFlags() = default;

bool looksLikeNetcdf(const std::string &path) {
    std::ifstream f(path, std::ios::binary);
    char b[4] = {0, 0, 0, 0};
    if (!f.read(b, 4)) return false;
    if (b[0] == 'C' && b[1] == 'D' && b[2] == 'F' && (b[3] == 1 || b[3] == 2 || b[3] == 5))
        return true;
    return static_cast<unsigned char>(b[0]) == 0x89 && b[1] == 'H' && b[2] == 'D' && b[3] == 'F';
}

void DataArgument::addTo(CLI::App &cmd, const std::string &help) {
    cmd.add_option("DATA", positional, help + " (the same as --data)");
    cmd.add_option("--data", flag, help);
}

std::string DataArgument::path() const {
    if (!positional.empty() && !flag.empty() && positional != flag)
        throw UsageError("--data " + flag + " and the positional " + positional +
                         ": give the data once");
    return flag.empty() ? positional : flag;
}

void SceneFlags::addTo(CLI::App &cmd, bool withSceneFile) {
    SceneFlagOptions o;
    o.positional = withSceneFile ? SceneFlagOptions::Positional::SceneOrData
                                 : SceneFlagOptions::Positional::None;
    addTo(cmd, o);
}

void SceneFlags::addTo(CLI::App &cmd, const SceneFlagOptions &options) {
    Impl &m = *m_impl;
    m.options = options;
    using P = SceneFlagOptions::Positional;
    if (options.positional == P::SceneOrData)
        m.positionalOption = cmd.add_option(
            "SCENE_OR_DATA", m.positional,
            "a TOML scene file (see --help-scene) or a NetCDF model output (= --data)");
    else if (options.positional == P::Data)
        m.positionalOption = cmd.add_option(
            "DATA", m.positional, "CF NetCDF model output (= --data; default: the demo lake)");
    for (const SceneKeyInfo &k : sceneKeys()) {
        if (k.flag.empty() || (options.keys && !options.keys(k.name()))) continue;
        if (!options.imageOutput && k.name() == "output.file") continue;
        m.bound.emplace_back();
        Impl::Bound &b = m.bound.back();
        b.key = k.name();
        std::string help = k.help + (k.expected.empty() ? "" : " [" + k.expected + "]") +
                           " (scene key " + k.name() + ")";
        if (k.type == "bool") {
            b.isSwitch = true;
            b.value = k.flag.rfind("--no-", 0) != 0;
            b.option = cmd.add_flag(k.flag, b.stored, help);
        } else {
            b.option = cmd.add_option(k.flag, b.text, help);
            if (!k.defaultText.empty()) b.option->default_str(k.defaultText);
        }
        if (k.name() == "render.height" && options.sizeFlag) {
            m.bound.emplace_back();
            Impl::Bound &s = m.bound.back();
            s.size = true;
            s.option = cmd.add_option("--size", s.text,
                                      "image size WxH, e.g. 1920x1080 (render.width and "
                                      "render.height)");
        }
        if (k.name() == "data.time" && options.frameAlias) {
            m.bound.emplace_back();
            Impl::Bound &f = m.bound.back();
            f.key = k.name();
            f.option = cmd.add_option("--frame", f.text, "the old name of --time")->group("");
        }
    }
}

bool SceneFlags::given(const std::string &key) const {
    for (const auto &b : m_impl->bound)
        if (b.option->count() > 0 &&
            (b.key == key || (b.size && (key == "render.width" || key == "render.height"))))
            return true;
    return false;
}

std::string SceneFlags::sceneFile() const {
    const Impl &m = *m_impl;
    if (m.positional.empty() || m.options.positional != SceneFlagOptions::Positional::SceneOrData)
        return "";
    return looksLikeNetcdf(m.positional) ? "" : m.positional;
}

SceneConfig SceneFlags::resolve(SceneConfig defaults) const {
    const Impl &m = *m_impl;
    SceneConfig scene = std::move(defaults);
    SceneOrigins origins;
    std::string positionalData;
    if (!m.positional.empty()) {
        namespace fs = std::filesystem;
        if (!fs::exists(m.positional)) throw UsageError(m.positional + ": file not found");
        if (m.options.positional == SceneFlagOptions::Positional::Data ||
            looksLikeNetcdf(m.positional))
            positionalData = m.positional;
        else
            scene = parseSceneFile(m.positional, scene, &origins);
        if (!positionalData.empty()) scene.dataPath = positionalData;
    }
    for (const auto &b : m.bound) {
        if (b.option->count() == 0) continue;
        if (b.size) {
            const auto x = b.text.find_first_of("xX");
            const std::string w = x == std::string::npos ? "" : b.text.substr(0, x);
            const std::string h = x == std::string::npos ? "" : b.text.substr(x + 1);
            if (w.empty() || h.empty() || h.find_first_of("xX") != std::string::npos)
                throw UsageError("--size: expected WxH, e.g. 1920x1080, found '" + b.text + "'");
            setSceneKeyFromText(scene, "render.width", w);
            setSceneKeyFromText(scene, "render.height", h);
            origins.erase("render.width");
            origins.erase("render.height");
            continue;
        }
        if (b.key == "data.file" && !positionalData.empty() && b.text != positionalData)
            throw UsageError("--data " + b.text + " and the positional " + positionalData +
                             ": give the data once");
        setSceneKeyFromText(scene, b.key, b.isSwitch ? (b.value ? "true" : "false") : b.text);
        origins.erase(b.key);
    }
    // Flags that set the camera explicitly replace a named view from the file, and vice versa.
    if (given("camera.view") && !given("camera.position")) {
        scene.position.reset();
        scene.target.reset();
    }
    validateScene(scene, &origins, m.options.imageOutput);
    return scene;
}

}  // namespace lakecast
