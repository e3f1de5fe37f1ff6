// water_surface.h -- the translucent water surface over the volume, held to a colour
// difference: it may tint what lies behind it by at most a stated CIE76 Delta-E, so the
// data's colours still match the colour bar.
#pragma once

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace lakecast {

/// The default bound (RenderSettings::waterSurfaceMaxDeltaE): a CIE76 difference of 3 is
/// about the smallest a viewer notices side by side (~2.3) -- the surface is seen as a faint
/// sheen, and a colour read against the bar is still the data's.
constexpr float kWaterSurfaceMaxDeltaE = 3.f;

/// The colour of a sample seen through the water surface: the surface of opacity `alpha` and
/// linear colour `water` over `behind` (linear premultiplied RGBA: all the ray meets behind
/// the surface), alpha water + (1 - alpha) behind. When the CIE76 difference between the
/// straight sRGB colours with and without the surface would exceed maxDeltaE, the
/// surface's opacity at this sample is lowered until it equals maxDeltaE (bisection on the
/// opacity, to 1e-4 of it); maxDeltaE <= 0: no bound.
glm::vec4 waterSurfaceOver(const glm::vec4 &behind, float alpha, const glm::vec3 &water,
                           float maxDeltaE);

/// The CIE76 difference between two linear premultiplied colours' straight sRGB (alpha 0:
/// black).
double deltaE76Linear(const glm::vec4 &a, const glm::vec4 &b);

}  // namespace lakecast
