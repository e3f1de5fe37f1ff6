// render_frame.h -- renders one frame: camera rays -> water intervals -> march -> surfaces.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/framebuffer.h"
#include "render/marcher.h"
#include "render/volume.h"

namespace lakecast {

struct TfTable;
class ShellScene;

/// Everything about a frame except the camera, the volume and the TF. Colours are linear RGB.
struct RenderSettings {
    int width = 960, height = 540;
    int spp = 1;  // samples per pixel, stratified, deterministic for `seed`
    std::uint32_t seed = 1;
    bool jitter = true;        // per-sample offset of the ray's sample grid (no wood grain)
    float stepFactor = 0.5f;   // step = stepFactor * Volume::smallestSpacing()
    float earlyExit = 0.995f;  // stop marching once alpha reaches this
    bool shading = false;      // Blinn-Phong gradient shading of the volume (headlight)
    bool drawBed = true;       // opaque shaded lakebed behind the volume
    std::vector<glm::vec3> bedTintLinear;  // bed colour by depth / Hmax; empty = plain sand
    float contourInterval = 0.f;           // bed contour lines every N metres; 0 = off
    bool drawWalls = true;
    bool drawWaterSurface = false;
    float waterSurfaceAlpha = 0.08f;
    glm::vec3 backgroundTop{0.52f, 0.63f, 0.76f};
    glm::vec3 backgroundBottom{0.92f, 0.93f, 0.95f};
    bool transparentBackground = false;
    enum class Marcher { Scalar, Simd } marcher = Marcher::Simd;
    glm::vec3 sunDirection{-0.4f, 0.45f, 0.8f};  // towards the sun (bed and wall lighting)
    int tileSize = 16;
    /// Section / cut-away: when `clip` is set, only the part of the lake inside clipBox
    /// (render space) is drawn -- volume, bed, walls and water surface alike -- so the
    /// cut faces show the vertical structure. Rays see through the removed part.
    bool clip = false;
    Bounds3 clipBox;
    /// Skip the tiles whose pixels cannot see the grid box or the shell (their screen
    /// rectangle, from the projected corners, plus a margin): they get the background
    /// without rays. Changes no pixel; off only to test that.
    bool cullTiles = true;
};

std::ostream &operator<<(std::ostream &os, const RenderSettings &s);

/// Timings and counts of one renderFrame call. intervalMs and marchMs are summed over the
/// worker threads (CPU time spent in each stage), totalMs is wall time.
struct RenderStats {
    double totalMs = 0, intervalMs = 0, marchMs = 0;
    bool cachedRays = false;  // the rays and intervals came from a FrameCache
    std::uint64_t rays = 0, raysInWater = 0, samples = 0;
    int threads = 0;
    std::string simdTarget;
};

std::ostream &operator<<(std::ostream &os, const RenderStats &s);

/// Camera-fixed work of a frame kept across frames (DESIGN 5): the camera rays, their water
/// intervals and spans, and the surfaces behind them. Pass the same FrameCache to successive
/// renderFrame calls of a movie whose camera, size, spp, seed and shell do not change; only
/// the march and the compositing are redone. Any change of those (or of the volume's
/// bounds or exaggeration) rebuilds it automatically. Holds only the rays that reach the
/// water. Not thread-safe: one cache per concurrent renderFrame.
class FrameCache {
  public:
    FrameCache();
    ~FrameCache();
    FrameCache(FrameCache &&) noexcept;
    FrameCache &operator=(FrameCache &&) noexcept;
    FrameCache(const FrameCache &) = delete;
    FrameCache &operator=(const FrameCache &) = delete;
    /// True once a frame has filled it.
    bool valid() const;
    /// Forgets the cached rays.
    void clear();
    /// Bytes held.
    std::size_t memoryBytes() const;

    struct Impl;
    Impl &impl() { return *m_impl; }

  private:
    std::unique_ptr<Impl> m_impl;
};

/// Renders the volume with the TF as seen by the camera. `shell` gives the water intervals;
/// nullptr clips to the grid box and its water columns (gridIntervals). The TF's refLength
/// should be volume.smallestSpacing(). Returns linear premultiplied RGBA. Throws
/// lakecast::Error for bad settings (size, spp, step) or a volume without values.
Framebuffer renderFrame(const Volume &volume, const TfTable &tf, const ShellScene *shell,
                        const Camera &camera, const RenderSettings &settings,
                        RenderStats *stats = nullptr, FrameCache *cache = nullptr);

/// Re-renders one pixel (its first sample ray) with the scalar marcher and returns a readable
/// trace: the ray, its water intervals, the spans marched, every sample (t, ds, value, depth,
/// alpha_s, accumulated alpha), the surface behind and the final colour (STYLE 2.5,
/// `--pixel X,Y --trace`). Throws lakecast::Error for a pixel outside the image.
std::string tracePixel(const Volume &volume, const TfTable &tf, const ShellScene *shell,
                       const Camera &camera, const RenderSettings &settings, int x, int y);

}  // namespace lakecast
