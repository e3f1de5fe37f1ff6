// surface_shading.h -- the opaque hybrid surfaces behind the volume: lakebed and walls.
#pragma once

#include <glm/vec3.hpp>

#include "render/render_frame.h"

namespace lakecast {

/// Shaded colour (linear RGB) of the lakebed at render-space point p: Lambert + ambient
/// under the sun, normal from the bathymetry gradient, optional depth tint and contour
/// lines. `footprint` is the pixel size at p (render units), for the contour line width.
glm::vec3 shadeBed(const Volume &volume, const RenderSettings &s, glm::vec3 p, float footprint);

/// Upward normal of the bed at lake-local (x, y), in render space.
glm::vec3 bedNormal(const Volume &volume, float x, float y);

/// Shaded colour of a wall hit by a ray with direction d.
glm::vec3 shadeWall(const RenderSettings &s, glm::vec3 d);

/// Colour of the translucent water surface.
glm::vec3 waterSurfaceColour();

}  // namespace lakecast
