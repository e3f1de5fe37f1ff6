// marcher.h -- the ray marchers: the scalar reference (the specification) and the Highway
// SIMD marcher with runtime dispatch. Both march the same spans on the same sample grid.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "geometry/ray_intervals.h"
#include "render/detail/classify.h"
#include "render/detail/volume_view.h"

namespace lakecast {

struct TfTable;

namespace detail {

/// Owns the arrays a TfView points into, including the classification lookup table, whose
/// depth rows span [0, maxDepthM] true metres (<= 0: as far as depthK * d = 8). Throws
/// lakecast::Error on an inconsistent table.
class PreparedTf {
  public:
    explicit PreparedTf(const TfTable &tf, float maxDepthM = 0.f);
    PreparedTf(const PreparedTf &) = delete;
    PreparedTf &operator=(const PreparedTf &) = delete;
    const TfView &view() const { return m_view; }

  private:
    void buildLut(float maxDepthM);
    std::vector<float> m_data;
    std::vector<float> m_lut;             // lambda, lutRows per entry
    std::vector<std::uint64_t> m_lutRgb;  // packed colour per entry
    TfView m_view;
};

/// One stretch of a ray to march, [t0, t1) in render units.
struct MarchSpan {
    float t0 = 0.f, t1 = 0.f;
};

/// A ray prepared for marching: unit direction, the origin of its global sample grid, the
/// spans (water intervals clipped to the grid box, cut at the first opaque surface), and the
/// premultiplied colour / alpha composited in front of them (e.g. the water surface).
struct MarchRay {
    glm::vec3 o{0.f}, d{0.f, 0.f, -1.f};
    float tGrid = 0.f;   // samples at t_n = tGrid + (n + jitter) * dt
    float jitter = 0.f;  // [0, 1)
    int spanCount = 0;
    MarchSpan spans[RayIntervals::kMaxIntervals];
    glm::vec3 c{0.f};
    float a = 0.f;
};

struct MarchResult {
    glm::vec3 c{0.f};
    float a = 0.f;
    std::uint32_t samples = 0;
};

struct MarchParams {
    float dt = 1.f;                    // step along the ray, render units
    float earlyExit = 0.995f;          // stop once alpha reaches this
    bool shading = false;              // Blinn-Phong with a headlight, normal = -gradient
    float gradH[3] = {1.f, 1.f, 1.f};  // central-difference half steps (render units)
    /// The reference path (marchScalar only; marchSimd hands it to marchScalar): the model's
    /// own sampling (Volume::sample) and the closed-form TF instead of the render grid and
    /// the lookup table. For tests that bound what the render grid and the table change.
    bool reference = false;
};

/// The spans of a batch of rays flattened into "tasks", as marchSimd marches them (one per
/// span that yields a sample: its ends, its first sample and whether it is single) and the rays
/// that have tasks (origin, direction, grid, colour in front: what a lane takes with a new ray,
/// so marching reads these compact rows and not the MarchRays). A
/// task's first sample index n0 is found once, as SampleCursor does it; a span too short for a
/// grid point is a `single` task (one sample at its middle, of length b - a); a span that
/// yields no sample is dropped. They depend on the rays, the step and the early exit only, so
/// a caller that marches the same rays again (a FrameCache) keeps them: marchSimd rebuilds
/// them when the ray count, dt, earlyExit or the dispatched target differ from what they were
/// built with; the caller sets `valid = false` when it changes the rays.
struct MarchTasks {
    std::vector<float> f;            // kFields floats per task
    std::vector<int> ray;            // ray of each task
    std::vector<std::uint8_t> last;  // the last task of its ray
    std::vector<int> firstOfRay;     // first task of each ray that has one, in ray order
    std::vector<float> rayF;         // kRayFields floats per ray that has a task, in ray order
    std::vector<int> empty;          // the rays with no task (their result is what is in front)
    enum { kA, kB, kN0, kSingle, kFields };
    enum { kOx, kOy, kOz, kDx, kDy, kDz, kTGrid, kJitter, kCr, kCg, kCb, kCa, kRayFields };
    bool valid = false;  // built for the rays below (set by marchSimd when kept)
    int rays = 0;
    float dt = 0.f, earlyExit = 0.f;
    std::int64_t target = 0;
    std::size_t memoryBytes() const;
};

/// Walks the samples of one ray: the global grid t_n, restricted to the spans. Each sample
/// stands for the stretch between the midpoints to its neighbours, cut at the span ends, so
/// the lengths of a span's samples add up to its length exactly. A span too short to hold a
/// grid point gets one sample at its middle. Shared by both marchers so they visit the same
/// (t, ds) sequence.
struct SampleCursor {
    int span = 0;
    int n = 0;
    bool fresh = true;

    bool next(const MarchRay &r, float dt, float &t, float &ds) {
        while (span < r.spanCount) {
            const float a = r.spans[span].t0, b = r.spans[span].t1;
            if (fresh) {
                fresh = false;
                n = int(std::ceil((a - r.tGrid) / dt - r.jitter));
                if (r.tGrid + (float(n) + r.jitter) * dt < a) ++n;
                const float tFirst = r.tGrid + (float(n) + r.jitter) * dt;
                if (!(tFirst < b)) {
                    ++span;
                    fresh = true;
                    if (b > a) {
                        t = 0.5f * (a + b);
                        ds = b - a;
                        return true;
                    }
                    continue;
                }
            }
            t = r.tGrid + (float(n) + r.jitter) * dt;
            if (!(t < b)) {
                ++span;
                fresh = true;
                continue;
            }
            const float lower = t - dt < a ? a : t - 0.5f * dt;
            const float upper = t + dt >= b ? b : t + 0.5f * dt;
            ds = upper - lower;
            ++n;
            return true;
        }
        return false;
    }
};

/// One sample of a ray as marchScalar composites it (for tracePixel and tests).
struct SampleEvent {
    int index = 0;            // sample number along the ray
    float t = 0.f, ds = 0.f;  // position along the ray and the length it stands for
    glm::vec3 p{0.f};         // render-space position
    float value = 0.f;        // sampled value; NaN = blank (nothing composited)
    float depthM = 0.f;       // true depth, metres
    float alpha = 0.f;        // opacity of a reference-length segment (classification)
    float alphaS = 0.f;       // opacity of this sample (opacity-corrected for ds)
    glm::vec3 colour{0.f};    // the sample's linear colour after shading
    glm::vec3 c{0.f};         // premultiplied colour accumulated so far (after this sample)
    float a = 0.f;            // alpha accumulated so far (after this sample)
};

/// Receives every sample marchScalar takes.
class SampleObserver {
  public:
    virtual ~SampleObserver() = default;
    virtual void sample(int ray, const SampleEvent &e) = 0;
};

/// Scalar reference marcher: front-to-back, premultiplied, opacity-corrected compositing
/// (docs/method.md §4) of n rays. With an observer, every sample is reported as it is composited
/// (the same code path; without one the reports compile away).
void marchScalar(const VolumeView &vol, const TfView &tf, const MarchParams &p,
                 const MarchRay *rays, int n, MarchResult *out, SampleObserver *observer = nullptr);

/// Highway marcher: Lanes() rays at once as SoA, lanes refilled as rays finish. Agrees with
/// marchScalar within kSimdTolerance per channel on every compiled target. `keep`: the rays'
/// tasks kept between calls (built when not valid for these rays and parameters), or nullptr
/// (built in per-thread scratch every call); the results are the same bit for bit.
void marchSimd(const VolumeView &vol, const TfView &tf, const MarchParams &p, const MarchRay *rays,
               int n, MarchResult *out, MarchTasks *keep = nullptr);

/// classify and stepOpacity on the dispatched Highway target, n values at a time (tests:
/// the vector instantiation of the same formulas).
void classifySimd(const TfView &tf, const float *x, const float *depthM, int n, float *r, float *g,
                  float *b, float *alpha);
void stepOpacitySimd(const float *alpha, const float *ds, float invRefLength, int n, float *out);

/// The stated bound between marchSimd and marchScalar, per channel (colour and alpha).
constexpr float kSimdTolerance = 1e-4f;

/// Highway targets compiled into this binary and supported by this CPU (bits).
std::vector<std::int64_t> supportedSimdTargets();
std::string simdTargetName(std::int64_t target);

/// For tests: restricts dispatch to `target` (0 restores the default) while it lives.
class ScopedSimdTarget {
  public:
    explicit ScopedSimdTarget(std::int64_t target);
    ~ScopedSimdTarget();
    ScopedSimdTarget(const ScopedSimdTarget &) = delete;
    ScopedSimdTarget &operator=(const ScopedSimdTarget &) = delete;
};

}  // namespace detail

/// The Highway target chosen at run time for marchSimd (e.g. "AVX3").
std::string simdTargetName();
/// Every target compiled into this binary (whether or not this CPU supports it).
std::vector<std::string> compiledSimdTargets();

}  // namespace lakecast
