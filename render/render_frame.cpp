// render_frame.cpp -- TBB tiles of camera rays: intervals (shell packets or the grid), the
// march, the hybrid surfaces and the background (DESIGN 4).
#include "render/render_frame.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <glm/geometric.hpp>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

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

struct TileScratch {
    std::vector<Ray> rays;
    std::vector<RayIntervals> intervals;
    std::vector<detail::MarchRay> march;
    std::vector<detail::MarchResult> results;
    std::vector<SurfaceHit> surfaces;
    std::vector<int> pixelOf;  // pixel index within the tile per ray
    double intervalMs = 0, marchMs = 0;
    std::uint64_t rays_ = 0, raysInWater = 0, samples = 0;
};

}  // namespace

std::ostream &operator<<(std::ostream &os, const RenderSettings &s) {
    return os << "RenderSettings{" << s.width << "x" << s.height << ", spp=" << s.spp
              << ", seed=" << s.seed << ", step=" << s.stepFactor << ", earlyExit=" << s.earlyExit
              << ", shading=" << s.shading << ", marcher="
              << (s.marcher == RenderSettings::Marcher::Simd ? "simd" : "scalar") << "}";
}

std::ostream &operator<<(std::ostream &os, const RenderStats &s) {
    return os << "RenderStats{total=" << s.totalMs << " ms, intervals=" << s.intervalMs
              << " ms, march=" << s.marchMs << " ms, rays=" << s.rays
              << ", inWater=" << s.raysInWater << ", samples=" << s.samples
              << ", threads=" << s.threads << ", simd=" << s.simdTarget << "}";
}

Framebuffer renderFrame(const Volume &volume, const TfTable &tf, const ShellScene *shell,
                        const Camera &camera, const RenderSettings &s, RenderStats *stats) {
    const auto tStart = Clock::now();
    // Validate the settings
    if (s.width < 1 || s.height < 1 || s.width > 32768 || s.height > 32768)
        throw Error("render: image size must be 1..32768 pixels each way, found " +
                    std::to_string(s.width) + "x" + std::to_string(s.height));
    if (s.spp < 1 || s.spp > 4096)
        throw Error("render: spp must be 1..4096, found " + std::to_string(s.spp));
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

    Framebuffer fb(s.width, s.height);
    tbb::enumerable_thread_specific<TileScratch> scratch;

    tbb::parallel_for(0, tilesX * tilesY, [&](int tileIndex) {
        TileScratch &ts = scratch.local();
        const int tx0 = (tileIndex % tilesX) * tile, ty0 = (tileIndex / tilesX) * tile;
        const int tx1 = std::min(tx0 + tile, s.width), ty1 = std::min(ty0 + tile, s.height);
        const int tw = tx1 - tx0;
        const int count = tw * (ty1 - ty0) * s.spp;
        if (int(ts.rays.size()) < count) {
            const std::size_t cap = std::size_t(tile) * tile * s.spp;
            ts.rays.resize(cap);
            ts.intervals.resize(cap);
            ts.march.resize(cap);
            ts.results.resize(cap);
            ts.surfaces.resize(cap);
            ts.pixelOf.resize(cap);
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
                    ts.march[r].jitter = s.jitter ? random01(s.seed, pixel, k, 2) : 0.5f;
                }
            }

        // Water intervals: the shell (one packet query per tile) or the grid's columns
        auto t0 = Clock::now();
        if (shell) {
            shell->intervals(ts.rays.data(), count, ts.intervals.data());
        } else {
            for (int i = 0; i < count; ++i) gridIntervals(volume, ts.rays[i], ts.intervals[i]);
        }
        ts.intervalMs += msSince(t0);

        // Clip to the grid box, stop at the first opaque surface, add the water surface
        int inWater = 0;
        for (int i = 0; i < count; ++i) {
            const Ray &ray = ts.rays[i];
            const RayIntervals &ri = ts.intervals[i];
            detail::MarchRay &mr = ts.march[i];
            SurfaceHit &hit = ts.surfaces[i];
            mr.o = ray.o;
            mr.d = ray.d;
            mr.spanCount = 0;
            mr.c = glm::vec3(0.f);
            mr.a = 0.f;
            hit = SurfaceHit{};
            float tb0, tb1;
            const bool inBox = box.intersect(ray.o, ray.d, ray.tMin, ray.tMax, tb0, tb1);
            mr.tGrid = inBox ? tb0 : 0.f;
            for (int k = 0; k < ri.count; ++k) {
                const Interval &iv = ri.iv[k];
                if (k == 0 && s.drawWaterSurface && iv.enter == Surface::WaterSurface) {
                    mr.c = s.waterSurfaceAlpha * waterColour;
                    mr.a = s.waterSurfaceAlpha;
                }
                if (inBox) {
                    const float a = std::max(iv.t0, tb0), b = std::min(iv.t1, tb1);
                    if (b > a) mr.spans[mr.spanCount++] = detail::MarchSpan{a, b};
                }
                if (iv.exit == Surface::Bed || iv.exit == Surface::Wall) {
                    hit.kind = iv.exit;
                    hit.t = iv.t1;
                    break;
                }
            }
            if (ri.count > 0) ++inWater;
        }
        ts.rays_ += std::uint64_t(count);
        ts.raysInWater += std::uint64_t(inWater);

        // March
        t0 = Clock::now();
        if (simd) detail::marchSimd(vol, tfv, mp, ts.march.data(), count, ts.results.data());
        else detail::marchScalar(vol, tfv, mp, ts.march.data(), count, ts.results.data());
        ts.marchMs += msSince(t0);

        // Surfaces behind the volume, the background, and the pixel filter
        const float invSpp = 1.f / float(s.spp);
        for (int i = 0; i < count; ++i) {
            const detail::MarchResult &res = ts.results[i];
            const SurfaceHit &hit = ts.surfaces[i];
            const Ray &ray = ts.rays[i];
            ts.samples += res.samples;
            glm::vec3 c = res.c;
            float a = res.a;
            bool opaque = false;
            if (hit.kind == Surface::Bed && s.drawBed) {
                const glm::vec3 p = ray.o + hit.t * ray.d;
                const float footprint = camera.orthographic ? cam.pixelSize() : hit.t * cam.pixelAngle();
                c += (1.f - a) * shadeBed(volume, s, p, footprint);
                opaque = true;
            } else if (hit.kind == Surface::Wall && s.drawWalls) {
                c += (1.f - a) * shadeWall(s, ray.d);
                opaque = true;
            }
            if (opaque) {
                a = 1.f;
            } else if (!s.transparentBackground) {
                const int py = ty0 + ts.pixelOf[i] / tw;
                const float u = s.height > 1 ? float(py) / float(s.height - 1) : 0.f;
                c += (1.f - a) * ((1.f - u) * s.backgroundTop + u * s.backgroundBottom);
                a = 1.f;
            }
            const int p = ts.pixelOf[i];
            fb.at(tx0 + p % tw, ty0 + p / tw) += invSpp * glm::vec4(c, a);
        }
    });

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
        st.totalMs = msSince(tStart);
        *stats = st;
    }
    return fb;
}

}  // namespace lakecast
