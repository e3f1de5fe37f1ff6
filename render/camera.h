// camera.h -- pinhole / orthographic camera, camera rays, and named views framed on a box.
#pragma once

#include <cmath>
#include <glm/vec3.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "render/bounds.h"

namespace lakecast {

/// A camera in render space. Perspective: fovDegrees is the vertical field of view.
/// Orthographic: orthoHeight is the height of the view (render units); rays start on the
/// plane through `position` perpendicular to the view direction.
struct Camera {
    glm::vec3 position{0.f, -1.f, 1.f};
    glm::vec3 target{0.f};
    glm::vec3 up{0.f, 0.f, 1.f};
    float fovDegrees = 35.f;
    bool orthographic = false;
    float orthoHeight = 0.f;
};

std::ostream &operator<<(std::ostream &os, const Camera &c);

/// Names accepted by namedView.
const std::vector<std::string> &namedViewNames();

/// A camera that frames box `b` for an image of the given aspect (width / height):
/// oblique (south-west, 35 deg up), top (orthographic, north up), north / south / east /
/// west (from that side, 30 deg up), reference (docs/method.md §5: from the south turned 15 deg to
/// the east, 40 deg up, the box filling ~90 % of the width). Throws lakecast::Error listing
/// the valid names for an unknown one.
Camera namedView(const std::string &name, const Bounds3 &b, float aspect);

/// Widens and shifts `cam` so that what it frames lands in the left (1 - fraction) of an
/// image of the given aspect, leaving the right `fraction` of the width free (for the
/// colour bar, see OverlayLayout::colourBarReserve). Perspective: the camera backs off by
/// 1 / (1 - fraction); orthographic: the view height grows by 1 / (1 - fraction); then both
/// move right by half the freed width. fraction 0 leaves the camera unchanged.
void reserveRightEdge(Camera &cam, float aspect, float fraction);

/// Re-frames `cam` on what is to be drawn (`points`, render space): its viewing direction,
/// up vector and field of view are kept; it is moved (and, orthographic, its view height
/// set) so that the points' image bounding box is centred in the part of the image left
/// free by the colour bar (the left 1 - rightReserve of the width) and spans `fill` of that
/// free width or of the image height, whichever binds. Perspective cameras converge in a
/// few iterations (the fit is exact to ~0.1 %). No points: unchanged.
void fitCameraToPoints(Camera &cam, const std::vector<glm::vec3> &points, float aspect,
                       float rightReserve, float fill = 0.92f);

/// What a scene says about its camera.
struct ViewRequest {
    std::string view = "oblique";  // a namedViewNames() entry; used without an explicit pose
    bool orthographic = false;     // force an orthographic projection
    bool explicitPose = false;     // position and target given (render space)
    glm::vec3 position{0.f}, target{0.f};
    bool explicitUp = false;
    glm::vec3 up{0.f, 0.f, 1.f};
    float fovDegrees = 35.f;  // used with an explicit pose (named views bring their own)
};

/// The camera of a request for an image of the given aspect. An explicit pose is used as
/// given (orthographic: the view height is 1.1 x the grid box's north-south extent). A named
/// view frames `lakeBox` (the reference view: `gridBox`, as the reference scene defines it);
/// forced orthographic, the view height fits the grid box with 10 % to spare; then
/// reserveRightEdge(rightReserve) leaves the colour bar's strip free.
Camera frameCamera(const ViewRequest &request, const Bounds3 &gridBox, const Bounds3 &lakeBox,
                   float aspect, float rightReserve);

/// The box named views frame: the lake shell's horizontal extent (its vertices) clipped to
/// the grid box, with the grid box's depth. The grid box itself when there are no vertices.
Bounds3 lakeFramingBox(const Bounds3 &gridBox, const std::vector<glm::vec3> &shellVertices);

/// The camera basis and per-pixel ray generation, precomputed once per frame.
class CameraRays {
  public:
    CameraRays(const Camera &camera, int width, int height);
    /// Ray through image point (px, py) in pixels (0,0 = top-left corner of the image):
    /// origin and unit direction. Inline: it runs once per pixel sample.
    void ray(float px, float py, glm::vec3 &o, glm::vec3 &d) const {
        const float sx = (px * m_invW - 1.f) * m_halfW;
        const float sy = (1.f - py * m_invH) * m_halfH;
        if (m_ortho) {
            o = m_origin + sx * m_right + sy * m_up;
            d = m_forward;
        } else {
            o = m_origin;
            // glm::normalize: v * inversesqrt(dot(v, v)), spelt out to keep glm's
            // geometric header out of this one
            const glm::vec3 v = m_forward + sx * m_right + sy * m_up;
            d = v * (1.f / std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z));
        }
    }
    /// Image position (pixels, as ray() takes them) where render-space point p appears;
    /// false if p is not in front of a perspective camera.
    bool project(glm::vec3 p, float &px, float &py) const;
    /// The angle (radians) one pixel spans; for orthographic cameras 0 and
    /// pixelSize() holds the footprint.
    float pixelAngle() const { return m_pixelAngle; }
    float pixelSize() const { return m_pixelSize; }
    glm::vec3 forward() const { return m_forward; }

  private:
    glm::vec3 m_origin, m_forward, m_right, m_up;
    float m_halfW = 1.f, m_halfH = 1.f;  // tan(fov/2)*aspect, tan(fov/2) or ortho half sizes
    float m_invW = 1.f, m_invH = 1.f;
    bool m_ortho = false;
    float m_pixelAngle = 0.f, m_pixelSize = 0.f;
};

}  // namespace lakecast
