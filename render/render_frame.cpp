// render_frame.cpp -- TBB tiles of camera rays: intervals (shell packets or the grid), the
// march, the hybrid surfaces and the background (docs/method.md §4).
#include "render/render_frame.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <sstream>

#include "geometry/error.h"
#include "geometry/shell_scene.h"
#include "render/bed_occlusion.h"
#include "render/drape.h"
#include "render/exploded.h"
#include "render/grid_intervals.h"
#include "render/render_limits.h"
#include "render/surface_shading.h"
#include "render/tf_table.h"
#include "render/water_surface.h"

namespace lakecast {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// A 32-bit integer hash (lowbias32), for deterministic per-sample random numbers.
std::uint32_t hash32(std::uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352dU;
    x ^= x >> 15;
    x *= 0x846ca68bU;
    x ^= x >> 16;
    return x;
}

float random01(std::uint32_t seed, std::uint32_t pixel, std::uint32_t sample, std::uint32_t dim) {
    const std::uint32_t h =
        hash32(seed * 0x9e3779b9U ^ hash32(pixel * 4u + dim) ^ hash32(sample + 0x632be5abU * dim));
    return float(h >> 8) * (1.f / 16777216.f);
}

/// What the ray meets after its last span: the opaque surface (drawn) and its shaded colour.
struct SurfaceHit {
    Surface kind = Surface::None;
    float t = 0.f;
    glm::vec3 colour{0.f};  // linear; valid when kind is Bed or Wall
    /// A section surface (curtain, slice, solid cut face; kind is then Wall): its colour is
    /// the TF's at `p` times `shade`, looked up in the shade stage (values change per frame).
    bool section = false;
    glm::vec3 p{0.f}, n{0.f};
    float shade = 1.f;
    /// The ray enters through the water surface drawn with this opacity (0: none): composited
    /// over the rest in the shade stage (waterSurfaceOver).
    float waterAlpha = 0.f;
    /// The volume in front is scaled by this (a curtain: SectionSurfaces::curtainFrontOpacity).
    float frontOpacity = 1.f;
};

/// What the shade stage reads of a SurfaceHit (28 of its 60 bytes), kept per wet ray: a cached
/// frame streams these for every wet ray.
struct ShadeHit {
    glm::vec3 colour{0.f};  // the surface's colour; a section's: its point p
    float shade = 1.f;      // a section's shade
    float waterAlpha = 0.f;
    float frontOpacity = 1.f;
    Surface kind = Surface::None;
    bool section = false;

    ShadeHit() = default;
    explicit ShadeHit(const SurfaceHit &h)
        : colour(h.section ? h.p : h.colour),
          shade(h.shade),
          waterAlpha(h.waterAlpha),
          frontOpacity(h.frontOpacity),
          kind(h.kind),
          section(h.section) {}
};

// ---------------------------------------------------------------------------------
// Stage 1: validate

void validateSettings(const Volume &volume, const RenderSettings &s) {
    if (s.width < 1 || s.height < 1 || s.width > kMaxImageSide || s.height > kMaxImageSide)
        throw Error("render: image size must be 1.." + std::to_string(kMaxImageSide) +
                    " pixels each way, found " + std::to_string(s.width) + "x" +
                    std::to_string(s.height));
    if (s.spp < 1 || s.spp > kMaxSpp)
        throw Error("render: spp must be 1.." + std::to_string(kMaxSpp) + ", found " +
                    std::to_string(s.spp));
    if (s.edgeSamples < 0 || s.edgeSamples > kMaxSpp)
        throw Error("render: edge samples must be 0.." + std::to_string(kMaxSpp) + ", found " +
                    std::to_string(s.edgeSamples));
    if (!(s.stepFactor > 0.f) || !std::isfinite(s.stepFactor))
        throw Error("render: step factor must be positive, found " + std::to_string(s.stepFactor));
    if (s.tileSize < 1 || s.tileSize > 256)
        throw Error("render: tile size must be 1..256, found " + std::to_string(s.tileSize));
    if (!volume.hasValues()) throw Error("render: the volume has no values (setValues not called)");
}

/// Everything a frame derives once from its inputs (shared by renderFrame and tracePixel).
struct FrameSetup {
    const Volume &volume;
    const ShellScene *shell;
    const Camera &camera;
    const RenderSettings &s;
    const TfTable &tf;
    detail::PreparedTf prepared;
    detail::MarchParams mp;
    CameraRays cam;
    Bounds3 box;
    int tilesX = 0, tilesY = 0;
    int sx = 1, sy = 1;  // spp strata
    glm::vec3 waterColour;
    bool simd = true;

    FrameSetup(const Volume &v, const TfTable &table, const ShellScene *sh, const Camera &c,
               const RenderSettings &settings)
        : volume(v),
          shell(sh),
          camera(c),
          s(settings),
          tf(table),
          prepared(table, v.maxDepth()),
          cam(c, settings.width, settings.height),
          box(v.renderBounds()),
          waterColour(waterSurfaceColour()) {
        mp.dt = s.stepFactor * v.smallestSpacing();
        mp.earlyExit = s.earlyExit;
        mp.shading = s.shading;
        mp.reference = s.referenceSampler;
        // Central differences one voxel spacing either side: of the trilinear interpolant
        // that is the trilinear interpolation of the voxels' own central differences (the
        // interpolated, then normalised, voxel gradient), continuous across cell faces with
        // kinks only at the voxel centres (half a spacing: also continuous, kinks at faces and
        // centres; a much shorter difference: one constant gradient per cell, facets).
        mp.gradH[0] = v.grid().dx;
        mp.gradH[1] = v.grid().dy;
        mp.gradH[2] = v.verticalSpacing();
        simd = s.marcher == RenderSettings::Marcher::Simd;
        tilesX = (s.width + s.tileSize - 1) / s.tileSize;
        tilesY = (s.height + s.tileSize - 1) / s.tileSize;
        sx = int(std::ceil(std::sqrt(float(s.spp))));
        sy = (s.spp + sx - 1) / sx;
    }

    /// Camera ray of sample k of pixel (x, y) (stratified jitter for spp > 1) and the
    /// offset of its sample grid.
    void sampleRay(int x, int y, int k, Ray &ray, float &jitter) const {
        const std::uint32_t pixel = std::uint32_t(y) * std::uint32_t(s.width) + x;
        float px = float(x) + 0.5f, py = float(y) + 0.5f;
        if (s.spp > 1) {
            px = float(x) + (float(k % sx) + random01(s.seed, pixel, k, 0)) / sx;
            py = float(y) + (float(k / sx) + random01(s.seed, pixel, k, 1)) / sy;
        }
        cam.ray(px, py, ray.o, ray.d);
        ray.tMin = 0.f;
        ray.tMax = 1e30f;
        jitter = s.jitter ? random01(s.seed, pixel, k, 2) : 0.5f;
    }

    /// Ray of extra sample k of `count` (edge anti-aliasing): stratified over the pixel on
    /// its own strata and random numbers (sample indices after the pixel's spp ones).
    void edgeRay(int x, int y, int k, int count, Ray &ray, float &jitter) const {
        const std::uint32_t pixel = std::uint32_t(y) * std::uint32_t(s.width) + x;
        // ex x ey strata with ex * ey = count: ex the largest divisor <= sqrt(count)
        int ex = int(std::sqrt(float(count)));
        while (count % ex) --ex;
        const int ey = count / ex;
        const std::uint32_t id = std::uint32_t(s.spp + k);
        const float px = float(x) + (float(k % ex) + random01(s.seed, pixel, id, 0)) / ex;
        const float py = float(y) + (float(k / ex) + random01(s.seed, pixel, id, 1)) / ey;
        cam.ray(px, py, ray.o, ray.d);
        ray.tMin = 0.f;
        ray.tMax = 1e30f;
        jitter = s.jitter ? random01(s.seed, pixel, id, 2) : 0.5f;
    }

    glm::vec4 background(int py) const {
        if (s.transparentBackground) return glm::vec4(0.f);
        const float u = s.height > 1 ? float(py) / float(s.height - 1) : 0.f;
        return glm::vec4((1.f - u) * s.backgroundTop + u * s.backgroundBottom, 1.f);
    }
};

// ---------------------------------------------------------------------------------
// Stage 2: cull -- which pixels' rays can meet anything. The shell's triangles (without a
// shell: the grid box's faces) are projected and rasterised conservatively into a mask of
// kBlock x kBlock pixel blocks: a block is set when any triangle's projection, widened by
// kMargin pixels, touches it. A ray that meets the shell crosses one of its triangles, and
// the projection of a triangle in front of a pinhole or orthographic camera is the triangle
// of the projected vertices, so every pixel outside the mask is background and needs no ray.
// The margin absorbs rounding (Embree's robust intersection, sub-pixel sample positions).
// If any vertex is behind the camera, the mask is off (every pixel is traced).

struct Coverage {
    static constexpr int kBlock = 4;
    static constexpr float kMargin = 2.f;
    bool active = false;
    int bw = 0, bh = 0;
    std::vector<std::uint8_t> blocks;
    bool pixel(int x, int y) const {
        return !active || blocks[std::size_t(y / kBlock) * bw + x / kBlock] != 0;
    }
    bool any(int x0, int y0, int x1, int y1) const {  // pixels [x0, x1) x [y0, y1)
        if (!active) return true;
        for (int by = y0 / kBlock; by <= (y1 - 1) / kBlock; ++by)
            for (int bx = x0 / kBlock; bx <= (x1 - 1) / kBlock; ++bx)
                if (blocks[std::size_t(by) * bw + bx]) return true;
        return false;
    }

    /// Marks the blocks a screen triangle (pixels) widened by kMargin can touch.
    void rasterise(const glm::vec2 &p0, const glm::vec2 &p1, const glm::vec2 &p2) {
        const float lo[2] = {std::min({p0.x, p1.x, p2.x}) - kMargin,
                             std::min({p0.y, p1.y, p2.y}) - kMargin};
        const float hi[2] = {std::max({p0.x, p1.x, p2.x}) + kMargin,
                             std::max({p0.y, p1.y, p2.y}) + kMargin};
        const float B = float(kBlock);
        if (!(hi[0] >= 0.f && hi[1] >= 0.f && lo[0] < B * bw && lo[1] < B * bh)) return;
        const int bx0 = std::max(0, int(std::floor(lo[0] / B)));
        const int by0 = std::max(0, int(std::floor(lo[1] / B)));
        const int bx1 = std::min(bw - 1, int(std::floor(hi[0] / B)));
        const int by1 = std::min(bh - 1, int(std::floor(hi[1] / B)));
        // Edge lines with unit inward normals: distance n . (q - a) >= -kMargin inside
        const glm::vec2 v[3] = {p0, p1, p2};
        const float area = (p1.x - p0.x) * (p2.y - p0.y) - (p1.y - p0.y) * (p2.x - p0.x);
        float nx[3], ny[3], c[3];
        int edges = 0;
        for (int e = 0; e < 3; ++e) {
            const glm::vec2 a = v[e], b = v[(e + 1) % 3];
            const float ex = b.x - a.x, ey = b.y - a.y;
            const float len = std::sqrt(ex * ex + ey * ey);
            if (!(len > 1e-6f) || !(std::abs(area) > 1e-6f * len)) continue;  // degenerate
            const float sgn = area > 0.f ? 1.f : -1.f;
            nx[edges] = -ey * sgn / len;
            ny[edges] = ex * sgn / len;
            c[edges] = -(nx[edges] * a.x + ny[edges] * a.y);
            ++edges;
        }
        if (edges < 3) edges = 0;  // a sliver seen edge-on: keep its (widened) box
        const float half = 0.5f * B;
        for (int by = by0; by <= by1; ++by)
            for (int bx = bx0; bx <= bx1; ++bx) {
                std::uint8_t &m = blocks[std::size_t(by) * bw + bx];
                if (m) continue;
                const float cx = (float(bx) + 0.5f) * B, cy = (float(by) + 0.5f) * B;
                bool inside = true;
                for (int e = 0; e < edges && inside; ++e) {
                    const float dist =
                        nx[e] * cx + ny[e] * cy + c[e] + half * (std::abs(nx[e]) + std::abs(ny[e]));
                    inside = dist >= -kMargin;
                }
                if (inside) m = 1;
            }
    }
};

Coverage coverageOf(const FrameSetup &f) {
    Coverage cov;
    if (!f.s.cullTiles) return cov;
    const std::vector<glm::vec3> *verts = nullptr;
    const std::vector<std::uint32_t> *idx = nullptr;
    std::vector<glm::vec3> boxVerts;
    std::vector<std::uint32_t> boxIdx;
    if (f.shell) {
        verts = &f.shell->vertices();
        idx = &f.shell->indices();
    } else {
        for (int k = 0; k < 8; ++k)
            boxVerts.emplace_back((k & 1) ? f.box.hi.x : f.box.lo.x,
                                  (k & 2) ? f.box.hi.y : f.box.lo.y,
                                  (k & 4) ? f.box.hi.z : f.box.lo.z);
        // Two triangles per face (orientation does not matter)
        boxIdx = {0, 1, 3, 0, 3, 2, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                  2, 3, 7, 2, 7, 6, 0, 2, 6, 0, 6, 4, 1, 3, 7, 1, 7, 5};
        verts = &boxVerts;
        idx = &boxIdx;
    }
    std::vector<glm::vec2> screen(verts->size());
    for (std::size_t v = 0; v < verts->size(); ++v) {
        float px, py;
        if (!f.cam.project((*verts)[v], px, py) || !std::isfinite(px) || !std::isfinite(py))
            return cov;  // behind the camera: trace everything
        screen[v] = glm::vec2(px, py);
    }
    cov.bw = (f.s.width + Coverage::kBlock - 1) / Coverage::kBlock;
    cov.bh = (f.s.height + Coverage::kBlock - 1) / Coverage::kBlock;
    cov.blocks.assign(std::size_t(cov.bw) * cov.bh, 0);
    for (std::size_t t = 0; t + 2 < idx->size(); t += 3)
        cov.rasterise(screen[(*idx)[t]], screen[(*idx)[t + 1]], screen[(*idx)[t + 2]]);
    cov.active = true;
    return cov;
}

// ---------------------------------------------------------------------------------
// Stage 3: generate tile rays

struct TileRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    int width() const { return x1 - x0; }
    int count(int spp) const { return (x1 - x0) * (y1 - y0) * spp; }
};

/// A pixel within its tile (tiles are at most 256 pixels wide, RenderSettings::tileSize) as
/// one int: dy * 256 + dx, so that shading finds it without a division.
constexpr int kTileShift = 8;
int tilePixel(int dx, int dy) { return (dy << kTileShift) | dx; }
int tilePixelX(int p) { return p & ((1 << kTileShift) - 1); }
int tilePixelY(int p) { return p >> kTileShift; }

TileRect tileRect(const FrameSetup &f, int tileIndex) {
    TileRect t;
    t.x0 = (tileIndex % f.tilesX) * f.s.tileSize;
    t.y0 = (tileIndex / f.tilesX) * f.s.tileSize;
    t.x1 = std::min(t.x0 + f.s.tileSize, f.s.width);
    t.y1 = std::min(t.y0 + f.s.tileSize, f.s.height);
    return t;
}

/// Per-thread scratch of the tile stages.
struct TileScratch {
    std::vector<Ray> rays;
    std::vector<RayIntervals> intervals;
    std::vector<float> jitter;
    std::vector<int> pixelOf;  // pixel within the tile per ray (tilePixel)
    std::vector<detail::MarchResult> results;
    std::vector<int> wetCount;  // wet samples per pixel of the tile (edge anti-aliasing)
    double intervalMs = 0, marchMs = 0;
    std::uint64_t rays_ = 0, raysInWater = 0, samples = 0, raysOverflowed = 0;

    /// Room for `count` rays with their intervals, jitter and pixel (grows, never shrinks).
    void reserveRays(int count) {
        if (int(rays.size()) >= count) return;
        rays.resize(count);
        intervals.resize(count);
        jitter.resize(count);
        pixelOf.resize(count);
    }
};

int generateTileRays(const FrameSetup &f, const TileRect &t, const Coverage &cov, TileScratch &ts) {
    const int count = t.count(f.s.spp);
    ts.reserveRays(count);
    int r = 0;
    for (int y = t.y0; y < t.y1; ++y)
        for (int x = t.x0; x < t.x1; ++x) {
            if (!cov.pixel(x, y)) continue;
            for (int k = 0; k < f.s.spp; ++k, ++r) {
                f.sampleRay(x, y, k, ts.rays[r], ts.jitter[r]);
                ts.pixelOf[r] = tilePixel(x - t.x0, y - t.y0);
            }
        }
    return r;
}

// ---------------------------------------------------------------------------------
// Stage 4: prepare (the camera-fixed, cacheable part) -- water intervals, march spans and
// the surface behind them, for the rays that meet anything.

/// Turns a ray's water intervals into march spans (clipped to the grid box and, when
/// set, the clip box) and the opaque surface that ends them. Returns false if the ray
/// meets nothing. The spans keep the ray's one global sample grid (tGrid = box entry).
bool prepareMarchRay(const Ray &ray, const RayIntervals &ri, const Bounds3 &box,
                     const RenderSettings &s, float jitter, detail::MarchRay &mr, SurfaceHit &hit) {
    mr = detail::MarchRay{};
    hit = SurfaceHit{};
    mr.o = ray.o;
    mr.d = ray.d;
    mr.jitter = jitter;
    if (ri.count == 0) return false;
    float c0 = ray.tMin, c1 = ray.tMax;
    if (s.clip && !s.clipBox.intersect(ray.o, ray.d, ray.tMin, ray.tMax, c0, c1)) return false;
    if (!s.sections.clipPlanes.empty() &&
        !clipToPlanes(s.sections.clipPlanes, ray.o, ray.d, c0, c1))
        return false;
    float tb0 = 0.f, tb1 = 0.f;
    const bool inBox = box.intersect(ray.o, ray.d, ray.tMin, ray.tMax, tb0, tb1);
    mr.tGrid = inBox ? tb0 : 0.f;
    for (int k = 0; k < ri.count; ++k) {
        const Interval &iv = ri.iv[k];
        if (iv.t1 < c0) continue;  // removed by the cut
        if (iv.t0 > c1) break;
        if (k == 0 && s.drawWaterSurface && iv.enter == Surface::WaterSurface && iv.t0 >= c0) {
            hit.waterAlpha = s.waterSurfaceAlpha;  // composited in the shade stage
        }
        if (inBox) {
            const float a = std::max({iv.t0, tb0, c0}), b = std::min({iv.t1, tb1, c1});
            if (b > a) mr.spans[mr.spanCount++] = detail::MarchSpan{a, b};
        }
        if (iv.t1 > c1) break;  // leaves the section inside the water
        if (iv.exit == Surface::Bed || iv.exit == Surface::Wall) {
            hit.kind = iv.exit;
            hit.t = iv.t1;
            break;
        }
    }
    return true;
}

/// The rays of one tile that reach the water (or a surface), ready to march: the output of
/// the prepare stage, and what a FrameCache keeps per tile.
struct WetRays {
    std::vector<detail::MarchRay> march;
    std::vector<ShadeHit> hits;
    /// Each sample's pixel within the tile (tilePixel); in an EdgeChunk its edge pixel's
    /// index within the chunk.
    std::vector<int> pixel;
    /// Rays that crossed more than RayIntervals::kMaxIntervals water intervals (their last
    /// interval was extended over the rest, so they march through land in between).
    std::uint64_t overflowed = 0;
    /// The SIMD marcher's tasks of `march` (built by the first frame that marches them; kept
    /// with the rays in a FrameCache, so a cached frame skips building them).
    detail::MarchTasks tasks;
    void clear() {
        march.clear();
        hits.clear();
        pixel.clear();
        overflowed = 0;
        tasks.valid = false;
    }
};

/// Section surfaces (render/section_surfaces.h) on a prepared ray: a solid cut face where
/// the ray enters the water through a cut, else the nearest curtain / slice inside its spans;
/// either ends the spans there as an opaque surface.
void applySections(const FrameSetup &f, const Ray &ray, const RayIntervals &ri,
                   detail::MarchRay &mr, SurfaceHit &hit) {
    const SectionSurfaces &sec = f.s.sections;
    if (mr.spanCount == 0) return;
    if (sec.solidCut && (f.s.clip || !sec.clipPlanes.empty())) {
        // Where the kept part starts along the ray, and through which face
        float c0 = ray.tMin, c1 = ray.tMax;
        glm::vec3 n(0.f);
        if (f.s.clip && f.s.clipBox.intersect(ray.o, ray.d, ray.tMin, ray.tMax, c0, c1)) {
            float enter = ray.tMin;
            for (int a = 0; a < 3; ++a) {
                if (ray.d[a] == 0.f) continue;
                const float face = ray.d[a] > 0.f ? f.s.clipBox.lo[a] : f.s.clipBox.hi[a];
                const float t = (face - ray.o[a]) / ray.d[a];
                if (t > enter && std::abs(face) < 1e29f) {
                    enter = t;
                    n = glm::vec3(0.f);
                    n[a] = ray.d[a] > 0.f ? -1.f : 1.f;
                }
            }
        }
        int entry = -1;
        if (clipToPlanes(sec.clipPlanes, ray.o, ray.d, c0, c1, &entry) && entry >= 0)
            n = sec.clipPlanes[std::size_t(entry)].n;
        const float l = glm::length(n);
        bool insideWater = false;
        for (int k = 0; k < ri.count; ++k)
            insideWater = insideWater || (ri.iv[k].t0 < c0 && c0 < ri.iv[k].t1);
        const glm::vec3 p = ray.o + c0 * ray.d;
        if (l > 0.f && c0 > ray.tMin && mr.spans[0].t0 == c0 && insideWater &&
            f.volume.depthAt(p.x, p.y) > 0.f) {
            const float waterAlpha = hit.waterAlpha;
            hit = SurfaceHit{};
            hit.waterAlpha = waterAlpha;
            hit.kind = Surface::Wall;
            hit.section = true;
            hit.t = c0;
            hit.p = p;
            hit.n = n / l;
            mr.spanCount = 0;
            return;
        }
    }
    if (!sec.hasSurfaces()) return;
    float t;
    glm::vec3 n;
    if (!nearestSectionSurface(f.volume, sec, ray.o, ray.d, mr.spans, mr.spanCount, t, n)) return;
    int k = 0;
    while (k < mr.spanCount && mr.spans[k].t1 < t) ++k;
    if (k < mr.spanCount) {
        mr.spans[k].t1 = t;
        mr.spanCount = mr.spans[k].t1 > mr.spans[k].t0 ? k + 1 : k;
    }
    const float waterAlpha = hit.waterAlpha;
    hit = SurfaceHit{};
    hit.waterAlpha = waterAlpha;
    hit.kind = Surface::Wall;
    hit.section = true;
    hit.t = t;
    hit.p = ray.o + t * ray.d;
    hit.n = n;
    if (std::abs(n.z) < 0.5f) hit.frontOpacity = sec.curtainFrontOpacity;  // a curtain
}

void intervalsOf(const FrameSetup &f, const Ray *rays, int n, RayIntervals *out) {
    if (f.shell)
        f.shell->intervals(rays, n, out);
    else
        for (int i = 0; i < n; ++i) gridIntervals(f.volume, rays[i], out[i]);
}

/// The opaque surface behind the volume, shaded (camera-fixed, so part of prepare): the bed
/// (Lambert, tint, contours) or a wall; a surface that is not drawn becomes None.
void shadeSurface(const FrameSetup &f, const detail::MarchRay &ray, SurfaceHit &hit) {
    if (hit.section) {
        const float footprint =
            f.camera.orthographic ? f.cam.pixelSize() : hit.t * f.cam.pixelAngle();
        hit.shade = sectionShade(f.volume, f.s.sections, hit.p, hit.n, f.s.sunDirection, footprint);
    } else if (hit.kind == Surface::Bed && f.s.drawBed) {
        const glm::vec3 pBed = ray.o + hit.t * ray.d;
        const float footprint =
            f.camera.orthographic ? f.cam.pixelSize() : hit.t * f.cam.pixelAngle();
        hit.colour = shadeBed(f.volume, f.s, pBed, footprint);
    } else if (hit.kind == Surface::Wall && f.s.drawWalls) {
        hit.colour = shadeWall(f.s, ray.d);
    } else {
        hit.kind = Surface::None;
    }
}

void prepareTile(const FrameSetup &f, const TileRect &t, const Coverage &cov, TileScratch &ts,
                 WetRays &wet) {
    wet.clear();
    const int count = generateTileRays(f, t, cov, ts);
    ts.rays_ += std::uint64_t(count);
    if (count == 0) return;
    const auto t0 = Clock::now();
    intervalsOf(f, ts.rays.data(), count, ts.intervals.data());
    ts.intervalMs += msSince(t0);
    for (int i = 0; i < count; ++i) {
        if (ts.intervals[i].overflow) ++wet.overflowed;
        detail::MarchRay mr;
        SurfaceHit hit;
        if (!prepareMarchRay(ts.rays[i], ts.intervals[i], f.box, f.s, ts.jitter[i], mr, hit))
            continue;
        applySections(f, ts.rays[i], ts.intervals[i], mr, hit);
        shadeSurface(f, mr, hit);
        wet.march.push_back(mr);
        wet.hits.emplace_back(hit);
        wet.pixel.push_back(ts.pixelOf[i]);
    }
}

// ---------------------------------------------------------------------------------
// Stage 5: march

/// `keep`: the rays' march tasks, kept between frames (a FrameCache), or nullptr.
void marchRays(const FrameSetup &f, const detail::MarchRay *rays, int n, detail::MarchResult *out,
               detail::MarchTasks *keep, detail::SampleObserver *observer = nullptr) {
    const detail::TfView &tfv = f.prepared.view();
    const detail::VolumeView &vol = f.volume.view();
    if (f.simd && !observer)
        detail::marchSimd(vol, tfv, f.mp, rays, n, out, keep);
    else
        detail::marchScalar(vol, tfv, f.mp, rays, n, out, observer);
}

// ---------------------------------------------------------------------------------
// Stage 6: shade -- the opaque surface behind the volume, else the background.

/// The sample's colour over what is behind: `hit` as ShadeHit has it, but a section's
/// colour already looked up (sectionShaded).
glm::vec4 shadeSample(const FrameSetup &f, const ShadeHit &hit, const detail::MarchResult &res,
                      const glm::vec4 &bg) {
    glm::vec3 c = hit.frontOpacity * res.c;
    float a = hit.frontOpacity * res.a;
    if (hit.kind != Surface::None) {
        c += (1.f - a) * hit.colour;
        a = 1.f;
    } else {
        c += (1.f - a) * glm::vec3(bg);
        a += (1.f - a) * bg.a;
    }
    if (hit.waterAlpha > 0.f)
        return waterSurfaceOver(glm::vec4(c, a), hit.waterAlpha, f.waterColour,
                                f.s.waterSurfaceMaxDeltaE);
    return glm::vec4(c, a);
}

/// Bits of what a pixel's samples met, for the edge anti-aliasing.
enum KindBits : std::uint8_t {
    kMetNothing = 1,  // no water: the background
    kMetWater = 2,    // water and no surface behind (e.g. seen through a cut)
    kMetBed = 4,
    kMetWall = 8,
    kMetSection = 16
};

/// A section hit with its colour for this frame's values: the TF's at its point, shaded.
ShadeHit sectionShaded(const FrameSetup &f, const ShadeHit &hit) {
    ShadeHit h = hit;
    h.colour = h.shade * sectionColour(f.volume, f.tf, hit.colour);
    return h;
}

std::uint8_t kindBit(const ShadeHit &h) {
    if (h.section) return kMetSection;
    if (h.kind == Surface::Bed) return kMetBed;
    if (h.kind == Surface::Wall) return kMetWall;
    return kMetWater;
}

/// Records in `kinds` (one byte per image pixel, zero before, or nullptr) what the tile's
/// samples met.
void recordKinds(const FrameSetup &f, const TileRect &t, const WetRays &wet, TileScratch &ts,
                 std::uint8_t *kinds) {
    if (!kinds) return;
    const int tw = t.width();
    ts.wetCount.assign(std::size_t(tw) * (t.y1 - t.y0), 0);
    for (std::size_t i = 0; i < wet.march.size(); ++i) {
        const int dx = tilePixelX(wet.pixel[i]), dy = tilePixelY(wet.pixel[i]);
        ++ts.wetCount[std::size_t(dy) * tw + dx];
        kinds[std::size_t(t.y0 + dy) * f.s.width + t.x0 + dx] |= kindBit(wet.hits[i]);
    }
    for (int dy = 0; dy < t.y1 - t.y0; ++dy) {
        std::uint8_t *row = kinds + std::size_t(t.y0 + dy) * f.s.width + t.x0;
        const int *count = ts.wetCount.data() + std::size_t(dy) * tw;
        for (int dx = 0; dx < tw; ++dx)
            if (count[dx] < f.s.spp) row[dx] |= kMetNothing;
    }
}

/// The tile's pixels: the background plus its wet samples. One pass, row by row: a pixel
/// without wet samples is the row's background; a pixel with some starts from it and each wet
/// sample replaces one background sample (the wet samples are in pixel order, so a pixel's
/// are consecutive), summed in a register and written once.
void shadeTile(const FrameSetup &f, const TileRect &t, const WetRays &wet,
               const detail::MarchResult *results, Framebuffer &fb, TileScratch &ts) {
    const float invSpp = 1.f / float(f.s.spp);
    const std::size_t n = wet.march.size();
    const int w = t.x1 - t.x0;
    std::size_t i = 0;
    std::uint64_t samples = 0;
    for (int dy = 0; dy < t.y1 - t.y0; ++dy) {
        const glm::vec4 bg = f.background(t.y0 + dy);
        glm::vec4 *row = &fb.at(t.x0, t.y0 + dy);
        int x = 0;
        while (i < n && tilePixelY(wet.pixel[i]) == dy) {
            const int pixel = wet.pixel[i], wetX = tilePixelX(pixel);
            for (; x < wetX; ++x) row[x] = bg;
            glm::vec4 sum = bg;
            for (; i < n && wet.pixel[i] == pixel; ++i) {
                samples += results[i].samples;
                const ShadeHit &h = wet.hits[i];
                if (h.section)
                    sum += invSpp * (shadeSample(f, sectionShaded(f, h), results[i], bg) - bg);
                else
                    sum += invSpp * (shadeSample(f, h, results[i], bg) - bg);
            }
            row[x++] = sum;
        }
        for (; x < w; ++x) row[x] = bg;
    }
    ts.samples += samples;
}

// ---------------------------------------------------------------------------------
// Edge anti-aliasing: the pixels whose samples met different things (or met something else
// than a 4-neighbour's did) -- shores against the background, the bed against a wall, a
// section's outline -- get RenderSettings::edgeSamples more samples, traced through the same
// stages, and average them with the first ones. The edge pixels and the prepared extra rays
// are camera-fixed: a FrameCache keeps them (EdgeRays), so a cached frame only marches them.

/// The edge pixels, row by row (bands of rows in parallel, joined in order).
std::vector<int> edgePixelsOf(const FrameSetup &f, const std::vector<std::uint8_t> &kinds) {
    const int w = f.s.width, h = f.s.height;
    constexpr int kBand = 32;  // rows per task
    const int bands = (h + kBand - 1) / kBand;
    std::vector<std::vector<int>> found(static_cast<std::size_t>(bands));
    tbb::parallel_for(0, bands, [&](int b) {
        std::vector<int> &edges = found[std::size_t(b)];
        for (int y = b * kBand; y < std::min(h, (b + 1) * kBand); ++y) {
            const std::uint8_t *row = kinds.data() + std::size_t(y) * w;
            const std::uint8_t *up = y > 0 ? row - w : nullptr;
            const std::uint8_t *down = y + 1 < h ? row + w : nullptr;
            for (int x = 0; x < w; ++x) {
                const std::uint8_t k = row[x];
                bool edge = (k & (k - 1)) != 0;  // more than one kind inside the pixel
                if (!edge && x > 0) edge = row[x - 1] != k;
                if (!edge && x + 1 < w) edge = row[x + 1] != k;
                if (!edge && up) edge = up[x] != k;
                if (!edge && down) edge = down[x] != k;
                if (edge) edges.push_back(y * w + x);
            }
        }
    });
    std::size_t total = 0;
    for (const std::vector<int> &e : found) total += e.size();
    std::vector<int> edges;
    edges.reserve(total);
    for (const std::vector<int> &e : found) edges.insert(edges.end(), e.begin(), e.end());
    return edges;
}

/// The prepared extra rays of one chunk of edge pixels (camera-fixed, kept in a FrameCache):
/// the rays that meet the water or a surface (WetRays, pixel = index within the chunk) and,
/// in ray order (pixel by pixel, sample by sample), whether each one does.
struct EdgeChunk {
    WetRays wet;
    std::vector<std::uint8_t> isWet;
};

/// The edge anti-aliasing of a frame: its edge pixels and their chunks of prepared rays.
struct EdgeRays {
    static constexpr int kChunk = 32;  // pixels per chunk (one task)
    std::vector<int> pixels;           // image pixel indices, row by row
    std::vector<EdgeChunk> chunks;     // filled when kept in a FrameCache
    void clear() {
        pixels.clear();
        chunks.clear();
    }
};

/// Prepare for edge pixels [e0, e1): trace their `extra` rays each, intervals, march spans
/// and the shaded surface behind (as prepareTile does for the first samples).
void prepareEdgeChunk(const FrameSetup &f, const std::vector<int> &edges, std::size_t e0,
                      std::size_t e1, TileScratch &ts, EdgeChunk &chunk) {
    const int extra = f.s.edgeSamples;
    const int count = int(e1 - e0) * extra;
    ts.reserveRays(count);
    int r = 0;
    for (std::size_t e = e0; e < e1; ++e)
        for (int k = 0; k < extra; ++k, ++r) {
            f.edgeRay(edges[e] % f.s.width, edges[e] / f.s.width, k, extra, ts.rays[r],
                      ts.jitter[r]);
            ts.pixelOf[r] = int(e - e0);
        }
    ts.rays_ += std::uint64_t(count);
    const auto t0 = Clock::now();
    intervalsOf(f, ts.rays.data(), count, ts.intervals.data());
    ts.intervalMs += msSince(t0);
    WetRays &wet = chunk.wet;
    wet.clear();
    chunk.isWet.assign(std::size_t(count), 0);
    for (int i = 0; i < count; ++i) {
        detail::MarchRay mr;
        SurfaceHit hit;
        if (!prepareMarchRay(ts.rays[i], ts.intervals[i], f.box, f.s, ts.jitter[i], mr, hit))
            continue;
        chunk.isWet[std::size_t(i)] = 1;
        applySections(f, ts.rays[i], ts.intervals[i], mr, hit);
        shadeSurface(f, mr, hit);
        wet.march.push_back(mr);
        wet.hits.emplace_back(hit);
        wet.pixel.push_back(ts.pixelOf[i]);
    }
}

/// March and shade a prepared chunk of edge pixels [e0, e1) and average their extra samples
/// with the pixels' first ones. Only the wet rays are marched (the marcher's lanes are
/// independent, so a ray's result does not depend on the others in the batch); the sums run
/// in ray order, so a cached frame adds exactly what an uncached one does.
void marchEdgeChunk(const FrameSetup &f, const std::vector<int> &edges, std::size_t e0,
                    std::size_t e1, EdgeChunk &chunk, bool keep, TileScratch &ts, Framebuffer &fb) {
    const int extra = f.s.edgeSamples;
    const float wOld = float(f.s.spp) / float(f.s.spp + extra);
    const float wNew = 1.f / float(f.s.spp + extra);
    WetRays &wet = chunk.wet;
    const int nWet = int(wet.march.size());
    if (int(ts.results.size()) < nWet) ts.results.resize(nWet);
    const auto t1 = Clock::now();
    marchRays(f, wet.march.data(), nWet, ts.results.data(), keep ? &wet.tasks : nullptr);
    ts.marchMs += msSince(t1);
    ts.raysInWater += std::uint64_t(nWet);
    int i = 0, w = 0;
    for (std::size_t e = e0; e < e1; ++e) {
        const int x = edges[e] % f.s.width, y = edges[e] / f.s.width;
        const glm::vec4 bg = f.background(y);
        glm::vec4 sum(0.f);
        for (int k = 0; k < extra; ++k, ++i) {
            if (!chunk.isWet[std::size_t(i)]) {
                sum += bg;
                continue;
            }
            const detail::MarchResult &res = ts.results[std::size_t(w)];
            ts.samples += res.samples;
            const ShadeHit &h = wet.hits[std::size_t(w)];
            ++w;
            sum += shadeSample(f, h.section ? sectionShaded(f, h) : h, res, bg);
        }
        glm::vec4 &px = fb.at(x, y);
        px = wOld * px + wNew * sum;
    }
}

/// Re-samples the edge pixels: prepares their chunks (into `keep` when given, else into
/// per-thread scratch) unless `reuse` (then `keep` holds them from an earlier frame), marches
/// and shades them.
void resampleEdges(const FrameSetup &f, EdgeRays &edges, bool reuse, bool keep, Framebuffer &fb,
                   tbb::enumerable_thread_specific<TileScratch> &scratch) {
    constexpr int kChunk = EdgeRays::kChunk;
    const int chunks = int((edges.pixels.size() + kChunk - 1) / kChunk);
    if (keep && !reuse) edges.chunks.assign(std::size_t(chunks), EdgeChunk{});
    tbb::enumerable_thread_specific<EdgeChunk> local;
    tbb::parallel_for(0, chunks, [&](int c) {
        TileScratch &ts = scratch.local();
        const std::size_t e0 = std::size_t(c) * kChunk;
        const std::size_t e1 = std::min(edges.pixels.size(), e0 + kChunk);
        EdgeChunk &chunk = keep ? edges.chunks[std::size_t(c)] : local.local();
        if (!reuse) prepareEdgeChunk(f, edges.pixels, e0, e1, ts, chunk);
        marchEdgeChunk(f, edges.pixels, e0, e1, chunk, keep, ts, fb);
    });
}

/// Everything the prepare stage's output depends on (the FrameCache key).
struct CacheKey {
    Camera camera;
    int width = 0, height = 0, spp = 0, tileSize = 0, edgeSamples = 0;
    std::uint32_t seed = 0;
    bool jitter = false, drawWaterSurface = false;
    float waterSurfaceAlpha = 0.f;
    std::uint64_t volumeGeometry = 0;
    std::uint64_t shell = 0;
    bool clip = false;
    Bounds3 clipBox;
    // The shaded surfaces are cached too
    bool drawBed = false, drawWalls = false;
    std::vector<glm::vec3> bedTint;
    float contourInterval = 0.f, bedRelief = 1.f;
    glm::vec3 sun{0.f};
    SectionSurfaces sections;
    std::uint64_t drape = 0;  // BedDrape::id(), 0 = none
    std::uint64_t bedOcclusion = 0;  // BedOcclusion::id(), 0 = none (render/bed_occlusion.h)
};

CacheKey cacheKey(const FrameSetup &f) {
    CacheKey key;
    key.camera = f.camera;
    key.width = f.s.width;
    key.height = f.s.height;
    key.spp = f.s.spp;
    key.edgeSamples = f.s.edgeSamples;
    key.tileSize = f.s.tileSize;
    key.seed = f.s.seed;
    key.jitter = f.s.jitter;
    key.drawWaterSurface = f.s.drawWaterSurface;
    key.waterSurfaceAlpha = f.s.waterSurfaceAlpha;
    key.volumeGeometry = f.volume.geometryId();
    key.shell = f.shell ? f.shell->id() : 0;
    key.clip = f.s.clip;
    key.clipBox = f.s.clipBox;
    key.drawBed = f.s.drawBed;
    key.drawWalls = f.s.drawWalls;
    key.bedTint = f.s.bedTintLinear;
    key.contourInterval = f.s.contourInterval;
    key.bedRelief = f.s.bedRelief;
    key.sun = f.s.sunDirection;
    key.sections = f.s.sections;
    key.drape = f.s.drape ? f.s.drape->id() : 0;
    key.bedOcclusion = f.s.bedOcclusion ? f.s.bedOcclusion->id() : 0;
    return key;
}

bool sameKey(const CacheKey &a, const CacheKey &b) {
    const Camera &c = a.camera, &d = b.camera;
    if (a.bedOcclusion != b.bedOcclusion) return false;
    return a.drape == b.drape && c.position == d.position && c.target == d.target && c.up == d.up &&
           c.fovDegrees == d.fovDegrees && c.orthographic == d.orthographic &&
           c.orthoHeight == d.orthoHeight && a.width == b.width && a.height == b.height &&
           a.spp == b.spp && a.edgeSamples == b.edgeSamples && a.tileSize == b.tileSize && a.seed == b.seed && a.jitter == b.jitter &&
           a.drawWaterSurface == b.drawWaterSurface && a.waterSurfaceAlpha == b.waterSurfaceAlpha &&
           a.volumeGeometry == b.volumeGeometry && a.shell == b.shell && a.clip == b.clip &&
           (!a.clip || (a.clipBox.lo == b.clipBox.lo && a.clipBox.hi == b.clipBox.hi)) &&
           a.drawBed == b.drawBed && a.drawWalls == b.drawWalls && a.bedTint == b.bedTint &&
           a.contourInterval == b.contourInterval && a.bedRelief == b.bedRelief && a.sun == b.sun &&
           a.sections == b.sections;
}

}  // namespace

struct FrameCache::Impl {
    bool valid = false;
    CacheKey key;
    std::vector<WetRays> tiles;
    EdgeRays edges;  // the edge anti-aliasing's pixels and extra rays
    ExplodedCache exploded;
};

FrameCache::FrameCache() : m_impl(std::make_unique<Impl>()) {}
FrameCache::~FrameCache() = default;
FrameCache::FrameCache(FrameCache &&) noexcept = default;
FrameCache &FrameCache::operator=(FrameCache &&) noexcept = default;
bool FrameCache::valid() const { return m_impl->valid; }
void FrameCache::clear() {
    m_impl->valid = false;
    m_impl->tiles.clear();
    m_impl->edges.clear();
}
ExplodedCache &FrameCache::exploded() { return m_impl->exploded; }
std::size_t FrameCache::memoryBytes() const {
    std::size_t bytes = m_impl->exploded.memoryBytes();
    const auto wetBytes = [](const WetRays &w) {
        return w.march.capacity() * sizeof(detail::MarchRay) +
               w.hits.capacity() * sizeof(ShadeHit) + w.pixel.capacity() * sizeof(int) +
               w.tasks.memoryBytes();
    };
    for (const WetRays &w : m_impl->tiles) bytes += wetBytes(w);
    bytes += m_impl->edges.pixels.capacity() * sizeof(int);
    for (const EdgeChunk &c : m_impl->edges.chunks) bytes += wetBytes(c.wet) + c.isWet.capacity();
    return bytes;
}

std::ostream &operator<<(std::ostream &os, const RenderSettings &s) {
    return os << "RenderSettings{" << s.width << "x" << s.height << ", spp=" << s.spp
              << ", seed=" << s.seed << ", step=" << s.stepFactor << ", earlyExit=" << s.earlyExit
              << ", shading=" << s.shading
              << ", marcher=" << (s.marcher == RenderSettings::Marcher::Simd ? "simd" : "scalar")
              << "}";
}

std::ostream &operator<<(std::ostream &os, const RenderStats &s) {
    return os << "RenderStats{total=" << s.totalMs << " ms, intervals=" << s.intervalMs
              << " ms, march=" << s.marchMs << " ms, rays=" << s.rays
              << ", inWater=" << s.raysInWater << ", samples=" << s.samples
              << ", threads=" << s.threads << ", simd=" << s.simdTarget << "}";
}

std::string overflowWarning(const RenderStats &s) {
    if (s.raysOverflowed == 0) return "";
    return std::to_string(s.raysOverflowed) + " of " + std::to_string(s.rays) +
           " rays crossed more than " + std::to_string(RayIntervals::kMaxIntervals) +
           " stretches of water (islands, a convoluted shore); their last stretch was extended "
           "over the rest, so those pixels also integrate across the land in between";
}

Framebuffer renderFrame(const Volume &volume, const TfTable &tf, const ShellScene *shell,
                        const Camera &camera, const RenderSettings &s, RenderStats *stats,
                        FrameCache *cache) {
    const auto tStart = Clock::now();
    validateSettings(volume, s);
    const FrameSetup f(volume, tf, shell, camera, s);

    // The camera-fixed part: reuse the cache when nothing it depends on changed
    FrameCache::Impl *cached = cache ? &cache->impl() : nullptr;
    const CacheKey key = cached ? cacheKey(f) : CacheKey{};
    const bool reuse = cached && cached->valid && sameKey(cached->key, key);
    if (cached && !reuse) {
        cached->valid = false;
        cached->key = key;
        cached->tiles.assign(std::size_t(f.tilesX) * f.tilesY, WetRays{});
        cached->edges.clear();
    }
    const Coverage cov = reuse ? Coverage{} : coverageOf(f);

    // Every pixel is written by its tile's shadeTile (background first), on the worker threads
    Framebuffer fb(s.width, s.height, Framebuffer::Unwritten{});
    // What each pixel's samples met (edge anti-aliasing; camera-fixed, so a cached frame
    // reuses the edge pixels found from it)
    std::vector<std::uint8_t> kinds;
    if (s.edgeSamples > 0 && !reuse) kinds.resize(std::size_t(s.width) * s.height);
    tbb::enumerable_thread_specific<TileScratch> scratch;
    tbb::enumerable_thread_specific<WetRays> uncached;
    const std::uint64_t tileCount = std::uint64_t(f.tilesX) * std::uint64_t(f.tilesY);
    std::atomic<std::uint64_t> tilesDone{0};
    tbb::parallel_for(0, f.tilesX * f.tilesY, [&](int tileIndex) {
        TileScratch &ts = scratch.local();
        const TileRect t = tileRect(f, tileIndex);
        WetRays &wet = cached ? cached->tiles[tileIndex] : uncached.local();
        if (!reuse) {
            if (cov.any(t.x0, t.y0, t.x1, t.y1))
                prepareTile(f, t, cov, ts, wet);
            else
                wet.clear();
        }
        ts.raysInWater += wet.march.size();
        ts.raysOverflowed += wet.overflowed;

        const int nWet = int(wet.march.size());
        if (nWet > 0) {
            if (int(ts.results.size()) < nWet) ts.results.resize(nWet);
            const auto t1 = Clock::now();
            marchRays(f, wet.march.data(), nWet, ts.results.data(),
                      cached ? &wet.tasks : nullptr);
            ts.marchMs += msSince(t1);
        }

        shadeTile(f, t, wet, ts.results.data(), fb, ts);
        if (!reuse) recordKinds(f, t, wet, ts, kinds.empty() ? nullptr : kinds.data());
        if (s.progress) s.progress(++tilesDone, tileCount);
    });
    std::uint64_t edgePixels = 0;
    if (s.edgeSamples > 0) {
        EdgeRays uncachedEdges;
        EdgeRays &edges = cached ? cached->edges : uncachedEdges;
        if (!reuse) edges.pixels = edgePixelsOf(f, kinds);
        edgePixels = edges.pixels.size();
        resampleEdges(f, edges, reuse, cached != nullptr, fb, scratch);
    }
    if (cached) cached->valid = true;

    if (stats) {
        RenderStats st;
        for (const TileScratch &ts : scratch) {
            st.intervalMs += ts.intervalMs;
            st.marchMs += ts.marchMs;
            st.rays += ts.rays_;
            st.raysInWater += ts.raysInWater;
            st.samples += ts.samples;
            st.raysOverflowed += ts.raysOverflowed;
        }
        st.threads = tbb::this_task_arena::max_concurrency();
        st.simdTarget = f.simd ? simdTargetName() : std::string("scalar");
        st.cachedRays = reuse;
        st.edgePixels = edgePixels;
        st.totalMs = msSince(tStart);
        *stats = st;
    }
    return fb;
}

namespace {

/// Writes each sample of the traced ray as one line.
class TraceWriter : public detail::SampleObserver {
  public:
    explicit TraceWriter(std::ostream &os) : m_os(os) {}
    void sample(int, const detail::SampleEvent &e) override {
        m_os << "  #" << e.index << " t=" << e.t << " ds=" << e.ds << " p=(" << e.p.x << ", "
             << e.p.y << ", " << e.p.z << ")";
        if (e.value != e.value) {
            m_os << " blank\n";
            return;
        }
        m_os << " value=" << e.value << " depth=" << e.depthM << "m alpha=" << e.alpha
             << " alpha_s=" << e.alphaS << " colour=(" << e.colour.r << ", " << e.colour.g << ", "
             << e.colour.b << ") A=" << e.a << "\n";
    }

  private:
    std::ostream &m_os;
};

}  // namespace

PixelTrace tracePixelDetailed(const Volume &volume, const TfTable &tf, const ShellScene *shell,
                              const Camera &camera, const RenderSettings &s, int x, int y) {
    validateSettings(volume, s);
    if (x < 0 || y < 0 || x >= s.width || y >= s.height)
        throw Error("pixel " + std::to_string(x) + "," + std::to_string(y) + ": outside the " +
                    std::to_string(s.width) + "x" + std::to_string(s.height) + " image");
    const FrameSetup f(volume, tf, shell, camera, s);
    std::ostringstream os;
    os.precision(7);
    Ray ray;
    float jitter;
    f.sampleRay(x, y, 0, ray, jitter);
    os << "pixel " << x << "," << y << " (sample 0 of " << s.spp << ")\n";
    os << "ray o=(" << ray.o.x << ", " << ray.o.y << ", " << ray.o.z << ") d=(" << ray.d.x << ", "
       << ray.d.y << ", " << ray.d.z << ")\n";
    RayIntervals ri;
    intervalsOf(f, &ray, 1, &ri);
    os << "intervals (" << (shell ? "shell" : "grid") << "): " << ri << "\n";
    float tb0 = 0.f, tb1 = 0.f;
    const bool inBox = f.box.intersect(ray.o, ray.d, ray.tMin, ray.tMax, tb0, tb1);
    os << "grid box: "
       << (inBox ? "[" + std::to_string(tb0) + ", " + std::to_string(tb1) + ")"
                 : std::string("missed"))
       << "\n";
    detail::MarchRay mr;
    SurfaceHit hit;
    const bool wet = prepareMarchRay(ray, ri, f.box, s, jitter, mr, hit);
    if (wet) applySections(f, ray, ri, mr, hit);
    const Surface met = hit.kind;
    if (wet) shadeSurface(f, mr, hit);
    os << "spans:";
    for (int k = 0; k < mr.spanCount; ++k)
        os << " [" << mr.spans[k].t0 << ", " << mr.spans[k].t1 << ")";
    os << "\nstep dt=" << f.mp.dt << " (refLength " << tf.refLength << "), jitter " << mr.jitter
       << (s.shading ? ", shading on" : "") << "\n";
    PixelTrace trace;
    const glm::vec4 bg = f.background(y);
    trace.pixel = bg;
    if (wet) {
        // The scalar marcher itself, reporting every sample (shading included)
        TraceWriter writer(os);
        detail::MarchResult res;
        marchRays(f, &mr, 1, &res, nullptr, &writer);
        trace.volumeColour = res.c;
        trace.volumeAlpha = res.a;
        trace.samples = res.samples;
        if (hit.section) hit.colour = hit.shade * sectionColour(f.volume, f.tf, hit.p);
        ShadeHit h(hit);
        h.colour = hit.colour;  // (a section's looked up above)
        trace.pixel = shadeSample(f, h, res, bg);
    }
    os << "surface behind: "
       << (hit.section            ? "section"
           : met == Surface::Bed  ? "bed"
           : met == Surface::Wall ? "wall"
                                  : "none");
    if (met != Surface::None) os << " at t=" << hit.t;
    if (hit.kind != Surface::None)
        os << ", colour (" << hit.colour.r << ", " << hit.colour.g << ", " << hit.colour.b << ")";
    else if (met != Surface::None)
        os << " (not drawn)";
    os << "\nvolume colour (premultiplied, linear) = (" << trace.volumeColour.r << ", "
       << trace.volumeColour.g << ", " << trace.volumeColour.b << "), alpha = " << trace.volumeAlpha
       << "\n";
    os << "pixel (premultiplied, linear RGBA) = (" << trace.pixel.r << ", " << trace.pixel.g << ", "
       << trace.pixel.b << ", " << trace.pixel.a << ")"
       << (s.spp > 1 ? " (this sample; the pixel averages " + std::to_string(s.spp) + ")" : "")
       << "\n";
    trace.text = os.str();
    return trace;
}

std::string tracePixel(const Volume &volume, const TfTable &tf, const ShellScene *shell,
                       const Camera &camera, const RenderSettings &s, int x, int y) {
    return tracePixelDetailed(volume, tf, shell, camera, s, x, y).text;
}

}  // namespace lakecast
