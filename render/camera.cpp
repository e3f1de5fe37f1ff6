#include "render/camera.h"

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "geometry/error.h"
#include "geometry/math_constants.h"

namespace lakecast {

namespace {

float radians(float deg) { return deg * float(kPi) / 180.f; }

/// Orthonormal basis for a camera; a view straight along `up` picks +y as up instead.
void basis(const Camera &c, glm::vec3 &f, glm::vec3 &r, glm::vec3 &u) {
    f = glm::normalize(c.target - c.position);
    glm::vec3 up = c.up;
    if (glm::length(glm::cross(f, up)) < 1e-6f)
        up = std::abs(f.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    r = glm::normalize(glm::cross(f, up));
    u = glm::cross(r, f);
}

/// Largest |NDC| over the box corners (x scaled by 1/aspect) for a perspective camera at
/// `eye` looking at `target`; inf if a corner is behind the camera.
float perspectiveFit(glm::vec3 eye, glm::vec3 target, glm::vec3 up, float fovDeg, float aspect,
                     const Bounds3 &b, bool widthOnly) {
    Camera c;
    c.position = eye;
    c.target = target;
    c.up = up;
    glm::vec3 f, r, u;
    basis(c, f, r, u);
    const float th = std::tan(0.5f * radians(fovDeg));
    float worst = 0.f;
    for (int n = 0; n < 8; ++n) {
        const glm::vec3 p((n & 1) ? b.hi.x : b.lo.x, (n & 2) ? b.hi.y : b.lo.y,
                          (n & 4) ? b.hi.z : b.lo.z);
        const glm::vec3 q = p - eye;
        const float z = glm::dot(q, f);
        if (z <= 0.f) return INFINITY;
        const float x = glm::dot(q, r) / (z * th * aspect);
        const float y = glm::dot(q, u) / (z * th);
        worst = std::max(worst, std::abs(x));
        if (!widthOnly) worst = std::max(worst, std::abs(y));
    }
    return worst;
}

/// A perspective camera looking at the box centre from azimuth `azDeg` (0 = from the south,
/// 90 = from the east; the direction the camera sits in) and elevation `elDeg`, at the
/// distance where the box spans `fill` of the frame.
Camera framedPerspective(const Bounds3 &b, float aspect, float azDeg, float elDeg, float fill,
                         bool widthOnly, float fov = 35.f) {
    const glm::vec3 target = b.centre();
    const float az = radians(azDeg), el = radians(elDeg);
    // azimuth 0: camera south of the target (at -y); positive turns it towards the east (+x)
    const glm::vec3 dir(std::sin(az) * std::cos(el), -std::cos(az) * std::cos(el), std::sin(el));
    const float size = std::max(glm::length(b.extent()), 1e-3f);
    float lo = 1e-3f * size, hi = 1e3f * size;
    for (int it = 0; it < 100; ++it) {  // the fit falls with the distance
        const float mid = std::sqrt(lo * hi);
        const float fit =
            perspectiveFit(target + mid * dir, target, {0, 0, 1}, fov, aspect, b, widthOnly);
        if (fit > fill)
            lo = mid;
        else
            hi = mid;
    }
    Camera c;
    c.position = target + hi * dir;
    c.target = target;
    c.up = {0, 0, 1};
    c.fovDegrees = fov;
    return c;
}

}  // namespace

std::ostream &operator<<(std::ostream &os, const Camera &c) {
    os << "Camera{pos=(" << c.position.x << ", " << c.position.y << ", " << c.position.z
       << "), target=(" << c.target.x << ", " << c.target.y << ", " << c.target.z << "), up=("
       << c.up.x << ", " << c.up.y << ", " << c.up.z << "), ";
    if (c.orthographic)
        os << "ortho height=" << c.orthoHeight;
    else
        os << "fov=" << c.fovDegrees;
    return os << "}";
}

const std::vector<std::string> &namedViewNames() {
    static const std::vector<std::string> names = {"oblique", "top",  "north",    "south",
                                                   "east",    "west", "reference"};
    return names;
}

Camera namedView(const std::string &name, const Bounds3 &b, float aspect) {
    if (!(aspect > 0.f)) throw Error("view: image aspect must be positive");
    if (name == "top") {
        Camera c;
        const glm::vec3 e = b.extent();
        c.orthographic = true;
        c.target = b.centre();
        c.position = c.target + glm::vec3(0, 0, std::max(e.z, 1e-3f) * 2.f + 1.f);
        c.up = {0, 1, 0};
        c.orthoHeight = std::max(e.y, e.x / aspect) / 0.95f;
        return c;
    }
    if (name == "oblique") return framedPerspective(b, aspect, -35.f, 35.f, 0.92f, false);
    if (name == "south") return framedPerspective(b, aspect, 0.f, 30.f, 0.92f, false);
    if (name == "north") return framedPerspective(b, aspect, 180.f, 30.f, 0.92f, false);
    if (name == "east") return framedPerspective(b, aspect, 90.f, 30.f, 0.92f, false);
    if (name == "west") return framedPerspective(b, aspect, -90.f, 30.f, 0.92f, false);
    if (name == "reference") return framedPerspective(b, aspect, 15.f, 40.f, 0.90f, true);
    std::string list;
    for (const auto &n : namedViewNames()) list += (list.empty() ? "" : ", ") + n;
    throw Error("view '" + name + "': unknown view; available: " + list);
}

void reserveRightEdge(Camera &cam, float aspect, float fraction) {
    if (!(fraction > 0.f)) return;
    const float f = fraction;
    const glm::vec3 fwd = glm::normalize(cam.target - cam.position);
    const glm::vec3 right = glm::normalize(glm::cross(fwd, cam.up));
    float shift = 0.f;
    if (cam.orthographic) {
        cam.orthoHeight /= (1.f - f);
        shift = 0.5f * f * cam.orthoHeight * aspect;
    } else {
        const float dist = glm::length(cam.target - cam.position) / (1.f - f);
        cam.position = cam.target - fwd * dist;
        shift = 0.5f * f * 2.f * dist * std::tan(glm::radians(0.5f * cam.fovDegrees)) * aspect;
    }
    cam.position += right * shift;
    cam.target += right * shift;
}

void fitCameraToPoints(Camera &cam, const std::vector<glm::vec3> &points, float aspect,
                       float rightReserve, float fill) {
    if (points.empty() || !(aspect > 0.f) || !(fill > 0.f)) return;
    const float r = std::clamp(rightReserve, 0.f, 0.9f);
    glm::vec3 f, right, up;
    basis(cam, f, right, up);
    const float targetDist = glm::length(cam.target - cam.position);
    if (cam.orthographic) {
        float x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
        for (const glm::vec3 &p : points) {
            const glm::vec3 q = p - cam.position;
            const float x = glm::dot(q, right), y = glm::dot(q, up);
            x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
        }
        const float h = std::max({y1 - y0, (x1 - x0) / (aspect * (1.f - r)), 1e-3f}) / fill;
        // the free strip's centre sits r/2 of the width left of the image centre
        const glm::vec3 shift =
            right * (0.5f * (x0 + x1) + 0.5f * r * h * aspect) + up * (0.5f * (y0 + y1));
        cam.position += shift;
        cam.target += shift;
        cam.orthoHeight = h;
        return;
    }
    const float th = std::tan(0.5f * radians(cam.fovDegrees)), tw = th * aspect;
    float depth = targetDist;  // the points' mean depth: the new target's distance
    for (int it = 0; it < 120; ++it) {
        float u0 = INFINITY, u1 = -INFINITY, v0 = INFINITY, v1 = -INFINITY, zMin = INFINITY;
        double zSum = 0.0;
        for (const glm::vec3 &p : points) {
            const glm::vec3 q = p - cam.position;
            const float z = glm::dot(q, f);
            zMin = std::min(zMin, z);
            zSum += z;
        }
        const float zMean = float(zSum / double(points.size()));
        if (!(zMean > 0.f)) return;  // the points are behind the camera: leave it
        depth = zMean;
        if (zMin < 1e-3f * zMean) {  // a point at or behind the camera: back off, retry
            cam.position -= f * zMean;
            continue;
        }
        float zu0 = zMean, zu1 = zMean, zv0 = zMean, zv1 = zMean;  // depths of the extremes
        for (const glm::vec3 &p : points) {
            const glm::vec3 q = p - cam.position;
            const float z = glm::dot(q, f);
            const float u = glm::dot(q, right) / (z * tw), v = glm::dot(q, up) / (z * th);
            if (u < u0) u0 = u, zu0 = z;
            if (u > u1) u1 = u, zu1 = z;
            if (v < v0) v0 = v, zv0 = z;
            if (v > v1) v1 = v, zv1 = z;
        }
        // image coordinates in [-1, 1]; the free strip is u in [-1, 1 - 2r]
        const float du = 0.5f * (u0 + u1) + r, dv = 0.5f * (v0 + v1);
        const float span = std::max((u1 - u0) / (2.f * (1.f - r)), 0.5f * (v1 - v0));
        const float scale = span / fill;
        if (std::abs(du) < 1e-4f && std::abs(dv) < 1e-4f && std::abs(scale - 1.f) < 1e-3f) break;
        // A sideways move by s shifts a point at depth z by s / z: move by the extremes'
        // harmonic-mean depth, damped (the extremes may change from step to step)
        const float zu = 2.f / (1.f / zu0 + 1.f / zu1), zv = 2.f / (1.f / zv0 + 1.f / zv1);
        const float gain = 0.6f;
        cam.position += gain * (right * (du * tw * zu) + up * (dv * th * zv));
        // move along the view: back by (scale - 1) of the mean depth, or forward by at most
        // half the nearest point's depth (near points grow faster than the mean)
        const float move = gain * std::max(zMean * (scale - 1.f), -0.5f * zMin);
        cam.position -= f * move;
        depth = zMean + move;
    }
    cam.target = cam.position + f * depth;
}

Camera frameCamera(const ViewRequest &request, const Bounds3 &gridBox, const Bounds3 &lakeBox,
                   float aspect, float rightReserve) {
    Camera cam;
    if (request.explicitPose) {
        cam.position = request.position;
        cam.target = request.target;
        if (request.explicitUp) cam.up = request.up;
        cam.fovDegrees = request.fovDegrees;
        cam.orthographic = request.orthographic;
        if (cam.orthographic) cam.orthoHeight = (gridBox.hi.y - gridBox.lo.y) * 1.1f;
        return cam;
    }
    cam = namedView(request.view, request.view == "reference" ? gridBox : lakeBox, aspect);
    if (request.orthographic && !cam.orthographic) {
        const Bounds3 &b = gridBox;
        cam.orthographic = true;
        cam.orthoHeight = std::max((b.hi.y - b.lo.y), (b.hi.x - b.lo.x) / aspect) * 1.1f;
    }
    reserveRightEdge(cam, aspect, rightReserve);
    return cam;
}

Bounds3 lakeFramingBox(const Bounds3 &gridBox, const std::vector<glm::vec3> &shellVertices) {
    Bounds3 box = gridBox;
    if (shellVertices.empty()) return box;
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const glm::vec3 &v : shellVertices) {
        lo = glm::min(lo, v);
        hi = glm::max(hi, v);
    }
    box.lo.x = std::max(lo.x, box.lo.x);
    box.lo.y = std::max(lo.y, box.lo.y);
    box.hi.x = std::min(hi.x, box.hi.x);
    box.hi.y = std::min(hi.y, box.hi.y);
    return box;
}

CameraRays::CameraRays(const Camera &camera, int width, int height) {
    basis(camera, m_forward, m_right, m_up);
    m_origin = camera.position;
    m_ortho = camera.orthographic;
    const float aspect = float(width) / float(std::max(height, 1));
    if (m_ortho) {
        m_halfH = 0.5f * camera.orthoHeight;
        m_halfW = m_halfH * aspect;
        m_pixelSize = camera.orthoHeight / float(std::max(height, 1));
    } else {
        m_halfH = std::tan(0.5f * radians(camera.fovDegrees));
        m_halfW = m_halfH * aspect;
        m_pixelAngle = 2.f * m_halfH / float(std::max(height, 1));
    }
    m_invW = 2.f / float(std::max(width, 1));
    m_invH = 2.f / float(std::max(height, 1));
}

bool CameraRays::project(glm::vec3 p, float &px, float &py) const {
    const glm::vec3 v = p - m_origin;
    float sx = glm::dot(v, m_right), sy = glm::dot(v, m_up);
    if (!m_ortho) {
        const float z = glm::dot(v, m_forward);
        if (!(z > 0.f)) return false;
        sx /= z;
        sy /= z;
    }
    px = (sx / m_halfW + 1.f) / m_invW;
    py = (1.f - sy / m_halfH) / m_invH;
    return std::isfinite(px) && std::isfinite(py);
}

}  // namespace lakecast
