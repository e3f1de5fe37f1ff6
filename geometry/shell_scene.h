// shell_scene.h -- Embree scene over the lake shell: per-ray water intervals.
#pragma once

#include <glm/vec3.hpp>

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

/// Move-only owner of an Embree scene built over a ShellMesh (RTC_SCENE_FLAG_ROBUST).
class ShellScene {
  public:
    /// Builds the scene; throws lakecast::Error / std::runtime_error on failure.
    ShellScene(const EmbreeDevice &device, const ShellMesh &mesh);
    ~ShellScene();
    ShellScene(ShellScene &&other) noexcept;
    ShellScene &operator=(ShellScene &&other) noexcept;
    ShellScene(const ShellScene &) = delete;
    ShellScene &operator=(const ShellScene &) = delete;

    /// Water intervals of one ray, clipped to [ray.tMin, ray.tMax].
    void intervals(const Ray &ray, RayIntervals &out) const noexcept;
    /// Water intervals of n rays (a tile): uses packets/streams internally.
    void intervals(const Ray *rays, int n, RayIntervals *out) const noexcept;

  private:
    RTCSceneTy *m_scene = nullptr;
    struct Impl;
    Impl *m_impl = nullptr;
};

}  // namespace lakecast
