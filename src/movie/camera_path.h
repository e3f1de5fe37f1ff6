// camera_path.h -- a movie's camera over its frames: fixed, an orbit around the lake, or
// keyframes joined by a smooth (C1) cubic Hermite spline with Catmull-Rom tangents.
#pragma once

#include <glm/vec3.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "render/camera.h"

namespace lakecast {

/// One `[[camera.keyframe]]` of a scene file. Exactly one of `frame` / `time` places it
/// (time in seconds of movie time: frame = time * fps). The camera is position + target,
/// or a named view (resolved on the lake by the caller); fov defaults to the scene's.
struct CameraKeyframe {
    std::optional<double> frame, time;
    std::optional<glm::vec3> position, target;
    std::string view;
    std::optional<double> fovDegrees;
};

/// A keyframe resolved to a frame position and a full camera.
struct ResolvedKeyframe {
    double frame = 0.0;
    glm::vec3 position{0.f}, target{0.f};
    float fovDegrees = 35.f;
};

/// The camera of every frame. Fixed: the scene's camera. Orbit: the scene's camera (position
/// and target together) turned about the vertical axis through `pivot` by `orbitDegrees`
/// over the movie (frame f at orbitDegrees * f / (N - 1); a whole number of turns uses
/// f / N so the loop is seamless). Keyframes: position, target and fov follow a cubic
/// Hermite spline through the keyframes with Catmull-Rom tangents (finite differences over
/// the keyframe frame positions, one-sided at the ends), so the path passes through every
/// keyframe, has a continuous velocity, and reproduces motion that is linear in time
/// exactly; before the first / after the last keyframe the camera holds.
class CameraPath {
  public:
    enum class Kind { Fixed, Orbit, Keyframes };

    static CameraPath fixed(const Camera &camera);
    static CameraPath orbit(const Camera &camera, glm::vec3 pivot, double degrees, int frames);
    /// Throws lakecast::Error for fewer than 1 keyframe or frame positions that do not
    /// increase strictly.
    static CameraPath keyframes(const Camera &base, std::vector<ResolvedKeyframe> keys);

    Kind kind() const { return m_kind; }
    /// True when every frame has the same camera (FrameCache reuse).
    bool isFixed() const { return m_kind == Kind::Fixed; }
    Camera at(int frame) const;
    const std::vector<ResolvedKeyframe> &keys() const { return m_keys; }
    double orbitDegrees() const { return m_degrees; }
    glm::vec3 pivot() const { return m_pivot; }

  private:
    Kind m_kind = Kind::Fixed;
    Camera m_base;
    glm::vec3 m_pivot{0.f};
    double m_degrees = 0.0;
    int m_frames = 1;
    std::vector<ResolvedKeyframe> m_keys;
};

std::ostream &operator<<(std::ostream &os, const ResolvedKeyframe &k);

/// Cubic Hermite interpolation through (x_i, y_i) (x strictly increasing) with Catmull-Rom
/// tangents m_i = (y_{i+1} - y_{i-1}) / (x_{i+1} - x_{i-1}), one-sided at the ends; clamps
/// outside [x_0, x_last]. Exposed for the tests.
double hermiteSpline(const std::vector<double> &x, const std::vector<double> &y, double at);

}  // namespace lakecast
