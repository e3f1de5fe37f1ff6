// bench_intervals.cpp -- water-interval queries on the demo shell for the reference camera.
//
// docs/method.md §5 reference view: the demo lake, 1920x1080, camera from the south turned 15 deg
// east, 40 deg up, the grid box filling ~90 % of the width, exaggeration 100. Rays are
// generated per 16x16 tile (as renderFrame does) and queried per tile. Counters:
// rays/s over all pixels; "water_rays" = rays with at least one interval. Variants:
// AllHits (collect-all filter), Walk (closest-hit walking), Plane (z = 0 analytic, only
// bed + walls in Embree), Stop (stopAtOpaque: end at the first bed/wall exit, which is all
// renderFrame uses); Single = one rtcIntersect1 per query, Packet16 = rtcIntersect16.
// "...Grid": the same walk with its queries answered by the triangle grid
// (geometry/triangle_grid.h; Single and Packet16 are then the same code).
// "...Water": only the rays that reach the water (in tile order, 256 per call), close to
// the rays renderFrame's coverage mask lets through (203 k traced, 189 k in the water at
// 1920x1080): rays/s there is the per-traced-ray rate of the interval stage.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <vector>

#include "geometry/embree_device.h"
#include "geometry/shell_scene.h"
#include "render/bounds.h"
#include "render/camera.h"
#include "src/app_paths.h"
#include "src/io/dataset.h"
#include "src/io/lake_shell.h"

namespace lakecast {
namespace {

constexpr int kWidth = 1920, kHeight = 1080, kTile = 16;

struct Fixture {
    LakeShell shell;
    EmbreeDevice device;
    std::vector<Ray> rays;  // tile by tile, row-major inside a tile
    std::vector<int> tileStart;
    std::vector<Ray> waterRays;  // the rays with a water interval (walkPlaneStop), in order
    std::unique_ptr<ShellScene> allHits, walk, walkPlane, walkStop, walkPlaneStop,
        walkPlaneStopGrid;

    Fixture() {
        const Dataset ds = Dataset::open(demoDatasetPath());
        LakeShellOptions opt;
        opt.shorelinePath = demoShorelinePath();
        opt.exaggeration = 100.f;
        shell = buildLakeShellForGrid(ds.grid(), opt);
        const GridGeometry &g = ds.grid();
        Bounds3 box;
        box.lo = glm::vec3(g.x0 - 0.5f * g.dx, g.y0 - 0.5f * g.dy, -g.maxDepth() * 100.f);
        box.hi = glm::vec3(g.x0 + (g.nx - 0.5f) * g.dx, g.y0 + (g.ny - 0.5f) * g.dy, 0.f);
        const Camera cam = namedView("reference", box, float(kWidth) / kHeight);
        const CameraRays cr(cam, kWidth, kHeight);
        for (int ty = 0; ty < kHeight; ty += kTile)
            for (int tx = 0; tx < kWidth; tx += kTile) {
                tileStart.push_back(int(rays.size()));
                for (int y = ty; y < std::min(ty + kTile, kHeight); ++y)
                    for (int x = tx; x < std::min(tx + kTile, kWidth); ++x) {
                        Ray r;
                        cr.ray(x + 0.5f, y + 0.5f, r.o, r.d);
                        rays.push_back(r);
                    }
            }
        tileStart.push_back(int(rays.size()));
        allHits = std::make_unique<ShellScene>(device, shell.mesh,
                                               ShellSceneOptions{IntervalMethod::AllHits, false});
        walk = std::make_unique<ShellScene>(device, shell.mesh,
                                            ShellSceneOptions{IntervalMethod::Walk, false});
        walkPlane = std::make_unique<ShellScene>(device, shell.mesh,
                                                 ShellSceneOptions{IntervalMethod::Walk, true});
        ShellSceneOptions stop{IntervalMethod::Walk, false};
        stop.stopAtOpaque = true;
        walkStop = std::make_unique<ShellScene>(device, shell.mesh, stop);
        stop.analyticSurface = true;
        walkPlaneStop = std::make_unique<ShellScene>(device, shell.mesh, stop);
        stop.triangleGrid = true;
        walkPlaneStopGrid = std::make_unique<ShellScene>(device, shell.mesh, stop);
        {
            std::vector<RayIntervals> iv(rays.size());
            for (std::size_t t = 0; t + 1 < tileStart.size(); ++t)
                walkPlaneStop->intervals(rays.data() + tileStart[t],
                                         tileStart[t + 1] - tileStart[t], iv.data() + tileStart[t]);
            for (std::size_t i = 0; i < rays.size(); ++i)
                if (iv[i].count > 0) waterRays.push_back(rays[i]);
        }
        Bounds3 meshBox{allHits->boundsMin(), allHits->boundsMax()};
        std::size_t inBox = 0;
        for (const Ray &r : rays) {
            float t0, t1;
            inBox += meshBox.intersect(r.o, r.d, r.tMin, r.tMax, t0, t1);
        }
        std::fprintf(stderr,
                     "demo shell: %zu triangles; reference camera %dx%d: %zu rays, %zu meet the "
                     "shell's box, %zu reach the water\n",
                     shell.mesh.triangleCount(), kWidth, kHeight, rays.size(), inBox,
                     waterRays.size());
    }
};

Fixture &fixture() {
    static Fixture f;
    return f;
}

void run(benchmark::State &state, const ShellScene &scene, bool packets) {
    Fixture &f = fixture();
    std::vector<RayIntervals> out(f.rays.size());
    for (auto _ : state) {
        for (std::size_t t = 0; t + 1 < f.tileStart.size(); ++t) {
            const int a = f.tileStart[t], n = f.tileStart[t + 1] - a;
            if (packets)
                scene.intervals(f.rays.data() + a, n, out.data() + a);
            else
                scene.intervalsSingle(f.rays.data() + a, n, out.data() + a);
        }
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    std::size_t water = 0;
    for (const auto &o : out) water += o.count > 0;
    state.counters["rays/s"] =
        benchmark::Counter(double(f.rays.size()) * state.iterations(), benchmark::Counter::kIsRate);
    state.counters["water_rays"] = double(water);
}

/// The rays that reach the water only, 256 per call; rays/s over those rays.
void runWater(benchmark::State &state, const ShellScene &scene, bool packets) {
    Fixture &f = fixture();
    const std::vector<Ray> &rays = f.waterRays;
    std::vector<RayIntervals> out(rays.size());
    for (auto _ : state) {
        for (std::size_t a = 0; a < rays.size(); a += 256) {
            const int n = int(std::min<std::size_t>(256, rays.size() - a));
            if (packets)
                scene.intervals(rays.data() + a, n, out.data() + a);
            else
                scene.intervalsSingle(rays.data() + a, n, out.data() + a);
        }
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.counters["rays/s"] =
        benchmark::Counter(double(rays.size()) * state.iterations(), benchmark::Counter::kIsRate);
    state.counters["water_rays"] = double(rays.size());
}

void BM_AllHitsSingle(benchmark::State &s) { run(s, *fixture().allHits, false); }
void BM_AllHitsPacket16(benchmark::State &s) { run(s, *fixture().allHits, true); }
void BM_WalkSingle(benchmark::State &s) { run(s, *fixture().walk, false); }
void BM_WalkPacket16(benchmark::State &s) { run(s, *fixture().walk, true); }
void BM_WalkPlaneSingle(benchmark::State &s) { run(s, *fixture().walkPlane, false); }
void BM_WalkPlanePacket16(benchmark::State &s) { run(s, *fixture().walkPlane, true); }
void BM_WalkStopSingle(benchmark::State &s) { run(s, *fixture().walkStop, false); }
void BM_WalkStopPacket16(benchmark::State &s) { run(s, *fixture().walkStop, true); }
void BM_WalkPlaneStopSingle(benchmark::State &s) { run(s, *fixture().walkPlaneStop, false); }
void BM_WalkPlaneStopPacket16(benchmark::State &s) { run(s, *fixture().walkPlaneStop, true); }

void BM_WalkPlaneStopGridSingle(benchmark::State &s) {
    run(s, *fixture().walkPlaneStopGrid, false);
}
void BM_WalkPlaneStopGridPacket16(benchmark::State &s) {
    run(s, *fixture().walkPlaneStopGrid, true);
}
void BM_WalkPlaneStopGridSingleWater(benchmark::State &s) {
    runWater(s, *fixture().walkPlaneStopGrid, false);
}
void BM_WalkPlaneStopGridPacket16Water(benchmark::State &s) {
    runWater(s, *fixture().walkPlaneStopGrid, true);
}
void BM_WalkPlaneStopSingleWater(benchmark::State &s) {
    runWater(s, *fixture().walkPlaneStop, false);
}
void BM_WalkPlaneStopPacket16Water(benchmark::State &s) {
    runWater(s, *fixture().walkPlaneStop, true);
}

/// One closest bed/wall crossing per water ray from its water-surface entry: the query
/// alone (no walk), by the triangle grid or by Embree (rtcIntersect1).
void runCrossing(benchmark::State &state, bool grid) {
    Fixture &f = fixture();
    std::vector<Ray> rays = f.waterRays;
    for (Ray &r : rays)
        if (r.d.z < 0.f) r.tMin = std::max(r.tMin, -r.o.z / r.d.z);
    float sum = 0.f;
    for (auto _ : state) {
        for (const Ray &r : rays) {
            BoundaryHit h;
            if (f.walkPlaneStopGrid->closestCrossing(r, grid, h)) sum += h.t;
        }
        benchmark::DoNotOptimize(sum);
    }
    state.counters["rays/s"] =
        benchmark::Counter(double(rays.size()) * state.iterations(), benchmark::Counter::kIsRate);
}
void BM_CrossingGrid(benchmark::State &s) { runCrossing(s, true); }
void BM_CrossingEmbreeSingle(benchmark::State &s) { runCrossing(s, false); }
BENCHMARK(BM_CrossingGrid)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_CrossingEmbreeSingle)->Unit(benchmark::kMillisecond)->MinTime(1.0);

BENCHMARK(BM_AllHitsSingle)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_AllHitsPacket16)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_WalkSingle)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_WalkPacket16)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_WalkPlaneSingle)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_WalkPlanePacket16)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_WalkStopSingle)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_WalkStopPacket16)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_WalkPlaneStopSingle)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_WalkPlaneStopPacket16)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_WalkPlaneStopGridSingle)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_WalkPlaneStopGridPacket16)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_WalkPlaneStopGridSingleWater)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_WalkPlaneStopGridPacket16Water)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_WalkPlaneStopSingleWater)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_WalkPlaneStopPacket16Water)->Unit(benchmark::kMillisecond)->MinTime(1.0);

}  // namespace
}  // namespace lakecast
