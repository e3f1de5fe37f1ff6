// surface_shading.h -- the opaque hybrid surfaces behind the volume: lakebed and walls.
#pragma once

#include <glm/vec3.hpp>
#include <vector>

#include "render/render_frame.h"

namespace lakecast {

/// The bed's default depth tint (linear RGB, 256 entries, index = depth / Hmax): a neutral
/// earth ramp from a light warm grey at the shore to a dark slate grey at the deepest bed.
/// Its CIELAB chroma is at most 6, so it lies outside the hue families of the data palettes
/// (they are saturated: the paper's palette has chroma >= 40 everywhere) and the bed seen
/// through thin water never takes a colour the colour bar gives to a value (docs/method.md
/// §4: the bed is darker and greyer than any colour of the bar).
std::vector<glm::vec3> defaultBedTint();

/// Albedo (linear RGB, before lighting) of the bed at render-space point p with true depth
/// `depth` (m): the depth tint (RenderSettings::bedTintLinear by depth / Hmax), or plain sand
/// without one. One function, so that a draped 2-D field replaces it in one place.
glm::vec3 bedAlbedo(const Volume &volume, const RenderSettings &s, glm::vec3 p, float depth);

/// Shaded colour (linear RGB) of the lakebed at render-space point p: albedo times a
/// hillshade (Lambert + ambient under the sun, normal from the bathymetry gradient with its
/// relief exaggerated by RenderSettings::bedRelief for the lighting only), times the
/// ambient occlusion factor (RenderSettings::bedOcclusion) when set, optional contour
/// lines. `footprint` is the pixel size at p (render units), for the contour line width.
glm::vec3 shadeBed(const Volume &volume, const RenderSettings &s, glm::vec3 p, float footprint);

/// Upward normal of the bed at lake-local (x, y), in render space (the geometric slope,
/// times `relief` in the horizontal components).
glm::vec3 bedNormal(const Volume &volume, float x, float y, float relief = 1.f);

/// Shaded colour of a wall hit by a ray with direction d.
glm::vec3 shadeWall(const RenderSettings &s, glm::vec3 d);

/// Colour of the translucent water surface.
glm::vec3 waterSurfaceColour();

}  // namespace lakecast
