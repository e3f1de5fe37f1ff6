// pipeline.h -- from a SceneConfig to a finished image: dataset, lake shell, transfer
// function, volume, camera, renderFrame, overlays. Shared by render, demo and bench.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/framebuffer.h"
#include "render/image_io.h"
#include "render/overlay_layout.h"
#include "render/render_frame.h"
#include "render/transfer_function.h"
#include "src/scene.h"

namespace lakecast {

struct TfSetup;
struct ExplodedView;
class Dataset;
class Volume;

/// What a scene holds that does not change between images of the same data: the open
/// dataset, the histogram over the TF scope, the certified shell and its Embree scene,
/// and the Volume of the current time step. Build once, render many (different TFs,
/// cameras, time steps).
class ScenePipeline {
  public:
    /// Opens scene.dataPath (or the demo lake), builds the histogram over the TF scope,
    /// the lake shell (shoreline, bathymetry, exaggeration) and loads scene.timeStep.
    /// Throws lakecast::Error for bad input. `log` gets progress lines (may be null).
    /// The scene's time spec is resolved and its grid checks done first (resolveSceneForDataset).
    explicit ScenePipeline(const SceneConfig &scene, std::ostream *log = nullptr);
    ~ScenePipeline();
    ScenePipeline(const ScenePipeline &) = delete;
    ScenePipeline &operator=(const ScenePipeline &) = delete;

    /// Loads another time step (memory: one step). Throws lakecast::Error if out of range.
    void setTimeStep(int t);
    /// Installs a field that is not one of the file's steps (a movie frame interpolated
    /// between two steps: grid().voxelCount() floats, NaN blank) and the time stamp the
    /// overlays and metadata show for it. timeStep() keeps the step last loaded.
    void setFrameValues(const std::vector<float> &values, const std::string &timeLabel);
    /// The time stamp of the installed field (the step's, or setFrameValues' label).
    std::string currentTimeLabel() const;
    int timeStep() const;
    int timeCount() const;
    std::string timeLabel(int t) const;

    /// The scene as built: time spec resolved into timeStep (render this one).
    const SceneConfig &scene() const;
    const Dataset &dataset() const;
    const TfSetup &tfSetup() const;
    const Volume &volume() const;
    float exaggeration() const;
    /// Shell report (JSON) for the metadata and logs.
    std::string shellSummary() const;

    /// The TF the scene asks for (kind, palette, opacity) on the pipeline's histogram.
    TransferFunction transferFunction(const SceneConfig &scene) const;
    /// The camera of a scene: explicit position/target, or the named view framed on the lake.
    Camera camera(const SceneConfig &scene) const;
    /// Renders the volume (no overlays) with the scene's camera, render and surface
    /// settings; depthK < 0 takes the scene's (or the default ln 4 / H_max).
    /// `cache` (optional) keeps the camera-fixed work across calls (see FrameCache; pixels
    /// unchanged), e.g. the frames of a fixed-camera movie over time steps.
    Framebuffer renderVolume(const SceneConfig &scene, const TransferFunction &tf,
                             RenderStats *stats = nullptr, FrameCache *cache = nullptr) const;
    /// renderVolume with a camera of the caller's (e.g. a georeferenced map's) in place of
    /// the scene's.
    Framebuffer renderVolume(const SceneConfig &scene, const TransferFunction &tf,
                             const Camera &camera, RenderStats *stats = nullptr) const;
    /// The ray, intervals, samples and colour of pixel (x, y) of renderVolume's image,
    /// as text (`lakecast render --trace-pixel X,Y`).
    std::string tracePixel(const SceneConfig &scene, int x, int y) const;
    /// renderVolume + overlays (colour bar, title, time stamp, scale bar).
    Framebuffer render(const SceneConfig &scene, RenderStats *stats = nullptr,
                       FrameCache *cache = nullptr) const;
    /// The scene as rendered with every automatic choice explicit: absolute data, shoreline
    /// and bathymetry paths (the demo's shoreline named), the time step as an index, the
    /// exaggeration and k_d used. output.file is left out of resolvedSceneToml.
    SceneConfig resolvedScene(const SceneConfig &scene) const;
    /// resolvedScene as TOML, headed by comments giving what is derived (the data file's
    /// size and SHA-256, the time stamp, the TF's numeric range and bins, the camera as
    /// numbers): what `render --dump-scene` prints and images embed as lakecast:scene, and
    /// what `render --from-image` renders again.
    std::string resolvedSceneToml(const SceneConfig &scene) const;
    /// Reports the tiles of every frame rendered from now on (RenderSettings::progress);
    /// empty = none.
    void setProgress(std::function<void(std::uint64_t, std::uint64_t)> progress);
    /// SHA-256 of the data file (computed on first use) and its size in bytes.
    const std::string &dataSha256(std::uint64_t *size = nullptr) const;
    /// Metadata that says how an image was made (scene TOML, data, TF, version).
    ImageMetadata metadata(const SceneConfig &scene, const RenderStats *stats = nullptr) const;

    /// What the scene's overlays say (colour-bar title, title, time stamp of the current step).
    OverlayContent overlayContent(const SceneConfig &scene) const;
    /// Draws the scene's overlays onto an image rendered from it with `camera`
    /// (OverlayLayout of the image's size; loads the overlay font).
    void drawOverlays(Framebuffer &fb, const SceneConfig &scene, const TransferFunction &tf,
                      const Camera &camera) const;
    /// Same, with camera(scene).
    void drawOverlays(Framebuffer &fb, const SceneConfig &scene, const TransferFunction &tf) const;

    /// The slab spacing of render.exploded (> 0) for this lake.
    ExplodedView explodedView(const SceneConfig &scene) const;
    /// Labels each slab of the exploded view by its layer and depth.
    void drawExplodedLabels(Framebuffer &fb, const SceneConfig &scene, const Camera &camera) const;

  private:
    /// The part of render space a scene's clip keeps (everything without a clip).
    Bounds3 clipKeepBox(const SceneConfig &scene) const;
    struct Prepared;
    Prepared prepare(const SceneConfig &scene, const TransferFunction &tf) const;
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

/// The shoreline a dataset names in its global attribute lakecast_shoreline (a path
/// relative to the data file's folder, or absolute); "" if none. A named file that is
/// missing is warned about and ignored (the grid's water mask is used).
std::string datasetShoreline(const Dataset &data, const std::string &dataPath);

/// The render settings of a scene (size, spp, step, surfaces, background, marcher).
RenderSettings renderSettingsFromScene(const SceneConfig &scene);

}  // namespace lakecast
