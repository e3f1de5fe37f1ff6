#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <glm/geometric.hpp>
#include <random>

#include "render/camera.h"
#include "render/framebuffer.h"
#include "render/grid_intervals.h"
#include "render/marcher.h"
#include "render/transfer_function.h"
#include "render/volume.h"
#include "tests/support/render_fixtures.h"

using namespace lakecast;

namespace {

/// Random rays into the lake, each with its spans from the grid's water intervals.
std::vector<detail::MarchRay> randomRays(const Volume &vol, int count, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    const Bounds3 b = vol.renderBounds();
    std::vector<detail::MarchRay> rays;
    while (int(rays.size()) < count) {
        // From above the lake towards a random point inside the box
        const glm::vec3 target = b.lo + glm::vec3(u(rng), u(rng), u(rng)) * b.extent();
        const glm::vec3 from = b.centre() + glm::vec3((u(rng) - 0.5f) * 3.f * b.extent().x,
                                                      (u(rng) - 0.5f) * 3.f * b.extent().y,
                                                      (0.2f + u(rng)) * b.extent().x);
        Ray ray;
        ray.o = from;
        ray.d = glm::normalize(target - from);
        RayIntervals ri;
        gridIntervals(vol, ray, ri);
        float tb0, tb1;
        if (!b.intersect(ray.o, ray.d, 0.f, 1e30f, tb0, tb1)) continue;
        detail::MarchRay mr;
        mr.o = ray.o;
        mr.d = ray.d;
        mr.tGrid = tb0;
        mr.jitter = u(rng);
        for (int k = 0; k < ri.count; ++k) mr.spans[mr.spanCount++] = {ri.iv[k].t0, ri.iv[k].t1};
        if (rays.size() % 5 == 0) {  // some start partly composited (a water surface)
            mr.a = 0.1f;
            mr.c = glm::vec3(0.05f, 0.07f, 0.08f);
        }
        rays.push_back(mr);
    }
    return rays;
}

struct SimdCase {
    std::string name;
    GridGeometry grid;
    std::vector<float> values;
    TfTable tf;
    bool shading = false;
    float earlyExit = 0.995f;
};

std::vector<SimdCase> simdCases() {
    std::vector<SimdCase> cases;
    {
        SimdCase c;
        c.name = "sigma island lake, blank patches, depth term";
        c.grid = test::islandLake(30, 20, 6, 30.f, 6.f);
        c.values = test::fillValues(c.grid, [](int i, int j, int k) {
            if ((i / 4 + j / 3) % 5 == 0) return test::nan();  // blank patches
            return std::sin(0.3f * i) + std::cos(0.45f * j) + 0.2f * k;
        });
        c.tf = test::rampTf(-2.f, 3.f, 1.f, std::log(4.f) / 6.f);
        cases.push_back(c);
    }
    {
        SimdCase c;
        c.name = "z-level grid, non-uniform levels, gamma 2.2, shading";
        c.grid = test::makeGrid(
            18, 14, 7, 25.f, 35.f,
            [](int i, int j) { return (i + j) % 11 == 0 ? test::nan() : 2.f + 0.4f * i; },
            VerticalKind::ZLevel, {0.5f, 1.f, 2.f, 3.5f, 5.f, 7.f, 9.5f});
        c.values = test::fillValues(c.grid, [&](int i, int j, int k) {
            return c.grid.levels[k] > 2.f + 0.4f * i ? test::nan() : 0.1f * i * j - 0.3f * k;
        });
        c.tf = test::rampTf(-3.f, 20.f, 1.f, 0.05f, 7, 33, 0.f, 0.9f);
        c.tf.gamma = 2.2f;
        c.shading = true;
        cases.push_back(c);
    }
    {
        SimdCase c;
        c.name = "opaque medium with early exit, shading";
        c.grid = test::boxLake(10, 10, 3, 20.f, 8.f);
        c.values = test::fillValues(c.grid, [](int i, int j, int k) { return float(i + j + k); });
        c.tf = test::rampTf(0.f, 20.f, 1.f, 0.f, 10, 256, 0.5f, 0.95f);
        c.shading = true;
        c.earlyExit = 0.9f;
        cases.push_back(c);
    }
    return cases;
}

float maxDifference(const std::vector<detail::MarchResult> &a,
                    const std::vector<detail::MarchResult> &b) {
    float m = 0.f;
    for (std::size_t i = 0; i < a.size(); ++i) {
        m = std::max({m, std::abs(a[i].c.r - b[i].c.r), std::abs(a[i].c.g - b[i].c.g),
                      std::abs(a[i].c.b - b[i].c.b), std::abs(a[i].a - b[i].a)});
    }
    return m;
}

}  // namespace

TEST_CASE("the SIMD marcher matches the scalar marcher on every target", "[render][simd]") {
    const std::vector<std::int64_t> targets = detail::supportedSimdTargets();
    REQUIRE(!targets.empty());
    INFO("compiled targets: " << compiledSimdTargets().size());
    for (SimdCase &sc : simdCases()) {
        Volume vol(sc.grid, 12.f);
        vol.setValues(sc.values);
        sc.tf.refLength = vol.smallestSpacing();
        const detail::PreparedTf prepared(sc.tf);
        detail::MarchParams p;
        p.dt = 0.37f * vol.smallestSpacing();
        p.earlyExit = sc.earlyExit;
        p.shading = sc.shading;
        p.gradH[0] = 0.5f * sc.grid.dx;
        p.gradH[1] = 0.5f * sc.grid.dy;
        p.gradH[2] = 0.5f * vol.verticalSpacing();
        const std::vector<detail::MarchRay> rays = randomRays(vol, 301, 5);
        std::vector<detail::MarchResult> ref(rays.size());
        detail::marchScalar(vol.view(), prepared.view(), p, rays.data(), int(rays.size()),
                            ref.data());
        std::uint64_t refSamples = 0;
        float maxA = 0.f;
        for (const auto &r : ref) {
            refSamples += r.samples;
            maxA = std::max(maxA, r.a);
        }
        REQUIRE(refSamples > 1000u);  // the rays do cross water
        REQUIRE(maxA > 0.3f);
        for (const std::int64_t target : targets) {
            const detail::ScopedSimdTarget scoped(target);
            CAPTURE(sc.name, detail::simdTargetName(target));
            REQUIRE(simdTargetName() == detail::simdTargetName(target));
            // Whole batch, then partly filled packets of every size up to 2 * 16 + 3
            std::vector<detail::MarchResult> got(rays.size());
            detail::marchSimd(vol.view(), prepared.view(), p, rays.data(), int(rays.size()),
                              got.data());
            CHECK(maxDifference(ref, got) <= detail::kSimdTolerance);
            std::uint64_t samples = 0;
            for (std::size_t i = 0; i < got.size(); ++i) {
                samples += got[i].samples;
                CHECK(std::isfinite(got[i].a));
            }
            CHECK(samples == refSamples);
            for (int n = 1; n <= 35; ++n) {
                std::vector<detail::MarchResult> part(n), partRef(n);
                const int offset = (n * 7) % 200;
                detail::marchSimd(vol.view(), prepared.view(), p, rays.data() + offset, n,
                                  part.data());
                partRef.assign(ref.begin() + offset, ref.begin() + offset + n);
                CAPTURE(n);
                CHECK(maxDifference(partRef, part) <= detail::kSimdTolerance);
            }
        }
    }
}

namespace {

bool sameBits(const std::vector<detail::MarchResult> &a, const std::vector<detail::MarchResult> &b) {
    for (std::size_t i = 0; i < a.size(); ++i)
        if (a[i].c != b[i].c || a[i].a != b[i].a || a[i].samples != b[i].samples) return false;
    return a.size() == b.size();
}

}  // namespace

TEST_CASE("kept march tasks give the SIMD marcher's results bit for bit and follow the step",
          "[render][simd]") {
    // What a FrameCache does: the same rays marched frame after frame with the tasks kept.
    // The kept tasks must give what building them afresh gives, also for the rays with
    // nothing to march (their results are written from the rays each time), and must be
    // rebuilt when the step, the early exit or the target changes.
    std::vector<SimdCase> cases = simdCases();
    SimdCase &sc = cases.front();
    Volume vol(sc.grid, 12.f);
    vol.setValues(sc.values);
    sc.tf.refLength = vol.smallestSpacing();
    const detail::PreparedTf prepared(sc.tf);
    std::vector<detail::MarchRay> rays = randomRays(vol, 301, 5);
    // Some rays with nothing to march (no spans; already opaque in front)
    for (std::size_t i = 0; i < rays.size(); i += 17) {
        rays[i].spanCount = 0;
        rays[i].c = glm::vec3(0.25f, 0.5f, float(i) / 1000.f);
        rays[i].a = 0.5f;
    }
    rays[5].a = 0.999f;
    const int n = int(rays.size());
    const auto march = [&](const detail::MarchParams &p, detail::MarchTasks *keep) {
        std::vector<detail::MarchResult> out(rays.size());
        for (detail::MarchResult &r : out) r.c = glm::vec3(-1.f), r.a = -1.f, r.samples = 7;
        detail::marchSimd(vol.view(), prepared.view(), p, rays.data(), n, out.data(), keep);
        return out;
    };
    detail::MarchParams p;
    p.dt = 0.37f * vol.smallestSpacing();
    p.earlyExit = 0.99f;
    detail::MarchTasks keep;  // kept across the targets too
    for (const std::int64_t target : detail::supportedSimdTargets()) {
        const detail::ScopedSimdTarget scoped(target);
        CAPTURE(detail::simdTargetName(target));
        const std::vector<detail::MarchResult> fresh = march(p, nullptr);
        CHECK(fresh[0].samples == 0);
        CHECK(fresh[0].a == 0.5f);
        CHECK(fresh[5].samples == 0);
        const std::vector<detail::MarchResult> first = march(p, &keep);
        CHECK(keep.valid);
        CHECK(sameBits(first, fresh));
        CHECK(sameBits(march(p, &keep), fresh));
        // Another step, then another early exit, with the same kept tasks
        detail::MarchParams p2 = p;
        p2.dt = 0.61f * vol.smallestSpacing();
        const std::vector<detail::MarchResult> fresh2 = march(p2, nullptr);
        CHECK(!sameBits(fresh2, fresh));
        CHECK(sameBits(march(p2, &keep), fresh2));
        CHECK(sameBits(march(p2, &keep), fresh2));
        detail::MarchParams p3 = p;
        p3.earlyExit = 0.2f;
        const std::vector<detail::MarchResult> fresh3 = march(p3, nullptr);
        CHECK(!sameBits(fresh3, fresh));
        CHECK(sameBits(march(p3, &keep), fresh3));
        CHECK(sameBits(march(p, &keep), fresh));
    }
}

TEST_CASE("the SIMD targets are reported", "[render][simd]") {
    const auto compiled = compiledSimdTargets();
    CHECK(!compiled.empty());
    const std::string chosen = simdTargetName();
    CHECK(std::find(compiled.begin(), compiled.end(), chosen) != compiled.end());
}

namespace {

/// The expected linear colour of TF colour index q (the 8-bit sRGB LUT colour, linearised).
glm::vec3 expectedColour(const TransferFunction &tf, int q) {
    const glm::dvec3 srgb = tf.kind() == TfKind::Segment
                                ? tf.palette().ramp((q + 0.5) / double(tf.bins()))
                                : tf.band()[std::size_t(q)];
    return glm::vec3(srgbToLinear(toByte(srgb.r) / 255.f), srgbToLinear(toByte(srgb.g) / 255.f),
                     srgbToLinear(toByte(srgb.b) / 255.f));
}

/// Whether the exact colour position of v (v N for segment, v P for linear, S_i + t m_i for
/// frequency) sits within float rounding of an integer, where float and double may pick
/// neighbouring colours.
bool nearColourEdge(const TransferFunction &tf, double v) {
    const int n = tf.bins(), i = std::min(int(v * n), n - 1);
    const double pos = tf.kind() == TfKind::Frequency
                           ? tf.starts()[i] + (v * n - i) * tf.pixels()[i]
                           : v * (tf.kind() == TfKind::Linear ? tf.levels() : n);
    return std::abs(pos - std::round(pos)) < 1e-6 * tf.levels();
}

}  // namespace

TEST_CASE("classify (scalar and every SIMD target) is the TransferFunction at depth",
          "[render][simd][tf]") {
    std::mt19937 rng(7);
    const Histogram h = [] {
        Histogram hh;
        hh.lo = -1.5;
        hh.hi = 31.0;
        hh.counts = {2, 40, 900, 3000, 1200, 0, 15, 7, 0, 1};
        return hh;
    }();
    const double depthK = 0.3, refLength = 2.0;
    const std::vector<std::int64_t> targets = detail::supportedSimdTargets();
    for (TfKind kind : {TfKind::Segment, TfKind::Linear, TfKind::Frequency}) {
        for (double gamma : {1.0, 2.2}) {
            const TransferFunction tf(kind, h, paperPalette(), 256, ValueOpacity{0.05, 0.7, gamma});
            const TfTable table = bakeTfTable(tf, depthK, refLength);
            const detail::PreparedTf prepared(table);
            const detail::TfView &view = prepared.view();
            CAPTURE(toString(kind), gamma);
            // Values across and beyond the range (clamped), the bin edges, depths 0..6 m
            std::uniform_real_distribution<float> U(-3.f, 33.f), D(0.f, 6.f);
            const int n = 20000;
            std::vector<float> xs(n), ds(n);
            for (int k = 0; k < n; ++k) {
                xs[k] = k < 11 ? float(h.binLo(k % 10)) : (k < 22 ? float(h.hi) : U(rng));
                ds[k] = k % 7 == 0 ? 0.f : D(rng);
            }
            std::vector<float> r(n), g(n), b(n), a(n);
            int edges = 0;
            for (int k = 0; k < n; ++k) {
                detail::classify(view, xs[k], ds[k], r[k], g[k], b[k], a[k]);
                const double v = tf.normalise(double(xs[k]));
                const float vf = table.normalise(xs[k]);
                const double expectA =
                    std::min(tf.valueAlpha(double(vf)) * std::exp(-depthK * ds[k]),
                             double(detail::kMaxAlpha));
                CHECK(a[k] == Approx(expectA).epsilon(2e-5).margin(1e-6));
                const glm::vec3 want = expectedColour(tf, tf.colourIndex(double(vf)));
                if (glm::vec3(r[k], g[k], b[k]) != want) {
                    // Only where float and double round the colour position differently
                    CHECK(nearColourEdge(tf, v));
                    ++edges;
                }
            }
            CHECK(edges < n / 1000);
            // The vector instantiation of the same formulas, on every target
            for (const std::int64_t target : targets) {
                const detail::ScopedSimdTarget scoped(target);
                CAPTURE(detail::simdTargetName(target));
                std::vector<float> vr(n), vg(n), vb(n), va(n);
                detail::classifySimd(view, xs.data(), ds.data(), n, vr.data(), vg.data(), vb.data(),
                                     va.data());
                int differ = 0;
                float maxDa = 0.f;
                for (int k = 0; k < n; ++k) {
                    maxDa = std::max(maxDa, std::abs(va[k] - a[k]));
                    if (vr[k] != r[k] || vg[k] != g[k] || vb[k] != b[k]) {
                        CHECK(nearColourEdge(tf, tf.normalise(double(xs[k]))));
                        ++differ;
                    }
                }
                CHECK(maxDa <= 2e-6f);
                CHECK(differ < n / 1000);
            }
        }
    }
}

TEST_CASE("stepOpacity (scalar and every SIMD target) is 1 - (1 - alpha)^(ds / dref)",
          "[render][simd][tf]") {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> A(0.f, 1.f), S(0.f, 3.f);
    const float refLength = 1.7f;
    const int n = 5000;
    std::vector<float> alpha(n), ds(n), got(n);
    for (int k = 0; k < n; ++k) {
        alpha[k] = k == 0 ? 0.f : std::min(A(rng), detail::kMaxAlpha);
        ds[k] = k == 1 ? 0.f : S(rng) * refLength;
    }
    for (int k = 0; k < n; ++k) {
        const float as = detail::stepOpacity(alpha[k], ds[k], 1.f / refLength);
        CAPTURE(alpha[k], ds[k]);
        CHECK(as == Approx(stepAlpha(alpha[k], ds[k], refLength)).margin(2e-6));
    }
    CHECK(detail::stepOpacity(0.37f, refLength, 1.f / refLength) == Approx(0.37f));
    for (const std::int64_t target : detail::supportedSimdTargets()) {
        const detail::ScopedSimdTarget scoped(target);
        CAPTURE(detail::simdTargetName(target));
        detail::stepOpacitySimd(alpha.data(), ds.data(), 1.f / refLength, n, got.data());
        float maxD = 0.f;
        for (int k = 0; k < n; ++k)
            maxD = std::max(maxD, std::abs(got[k] - float(stepAlpha(alpha[k], ds[k], refLength))));
        CHECK(maxD <= 2e-6f);
    }
}
