#include "render/surface_shading.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "render/bed_occlusion.h"
#include "render/detail/shading_constants.h"
#include "render/framebuffer.h"
#include "render/drape.h"

namespace lakecast {

namespace {

constexpr float kAmbient = 0.35f;
const glm::vec3 kSand(0.48f, 0.42f, 0.32f);
const glm::vec3 kWall(0.36f, 0.33f, 0.30f);

glm::vec3 safeSun(const RenderSettings &s) {
    const float l = glm::length(s.sunDirection);
    return l > 0.f ? s.sunDirection / l : glm::vec3(0, 0, 1);
}

/// bedNormal for a known h = vol.depthAt(x, y).
glm::vec3 bedNormalAt(const Volume &vol, float x, float y, float h, float relief) {
    const GridGeometry &g = vol.grid();
    const float hx = 0.5f * g.dx, hy = 0.5f * g.dy;
    const float gx =
        detail::centralDifference(vol.depthAt(x - hx, y), h, vol.depthAt(x + hx, y), hx);
    const float gy =
        detail::centralDifference(vol.depthAt(x, y - hy), h, vol.depthAt(x, y + hy), hy);
    // The bed is z = -E * H(x, y): upward normal along (E * dH/dx, E * dH/dy, 1).
    const float e = vol.exaggeration() * relief;
    return glm::normalize(glm::vec3(e * gx, e * gy, 1.f));
}

}  // namespace

std::vector<glm::vec3> defaultBedTint() {
    // sRGB end points: light warm grey at the shore, dark slate grey at the deepest bed
    const glm::vec3 shore(0.66f, 0.64f, 0.60f), deep(0.30f, 0.31f, 0.32f);
    std::vector<glm::vec3> ramp(256);
    for (int i = 0; i < 256; ++i) {
        const glm::vec3 c = glm::mix(shore, deep, float(i) / 255.f);
        ramp[i] = glm::vec3(srgbToLinear(c.r), srgbToLinear(c.g), srgbToLinear(c.b));
    }
    return ramp;
}

glm::vec3 bedNormal(const Volume &vol, float x, float y, float relief) {
    return bedNormalAt(vol, x, y, vol.depthAt(x, y), relief);
}

glm::vec3 bedAlbedo(const Volume &vol, const RenderSettings &s, glm::vec3 /*p*/, float depth) {
    if (s.bedTintLinear.empty() || !(vol.maxDepth() > 0.f)) return kSand;
    const int size = int(s.bedTintLinear.size());
    const int q = std::clamp(int(depth / vol.maxDepth() * float(size)), 0, size - 1);
    return s.bedTintLinear[q];
}

glm::vec3 shadeBed(const Volume &vol, const RenderSettings &s, glm::vec3 p, float footprint) {
    float depth = vol.depthAt(p.x, p.y);
    const glm::vec3 n = bedNormalAt(vol, p.x, p.y, depth, 1.f);
    if (depth != depth) depth = std::max(-p.z / vol.exaggeration(), 0.f);
    // Hillshade: the lighting sees the relief exaggerated by bedRelief (the geometry does not)
    const float relief = std::max(s.bedRelief, 0.f);
    const glm::vec3 nLight =
        relief == 1.f ? n : glm::normalize(glm::vec3(relief * n.x, relief * n.y, n.z));
    glm::vec3 base = bedAlbedo(vol, s, p, depth);
    if (s.drape) base = s.drape->albedo(p.x, p.y, base);  // a 2-D field draped on the bed
    glm::vec3 c =
        base * (kAmbient + (1.f - kAmbient) * std::max(0.f, glm::dot(nLight, safeSun(s))));
    if (s.bedOcclusion) c *= s.bedOcclusion->factorAt(p.x, p.y);  // ambient occlusion
    if (s.contourInterval > 0.f) {
        // Distance to the nearest contour, converted to a horizontal distance by the slope
        const float level = std::round(depth / s.contourInterval);
        if (level >= 1.f) {
            const float dm = std::abs(depth - level * s.contourInterval);
            const float e = vol.exaggeration();
            const float slope = std::sqrt(n.x * n.x + n.y * n.y) / std::max(n.z, 1e-4f) / e;
            const float horizontal = slope > 1e-9f ? dm / slope : INFINITY;
            if (horizontal < 0.75f * footprint) c *= 0.3f;
        }
    }
    return c;
}

glm::vec3 shadeWall(const RenderSettings &s, glm::vec3 d) {
    glm::vec3 n(-d.x, -d.y, 0.f);
    const float l = glm::length(n);
    n = l > 1e-6f ? n / l : glm::vec3(0, 0, 1);
    return kWall * (kAmbient + (1.f - kAmbient) * std::max(0.f, glm::dot(n, safeSun(s))));
}

glm::vec3 waterSurfaceColour() { return glm::vec3(0.55f, 0.72f, 0.85f); }

}  // namespace lakecast
