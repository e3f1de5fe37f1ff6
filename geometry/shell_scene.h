// shell_scene.h -- Embree scene over the lake shell: per-ray water intervals.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

#include "geometry/ray_intervals.h"

struct RTCSceneTy;

namespace lakecast {

class EmbreeDevice;
struct ShellMesh;

/// A ray in render space (lake-local metres, z scaled by the exaggeration).
struct Ray {
    glm::vec3 o{0.f};
    glm::vec3 d{0.f, 0.f, -1.f};
    float tMin = 0.f;
    float tMax = 1e30f;
};

/// How ShellScene finds the crossings of a ray with the shell.
enum class IntervalMethod {
    /// Walk when the mesh allows the analytic water surface, else AllHits.
    Auto,
    /// One traversal per ray to +inf with a context filter that records every hit
    /// (Embree's next_hit / OSPRay clipping style).
    AllHits,
    /// Closest-hit walking: repeated closest-hit queries, each starting just past the
    /// previous hit; with `analyticSurface`, the water surface z = 0 is intersected
    /// analytically and only bed + walls are in the Embree scene.
    Walk,
};

struct ShellSceneOptions {
    IntervalMethod method = IntervalMethod::Auto;
    /// Use the plane z = 0 for the WaterSurface triangles (Walk only). Ignored (off) when
    /// the mesh's WaterSurface triangles are not all exactly at z = 0.
    bool analyticSurface = true;
    /// Stop each ray at the first interval that leaves through the Bed or a Wall (the
    /// renderer treats those as opaque): later intervals are not reported, which saves the
    /// queries past the bed. Off: every interval of the ray.
    bool stopAtOpaque = false;
    /// Walk with the analytic surface: answer its closest-hit queries with a DDA over a 2-D
    /// grid of the bed + wall triangles (geometry/triangle_grid.h; the same crossings as
    /// Embree's). Off: Embree, the reference (faster on the demo shell so far: bench/README.md
    /// "Issue 10, round 5").
    bool triangleGrid = false;
};

/// Move-only owner of an Embree scene built over a ShellMesh (RTC_SCENE_FLAG_ROBUST,
/// build quality HIGH). It keeps its own copy of the per-triangle Surface tags and
/// retains the device, so it may outlive the EmbreeDevice object and the mesh.
///
/// Intervals: t is the ray's own parameter (p = o + t*d, d need not be unit length),
/// in render space. Interval::enter / exit name the surface crossed at t0 / t1, or
/// Surface::None where the interval was clipped by ray.tMin / ray.tMax (e.g. a camera
/// inside the water). Crossings are classified outward-CCW: entering <=> dot(d, Ng) < 0.
class ShellScene {
  public:
    /// Builds the scene; throws lakecast::Error / std::runtime_error on failure.
    ShellScene(const EmbreeDevice &device, const ShellMesh &mesh,
               const ShellSceneOptions &options = {});
    ~ShellScene();
    ShellScene(ShellScene &&other) noexcept;
    ShellScene &operator=(ShellScene &&other) noexcept;
    ShellScene(const ShellScene &) = delete;
    ShellScene &operator=(const ShellScene &) = delete;

    /// Water intervals of one ray, clipped to [ray.tMin, ray.tMax].
    void intervals(const Ray &ray, RayIntervals &out) const noexcept;
    /// Water intervals of n rays (a tile): uses packets/streams internally.
    void intervals(const Ray *rays, int n, RayIntervals *out) const noexcept;
    /// Water intervals of n rays, one ray at a time (for measurements and tests).
    void intervalsSingle(const Ray *rays, int n, RayIntervals *out) const noexcept;

    /// Closest bed or wall crossing of the ray with t in [ray.tMin, ray.tMax], from the
    /// triangle grid (`useGrid`) or from Embree, in a scene with the analytic surface (its
    /// water surface is no triangle); primId is the mesh's triangle number. For tests and
    /// measurements that compare the two. False when there is none or no analytic surface.
    bool closestCrossing(const Ray &ray, bool useGrid, BoundaryHit &hit) const noexcept;

    /// The method actually used (Auto resolved) and whether z = 0 is analytic.
    IntervalMethod method() const;
    bool analyticSurface() const;
    /// Whether the walk's closest-hit queries go to the triangle grid (not Embree).
    bool triangleGrid() const;
    /// A number unique to this scene among all ShellScenes built by the process (kept when
    /// moved): lets a cache tell a rebuilt scene from the one it was filled with.
    std::uint64_t id() const;
    /// The mesh's triangles in render space (3 indices per triangle into vertices()), every
    /// surface included: for screen-space coverage (which pixels' rays can meet the shell).
    const std::vector<glm::vec3> &vertices() const;
    const std::vector<std::uint32_t> &indices() const;
    /// Bounds of the mesh in render space.
    glm::vec3 boundsMin() const;
    glm::vec3 boundsMax() const;

  private:
    RTCSceneTy *m_scene = nullptr;
    struct Impl;
    Impl *m_impl = nullptr;
};

}  // namespace lakecast
