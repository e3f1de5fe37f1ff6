// render_frame.h -- renders one frame: camera rays -> water intervals -> march -> surfaces.
#pragma once

#include <cstdint>
#include <functional>
#include <glm/vec3.hpp>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/framebuffer.h"
#include "render/marcher.h"
#include "render/section_surfaces.h"
#include "render/volume.h"

namespace lakecast {

struct TfTable;
class ShellScene;
class ExplodedCache;
class BedDrape;
class BedOcclusion;

/// Everything about a frame except the camera, the volume and the TF. Colours are linear RGB.
struct RenderSettings {
    int width = 960, height = 540;
    int spp = 1;  // samples per pixel, stratified, deterministic for `seed`
    /// Edge anti-aliasing: pixels whose samples, or whose 4-neighbours' samples, met different
    /// surfaces (background, water over the bed, a wall, a section) get this many more
    /// stratified samples (docs/method.md §4); with a FrameCache the edge pixels and their
    /// extra rays are kept with the others, so a cached frame only marches them; 0 = off.
    int edgeSamples = 0;
    std::uint32_t seed = 1;
    bool jitter = true;        // per-sample offset of the ray's sample grid (no wood grain)
    float stepFactor = 0.5f;   // step = stepFactor * Volume::smallestSpacing()
    float earlyExit = 0.995f;  // stop marching once alpha reaches this
    bool shading = false;      // Blinn-Phong gradient shading of the volume (headlight)
    bool drawBed = true;       // opaque shaded lakebed behind the volume
    std::vector<glm::vec3> bedTintLinear;  // bed colour by depth / Hmax; empty = plain sand
    /// Hillshade z-factor: the bed's lighting sees its slopes this many times steeper than
    /// the geometry (exaggerated) has them, so the relief of a shallow lake shows; 1 = as built.
    float bedRelief = 1.f;
    float contourInterval = 0.f;  // bed contour lines every N metres; 0 = off
    bool drawWalls = true;
    bool drawWaterSurface = false;
    float waterSurfaceAlpha = 0.08f;
    /// The surface may change the colour behind it by at most this CIE76 Delta-E: where its
    /// tint would shift more, its opacity there is lowered (render/water_surface.h,
    /// kWaterSurfaceMaxDeltaE = 3). 0 = no bound.
    float waterSurfaceMaxDeltaE = 3.f;
    glm::vec3 backgroundTop{0.52f, 0.63f, 0.76f};
    glm::vec3 backgroundBottom{0.92f, 0.93f, 0.95f};
    bool transparentBackground = false;
    enum class Marcher { Scalar, Simd } marcher = Marcher::Simd;
    /// Tests: march the model grid with the closed-form TF (MarchParams::reference, scalar).
    bool referenceSampler = false;
    glm::vec3 sunDirection{-0.4f, 0.45f, 0.8f};  // towards the sun (bed and wall lighting)
    int tileSize = 16;
    /// Section / cut-away: when `clip` is set, only the part of the lake inside clipBox
    /// (render space) is drawn -- volume, bed, walls and water surface alike -- so the
    /// cut faces show the vertical structure. Rays see through the removed part.
    bool clip = false;
    Bounds3 clipBox;
    /// Curtains, slices, cut planes and solid cut faces (render/section_surfaces.h). The cut
    /// planes apply with or without `clip`.
    SectionSurfaces sections;
    /// A 2-D field draped on the bed (render/drape.h): its TF colour replaces the bed's
    /// albedo where it has a value, lit as the bed is. Null = none.
    std::shared_ptr<const BedDrape> drape;
    /// Ambient occlusion of the bed (render/bed_occlusion.h): its factor multiplies the bed's
    /// lighting. Null = none.
    std::shared_ptr<const BedOcclusion> bedOcclusion;
    /// Trace only the pixels whose rays can meet the shell (or, without one, the grid box):
    /// its triangles rasterised conservatively at 4 x 4-pixel blocks with a 2-pixel margin;
    /// the other pixels get the background without a ray. Changes no pixel; off only to test
    /// that.
    bool cullTiles = true;
    /// Called as tiles finish, with (tiles done, tiles in the frame), from the worker
    /// threads (must be thread-safe; e.g. a progress bar). Changes no pixel.
    std::function<void(std::uint64_t, std::uint64_t)> progress;
};

std::ostream &operator<<(std::ostream &os, const RenderSettings &s);

/// Timings and counts of one renderFrame call. intervalMs and marchMs are summed over the
/// worker threads (time spent in each stage), totalMs is wall time. rays counts the camera
/// rays traced (pixels x spp the culling let through; 0 for a frame from a FrameCache),
/// raysInWater those that reached the water or a surface (marched).
struct RenderStats {
    double totalMs = 0, intervalMs = 0, marchMs = 0;
    bool cachedRays = false;  // the rays and intervals came from a FrameCache
    std::uint64_t rays = 0, raysInWater = 0, samples = 0;
    /// Rays with more water intervals than RayIntervals::kMaxIntervals: their last interval
    /// was extended over the rest, so they also march across the land in between. Callers
    /// warn when it is not 0 (see overflowWarning).
    std::uint64_t raysOverflowed = 0;
    /// Pixels that the edge anti-aliasing resampled (RenderSettings::edgeSamples); their extra
    /// rays are counted in rays / raysInWater / samples too.
    std::uint64_t edgePixels = 0;
    int threads = 0;
    std::string simdTarget;
};

std::ostream &operator<<(std::ostream &os, const RenderStats &s);

/// "" when no ray overflowed, else a one-line warning naming the count and what it means.
std::string overflowWarning(const RenderStats &s);

/// The camera-fixed work of a frame, kept across frames (docs/method.md §5).
///
/// renderFrame runs six stages: validate the settings; cull (the screen region that can see
/// the grid box or the shell); generate each tile's camera rays; prepare (water intervals from
/// the shell or the grid, march spans clipped to the grid box and the section, the water
/// surface in front and the opaque surface behind); march; shade (surfaces, background,
/// framebuffer). A FrameCache holds the output of *prepare* -- for every tile, the rays that
/// reach the water or a surface, with their spans and surface hits -- so a frame rendered
/// through a valid cache only marches and shades.
///
/// Typical use, a time-series movie with a fixed camera:
///
///     FrameCache cache;
///     for (int t = 0; t < steps; ++t) {
///         volume.setValues(valuesOf(t));   // new values, same grid
///         Framebuffer fb = renderFrame(volume, tf, shell, camera, settings, &stats, &cache);
///     }
///
/// The prepared rays include the shaded bed / wall colour behind each one (camera-fixed too),
/// and the edge anti-aliasing's pixels with their extra rays (RenderSettings::edgeSamples).
/// The cache is keyed on everything they depend on: the camera, width, height, spp, seed,
/// jitter, tile size, edge samples, the water surface (on/off, opacity), the section (clip box), the bed
/// and wall settings (drawn, tint, contours, relief, sun), the shell (ShellScene::id(), so a
/// rebuilt shell at the same address is noticed) and the volume's geometry (Volume::geometryId():
/// grid, bathymetry, layers, exaggeration). Any change of those rebuilds it automatically on
/// the next call. It holds no voxel values, so the same cache serves a Volume whose values
/// change every frame (setValues), another Volume of the same grid, and any TF, step, volume
/// shading, early exit, marcher or background. Memory: about 220 bytes per ray that reaches
/// the water (memoryBytes()). Not thread-safe: one cache per concurrent renderFrame.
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
    /// The same for exploded frames (render/exploded.h): their slab hits.
    ExplodedCache &exploded();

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

/// One pixel re-rendered by the scalar marcher with an observer on every sample.
struct PixelTrace {
    /// The first sample ray's final premultiplied linear RGBA (volume, surface behind and
    /// background): renderFrame's pixel for spp = 1 with the scalar marcher.
    glm::vec4 pixel{0.f};
    glm::vec3 volumeColour{0.f};  // the volume alone (premultiplied), before the surface
    float volumeAlpha = 0.f;
    std::uint32_t samples = 0;
    /// A readable trace: the ray, its water intervals, the spans marched, every sample (t, ds,
    /// value, depth, alpha, alpha_s, shaded colour, accumulated alpha), the surface behind and
    /// the final colour.
    std::string text;
};

/// Re-renders pixel (x, y) (its first sample ray) through the same stages as renderFrame,
/// marching with the scalar marcher (shading included) and recording every sample (STYLE
/// 2.5, `--trace-pixel X,Y`). Throws lakecast::Error for a pixel outside the image or bad
/// settings.
PixelTrace tracePixelDetailed(const Volume &volume, const TfTable &tf, const ShellScene *shell,
                              const Camera &camera, const RenderSettings &settings, int x, int y);
/// tracePixelDetailed(...).text.
std::string tracePixel(const Volume &volume, const TfTable &tf, const ShellScene *shell,
                       const Camera &camera, const RenderSettings &settings, int x, int y);

}  // namespace lakecast
