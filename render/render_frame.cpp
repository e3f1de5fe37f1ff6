// render_frame.cpp -- TBB tiles of camera rays: intervals (shell packets or the grid), the
// march, the hybrid surfaces and the background (DESIGN 4).
#include "render/render_frame.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <glm/geometric.hpp>
#include <sstream>

#include "geometry/error.h"
#include "geometry/shell_scene.h"
#include "render/grid_intervals.h"
#include "render/render_limits.h"
#include "render/surface_shading.h"
#include "render/tf_table.h"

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

/// What the ray meets after its last span.
struct SurfaceHit {
    Surface kind = Surface::None;
    float t = 0.f;
};

/// Turns a ray's water intervals into march spans (clipped to the grid box and, when
/// set, the clip box) and the opaque surface that ends them. Returns false if the ray
/// meets nothing. The spans keep the ray's one global sample grid (tGrid = box entry).
bool prepareMarchRay(const Ray &ray, const RayIntervals &ri, const Bounds3 &box,
                     const RenderSettings &s, const glm::vec3 &waterColour, float jitter,
                     detail::MarchRay &mr, SurfaceHit &hit) {
    if (ri.count == 0) return false;
    float c0 = ray.tMin, c1 = ray.tMax;
    if (s.clip && !s.clipBox.intersect(ray.o, ray.d, ray.tMin, ray.tMax, c0, c1)) return false;
    mr = detail::MarchRay{};
    hit = SurfaceHit{};
    mr.o = ray.o;
    mr.d = ray.d;
    mr.jitter = jitter;
    float tb0 = 0.f, tb1 = 0.f;
    const bool inBox = box.intersect(ray.o, ray.d, ray.tMin, ray.tMax, tb0, tb1);
    mr.tGrid = inBox ? tb0 : 0.f;
    for (int k = 0; k < ri.count; ++k) {
        const Interval &iv = ri.iv[k];
        if (iv.t1 < c0) continue;  // removed by the cut
        if (iv.t0 > c1) break;
        if (k == 0 && s.drawWaterSurface && iv.enter == Surface::WaterSurface && iv.t0 >= c0) {
            mr.c = s.waterSurfaceAlpha * waterColour;
            mr.a = s.waterSurfaceAlpha;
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

/// The rays of one tile that reach the water (or a surface), ready to march.
struct WetRays {
    std::vector<detail::MarchRay> march;
    std::vector<SurfaceHit> hits;
    std::vector<int> pixel;  // sample's pixel index within the tile
    std::uint64_t inWater = 0;
    void clear() {
        march.clear();
        hits.clear();
        pixel.clear();
        inWater = 0;
    }
};

struct TileScratch {
    std::vector<Ray> rays;
    std::vector<RayIntervals> intervals;
    std::vector<float> jitter;
    std::vector<int> pixelOf;  // pixel index within the tile per ray
    std::vector<detail::MarchResult> results;
    WetRays wet;  // used when there is no cache
    double intervalMs = 0, marchMs = 0;
    std::uint64_t rays_ = 0, raysInWater = 0, samples = 0;
};

/// Everything the cached rays depend on.
struct CacheKey {
    Camera camera;
    int width = 0, height = 0, spp = 0, tileSize = 0;
    std::uint32_t seed = 0;
    bool jitter = false, drawWaterSurface = false;
    float waterSurfaceAlpha = 0.f;
    Bounds3 bounds;
    float exaggeration = 0.f;
    const ShellScene *shell = nullptr;
    bool clip = false;
    Bounds3 clipBox;
};

bool sameKey(const CacheKey &a, const CacheKey &b) {
    const Camera &c = a.camera, &d = b.camera;
    return c.position == d.position && c.target == d.target && c.up == d.up &&
           c.fovDegrees == d.fovDegrees && c.orthographic == d.orthographic &&
           c.orthoHeight == d.orthoHeight && a.width == b.width && a.height == b.height &&
           a.spp == b.spp && a.tileSize == b.tileSize && a.seed == b.seed && a.jitter == b.jitter &&
           a.drawWaterSurface == b.drawWaterSurface && a.waterSurfaceAlpha == b.waterSurfaceAlpha &&
           a.bounds.lo == b.bounds.lo && a.bounds.hi == b.bounds.hi &&
           a.exaggeration == b.exaggeration && a.shell == b.shell && a.clip == b.clip &&
           (!a.clip || (a.clipBox.lo == b.clipBox.lo && a.clipBox.hi == b.clipBox.hi));
}

}  // namespace

struct FrameCache::Impl {
    bool valid = false;
    CacheKey key;
    std::vector<WetRays> tiles;
};

FrameCache::FrameCache() : m_impl(std::make_unique<Impl>()) {}
FrameCache::~FrameCache() = default;
FrameCache::FrameCache(FrameCache &&) noexcept = default;
FrameCache &FrameCache::operator=(FrameCache &&) noexcept = default;
bool FrameCache::valid() const { return m_impl->valid; }
void FrameCache::clear() {
    m_impl->valid = false;
    m_impl->tiles.clear();
}
std::size_t FrameCache::memoryBytes() const {
    std::size_t bytes = 0;
    for (const WetRays &w : m_impl->tiles)
        bytes += w.march.capacity() * sizeof(detail::MarchRay) +
                 w.hits.capacity() * sizeof(SurfaceHit) + w.pixel.capacity() * sizeof(int);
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

Framebuffer renderFrame(const Volume &volume, const TfTable &tf, const ShellScene *shell,
                        const Camera &camera, const RenderSettings &s, RenderStats *stats,
                        FrameCache *cache) {
    const auto tStart = Clock::now();
    // Validate the settings
    if (s.width < 1 || s.height < 1 || s.width > kMaxImageSide || s.height > kMaxImageSide)
        throw Error("render: image size must be 1.." + std::to_string(kMaxImageSide) +
                    " pixels each way, found " + std::to_string(s.width) + "x" +
                    std::to_string(s.height));
    if (s.spp < 1 || s.spp > kMaxSpp)
        throw Error("render: spp must be 1.." + std::to_string(kMaxSpp) + ", found " +
                    std::to_string(s.spp));
    if (!(s.stepFactor > 0.f) || !std::isfinite(s.stepFactor))
        throw Error("render: step factor must be positive, found " + std::to_string(s.stepFactor));
    if (s.tileSize < 1 || s.tileSize > 256)
        throw Error("render: tile size must be 1..256, found " + std::to_string(s.tileSize));
    if (!volume.hasValues()) throw Error("render: the volume has no values (setValues not called)");

    const detail::PreparedTf prepared(tf);
    const detail::TfView &tfv = prepared.view();
    const detail::VolumeView &vol = volume.view();
    detail::MarchParams mp;
    mp.dt = s.stepFactor * volume.smallestSpacing();
    mp.earlyExit = s.earlyExit;
    mp.shading = s.shading;
    mp.gradH[0] = 0.5f * volume.grid().dx;
    mp.gradH[1] = 0.5f * volume.grid().dy;
    mp.gradH[2] = 0.5f * volume.verticalSpacing();
    const bool simd = s.marcher == RenderSettings::Marcher::Simd;

    const CameraRays cam(camera, s.width, s.height);
    const Bounds3 box = volume.renderBounds();
    const int tile = s.tileSize;
    const int tilesX = (s.width + tile - 1) / tile, tilesY = (s.height + tile - 1) / tile;
    const int sx = int(std::ceil(std::sqrt(float(s.spp))));
    const int sy = (s.spp + sx - 1) / sx;
    const glm::vec3 waterColour = waterSurfaceColour();

    // The camera-fixed part: reuse the cache when nothing it depends on changed
    CacheKey key;
    key.camera = camera;
    key.width = s.width;
    key.height = s.height;
    key.spp = s.spp;
    key.tileSize = s.tileSize;
    key.seed = s.seed;
    key.jitter = s.jitter;
    key.drawWaterSurface = s.drawWaterSurface;
    key.waterSurfaceAlpha = s.waterSurfaceAlpha;
    key.bounds = box;
    key.clip = s.clip;
    key.clipBox = s.clipBox;
    key.exaggeration = volume.exaggeration();
    key.shell = shell;
    FrameCache::Impl *cached = cache ? &cache->impl() : nullptr;
    const bool reuse = cached && cached->valid && sameKey(cached->key, key);
    if (cached && !reuse) {
        cached->valid = false;
        cached->key = key;
        cached->tiles.assign(std::size_t(tilesX) * tilesY, WetRays{});
    }

    // The screen rectangle that can see anything: the projected corners of the grid box
    // and the shell's bounds. Tiles outside it are background only (cullTiles).
    bool cull = s.cullTiles;
    float sx0 = 1e30f, sy0 = 1e30f, sx1 = -1e30f, sy1 = -1e30f;
    if (cull) {
        Bounds3 seen = box;
        if (shell) {
            seen.lo = glm::min(seen.lo, shell->boundsMin());
            seen.hi = glm::max(seen.hi, shell->boundsMax());
        }
        for (int c = 0; c < 8 && cull; ++c) {
            const glm::vec3 p((c & 1) ? seen.hi.x : seen.lo.x, (c & 2) ? seen.hi.y : seen.lo.y,
                              (c & 4) ? seen.hi.z : seen.lo.z);
            float px, py;
            if (!cam.project(p, px, py)) cull = false;  // a corner behind the camera
            sx0 = std::min(sx0, px);
            sy0 = std::min(sy0, py);
            sx1 = std::max(sx1, px);
            sy1 = std::max(sy1, py);
        }
        const float margin = 2.f;
        sx0 -= margin;
        sy0 -= margin;
        sx1 += margin;
        sy1 += margin;
    }

    Framebuffer fb(s.width, s.height);
    tbb::enumerable_thread_specific<TileScratch> scratch;

    tbb::parallel_for(0, tilesX * tilesY, [&](int tileIndex) {
        TileScratch &ts = scratch.local();
        const int tx0 = (tileIndex % tilesX) * tile, ty0 = (tileIndex / tilesX) * tile;
        const int tx1 = std::min(tx0 + tile, s.width), ty1 = std::min(ty0 + tile, s.height);
        const int tw = tx1 - tx0;
        const int count = tw * (ty1 - ty0) * s.spp;
        WetRays &wet = cached ? cached->tiles[tileIndex] : ts.wet;
        const bool culled =
            cull && (float(tx1) < sx0 || float(tx0) > sx1 || float(ty1) < sy0 || float(ty0) > sy1);
        if (culled) wet.clear();
        if (!reuse && !culled) {
            wet.clear();
            if (int(ts.rays.size()) < count) {
                ts.rays.resize(count);
                ts.intervals.resize(count);
                ts.jitter.resize(count);
                ts.pixelOf.resize(count);
            }

            // Generate the tile's camera rays (stratified sub-pixel positions)
            int r = 0;
            for (int y = ty0; y < ty1; ++y)
                for (int x = tx0; x < tx1; ++x) {
                    const std::uint32_t pixel = std::uint32_t(y) * std::uint32_t(s.width) + x;
                    for (int k = 0; k < s.spp; ++k, ++r) {
                        float px = float(x) + 0.5f, py = float(y) + 0.5f;
                        if (s.spp > 1) {
                            px = float(x) + (float(k % sx) + random01(s.seed, pixel, k, 0)) / sx;
                            py = float(y) + (float(k / sx) + random01(s.seed, pixel, k, 1)) / sy;
                        }
                        Ray &ray = ts.rays[r];
                        cam.ray(px, py, ray.o, ray.d);
                        ray.tMin = 0.f;
                        ray.tMax = 1e30f;
                        ts.pixelOf[r] = (y - ty0) * tw + (x - tx0);
                        ts.jitter[r] = s.jitter ? random01(s.seed, pixel, k, 2) : 0.5f;
                    }
                }

            // Water intervals: the shell (one packet query per tile) or the grid's columns
            const auto t0 = Clock::now();
            if (shell) {
                shell->intervals(ts.rays.data(), count, ts.intervals.data());
            } else {
                for (int i = 0; i < count; ++i) gridIntervals(volume, ts.rays[i], ts.intervals[i]);
            }
            ts.intervalMs += msSince(t0);

            // Clip to the grid box, stop at the first opaque surface, add the water surface;
            // keep only the rays that meet something
            for (int i = 0; i < count; ++i) {
                detail::MarchRay mr;
                SurfaceHit hit;
                if (!prepareMarchRay(ts.rays[i], ts.intervals[i], box, s, waterColour, ts.jitter[i],
                                     mr, hit))
                    continue;
                wet.march.push_back(mr);
                wet.hits.push_back(hit);
                wet.pixel.push_back(ts.pixelOf[i]);
                ++wet.inWater;
            }
        }
        ts.rays_ += std::uint64_t(count);
        ts.raysInWater += wet.inWater;

        // March the wet rays
        const int nWet = int(wet.march.size());
        if (int(ts.results.size()) < nWet) ts.results.resize(nWet);
        const auto t1 = Clock::now();
        if (simd)
            detail::marchSimd(vol, tfv, mp, wet.march.data(), nWet, ts.results.data());
        else
            detail::marchScalar(vol, tfv, mp, wet.march.data(), nWet, ts.results.data());
        ts.marchMs += msSince(t1);

        // Background everywhere, then each wet sample replaces one background sample
        auto background = [&](int py) {
            if (s.transparentBackground) return glm::vec4(0.f);
            const float u = s.height > 1 ? float(py) / float(s.height - 1) : 0.f;
            return glm::vec4((1.f - u) * s.backgroundTop + u * s.backgroundBottom, 1.f);
        };
        for (int y = ty0; y < ty1; ++y) {
            const glm::vec4 bg = background(y);
            for (int x = tx0; x < tx1; ++x) fb.at(x, y) = bg;
        }
        const float invSpp = 1.f / float(s.spp);
        for (int i = 0; i < nWet; ++i) {
            const detail::MarchResult &res = ts.results[i];
            const SurfaceHit &hit = wet.hits[i];
            const detail::MarchRay &ray = wet.march[i];
            ts.samples += res.samples;
            const int p = wet.pixel[i];
            const int px = tx0 + p % tw, py = ty0 + p / tw;
            const glm::vec4 bg = background(py);
            glm::vec3 c = res.c;
            float a = res.a;
            // The opaque surface behind the volume, else the background
            if (hit.kind == Surface::Bed && s.drawBed) {
                const glm::vec3 pBed = ray.o + hit.t * ray.d;
                const float footprint =
                    camera.orthographic ? cam.pixelSize() : hit.t * cam.pixelAngle();
                c += (1.f - a) * shadeBed(volume, s, pBed, footprint);
                a = 1.f;
            } else if (hit.kind == Surface::Wall && s.drawWalls) {
                c += (1.f - a) * shadeWall(s, ray.d);
                a = 1.f;
            } else {
                c += (1.f - a) * glm::vec3(bg);
                a += (1.f - a) * bg.a;
            }
            fb.at(px, py) += invSpp * (glm::vec4(c, a) - bg);
        }
    });
    if (cached) cached->valid = true;

    if (stats) {
        RenderStats st;
        for (const TileScratch &ts : scratch) {
            st.intervalMs += ts.intervalMs;
            st.marchMs += ts.marchMs;
            st.rays += ts.rays_;
            st.raysInWater += ts.raysInWater;
            st.samples += ts.samples;
        }
        st.threads = tbb::this_task_arena::max_concurrency();
        st.simdTarget = simd ? simdTargetName() : std::string("scalar");
        st.cachedRays = reuse;
        st.totalMs = msSince(tStart);
        *stats = st;
    }
    return fb;
}

std::string tracePixel(const Volume &volume, const TfTable &tf, const ShellScene *shell,
                       const Camera &camera, const RenderSettings &s, int x, int y) {
    if (x < 0 || y < 0 || x >= s.width || y >= s.height)
        throw Error("pixel " + std::to_string(x) + "," + std::to_string(y) + ": outside the " +
                    std::to_string(s.width) + "x" + std::to_string(s.height) + " image");
    std::ostringstream os;
    const CameraRays cam(camera, s.width, s.height);
    const std::uint32_t pixel = std::uint32_t(y) * std::uint32_t(s.width) + x;
    const int sx = int(std::ceil(std::sqrt(float(s.spp))));
    const int sy = (s.spp + sx - 1) / sx;
    float px = float(x) + 0.5f, py = float(y) + 0.5f;
    if (s.spp > 1) {
        px = float(x) + random01(s.seed, pixel, 0, 0) / sx;
        py = float(y) + random01(s.seed, pixel, 0, 1) / sy;
    }
    Ray ray;
    cam.ray(px, py, ray.o, ray.d);
    os << "pixel " << x << "," << y << " (sample 0 at " << px << ", " << py << ")\n";
    os << "ray o=(" << ray.o.x << ", " << ray.o.y << ", " << ray.o.z << ") d=(" << ray.d.x << ", "
       << ray.d.y << ", " << ray.d.z << ")\n";
    RayIntervals ri;
    if (shell)
        shell->intervals(ray, ri);
    else
        gridIntervals(volume, ray, ri);
    os << "intervals (" << (shell ? "shell" : "grid") << "): " << ri << "\n";
    const Bounds3 box = volume.renderBounds();
    float tb0 = 0.f, tb1 = 0.f;
    const bool inBox = box.intersect(ray.o, ray.d, ray.tMin, ray.tMax, tb0, tb1);
    os << "grid box: "
       << (inBox ? "[" + std::to_string(tb0) + ", " + std::to_string(tb1) + ")"
                 : std::string("missed"))
       << "\n";
    detail::MarchRay mr;
    SurfaceHit hit;
    prepareMarchRay(ray, ri, box, s, waterSurfaceColour(),
                    s.jitter ? random01(s.seed, pixel, 0, 2) : 0.5f, mr, hit);
    os << "spans:";
    for (int k = 0; k < mr.spanCount; ++k)
        os << " [" << mr.spans[k].t0 << ", " << mr.spans[k].t1 << ")";
    const float dt = s.stepFactor * volume.smallestSpacing();
    os << "\nstep dt=" << dt << " (refLength " << tf.refLength << "), jitter " << mr.jitter << "\n";
    const detail::PreparedTf prepared(tf);
    detail::SampleCursor cursor;
    float t, ds, a = mr.a;
    glm::vec3 c = mr.c;
    int n = 0;
    while (a < s.earlyExit && cursor.next(mr, dt, t, ds)) {
        const glm::vec3 p = ray.o + t * ray.d;
        const float v = volume.sample(p);
        os << "  #" << n++ << " t=" << t << " ds=" << ds << " p=(" << p.x << ", " << p.y << ", "
           << p.z << ")";
        if (v != v) {
            os << " blank\n";
            continue;
        }
        float r, g, b, alpha;
        const float depth = std::max(-p.z / volume.exaggeration(), 0.f);
        detail::classify(prepared.view(), v, depth, r, g, b, alpha);
        const float as = 1.f - std::exp(ds / tf.refLength * std::log(1.f - alpha));
        c += (1.f - a) * as * glm::vec3(r, g, b);
        a += (1.f - a) * as;
        os << " value=" << v << " depth=" << depth << "m alpha=" << alpha << " alpha_s=" << as
           << " A=" << a << "\n";
    }
    os << "surface behind: "
       << (hit.kind == Surface::Bed    ? "bed"
           : hit.kind == Surface::Wall ? "wall"
                                       : "none");
    if (hit.kind != Surface::None) os << " at t=" << hit.t;
    os << "\nvolume colour (premultiplied, linear) = (" << c.r << ", " << c.g << ", " << c.b
       << "), alpha = " << a << " (shading not traced)\n";
    return os.str();
}

}  // namespace lakecast
