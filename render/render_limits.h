// render_limits.h -- the largest image and sampling settings lakecast accepts. One place:
// the scene validation (src/scene.cpp), `render --help-scene` and renderFrame use these.
#pragma once

namespace lakecast {

/// Largest image width and height in pixels (a 16384 x 16384 RGBA float frame is 4 GiB).
constexpr int kMaxImageSide = 16384;
/// Largest number of samples per pixel.
constexpr int kMaxSpp = 1024;
/// Largest number of march samples along one ray through the grid box (its diagonal
/// divided by the step); a smaller step would make a frame take hours.
constexpr double kMaxSamplesPerRay = 1.0e5;

}  // namespace lakecast
