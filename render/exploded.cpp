// exploded.cpp -- layers drawn apart as thin slabs (docs/method.md §8).
#include "render/exploded.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "geometry/error.h"
#include "render/render_limits.h"
#include "render/tf_table.h"
#include "render/volume.h"

namespace lakecast {

namespace {

/// Depth (true metres) of layer k's centre in a column of depth h; NaN where the column
/// does not hold the layer.
float layerCentre(const GridGeometry &g, int k, float h) {
    if (!(h > 0.f)) return NAN;
    if (g.vertical == VerticalKind::Sigma) return g.levels[k] * h;
    return g.levels[k] <= h ? g.levels[k] : NAN;
}

bool holdsLayer(const Volume &vol, int k, float x, float y) {
    return layerCentre(vol.grid(), k, vol.depthAt(x, y)) ==
           layerCentre(vol.grid(), k, vol.depthAt(x, y));
}

}  // namespace

float meanLayerDepth(const Volume &vol, int k) {
    const GridGeometry &g = vol.grid();
    double sum = 0.0;
    std::size_t n = 0;
    for (float h : g.depth) {
        const float d = layerCentre(g, k, h);
        if (d == d) {
            sum += d;
            ++n;
        }
    }
    return n ? float(sum / double(n)) : NAN;
}

Framebuffer renderExploded(const Volume &vol, const TfTable &tf, const Camera &camera,
                           const RenderSettings &s, const ExplodedView &view) {
    if (s.width < 1 || s.height < 1 || s.width > kMaxImageSide || s.height > kMaxImageSide)
        throw Error("render: image size must be 1.." + std::to_string(kMaxImageSide) +
                    " pixels each way, found " + std::to_string(s.width) + "x" +
                    std::to_string(s.height));
    if (!(view.spacing > 0.f) || !std::isfinite(view.spacing))
        throw Error("render.exploded: the slab spacing must be positive");
    if (!vol.hasValues()) throw Error("render: the volume has no values (setValues not called)");
    const GridGeometry &g = vol.grid();
    const float E = vol.exaggeration();
    const CameraRays rays(camera, s.width, s.height);
    const glm::vec3 sun = glm::length(s.sunDirection) > 0.f ? glm::normalize(s.sunDirection)
                                                            : glm::vec3(0.f, 0.f, 1.f);
    const int n = std::max(1, int(std::lround(std::sqrt(float(std::max(1, s.spp))))));
    const float thick = view.thickness();

    auto background = [&](int py) {
        if (s.transparentBackground) return glm::vec4(0.f);
        const float u = s.height > 1 ? float(py) / float(s.height - 1) : 0.f;
        return glm::vec4((1.f - u) * s.backgroundTop + u * s.backgroundBottom, 1.f);
    };
    auto colourAt = [&](int k, float x, float y) {
        const float d = layerCentre(g, k, vol.depthAt(x, y));
        const float v = vol.sample(glm::vec3(x, y, -d * E));
        if (v != v || tf.coloursLinear.empty()) return glm::vec3(0.45f);
        return tf.coloursLinear[std::size_t(tf.colourIndex(tf.normalise(v)))];
    };

    Framebuffer fb(s.width, s.height);
    tbb::parallel_for(0, s.height, [&](int py) {
        const glm::vec4 bg = background(py);
        for (int px = 0; px < s.width; ++px) {
            glm::vec4 sum(0.f);
            for (int sy = 0; sy < n; ++sy)
                for (int sx = 0; sx < n; ++sx) {
                    glm::vec3 o, d;
                    rays.ray(float(px) + (float(sx) + 0.5f) / float(n),
                             float(py) + (float(sy) + 0.5f) / float(n), o, d);
                    const float footprint = camera.orthographic ? rays.pixelSize() : 0.f;
                    float best = INFINITY;
                    glm::vec3 c(0.f);
                    for (int k = 0; k < g.nk; ++k) {
                        if (std::abs(d.z) < 1e-12f) break;
                        const float zTop = view.sheetZ(k);
                        // The top face (seen from above) or the bottom face (from below)
                        const float zFace = d.z < 0.f ? zTop : zTop - thick;
                        const float t = (zFace - o.z) / d.z;
                        if (!(t > 0.f) || !(t < best)) continue;
                        const glm::vec3 p = o + t * d;
                        if (holdsLayer(vol, k, p.x, p.y)) {
                            const float w =
                                1.25f * (camera.orthographic ? footprint : t * rays.pixelAngle());
                            const glm::vec3 nrm(0.f, 0.f, d.z < 0.f ? 1.f : -1.f);
                            float shade = 0.84f + 0.16f * std::max(0.f, glm::dot(nrm, sun));
                            const bool rim = !holdsLayer(vol, k, p.x + w, p.y) ||
                                             !holdsLayer(vol, k, p.x - w, p.y) ||
                                             !holdsLayer(vol, k, p.x, p.y + w) ||
                                             !holdsLayer(vol, k, p.x, p.y - w);
                            if (rim) shade *= 0.3f;
                            best = t;
                            c = shade * colourAt(k, p.x, p.y);
                            continue;
                        }
                        // Missed the face: the ray may still cross the slab's side, when it
                        // meets the other face inside the layer's outline
                        const float zOther = d.z < 0.f ? zTop - thick : zTop;
                        const float t2 = (zOther - o.z) / d.z;
                        if (!(t2 > 0.f) || !(t2 < best)) continue;
                        const glm::vec3 q = o + t2 * d;
                        if (holdsLayer(vol, k, q.x, q.y)) {
                            best = t;
                            c = 0.5f * colourAt(k, q.x, q.y);
                        }
                    }
                    sum += std::isfinite(best) ? glm::vec4(c, 1.f) : bg;
                }
            fb.at(px, py) = sum / float(n * n);
        }
    });
    return fb;
}

}  // namespace lakecast
