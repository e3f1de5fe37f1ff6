// test_render_threads.cpp -- renderFrame called from several threads at once gives exactly
// the images of sequential calls (shared Volume, TF table and ShellScene are read-only;
// each call has its own FrameCache). Also run under ThreadSanitizer (see README "Limits").
#include <catch2/catch.hpp>
#include <cmath>
#include <thread>
#include <vector>

#include "geometry/embree_device.h"
#include "geometry/shell_scene.h"
#include "render/render_frame.h"
#include "render/volume.h"
#include "tests/geometry/shell_fixtures.h"
#include "tests/support/render_fixtures.h"

using namespace lakecast;

#if defined(__SANITIZE_THREAD__)
#include <oneapi/tbb/global_control.h>
namespace {
// Under ThreadSanitizer (scripts/tsan-tests.sh) TBB runs without worker threads: libtbb is
// not instrumented, so the hand-off of a parallel_for body to a worker (ordered by an
// atomic inside libtbb) is invisible to TSan and every captured variable would be reported
// as a race. The threads under test are then exactly the std::threads below (created and
// joined through intercepted pthread calls), each running renderFrame on shared data.
const tbb::global_control kNoWorkers(tbb::global_control::max_allowed_parallelism, 1);
}  // namespace
#endif

TEST_CASE("renderFrame from two threads at once equals sequential calls", "[render][threads]") {
    const GridGeometry grid = test::islandLake(40, 28, 5, 40.f, 5.f);
    Volume volume(grid, 40.f);
    volume.setValues(test::fillValues(grid, [](int i, int j, int k) {
        const float u = float(i) / 40.f, v = float(j) / 28.f;
        return std::exp(-8.f * ((u - 0.3f) * (u - 0.3f) + (v - 0.5f) * (v - 0.5f))) *
                   (1.f - 0.15f * k) +
               0.1f * std::sin(9.f * u);
    }));
    const TfTable tf = test::rampTf(-0.1f, 1.1f, volume.smallestSpacing(), std::log(4.f) / 5.f);
    // A shell: a box inside the grid (Embree scene shared by both threads).
    ShellMesh mesh = test::unitCube();
    const Bounds3 b = volume.renderBounds();
    const glm::vec3 lo = b.lo + 0.2f * (b.hi - b.lo), hi = b.hi - 0.1f * (b.hi - b.lo);
    for (glm::vec3 &v : mesh.vertices) v = lo + v * (hi - lo);
    mesh.surface[0] = mesh.surface[1] = Surface::Bed;
    mesh.surface[2] = mesh.surface[3] = Surface::WaterSurface;
    mesh.exaggeration = 40.f;
    const EmbreeDevice device;
    const ShellScene shell(device, mesh);

    struct Job {
        const ShellScene *shell;
        std::string view;
        RenderSettings s;
    };
    std::vector<Job> jobs;
    for (const char *view : {"oblique", "south", "top"})
        for (const ShellScene *sh : {static_cast<const ShellScene *>(nullptr), &shell}) {
            Job j{sh, view, {}};
            j.s.width = 96;
            j.s.height = 64;
            j.s.spp = 2;
            j.s.seed = 7;
            j.s.shading = std::string(view) == "top";
            j.s.drawWaterSurface = true;
            jobs.push_back(j);
        }
    auto render = [&](const Job &j, FrameCache *cache) {
        const Camera cam = namedView(j.view, volume.renderBounds(), 1.5f);
        return renderFrame(volume, tf, j.shell, cam, j.s, nullptr, cache);
    };
    std::vector<Framebuffer> sequential;
    for (const Job &j : jobs) sequential.push_back(render(j, nullptr));

    for (int round = 0; round < 3; ++round) {
        // Two threads, each rendering every job (in opposite orders) with its own cache.
        std::vector<Framebuffer> a(jobs.size()), c(jobs.size());
        std::thread t1([&] {
            FrameCache cache;
            for (std::size_t i = 0; i < jobs.size(); ++i) a[i] = render(jobs[i], &cache);
        });
        std::thread t2([&] {
            for (std::size_t i = jobs.size(); i-- > 0;) c[i] = render(jobs[i], nullptr);
        });
        t1.join();
        t2.join();
        for (std::size_t i = 0; i < jobs.size(); ++i) {
            INFO("job " << i << " (" << jobs[i].view << (jobs[i].shell ? ", shell" : "") << ")");
            CHECK(a[i].rgba == sequential[i].rgba);
            CHECK(c[i].rgba == sequential[i].rgba);
        }
    }
}
