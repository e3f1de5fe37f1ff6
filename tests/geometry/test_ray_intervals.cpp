// test_ray_intervals.cpp -- the pure hits -> intervals logic, without Embree.
#include <catch2/catch.hpp>
#include <random>
#include <vector>

#include "geometry/ray_intervals.h"

using namespace lakecast;

namespace {
BoundaryHit in(float t, Surface s = Surface::WaterSurface) { return {t, true, 0, s}; }
BoundaryHit out(float t, Surface s = Surface::Bed) { return {t, false, 0, s}; }

void checkInvariants(const RayIntervals &r, float tMin, float tMax) {
    for (int i = 0; i < r.count; ++i) {
        INFO(r);
        REQUIRE(r.iv[i].t0 >= tMin);
        REQUIRE(r.iv[i].t1 <= tMax);
        REQUIRE(r.iv[i].t0 < r.iv[i].t1);
        if (i) REQUIRE(r.iv[i - 1].t1 < r.iv[i].t0);
    }
}
}  // namespace

TEST_CASE("buildIntervals pairs crossings into water intervals", "[geometry]") {
    const std::vector<BoundaryHit> h = {in(1), out(2, Surface::Wall), in(5, Surface::Wall), out(7)};
    RayIntervals r = buildIntervals(h.data(), int(h.size()), 0, 0.f, 100.f);
    REQUIRE(r.count == 2);
    CHECK(r.iv[0].t0 == 1.f);
    CHECK(r.iv[0].t1 == 2.f);
    CHECK(r.iv[0].enter == Surface::WaterSurface);
    CHECK(r.iv[0].exit == Surface::Wall);
    CHECK(r.iv[1].t0 == 5.f);
    CHECK(r.iv[1].t1 == 7.f);
    CHECK(r.iv[1].exit == Surface::Bed);

    SECTION("clipped to [tMin, tMax]; clipped ends have no surface") {
        r = buildIntervals(h.data(), int(h.size()), 0, 1.5f, 6.f);
        REQUIRE(r.count == 2);
        CHECK(r.iv[0].t0 == 1.5f);
        CHECK(r.iv[0].enter == Surface::None);
        CHECK(r.iv[1].t1 == 6.f);
        CHECK(r.iv[1].exit == Surface::None);
    }
    SECTION("origin inside") {
        const std::vector<BoundaryHit> g = {out(3), in(4), out(6)};
        r = buildIntervals(g.data(), 3, 1, 0.5f, 100.f);
        REQUIRE(r.count == 2);
        CHECK(r.iv[0].t0 == 0.5f);
        CHECK(r.iv[0].t1 == 3.f);
        CHECK(r.iv[0].enter == Surface::None);
    }
    SECTION("no hits") {
        CHECK(buildIntervals(nullptr, 0, 0, 0.f, 1.f).count == 0);
        r = buildIntervals(nullptr, 0, 1, 0.f, 1.f);
        REQUIRE(r.count == 1);
        CHECK(r.iv[0].t1 == 1.f);
    }
}

TEST_CASE("buildIntervals is robust to duplicate and touching crossings", "[geometry]") {
    SECTION("a shared edge reported by both triangles counts once") {
        const std::vector<BoundaryHit> h = {in(1), in(1), out(2), out(2.0000001f)};
        const RayIntervals r = buildIntervals(h.data(), 4, 0, 0.f, 10.f);
        REQUIRE(r.count == 1);
        CHECK(r.iv[0].t0 == 1.f);
        CHECK(r.iv[0].t1 == 2.f);
    }
    SECTION("a silhouette edge (enter + exit at one t) is a touch, in either order") {
        for (bool enterFirst : {true, false}) {
            std::vector<BoundaryHit> h = {enterFirst ? in(1) : out(1), enterFirst ? out(1) : in(1),
                                          in(3), out(4)};
            const RayIntervals r = buildIntervals(h.data(), 4, 0, 0.f, 10.f);
            REQUIRE(r.count == 1);
            CHECK(r.iv[0].t0 == 3.f);
        }
    }
    SECTION("a touch from inside keeps the interval whole") {
        const std::vector<BoundaryHit> h = {in(1), out(2), in(2), out(4)};
        const RayIntervals r = buildIntervals(h.data(), 4, 0, 0.f, 10.f);
        REQUIRE(r.count == 1);
        CHECK(r.iv[0].t0 == 1.f);
        CHECK(r.iv[0].t1 == 4.f);
    }
    SECTION("a stray same-sign crossing is ignored") {
        const std::vector<BoundaryHit> h = {in(1), in(1.5f), out(2), out(3)};
        const RayIntervals r = buildIntervals(h.data(), 4, 0, 0.f, 10.f);
        REQUIRE(r.count == 1);
        CHECK(r.iv[0].t1 == 2.f);
    }
}

TEST_CASE("buildIntervals overflow extends the last interval", "[geometry]") {
    std::vector<BoundaryHit> h;
    for (int i = 0; i < 12; ++i) {
        h.push_back(in(float(2 * i)));
        h.push_back(out(float(2 * i + 1)));
    }
    const RayIntervals r = buildIntervals(h.data(), int(h.size()), 0, 0.f, 100.f);
    CHECK(r.overflow);
    REQUIRE(r.count == RayIntervals::kMaxIntervals);
    CHECK(r.iv[r.count - 1].t1 == 23.f);
    checkInvariants(r, 0.f, 100.f);
}

TEST_CASE("buildIntervals invariants on random alternating crossings", "[geometry]") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    for (int trial = 0; trial < 500; ++trial) {
        const int n = int(u(rng) * 12);
        std::vector<BoundaryHit> h;
        float t = u(rng) * 3.f;
        const bool startInside = u(rng) < 0.3f;
        for (int i = 0; i < n; ++i) {
            t += u(rng) * 2.f + 0.01f;
            h.push_back({t, (i % 2 == 0) != startInside, 0, Surface::Bed});
        }
        const float tMin = u(rng) * 5.f, tMax = tMin + u(rng) * 20.f;
        const RayIntervals r = buildIntervals(h.data(), n, startInside ? 1 : 0, tMin, tMax);
        checkInvariants(r, tMin, tMax);
        // Total length equals the measure of the water set inside [tMin, tMax].
        double expect = 0;
        bool inside = startInside;
        float prev = -1e30f;
        for (int i = 0; i <= n; ++i) {
            const float ti = i < n ? h[i].t : 1e30f;
            if (inside) expect += std::max(0.f, std::min(ti, tMax) - std::max(prev, tMin));
            inside = !inside;
            prev = ti;
        }
        double got = 0;
        for (int i = 0; i < r.count; ++i) got += r.iv[i].t1 - r.iv[i].t0;
        if (!r.overflow) REQUIRE(got == Approx(expect).margin(1e-4));
    }
}
