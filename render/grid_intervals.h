// grid_intervals.h -- water intervals of a ray without a shell: the grid's box and its water
// columns (a column with NaN depth is land; the bed is at -H(x, y) * E from Volume::depthAt).
#pragma once

#include "geometry/ray_intervals.h"
#include "geometry/shell_scene.h"
#include "render/volume.h"

namespace lakecast {

/// Intervals of `ray` (unit direction) inside the water of the grid, clipped to
/// [ray.tMin, ray.tMax]. Exits are tagged Bed (below H*E), Wall (into a land column),
/// WaterSurface (up through z = 0) or None (out of a side of the grid box). Boundaries are
/// found by stepping half a cell horizontally and bisecting each change, so a ray that only
/// grazes the bed within one step may miss it.
void gridIntervals(const Volume &volume, const Ray &ray, RayIntervals &out);

}  // namespace lakecast
