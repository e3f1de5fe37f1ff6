// exploded.h -- the exploded view: each layer of the grid drawn as a thin, flat slab coloured
// by that layer's values, the slabs stacked apart vertically so every layer is seen whole
// (docs/method.md §8).
#pragma once

#include <glm/vec3.hpp>
#include <vector>

#include "render/camera.h"
#include "render/framebuffer.h"
#include "render/render_frame.h"

namespace lakecast {

class Volume;
struct TfTable;

/// Slab k (k = 0 the surface layer) has its top at render z = sheetZ(k) = -k * spacing and is
/// 0.15 * spacing thick. It covers the water columns that hold layer k (sigma: every one;
/// z levels: those at least levels[k] deep); at (x, y) it shows the TF colour of the value
/// at layer k's centre there (Volume::sample at depth levels[k] * H, or levels[k]), softly lit,
/// with its rim outlined and its side darker. `spacing` is in render units (> 0).
struct ExplodedView {
    float spacing = 1.f;
    float sheetZ(int k) const { return -float(k) * spacing; }
    float thickness() const { return 0.15f * spacing; }
};

/// Renders the exploded view with the camera and the settings' size, spp (a regular
/// sqrt(spp) x sqrt(spp) grid per pixel), background and sun; no volume, bed or walls.
/// Linear premultiplied RGBA. Throws lakecast::Error for a bad size or spacing.
Framebuffer renderExploded(const Volume &volume, const TfTable &tf, const Camera &camera,
                           const RenderSettings &settings, const ExplodedView &view);

/// The mean depth (true metres) of layer k's centre over the water columns that hold it.
float meanLayerDepth(const Volume &volume, int k);

}  // namespace lakecast
