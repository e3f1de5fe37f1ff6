// movie_renderer.h -- one movie frame at a time: the field interpolated between the two time
// steps around it (streamed, at most two resident), the camera of its place on the path,
// the FrameCache for a fixed camera, the overlays with the interpolated time stamp.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "render/image_io.h"
#include "render/render_frame.h"
#include "render/transfer_function.h"
#include "src/movie/camera_path.h"
#include "src/movie/movie_settings.h"
#include "src/movie/time_interp.h"
#include "src/scene.h"

namespace lakecast {

class ScenePipeline;
class Dataset;

/// The time stamp of a frame: the step's label on a step, else the interpolated time
/// coordinate in the file's calendar, rounded to the minute (to the second for steps less
/// than ten minutes apart).
std::string frameTimeLabel(const Dataset &data, const FrameTime &t);

/// Everything a movie is, resolved against its data and lake.
struct MoviePlan {
    SceneConfig scene;  // the resolved scene (TF scope series, data.time = first step)
    MovieSettings settings;
    int first = 0, last = 0, frames = 1;
    std::vector<FrameTime> times;  // one per frame
    CameraPath path;
    std::string key;  // hash of everything that decides the pixels (frame folder manifest)
    std::string description;
};

/// The scene a movie needs from its scene: TF scope series (warns on stderr when it changes
/// scope frame) and the first step loaded. Call before building the pipeline.
SceneConfig movieScene(SceneConfig scene, const MovieSettings &settings, bool warn);

/// Resolves steps, frame count, frame times and the camera path on the pipeline's data and
/// lake. Throws lakecast::Error for bad settings (steps out of range, keyframes, ...).
MoviePlan planMovie(const ScenePipeline &pipeline, const SceneConfig &scene,
                    const MovieSettings &settings);

/// The resolved plan as text: the scene, the [movie] section and the camera path per frame
/// (every frame up to 60, else 60 evenly spaced ones and the keyframes) as TOML comments.
std::string describePlan(const ScenePipeline &pipeline, const MoviePlan &plan);

class MovieFrameRenderer {
  public:
    /// `useCache` keeps the camera-fixed work (rays, intervals, surfaces) across frames when
    /// the path is fixed; off re-traces every frame (for measuring the cache).
    MovieFrameRenderer(ScenePipeline &pipeline, const MoviePlan &plan, bool useCache = true);
    ~MovieFrameRenderer();

    /// Renders frame f with overlays. Frames may come in any order (shards); the pixels of a
    /// frame depend only on the plan and f.
    Framebuffer render(int frame, RenderStats *stats = nullptr);
    /// Image metadata of frame f (deterministic: no timings).
    ImageMetadata metadata(int frame) const;
    /// The scene of frame f (camera from the path).
    SceneConfig sceneAt(int frame) const;
    /// Time steps currently held in memory (at most two).
    int residentSteps() const;
    /// Time steps read from the file so far.
    int stepsRead() const { return m_stepsRead; }

  private:
    const std::vector<float> &step(int t, int keep);

    ScenePipeline &m_pipeline;
    const MoviePlan &m_plan;
    bool m_useCache = true;
    FrameCache m_cache;
    struct Held {
        int index = -1;
        std::vector<float> values;
    } m_held[2];
    std::vector<float> m_blend;
    int m_stepsRead = 0;
    std::unique_ptr<TransferFunction> m_tf;
};

}  // namespace lakecast
