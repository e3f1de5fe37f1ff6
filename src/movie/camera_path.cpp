#include "src/movie/camera_path.h"

#include <cmath>
#include <string>

#include "geometry/error.h"

namespace lakecast {

std::ostream &operator<<(std::ostream &os, const ResolvedKeyframe &k) {
    return os << "Keyframe{frame=" << k.frame << ", position=(" << k.position.x << ", "
              << k.position.y << ", " << k.position.z << "), target=(" << k.target.x << ", "
              << k.target.y << ", " << k.target.z << "), fov=" << k.fovDegrees << "}";
}

namespace {

/// Tangent dy/dx at knot i (Catmull-Rom on uneven knots; one-sided at the ends).
double tangent(const std::vector<double> &x, const std::vector<double> &y, std::size_t i) {
    const std::size_t n = x.size();
    if (n < 2) return 0.0;
    if (i == 0) return (y[1] - y[0]) / (x[1] - x[0]);
    if (i == n - 1) return (y[n - 1] - y[n - 2]) / (x[n - 1] - x[n - 2]);
    return (y[i + 1] - y[i - 1]) / (x[i + 1] - x[i - 1]);
}

}  // namespace

double hermiteSpline(const std::vector<double> &x, const std::vector<double> &y, double at) {
    const std::size_t n = x.size();
    if (n == 0) return 0.0;
    if (n == 1 || at <= x.front()) return y.front();
    if (at >= x.back()) return y.back();
    std::size_t i = 0;
    while (i + 2 < n && x[i + 1] <= at) ++i;
    const double h = x[i + 1] - x[i];
    const double u = (at - x[i]) / h;
    const double u2 = u * u, u3 = u2 * u;
    const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u;
    const double h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
    return h00 * y[i] + h10 * h * tangent(x, y, i) + h01 * y[i + 1] +
           h11 * h * tangent(x, y, i + 1);
}

CameraPath CameraPath::fixed(const Camera &camera) {
    CameraPath p;
    p.m_kind = Kind::Fixed;
    p.m_base = camera;
    return p;
}

CameraPath CameraPath::orbit(const Camera &camera, glm::vec3 pivot, double degrees, int frames) {
    CameraPath p;
    p.m_kind = Kind::Orbit;
    p.m_base = camera;
    p.m_pivot = pivot;
    p.m_degrees = degrees;
    p.m_frames = std::max(1, frames);
    return p;
}

CameraPath CameraPath::keyframes(const Camera &base, std::vector<ResolvedKeyframe> keys) {
    if (keys.empty()) throw Error("camera.keyframe: no keyframes");
    for (std::size_t i = 1; i < keys.size(); ++i)
        if (!(keys[i].frame > keys[i - 1].frame))
            throw Error("camera.keyframe: keyframe " + std::to_string(i + 1) + " (frame " +
                        std::to_string(keys[i].frame) +
                        ") must come after the one before it (frame " +
                        std::to_string(keys[i - 1].frame) + ")");
    CameraPath p;
    p.m_kind = Kind::Keyframes;
    p.m_base = base;
    p.m_keys = std::move(keys);
    return p;
}

Camera CameraPath::at(int frame) const {
    Camera c = m_base;
    switch (m_kind) {
        case Kind::Fixed:
            return c;
        case Kind::Orbit: {
            // Whole turns loop seamlessly (the last frame stops one step short of the first)
            const double turns = m_degrees / 360.0;
            const bool loop = m_degrees != 0.0 && std::fabs(turns - std::round(turns)) < 1e-9;
            const int div = loop ? m_frames : std::max(1, m_frames - 1);
            const double angle = m_degrees * double(frame) / double(div) * M_PI / 180.0;
            const double cs = std::cos(angle), sn = std::sin(angle);
            auto turn = [&](glm::vec3 p) {
                const double dx = p.x - m_pivot.x, dy = p.y - m_pivot.y;
                return glm::vec3(float(m_pivot.x + cs * dx - sn * dy),
                                 float(m_pivot.y + sn * dx + cs * dy), p.z);
            };
            c.position = turn(c.position);
            c.target = turn(c.target);
            if (c.up.x != 0.f || c.up.y != 0.f) {  // a tilted up vector turns with the camera
                const glm::vec3 u = turn(m_pivot + c.up) - m_pivot;
                c.up = u;
            }
            return c;
        }
        case Kind::Keyframes: {
            std::vector<double> x, y;
            x.reserve(m_keys.size());
            for (const auto &k : m_keys) x.push_back(k.frame);
            auto channel = [&](auto get) {
                y.clear();
                for (const auto &k : m_keys) y.push_back(double(get(k)));
                return float(hermiteSpline(x, y, double(frame)));
            };
            for (int d = 0; d < 3; ++d) {
                c.position[d] = channel([d](const ResolvedKeyframe &k) { return k.position[d]; });
                c.target[d] = channel([d](const ResolvedKeyframe &k) { return k.target[d]; });
            }
            c.fovDegrees = channel([](const ResolvedKeyframe &k) { return k.fovDegrees; });
            c.fovDegrees = std::min(179.f, std::max(1.f, c.fovDegrees));
            return c;
        }
    }
    return c;
}

}  // namespace lakecast
