// exploded.h -- the exploded view: each layer of the grid drawn as a thin, flat slab coloured
// by that layer's values, the slabs stacked apart vertically so every layer is seen whole
// (docs/method.md §8).
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <memory>
#include <vector>

#include "render/camera.h"
#include "render/framebuffer.h"
#include "render/render_frame.h"

namespace lakecast {

class Volume;
struct TfTable;

/// Slab k (k = 0 the surface layer) has its top at render z = sheetZ(k) = -k * spacing and is
/// 0.15 * spacing thick. It covers the water columns that hold layer k (sigma: every one;
/// z levels: those at least levels[k] deep), cut to `outline` when given; at (x, y) it shows
/// the TF colour of the value at layer k's centre there (Volume::sample at depth
/// levels[k] * H, or levels[k]; inside the outline over a land cell, the nearest water
/// column's), softly lit, with its rim outlined and its side darker. `spacing` is in render
/// units (> 0).
struct ExplodedView {
    float spacing = 1.f;
    /// The lake's outline as triangles (3 points each, lake-local x, y): the shell's water
    /// surface. A slab covers only what lies inside them, so its rim follows the shoreline
    /// instead of the cells' staircase. Empty: the water columns' cells.
    std::vector<glm::vec2> outline;
    float sheetZ(int k) const { return -float(k) * spacing; }
    float thickness() const { return 0.15f * spacing; }
};

/// The camera-fixed part of exploded frames: for every sample ray, the slab point it meets
/// (or none) and its brightness, so frames of a fixed camera only look the values up
/// (a movie of the exploded view; like FrameCache for the volume). Keyed on the camera, the
/// size, spp, sun, the view (spacing, outline) and the volume's geometry; any change rebuilds
/// it on the next call. Not thread-safe: one cache per concurrent renderExploded.
class ExplodedCache {
  public:
    ExplodedCache();
    ~ExplodedCache();
    ExplodedCache(ExplodedCache &&) noexcept;
    ExplodedCache &operator=(ExplodedCache &&) noexcept;
    bool valid() const;
    void clear();
    std::size_t memoryBytes() const;

    struct Impl;
    Impl &impl() { return *m_impl; }

  private:
    std::unique_ptr<Impl> m_impl;
};

/// Renders the exploded view with the camera and the settings' size, spp (a regular
/// sqrt(spp) x sqrt(spp) grid per pixel), background and sun; no volume, bed or walls.
/// Linear premultiplied RGBA. `stats` gets the wall time, the sample rays, those that met a
/// slab (raysInWater) and the value look-ups (samples, one per slab hit); `cache` keeps the
/// hits for the next frame. Throws lakecast::Error for a bad size or spacing.
Framebuffer renderExploded(const Volume &volume, const TfTable &tf, const Camera &camera,
                           const RenderSettings &settings, const ExplodedView &view,
                           RenderStats *stats = nullptr, ExplodedCache *cache = nullptr);

/// The mean depth (true metres) of layer k's centre over the water columns that hold it.
float meanLayerDepth(const Volume &volume, int k);

}  // namespace lakecast
