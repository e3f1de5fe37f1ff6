// render_frame.cpp -- TBB tiles of camera rays: intervals (shell packets or the grid), the
// march, the hybrid surfaces and the background (DESIGN 4).
#include "render/render_frame.h"
#include "render/render_limits.h"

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
    detail::PreparedTf prepared;
    detail::MarchParams mp;
    CameraRays cam;
    Bounds3 box;
    int tilesX = 0, tilesY = 0;
    int sx = 1, sy = 1;  // spp strata
    glm::vec3 waterColour;
    bool simd = true;

    FrameSetup(const Volume &v, const TfTable &tf, const ShellScene *sh, const Camera &c,
               const RenderSettings &settings)
        : volume(v),
          shell(sh),
          camera(c),
          s(settings),
          prepared(tf),
          cam(c, settings.width, settings.height),
          box(v.renderBounds()),
          waterColour(waterSurfaceColour()) {
        mp.dt = s.stepFactor * v.smallestSpacing();
        mp.earlyExit = s.earlyExit;
        mp.shading = s.shading;
        mp.gradH[0] = 0.5f * v.grid().dx;
        mp.gradH[1] = 0.5f * v.grid().dy;
        mp.gradH[2] = 0.5f * v.verticalSpacing();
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

    glm::vec4 background(int py) const {
        if (s.transparentBackground) return glm::vec4(0.f);
        const float u = s.height > 1 ? float(py) / float(s.height - 1) : 0.f;
        return glm::vec4((1.f - u) * s.backgroundTop + u * s.backgroundBottom, 1.f);
    }
};

// ---------------------------------------------------------------------------------
// Stage 2: cull -- the screen rectangle that can see anything: the projected corners of the
// grid box and the shell's bounds, plus a margin. Tiles outside it are background only.

struct ScreenCull {
    bool active = false;
    float x0 = 0.f, y0 = 0.f, x1 = 0.f, y1 = 0.f;
    bool culled(int tx0, int ty0, int tx1, int ty1) const {
        return active && (float(tx1) < x0 || float(tx0) > x1 || float(ty1) < y0 || float(ty0) > y1);
    }
};

ScreenCull cullRect(const FrameSetup &f) {
    ScreenCull c;
    if (!f.s.cullTiles) return c;
    Bounds3 seen = f.box;
    if (f.shell) {
        seen.lo = glm::min(seen.lo, f.shell->boundsMin());
        seen.hi = glm::max(seen.hi, f.shell->boundsMax());
    }
    c.x0 = c.y0 = 1e30f;
    c.x1 = c.y1 = -1e30f;
    for (int k = 0; k < 8; ++k) {
        const glm::vec3 p((k & 1) ? seen.hi.x : seen.lo.x, (k & 2) ? seen.hi.y : seen.lo.y,
                          (k & 4) ? seen.hi.z : seen.lo.z);
        float px, py;
        if (!f.cam.project(p, px, py)) return ScreenCull{};  // a corner behind the camera
        c.x0 = std::min(c.x0, px);
        c.y0 = std::min(c.y0, py);
        c.x1 = std::max(c.x1, px);
        c.y1 = std::max(c.y1, py);
    }
    const float margin = 2.f;
    c.x0 -= margin;
    c.y0 -= margin;
    c.x1 += margin;
    c.y1 += margin;
    c.active = true;
    return c;
}

// ---------------------------------------------------------------------------------
// Stage 3: generate tile rays

struct TileRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    int width() const { return x1 - x0; }
    int count(int spp) const { return (x1 - x0) * (y1 - y0) * spp; }
};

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
    std::vector<int> pixelOf;  // pixel index within the tile per ray
    std::vector<detail::MarchResult> results;
    double intervalMs = 0, marchMs = 0;
    std::uint64_t rays_ = 0, raysInWater = 0, samples = 0;
};

int generateTileRays(const FrameSetup &f, const TileRect &t, TileScratch &ts) {
    const int count = t.count(f.s.spp);
    if (int(ts.rays.size()) < count) {
        ts.rays.resize(count);
        ts.intervals.resize(count);
        ts.jitter.resize(count);
        ts.pixelOf.resize(count);
    }
    int r = 0;
    for (int y = t.y0; y < t.y1; ++y)
        for (int x = t.x0; x < t.x1; ++x)
            for (int k = 0; k < f.s.spp; ++k, ++r) {
                f.sampleRay(x, y, k, ts.rays[r], ts.jitter[r]);
                ts.pixelOf[r] = (y - t.y0) * t.width() + (x - t.x0);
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
                     const RenderSettings &s, const glm::vec3 &waterColour, float jitter,
                     detail::MarchRay &mr, SurfaceHit &hit) {
    mr = detail::MarchRay{};
    hit = SurfaceHit{};
    mr.o = ray.o;
    mr.d = ray.d;
    mr.jitter = jitter;
    if (ri.count == 0) return false;
    float c0 = ray.tMin, c1 = ray.tMax;
    if (s.clip && !s.clipBox.intersect(ray.o, ray.d, ray.tMin, ray.tMax, c0, c1)) return false;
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

/// The rays of one tile that reach the water (or a surface), ready to march: the output of
/// the prepare stage, and what a FrameCache keeps per tile.
struct WetRays {
    std::vector<detail::MarchRay> march;
    std::vector<SurfaceHit> hits;
    std::vector<int> pixel;  // sample's pixel index within the tile
    void clear() {
        march.clear();
        hits.clear();
        pixel.clear();
    }
};

void intervalsOf(const FrameSetup &f, const Ray *rays, int n, RayIntervals *out) {
    if (f.shell)
        f.shell->intervals(rays, n, out);
    else
        for (int i = 0; i < n; ++i) gridIntervals(f.volume, rays[i], out[i]);
}

void prepareTile(const FrameSetup &f, const TileRect &t, TileScratch &ts, WetRays &wet) {
    wet.clear();
    const int count = generateTileRays(f, t, ts);
    const auto t0 = Clock::now();
    intervalsOf(f, ts.rays.data(), count, ts.intervals.data());
    ts.intervalMs += msSince(t0);
    for (int i = 0; i < count; ++i) {
        detail::MarchRay mr;
        SurfaceHit hit;
        if (!prepareMarchRay(ts.rays[i], ts.intervals[i], f.box, f.s, f.waterColour, ts.jitter[i],
                             mr, hit))
            continue;
        wet.march.push_back(mr);
        wet.hits.push_back(hit);
        wet.pixel.push_back(ts.pixelOf[i]);
    }
}

// ---------------------------------------------------------------------------------
// Stage 5: march

void marchRays(const FrameSetup &f, const detail::MarchRay *rays, int n, detail::MarchResult *out,
               detail::SampleObserver *observer = nullptr) {
    const detail::TfView &tfv = f.prepared.view();
    const detail::VolumeView &vol = f.volume.view();
    if (f.simd && !observer)
        detail::marchSimd(vol, tfv, f.mp, rays, n, out);
    else
        detail::marchScalar(vol, tfv, f.mp, rays, n, out, observer);
}

// ---------------------------------------------------------------------------------
// Stage 6: shade -- the opaque surface behind the volume, else the background.

glm::vec4 shadeSample(const FrameSetup &f, const detail::MarchRay &ray, const SurfaceHit &hit,
                      const detail::MarchResult &res, const glm::vec4 &bg) {
    glm::vec3 c = res.c;
    float a = res.a;
    if (hit.kind == Surface::Bed && f.s.drawBed) {
        const glm::vec3 pBed = ray.o + hit.t * ray.d;
        const float footprint =
            f.camera.orthographic ? f.cam.pixelSize() : hit.t * f.cam.pixelAngle();
        c += (1.f - a) * shadeBed(f.volume, f.s, pBed, footprint);
        a = 1.f;
    } else if (hit.kind == Surface::Wall && f.s.drawWalls) {
        c += (1.f - a) * shadeWall(f.s, ray.d);
        a = 1.f;
    } else {
        c += (1.f - a) * glm::vec3(bg);
        a += (1.f - a) * bg.a;
    }
    return glm::vec4(c, a);
}

void shadeTile(const FrameSetup &f, const TileRect &t, const WetRays &wet,
               const detail::MarchResult *results, Framebuffer &fb, TileScratch &ts) {
    for (int y = t.y0; y < t.y1; ++y) {
        const glm::vec4 bg = f.background(y);
        for (int x = t.x0; x < t.x1; ++x) fb.at(x, y) = bg;
    }
    // Each wet sample replaces one background sample of its pixel
    const float invSpp = 1.f / float(f.s.spp);
    const int tw = t.width();
    for (std::size_t i = 0; i < wet.march.size(); ++i) {
        ts.samples += results[i].samples;
        const int p = wet.pixel[i];
        const int px = t.x0 + p % tw, py = t.y0 + p / tw;
        const glm::vec4 bg = f.background(py);
        fb.at(px, py) += invSpp * (shadeSample(f, wet.march[i], wet.hits[i], results[i], bg) - bg);
    }
}

/// Everything the prepare stage's output depends on (the FrameCache key).
struct CacheKey {
    Camera camera;
    int width = 0, height = 0, spp = 0, tileSize = 0;
    std::uint32_t seed = 0;
    bool jitter = false, drawWaterSurface = false;
    float waterSurfaceAlpha = 0.f;
    std::uint64_t volumeGeometry = 0;
    std::uint64_t shell = 0;
    bool clip = false;
    Bounds3 clipBox;
};

CacheKey cacheKey(const FrameSetup &f) {
    CacheKey key;
    key.camera = f.camera;
    key.width = f.s.width;
    key.height = f.s.height;
    key.spp = f.s.spp;
    key.tileSize = f.s.tileSize;
    key.seed = f.s.seed;
    key.jitter = f.s.jitter;
    key.drawWaterSurface = f.s.drawWaterSurface;
    key.waterSurfaceAlpha = f.s.waterSurfaceAlpha;
    key.volumeGeometry = f.volume.geometryId();
    key.shell = f.shell ? f.shell->id() : 0;
    key.clip = f.s.clip;
    key.clipBox = f.s.clipBox;
    return key;
}

bool sameKey(const CacheKey &a, const CacheKey &b) {
    const Camera &c = a.camera, &d = b.camera;
    return c.position == d.position && c.target == d.target && c.up == d.up &&
           c.fovDegrees == d.fovDegrees && c.orthographic == d.orthographic &&
           c.orthoHeight == d.orthoHeight && a.width == b.width && a.height == b.height &&
           a.spp == b.spp && a.tileSize == b.tileSize && a.seed == b.seed && a.jitter == b.jitter &&
           a.drawWaterSurface == b.drawWaterSurface && a.waterSurfaceAlpha == b.waterSurfaceAlpha &&
           a.volumeGeometry == b.volumeGeometry && a.shell == b.shell && a.clip == b.clip &&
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
    }
    const ScreenCull cull = cullRect(f);

    Framebuffer fb(s.width, s.height);
    tbb::enumerable_thread_specific<TileScratch> scratch;
    tbb::enumerable_thread_specific<WetRays> uncached;
    tbb::parallel_for(0, f.tilesX * f.tilesY, [&](int tileIndex) {
        TileScratch &ts = scratch.local();
        const TileRect t = tileRect(f, tileIndex);
        WetRays &wet = cached ? cached->tiles[tileIndex] : uncached.local();
        const bool culled = cull.culled(t.x0, t.y0, t.x1, t.y1);
        if (culled)
            wet.clear();
        else if (!reuse)
            prepareTile(f, t, ts, wet);
        ts.rays_ += std::uint64_t(t.count(s.spp));
        ts.raysInWater += wet.march.size();

        const int nWet = int(wet.march.size());
        if (int(ts.results.size()) < nWet) ts.results.resize(nWet);
        const auto t1 = Clock::now();
        marchRays(f, wet.march.data(), nWet, ts.results.data());
        ts.marchMs += msSince(t1);

        shadeTile(f, t, wet, ts.results.data(), fb, ts);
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
        st.simdTarget = f.simd ? simdTargetName() : std::string("scalar");
        st.cachedRays = reuse;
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
    const bool wet = prepareMarchRay(ray, ri, f.box, s, f.waterColour, jitter, mr, hit);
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
        marchRays(f, &mr, 1, &res, &writer);
        trace.volumeColour = res.c;
        trace.volumeAlpha = res.a;
        trace.samples = res.samples;
        trace.pixel = shadeSample(f, mr, hit, res, bg);
    }
    os << "surface behind: "
       << (hit.kind == Surface::Bed    ? "bed"
           : hit.kind == Surface::Wall ? "wall"
                                       : "none");
    if (hit.kind != Surface::None) os << " at t=" << hit.t;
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
