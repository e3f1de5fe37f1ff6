// test_shell_scene.cpp -- Embree water intervals: winding, parity, islands, inside, grazing.
#include <catch2/catch.hpp>
#include <glm/geometric.hpp>
#include <random>
#include <sstream>
#include <vector>

#include "geometry/embree_device.h"
#include "geometry/shell_scene.h"
#include "tests/geometry/shell_fixtures.h"

using namespace lakecast;

namespace {

struct Variant {
    const char *name;
    IntervalMethod method;
    bool analytic;
    bool packets;
    bool grid = false;  // walk+plane: queries by the triangle grid instead of Embree
};
const Variant kVariants[] = {{"all-hits single", IntervalMethod::AllHits, false, false},
                             {"all-hits packets", IntervalMethod::AllHits, false, true},
                             {"walk single", IntervalMethod::Walk, false, false},
                             {"walk packets", IntervalMethod::Walk, false, true},
                             {"walk+plane single", IntervalMethod::Walk, true, false},
                             {"walk+plane packets", IntervalMethod::Walk, true, true},
                             {"walk+plane grid single", IntervalMethod::Walk, true, false, true},
                             {"walk+plane grid packets", IntervalMethod::Walk, true, true, true}};

ShellSceneOptions options(const Variant &v) {
    ShellSceneOptions so;
    so.method = v.method;
    so.analyticSurface = v.analytic;
    so.triangleGrid = v.grid;
    return so;
}

std::vector<RayIntervals> query(const ShellScene &s, const std::vector<Ray> &rays, bool packets) {
    std::vector<RayIntervals> out(rays.size());
    if (packets)
        s.intervals(rays.data(), int(rays.size()), out.data());
    else
        s.intervalsSingle(rays.data(), int(rays.size()), out.data());
    return out;
}

void checkInvariants(const RayIntervals &r, const Ray &ray) {
    INFO(r);
    for (int i = 0; i < r.count; ++i) {
        REQUIRE(r.iv[i].t0 >= ray.tMin);
        REQUIRE(r.iv[i].t1 <= ray.tMax);
        REQUIRE(r.iv[i].t0 < r.iv[i].t1);
        if (i) REQUIRE(r.iv[i - 1].t1 < r.iv[i].t0);
    }
}

Ray rayThrough(glm::vec3 o, glm::vec3 target) {
    Ray r;
    r.o = o;
    r.d = glm::normalize(target - o);
    return r;
}

}  // namespace

TEST_CASE("unit cube pins the winding: outward CCW => entering when dot(d, Ng) < 0", "[embree]") {
    EmbreeDevice device;
    const ShellMesh cube = test::unitCube();
    for (const Variant &v : kVariants) {
        CAPTURE(v.name);
        const ShellScene scene(device, cube, options(v));
        CHECK_FALSE(scene.analyticSurface());  // the cube is not a lake: no plane z = 0
        std::vector<Ray> rays;
        Ray r;
        r.o = {-1.f, 0.3f, 0.6f};
        r.d = {1.f, 0.f, 0.f};
        rays.push_back(r);
        r.o = {0.4f, 0.7f, 3.f};
        r.d = {0.f, 0.f, -2.f};  // not unit: t in units of d
        rays.push_back(r);
        const auto res = query(scene, rays, v.packets);
        REQUIRE(res[0].count == 1);
        CHECK(res[0].iv[0].t0 == Approx(1.f));
        CHECK(res[0].iv[0].t1 == Approx(2.f));
        REQUIRE(res[1].count == 1);
        CHECK(res[1].iv[0].t0 == Approx(1.f));
        CHECK(res[1].iv[0].t1 == Approx(1.5f));
        CHECK(res[1].iv[0].enter == Surface::Wall);
    }
}

TEST_CASE("a ray across an island gets two intervals", "[embree]") {
    EmbreeDevice device;
    ShellOptions opt;
    opt.maxEdge = 150;
    opt.exaggeration = 20;
    const ShellMesh mesh = buildLakeShell(
        test::islandLake(), [](double, double) { return 2.f; }, opt);
    for (const Variant &v : kVariants) {
        CAPTURE(v.name);
        const ShellScene scene(device, mesh, options(v));
        CHECK(scene.analyticSurface() == (v.method == IntervalMethod::Walk && v.analytic));
        CHECK(scene.triangleGrid() == (scene.analyticSurface() && v.grid));
        std::vector<Ray> rays;
        for (int k = 0; k < 20; ++k) {
            Ray r;  // horizontal, 1 m below the surface (z = -20 render units), west to east
            r.o = {-500.f, 800.f + 20.f * k, -20.f};
            r.d = {1.f, 0.f, 0.f};
            rays.push_back(r);
        }
        const auto res = query(scene, rays, v.packets);
        for (std::size_t k = 0; k < rays.size(); ++k) {
            INFO(k << " " << res[k]);
            REQUIRE(res[k].count == 2);
            CHECK(res[k].iv[0].t0 == Approx(500.f));
            CHECK(res[k].iv[0].t1 == Approx(2000.f));
            CHECK(res[k].iv[1].t0 == Approx(3000.f));
            CHECK(res[k].iv[1].t1 == Approx(4500.f));
            CHECK(res[k].iv[0].enter == Surface::Wall);
            CHECK(res[k].iv[1].exit == Surface::Wall);
        }
    }
}

TEST_CASE("crossing parity for rays aimed exactly at shared vertices and edges", "[embree]") {
    EmbreeDevice device;
    ShellOptions opt;
    opt.maxEdge = 300;
    opt.exaggeration = 100;
    const test::Bowl bowl;
    const ShellMesh mesh = buildLakeShell(
        bowl.shoreline(128), [&](double x, double y) { return bowl.depth(x, y) + 1.f; }, opt);
    // Targets: every surface vertex and every surface edge midpoint (interior ones).
    std::vector<glm::vec3> targets;
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        if (mesh.surface[t] != Surface::WaterSurface) continue;
        for (int c = 0; c < 3; ++c) {
            const glm::vec3 a = mesh.vertices[mesh.indices[3 * t + c]];
            const glm::vec3 b = mesh.vertices[mesh.indices[3 * t + (c + 1) % 3]];
            if (glm::length(glm::vec2(a)) < 0.95f * bowl.R) targets.push_back(a);
            const glm::vec3 m = 0.5f * (a + b);
            if (glm::length(glm::vec2(m)) < 0.95f * bowl.R) targets.push_back(m);
        }
    }
    REQUIRE(targets.size() > 100);
    const glm::vec3 cams[] = {
        {0.f, -3000.f, 2500.f}, {200.f, 100.f, 4000.f}, {-2500.f, 10.f, 10.f}};
    for (const Variant &v : kVariants) {
        CAPTURE(v.name);
        const ShellScene scene(device, mesh, options(v));
        for (const glm::vec3 &cam : cams) {
            std::vector<Ray> rays;
            for (const auto &p : targets) rays.push_back(rayThrough(cam, p));
            const auto res = query(scene, rays, v.packets);
            for (std::size_t k = 0; k < rays.size(); ++k) {
                INFO("target " << targets[k].x << "," << targets[k].y << " -> " << res[k]);
                checkInvariants(res[k], rays[k]);
                REQUIRE(res[k].count >= 1);
                const float tSurface = glm::length(targets[k] - cam);
                CHECK(res[k].iv[0].t0 == Approx(tSurface).epsilon(1e-5));
                CHECK(res[k].iv[0].enter == Surface::WaterSurface);
            }
        }
    }
}

TEST_CASE("all interval methods agree on random rays", "[embree]") {
    EmbreeDevice device;
    ShellOptions opt;
    opt.maxEdge = 100;
    opt.exaggeration = 100;
    const ShellMesh mesh = buildLakeShell(
        test::islandLake(),
        [](double x, double y) {
            return float(1.0 +
                         4.0 * std::sin(x / 700.0) * std::cos(y / 500.0) * std::sin(x / 700.0));
        },
        opt);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    std::vector<Ray> rays;
    for (int k = 0; k < 4000; ++k) {
        Ray r;
        r.o = {-1000.f + 6000.f * u(rng), -1000.f + 4000.f * u(rng), -600.f + 3000.f * u(rng)};
        const glm::vec3 target{4000.f * u(rng), 2000.f * u(rng), -500.f * u(rng)};
        r.d = glm::normalize(target - r.o);
        r.tMin = u(rng) < 0.2f ? 100.f * u(rng) : 0.f;
        rays.push_back(r);
    }
    const ShellScene ref(device, mesh, {IntervalMethod::AllHits, false});
    const auto expect = query(ref, rays, false);
    int nonEmpty = 0;
    for (const auto &e : expect) nonEmpty += e.count > 0;
    CHECK(nonEmpty > 1000);
    for (const Variant &v : kVariants) {
        CAPTURE(v.name);
        const ShellScene scene(device, mesh, options(v));
        const auto got = query(scene, rays, v.packets);
        int mismatches = 0;
        std::ostringstream why;
        for (std::size_t k = 0; k < rays.size(); ++k) {
            checkInvariants(got[k], rays[k]);
            bool same = got[k].count == expect[k].count;
            for (int i = 0; same && i < got[k].count; ++i)
                same = std::abs(got[k].iv[i].t0 - expect[k].iv[i].t0) <=
                           1e-3f * (1.f + expect[k].iv[i].t0) &&
                       std::abs(got[k].iv[i].t1 - expect[k].iv[i].t1) <=
                           1e-3f * (1.f + expect[k].iv[i].t1) &&
                       got[k].iv[i].enter == expect[k].iv[i].enter &&
                       got[k].iv[i].exit == expect[k].iv[i].exit;
            if (!same) {
                ++mismatches;
                why << "ray " << k << " o=(" << rays[k].o.x << "," << rays[k].o.y << ","
                    << rays[k].o.z << ") d=(" << rays[k].d.x << "," << rays[k].d.y << ","
                    << rays[k].d.z << ") tMin=" << rays[k].tMin << ": " << got[k] << " vs "
                    << expect[k] << "; ";
            }
        }
        INFO(why.str());
        CHECK(mismatches == 0);
    }
}

TEST_CASE("a camera inside the lake starts its interval at tMin", "[embree]") {
    EmbreeDevice device;
    ShellOptions opt;
    opt.maxEdge = 200;
    opt.exaggeration = 10;
    const ShellMesh mesh = buildLakeShell(
        test::islandLake(), [](double, double) { return 5.f; }, opt);
    for (const Variant &v : kVariants) {
        CAPTURE(v.name);
        const ShellScene scene(device, mesh, options(v));
        std::vector<Ray> rays(3);
        rays[0].o = {500.f, 500.f, -25.f};  // mid-depth (bed at -50)
        rays[0].d = {0.f, 0.f, 1.f};        // up: leaves through the surface
        rays[1].o = rays[0].o;
        rays[1].d = {0.f, 0.f, -1.f};  // down: leaves through the bed
        rays[2].o = {500.f, 1000.f, -25.f};
        rays[2].d = {1.f, 0.f, 0.f};  // east: across the island
        rays[2].tMin = 10.f;
        const auto res = query(scene, rays, v.packets);
        REQUIRE(res[0].count == 1);
        CHECK(res[0].iv[0].t0 == 0.f);
        CHECK(res[0].iv[0].enter == Surface::None);
        CHECK(res[0].iv[0].t1 == Approx(25.f));
        CHECK(res[0].iv[0].exit == Surface::WaterSurface);
        REQUIRE(res[1].count == 1);
        CHECK(res[1].iv[0].t1 == Approx(25.f));
        CHECK(res[1].iv[0].exit == Surface::Bed);
        REQUIRE(res[2].count == 2);
        CHECK(res[2].iv[0].t0 == 10.f);
        CHECK(res[2].iv[0].t1 == Approx(1000.f));
        CHECK(res[2].iv[1].t0 == Approx(2000.f));
        CHECK(res[2].iv[1].t1 == Approx(3500.f));
    }
}

TEST_CASE("grazing rays give sane intervals", "[embree]") {
    EmbreeDevice device;
    ShellOptions opt;
    opt.maxEdge = 200;
    opt.exaggeration = 10;
    const ShellMesh mesh = buildLakeShell(
        test::islandLake(), [](double, double) { return 5.f; }, opt);
    for (const Variant &v : kVariants) {
        CAPTURE(v.name);
        const ShellScene scene(device, mesh, options(v));
        std::vector<Ray> rays;
        for (float z : {0.f, -1e-4f, -50.f, -50.f + 1e-3f}) {
            for (float y : {100.f, 1000.f, 700.f, 0.f}) {
                Ray r;  // along the surface, the bed, and the island / outer walls
                r.o = {-100.f, y, z};
                r.d = {1.f, 0.f, 0.f};
                rays.push_back(r);
            }
        }
        Ray r;  // in the plane of the west wall, diagonally down
        r.o = {0.f, -100.f, 10.f};
        r.d = glm::normalize(glm::vec3(0.f, 1.f, -0.02f));
        rays.push_back(r);
        const auto res = query(scene, rays, v.packets);
        for (std::size_t k = 0; k < rays.size(); ++k) {
            INFO(k << " " << res[k]);
            checkInvariants(res[k], rays[k]);
            // Water only lies within the lake: x in [0, 4000] => t in [100, 4100].
            for (int i = 0; i < res[k].count; ++i) {
                if (rays[k].d.x > 0.f) {
                    CHECK(res[k].iv[i].t0 >= 100.f - 1e-2f);
                    CHECK(res[k].iv[i].t1 <= 4100.f + 1e-2f);
                }
            }
        }
        // Strictly inside the water (z = -1e-4, y = 1000): two intervals around the island.
        CHECK(res[5].count == 2);
        CHECK(res[6].count >= 1);  // y = 700: runs along the island's south wall plane
    }
}

TEST_CASE("ShellScene is move-only and outlives its device object", "[embree]") {
    ShellScene *kept = nullptr;
    {
        EmbreeDevice device;
        EmbreeDevice moved = std::move(device);
        ShellScene a(moved, test::unitCube());
        ShellScene b = std::move(a);
        kept = new ShellScene(std::move(b));
    }
    Ray r;
    r.o = {0.5f, 0.5f, 5.f};
    RayIntervals out;
    kept->intervals(r, out);
    CHECK(out.count == 1);
    delete kept;
    EmbreeDevice device;
    CHECK_NOTHROW(device.throwIfError("idle"));
    ShellMesh bad = test::unitCube();
    bad.indices[0] = 999;
    CHECK_THROWS(ShellScene(device, bad));
}

TEST_CASE("the triangle grid finds Embree's closest bed and wall crossings", "[embree]") {
    EmbreeDevice device;
    ShellOptions opt;
    opt.maxEdge = 100;
    opt.exaggeration = 100;
    const test::Bowl bowl;
    const ShellMesh meshes[] = {
        buildLakeShell(
            test::islandLake(),
            [](double x, double y) {
                return float(1.0 +
                             4.0 * std::sin(x / 700.0) * std::cos(y / 500.0) * std::sin(x / 700.0));
            },
            opt),
        buildLakeShell(
            bowl.shoreline(128), [&](double x, double y) { return bowl.depth(x, y) + 1.f; }, opt)};
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    for (const ShellMesh &mesh : meshes) {
        ShellSceneOptions so{IntervalMethod::Walk, true};
        so.triangleGrid = true;
        const ShellScene scene(device, mesh, so);
        REQUIRE(scene.triangleGrid());
        const glm::vec3 lo = scene.boundsMin(), hi = scene.boundsMax();
        int hits = 0, samePrim = 0, walls = 0;
        const int n = 20000;
        for (int k = 0; k < n; ++k) {
            Ray r;  // from above, from the side and from inside, towards a point in the box
            const glm::vec3 span = hi - lo;
            r.o = lo + glm::vec3(u(rng) * 1.6f - 0.3f, u(rng) * 1.6f - 0.3f, u(rng) * 3.f - 1.f) *
                           glm::max(span, glm::vec3(1.f));
            const glm::vec3 target = lo + glm::vec3(u(rng), u(rng), u(rng)) * span;
            r.d = target - r.o;  // not unit length
            r.tMin = u(rng) < 0.3f ? 0.5f * u(rng) : 0.f;
            r.tMax = u(rng) < 0.2f ? 0.5f + u(rng) : 1e30f;
            BoundaryHit e, g;
            const bool he = scene.closestCrossing(r, false, e);
            const bool hg = scene.closestCrossing(r, true, g);
            INFO("ray " << k << " o=(" << r.o.x << "," << r.o.y << "," << r.o.z << ") d=(" << r.d.x
                        << "," << r.d.y << "," << r.d.z << ") embree t=" << e.t << " prim "
                        << e.primId << ", grid t=" << g.t << " prim " << g.primId);
            REQUIRE(he == hg);
            if (!he) continue;
            ++hits;
            CHECK(g.t == Approx(e.t).epsilon(1e-4));
            CHECK(g.t >= r.tMin);
            CHECK(g.t <= r.tMax);
            CHECK(g.surface == e.surface);
            CHECK(g.surface == mesh.surface[g.primId]);
            samePrim += g.primId == e.primId;
            walls += e.surface == Surface::Wall;
            if (g.primId == e.primId) CHECK(g.entering == e.entering);
        }
        CHECK(hits > n / 4);
        CHECK(walls > 100);
        // A different triangle only where the ray meets a shared edge or vertex.
        CHECK(samePrim >= hits - hits / 1000);
    }
}
