// water_surface.cpp -- the water surface's tint, bounded in CIE76 Delta-E.
#include "render/water_surface.h"

#include <algorithm>

#include "render/color_metrics.h"
#include "render/framebuffer.h"

namespace lakecast {

namespace {

glm::dvec3 straightSrgb(const glm::vec4 &c) {
    if (!(c.a > 0.f)) return glm::dvec3(0.0);
    glm::dvec3 s;
    for (int k = 0; k < 3; ++k) s[k] = linearToSrgb(std::clamp(c[k] / c.a, 0.f, 1.f));
    return s;
}

}  // namespace

double deltaE76Linear(const glm::vec4 &a, const glm::vec4 &b) {
    return deltaE76(straightSrgb(a), straightSrgb(b));
}

glm::vec4 waterSurfaceOver(const glm::vec4 &behind, float alpha, const glm::vec3 &water,
                           float maxDeltaE) {
    if (!(alpha > 0.f)) return behind;
    const glm::vec4 withSurface = glm::vec4(alpha * water, alpha) + (1.f - alpha) * behind;
    if (!(maxDeltaE > 0.f) || deltaE76Linear(withSurface, behind) <= double(maxDeltaE))
        return withSurface;
    // The composite with the surface at opacity f * alpha is behind + f (withSurface - behind)
    float lo = 0.f, hi = 1.f;
    while (hi - lo > 1e-4f) {
        const float f = 0.5f * (lo + hi);
        if (deltaE76Linear(behind + f * (withSurface - behind), behind) <= double(maxDeltaE))
            lo = f;
        else
            hi = f;
    }
    return behind + lo * (withSurface - behind);
}

}  // namespace lakecast
