// fuzz_scene.cpp -- the scene file (TOML) parser and validator.
#include "fuzz/fuzz_common.h"
#include "src/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    using namespace lakecast;
    const std::string &path = fuzz::inputFile(data, size, ".toml");
    return fuzz::expectOnlyLakecastErrors([&] {
        const SceneConfig s = loadSceneFile(path);
        validateScene(s);
        (void)sceneToToml(s);
    });
}
