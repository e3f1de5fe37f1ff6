// exploded.cpp -- layers drawn apart as thin slabs (docs/method.md §8).
#include "render/exploded.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <glm/geometric.hpp>
#include <memory>

#include "geometry/error.h"
#include "render/render_limits.h"
#include "render/tf_table.h"
#include "render/volume.h"

namespace lakecast {

namespace {

using Clock = std::chrono::steady_clock;

/// Depth (true metres) of layer k's centre in a column of depth h; NaN where the column
/// does not hold the layer.
float layerCentre(const GridGeometry &g, int k, float h) {
    if (!(h > 0.f)) return NAN;
    if (g.vertical == VerticalKind::Sigma) return g.levels[k] * h;
    return g.levels[k] <= h ? g.levels[k] : NAN;
}

/// Point-in-outline queries on the outline's triangles, through a uniform grid of buckets.
class Footprint {
  public:
    explicit Footprint(const std::vector<glm::vec2> &tri) : m_tri(tri) {
        const std::size_t n = tri.size() / 3;
        if (n == 0) return;
        m_lo = glm::vec2(1e30f);
        m_hi = glm::vec2(-1e30f);
        for (const glm::vec2 &p : tri) {
            m_lo = glm::min(m_lo, p);
            m_hi = glm::max(m_hi, p);
        }
        m_n = std::clamp(int(std::sqrt(double(n))), 1, 512);
        m_cell = (m_hi - m_lo) / float(m_n);
        m_cell = glm::max(m_cell, glm::vec2(1e-6f));
        m_buckets.assign(std::size_t(m_n) * m_n, {});
        for (std::size_t t = 0; t < n; ++t) {
            glm::vec2 lo = glm::min(glm::min(tri[3 * t], tri[3 * t + 1]), tri[3 * t + 2]);
            glm::vec2 hi = glm::max(glm::max(tri[3 * t], tri[3 * t + 1]), tri[3 * t + 2]);
            const int i0 = cellOf(lo.x, 0), i1 = cellOf(hi.x, 0);
            const int j0 = cellOf(lo.y, 1), j1 = cellOf(hi.y, 1);
            for (int j = j0; j <= j1; ++j)
                for (int i = i0; i <= i1; ++i)
                    m_buckets[std::size_t(j) * m_n + i].push_back(std::uint32_t(t));
        }
    }
    bool empty() const { return m_buckets.empty(); }
    bool contains(float x, float y) const {
        if (!(x >= m_lo.x && x <= m_hi.x && y >= m_lo.y && y <= m_hi.y)) return false;
        const glm::vec2 q(x, y);
        for (std::uint32_t t : m_buckets[std::size_t(cellOf(y, 1)) * m_n + cellOf(x, 0)]) {
            const glm::vec2 a = m_tri[3 * t], b = m_tri[3 * t + 1], c = m_tri[3 * t + 2];
            const float d0 = cross(b - a, q - a), d1 = cross(c - b, q - b),
                        d2 = cross(a - c, q - c);
            const bool neg = d0 < 0.f || d1 < 0.f || d2 < 0.f;
            const bool pos = d0 > 0.f || d1 > 0.f || d2 > 0.f;
            if (!(neg && pos)) return true;
        }
        return false;
    }

  private:
    static float cross(glm::vec2 u, glm::vec2 v) { return u.x * v.y - u.y * v.x; }
    int cellOf(float v, int axis) const {
        return std::clamp(int((v - m_lo[axis]) / m_cell[axis]), 0, m_n - 1);
    }
    const std::vector<glm::vec2> &m_tri;
    glm::vec2 m_lo{0.f}, m_hi{0.f}, m_cell{1.f};
    int m_n = 0;
    std::vector<std::vector<std::uint32_t>> m_buckets;
};

/// What one sample ray meets: the slab point whose value colours it (NaN: a slab with no
/// value there, drawn grey), and its brightness; shade < 0 = nothing (background).
struct SlabHit {
    glm::vec3 p{0.f};
    float shade = -1.f;
};

/// The geometry of the slabs: which points they cover and where their colour is sampled.
struct Slabs {
    const Volume &vol;
    const GridGeometry &g;
    const ExplodedView &view;
    Footprint footprint;
    float E;

    Slabs(const Volume &v, const ExplodedView &ev)
        : vol(v), g(v.grid()), view(ev), footprint(ev.outline), E(v.exaggeration()) {}

    /// Column depth at (x, y); inside the outline over a land cell, the nearest water
    /// column's (its centre in `at`).
    float columnDepth(float x, float y, glm::vec2 &at) const {
        at = glm::vec2(x, y);
        const float h = vol.depthAt(x, y);
        if (h > 0.f || footprint.empty()) return h;
        const int ci = int(std::lround((x - g.x0) / g.dx)),
                  cj = int(std::lround((y - g.y0) / g.dy));
        float best = INFINITY, depth = NAN;
        for (int j = cj - 1; j <= cj + 1; ++j)
            for (int i = ci - 1; i <= ci + 1; ++i) {
                if (i < 0 || j < 0 || i >= g.nx || j >= g.ny) continue;
                const float d = g.depth[g.columnIndex(i, j)];
                if (!(d > 0.f)) continue;
                const glm::vec2 c(g.x0 + float(i) * g.dx, g.y0 + float(j) * g.dy);
                const float r = glm::dot(c - at, c - at);
                if (r < best) {
                    best = r;
                    depth = d;
                    at = c;
                }
            }
        return depth;
    }
    bool holds(int k, float x, float y) const {
        if (!footprint.empty() && !footprint.contains(x, y)) return false;
        glm::vec2 at;
        const float d = layerCentre(g, k, columnDepth(x, y, at));
        return d == d;
    }
    /// The point whose value colours slab k at (x, y).
    glm::vec3 samplePoint(int k, float x, float y) const {
        glm::vec2 at;
        const float d = layerCentre(g, k, columnDepth(x, y, at));
        return glm::vec3(at.x, at.y, -d * E);
    }
};

SlabHit traceSlabs(const Slabs &slabs, const CameraRays &rays, const Camera &camera,
                   const glm::vec3 &sun, float px, float py) {
    const ExplodedView &view = slabs.view;
    const float thick = view.thickness();
    glm::vec3 o, d;
    rays.ray(px, py, o, d);
    const float footprint = camera.orthographic ? rays.pixelSize() : 0.f;
    float best = INFINITY;
    SlabHit hit;
    for (int k = 0; k < slabs.g.nk; ++k) {
        if (std::abs(d.z) < 1e-12f) break;
        const float zTop = view.sheetZ(k);
        // The top face (seen from above) or the bottom face (from below)
        const float zFace = d.z < 0.f ? zTop : zTop - thick;
        const float t = (zFace - o.z) / d.z;
        if (!(t > 0.f) || !(t < best)) continue;
        const glm::vec3 p = o + t * d;
        if (slabs.holds(k, p.x, p.y)) {
            const float w = 1.25f * (camera.orthographic ? footprint : t * rays.pixelAngle());
            const glm::vec3 nrm(0.f, 0.f, d.z < 0.f ? 1.f : -1.f);
            float shade = 0.84f + 0.16f * std::max(0.f, glm::dot(nrm, sun));
            const bool rim = !slabs.holds(k, p.x + w, p.y) || !slabs.holds(k, p.x - w, p.y) ||
                             !slabs.holds(k, p.x, p.y + w) || !slabs.holds(k, p.x, p.y - w);
            if (rim) shade *= 0.3f;
            best = t;
            hit.p = slabs.samplePoint(k, p.x, p.y);
            hit.shade = shade;
            continue;
        }
        // Missed the face: the ray may still cross the slab's side, when it meets the other
        // face inside the layer's outline
        const float zOther = d.z < 0.f ? zTop - thick : zTop;
        const float t2 = (zOther - o.z) / d.z;
        if (!(t2 > 0.f) || !(t2 < best)) continue;
        const glm::vec3 q = o + t2 * d;
        if (slabs.holds(k, q.x, q.y)) {
            best = t;
            hit.p = slabs.samplePoint(k, q.x, q.y);
            hit.shade = 0.5f;
        }
    }
    return hit;
}

struct ExplodedKey {
    Camera camera;
    int width = 0, height = 0, spp = 0;
    glm::vec3 sun{0.f};
    float spacing = 0.f;
    std::vector<glm::vec2> outline;
    std::uint64_t volumeGeometry = 0;
};

bool sameKey(const ExplodedKey &a, const ExplodedKey &b) {
    const Camera &c = a.camera, &d = b.camera;
    return c.position == d.position && c.target == d.target && c.up == d.up &&
           c.fovDegrees == d.fovDegrees && c.orthographic == d.orthographic &&
           c.orthoHeight == d.orthoHeight && a.width == b.width && a.height == b.height &&
           a.spp == b.spp && a.sun == b.sun && a.spacing == b.spacing && a.outline == b.outline &&
           a.volumeGeometry == b.volumeGeometry;
}

}  // namespace

struct ExplodedCache::Impl {
    bool valid = false;
    ExplodedKey key;
    std::vector<SlabHit> hits;  // n * n per pixel, row by row
};

ExplodedCache::ExplodedCache() : m_impl(std::make_unique<Impl>()) {}
ExplodedCache::~ExplodedCache() = default;
ExplodedCache::ExplodedCache(ExplodedCache &&) noexcept = default;
ExplodedCache &ExplodedCache::operator=(ExplodedCache &&) noexcept = default;
bool ExplodedCache::valid() const { return m_impl->valid; }
void ExplodedCache::clear() {
    m_impl->valid = false;
    m_impl->hits.clear();
}
std::size_t ExplodedCache::memoryBytes() const { return m_impl->hits.capacity() * sizeof(SlabHit); }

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
                           const RenderSettings &s, const ExplodedView &view, RenderStats *stats,
                           ExplodedCache *cache) {
    const auto t0 = Clock::now();
    if (s.width < 1 || s.height < 1 || s.width > kMaxImageSide || s.height > kMaxImageSide)
        throw Error("render: image size must be 1.." + std::to_string(kMaxImageSide) +
                    " pixels each way, found " + std::to_string(s.width) + "x" +
                    std::to_string(s.height));
    if (!(view.spacing > 0.f) || !std::isfinite(view.spacing))
        throw Error("render.exploded: the slab spacing must be positive");
    if (!vol.hasValues()) throw Error("render: the volume has no values (setValues not called)");
    const CameraRays rays(camera, s.width, s.height);
    const glm::vec3 sun = glm::length(s.sunDirection) > 0.f ? glm::normalize(s.sunDirection)
                                                            : glm::vec3(0.f, 0.f, 1.f);
    const int n = std::max(1, int(std::lround(std::sqrt(float(std::max(1, s.spp))))));
    const std::size_t perPixel = std::size_t(n) * std::size_t(n);

    auto background = [&](int py) {
        if (s.transparentBackground) return glm::vec4(0.f);
        const float u = s.height > 1 ? float(py) / float(s.height - 1) : 0.f;
        return glm::vec4((1.f - u) * s.backgroundTop + u * s.backgroundBottom, 1.f);
    };
    auto colourOf = [&](const SlabHit &h) {
        const float v = h.p.z == h.p.z ? vol.sample(h.p) : NAN;
        if (v != v || tf.coloursLinear.empty()) return glm::vec3(0.45f);
        return tf.coloursLinear[std::size_t(tf.colourIndex(tf.normalise(v)))];
    };
    std::unique_ptr<Slabs> slabsPtr;  // built only when a frame traces (not from the cache)
    auto traceRow = [&](int py, SlabHit *h) {
        const Slabs &slabs = *slabsPtr;
        for (int px = 0; px < s.width; ++px)
            for (int sy = 0; sy < n; ++sy)
                for (int sx = 0; sx < n; ++sx)
                    *h++ = traceSlabs(slabs, rays, camera, sun,
                                      float(px) + (float(sx) + 0.5f) / float(n),
                                      float(py) + (float(sy) + 0.5f) / float(n));
    };
    Framebuffer fb(s.width, s.height);
    std::atomic<std::uint64_t> hits{0};
    auto shadeRow = [&](int py, const SlabHit *h) {
        const glm::vec4 bg = background(py);
        std::uint64_t rowHits = 0;
        for (int px = 0; px < s.width; ++px) {
            glm::vec4 sum(0.f);
            for (std::size_t k = 0; k < perPixel; ++k, ++h) {
                if (h->shade < 0.f) {
                    sum += bg;
                    continue;
                }
                ++rowHits;
                sum += glm::vec4(h->shade * colourOf(*h), 1.f);
            }
            fb.at(px, py) = sum / float(perPixel);
        }
        hits += rowHits;
    };
    const std::size_t rowSize = std::size_t(s.width) * perPixel;

    // The camera-fixed part, each sample's slab hit: kept in the cache when one is given
    // (reused when nothing it depends on changed), else traced and shaded row by row
    bool reuse = false;
    auto t1 = t0;
    if (cache) {
        ExplodedCache::Impl &c = cache->impl();
        ExplodedKey key;
        key.camera = camera;
        key.width = s.width;
        key.height = s.height;
        key.spp = n;
        key.sun = sun;
        key.spacing = view.spacing;
        key.outline = view.outline;
        key.volumeGeometry = vol.geometryId();
        reuse = c.valid && sameKey(c.key, key);
        if (!reuse) {
            slabsPtr = std::make_unique<Slabs>(vol, view);
            c.valid = false;
            c.key = std::move(key);
            c.hits.assign(rowSize * std::size_t(s.height), SlabHit{});
            tbb::parallel_for(0, s.height, [&](int py) { traceRow(py, &c.hits[py * rowSize]); });
            c.valid = true;
        }
        t1 = Clock::now();
        tbb::parallel_for(0, s.height, [&](int py) { shadeRow(py, &c.hits[py * rowSize]); });
    } else {
        slabsPtr = std::make_unique<Slabs>(vol, view);
        tbb::parallel_for(0, s.height, [&](int py) {
            std::vector<SlabHit> row(rowSize);
            traceRow(py, row.data());
            shadeRow(py, row.data());
        });
    }
    if (stats) {
        RenderStats st;
        st.rays = std::uint64_t(s.width) * std::uint64_t(s.height) * perPixel;
        st.raysInWater = hits;
        st.samples = hits;  // one value look-up per sample ray that meets a slab
        // With a cache: the slab tracing (intervals) and the colour look-ups (march) apart
        if (cache) {
            st.intervalMs = std::chrono::duration<double, std::milli>(t1 - t0).count();
            st.marchMs = std::chrono::duration<double, std::milli>(Clock::now() - t1).count();
        }
        st.cachedRays = reuse;
        st.threads = tbb::this_task_arena::max_concurrency();
        st.simdTarget = "exploded view (no march)";
        st.totalMs = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        *stats = st;
    }
    return fb;
}

}  // namespace lakecast
