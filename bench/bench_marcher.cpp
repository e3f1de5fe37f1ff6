// bench_marcher.cpp -- Google Benchmark kernels of the renderer: the sampler, the scalar and
// the Highway marchers (Msamples/s; items = samples), and a small renderFrame.
// Synthetic data only (a demo-sized sigma lake, 330 x 66 x 5), so it runs anywhere.
#include <benchmark/benchmark.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <random>

#include "render/grid_intervals.h"
#include "render/marcher.h"
#include "render/render_frame.h"
#include "render/volume.h"
#include "tests/support/render_fixtures.h"

using namespace lakecast;

namespace {

struct BenchLake {
    GridGeometry grid = test::islandLake(330, 66, 5, 200.f, 5.f);
    Volume volume{grid, 100.f};
    TfTable tf;
    std::vector<detail::MarchRay> rays;
    BenchLake() {
        volume.setValues(test::fillValues(grid, [](int i, int j, int k) {
            return 20.f + 5.f * std::sin(0.05f * i) * std::cos(0.2f * j) - 0.5f * k;
        }));
        tf = test::rampTf(10.f, 30.f, volume.smallestSpacing(), std::log(4.f) / 5.f);
        // Camera rays of the reference-like view that reach the water
        const Camera cam = namedView("reference", volume.renderBounds(), 16.f / 9.f);
        const CameraRays cr(cam, 480, 270);
        const Bounds3 b = volume.renderBounds();
        std::mt19937 rng(1);
        std::uniform_real_distribution<float> u(0.f, 1.f);
        for (int y = 0; y < 270 && rays.size() < 8192; y += 2)
            for (int x = 0; x < 480; x += 2) {
                Ray ray;
                cr.ray(x + 0.5f, y + 0.5f, ray.o, ray.d);
                RayIntervals ri;
                gridIntervals(volume, ray, ri);
                float t0, t1;
                if (ri.count == 0 || !b.intersect(ray.o, ray.d, 0.f, 1e30f, t0, t1)) continue;
                detail::MarchRay mr;
                mr.o = ray.o;
                mr.d = ray.d;
                mr.tGrid = t0;
                mr.jitter = u(rng);
                for (int k = 0; k < ri.count; ++k)
                    mr.spans[mr.spanCount++] = {ri.iv[k].t0, ri.iv[k].t1};
                rays.push_back(mr);
            }
    }
};

const BenchLake &lake() {
    static const BenchLake l;
    return l;
}

void runMarcher(benchmark::State &state, bool simd, bool shading) {
    const BenchLake &l = lake();
    const detail::PreparedTf prepared(l.tf, l.volume.maxDepth());
    detail::MarchParams p;
    p.dt = 0.5f * l.volume.smallestSpacing();
    p.shading = shading;
    p.gradH[0] = 0.5f * l.grid.dx;
    p.gradH[1] = 0.5f * l.grid.dy;
    p.gradH[2] = 0.5f * l.volume.verticalSpacing();
    std::vector<detail::MarchResult> out(l.rays.size());
    std::uint64_t samples = 0;
    for (auto _ : state) {
        if (simd)
            detail::marchSimd(l.volume.view(), prepared.view(), p, l.rays.data(),
                              int(l.rays.size()), out.data());
        else
            detail::marchScalar(l.volume.view(), prepared.view(), p, l.rays.data(),
                                int(l.rays.size()), out.data());
        benchmark::DoNotOptimize(out.data());
        for (const auto &r : out) samples += r.samples;
    }
    state.SetItemsProcessed(std::int64_t(samples));
    state.SetLabel(simd ? simdTargetName() : "scalar");
}

/// The SIMD marcher restricted to one compiled target (state.range(0) = its bit), to compare
/// e.g. AVX2 with AVX3 on the same CPU.
void BM_MarchSimdTarget(benchmark::State &state) {
    const std::int64_t target = state.range(0);
    bool supported = false;
    for (std::int64_t t : detail::supportedSimdTargets()) supported |= t == target;
    if (!supported) {
        state.SkipWithError("target not supported by this CPU");
        return;
    }
    const detail::ScopedSimdTarget only(target);
    runMarcher(state, true, false);
}

void BM_MarchScalar(benchmark::State &state) { runMarcher(state, false, false); }
void BM_MarchSimd(benchmark::State &state) { runMarcher(state, true, false); }
void BM_MarchScalarShaded(benchmark::State &state) { runMarcher(state, false, true); }
void BM_MarchSimdShaded(benchmark::State &state) { runMarcher(state, true, true); }

void BM_Sample(benchmark::State &state) {
    const BenchLake &l = lake();
    const Bounds3 b = l.volume.renderBounds();
    std::mt19937 rng(2);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    std::vector<glm::vec3> pts(4096);
    for (auto &p : pts) p = b.lo + glm::vec3(u(rng), u(rng), u(rng)) * b.extent();
    for (auto _ : state) {
        float sum = 0.f;
        for (const auto &p : pts) {
            const float v = l.volume.sample(p);
            if (v == v) sum += v;
        }
        benchmark::DoNotOptimize(sum);
    }
    state.SetItemsProcessed(state.iterations() * std::int64_t(pts.size()));
}

void BM_RenderFrameNoShell(benchmark::State &state) {
    const BenchLake &l = lake();
    const Camera cam = namedView("reference", l.volume.renderBounds(), 16.f / 9.f);
    RenderSettings s;
    s.width = 480;
    s.height = 270;
    s.marcher = state.range(0) ? RenderSettings::Marcher::Simd : RenderSettings::Marcher::Scalar;
    std::uint64_t samples = 0;
    for (auto _ : state) {
        RenderStats st;
        Framebuffer fb = renderFrame(l.volume, l.tf, nullptr, cam, s, &st);
        benchmark::DoNotOptimize(fb.rgba.data());
        samples += st.samples;
    }
    state.SetItemsProcessed(std::int64_t(samples));
}

}  // namespace

BENCHMARK(BM_MarchScalar)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MarchSimd)->Unit(benchmark::kMillisecond);
// Highway target bits: AVX3 = 1 << 8, AVX2 = 1 << 9, SSE4 = 1 << 11 (hwy/detect_targets.h)
BENCHMARK(BM_MarchSimdTarget)
    ->Arg(std::int64_t(1) << 8)
    ->Arg(std::int64_t(1) << 9)
    ->Arg(std::int64_t(1) << 11)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MarchScalarShaded)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MarchSimdShaded)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sample)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RenderFrameNoShell)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
