// shell_scene.cpp -- Embree scene over the lake shell and the per-ray interval queries.
//
// Two ways to find the crossings (measured in bench/bench_intervals.cpp):
//  - AllHits: one traversal to +inf, a context filter records and rejects every hit;
//  - Walk: closest-hit queries, each starting just past the previous hit. With the
//    analytic surface, the WaterSurface triangles are replaced by the plane z = 0: only
//    bed + walls are in the traced scene, and a plane crossing going down is water iff
//    the next bed/wall crossing is an exit. A walk whose crossings do not alternate
//    (a grazing ray whose coincident pair was half skipped) is redone with AllHits.
#include "geometry/shell_scene.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <limits>
#include <utility>
#include <vector>

#include "geometry/embree_device.h"
#include "geometry/error.h"
#include "geometry/shell_mesh.h"
#include "geometry/triangle_grid.h"

namespace lakecast {

namespace {

constexpr int kMaxHits = 64;
constexpr int kMaxSteps = kMaxHits;
constexpr int kPacket = 16;
constexpr float kInf = std::numeric_limits<float>::infinity();

/// Lane i of a 16-ray packet from o along d over [tnear, tfar], with no hit yet.
void setPacketLane(RTCRayHit16 &rh, int i, glm::vec3 o, glm::vec3 d, float tnear, float tfar) {
    rh.ray.org_x[i] = o.x, rh.ray.org_y[i] = o.y, rh.ray.org_z[i] = o.z;
    rh.ray.dir_x[i] = d.x, rh.ray.dir_y[i] = d.y, rh.ray.dir_z[i] = d.z;
    rh.ray.tnear[i] = tnear;
    rh.ray.tfar[i] = tfar;
    rh.ray.time[i] = 0.f;
    rh.ray.mask[i] = 0xFFFFFFFFu;
    rh.ray.id[i] = unsigned(i);
    rh.ray.flags[i] = 0;
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
}

/// A single Embree ray/hit record from o along d over [tnear, tfar], with no hit yet.
RTCRayHit makeRayHit(glm::vec3 o, glm::vec3 d, float tnear, float tfar) {
    RTCRayHit rh;
    rh.ray.org_x = o.x, rh.ray.org_y = o.y, rh.ray.org_z = o.z;
    rh.ray.dir_x = d.x, rh.ray.dir_y = d.y, rh.ray.dir_z = d.z;
    rh.ray.tnear = tnear;
    rh.ray.tfar = tfar;
    rh.ray.time = 0.f;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    return rh;
}

/// Per-ray crossing storage. The array is deliberately left uninitialised (a union):
/// zero-filling 64 hits per ray cost more than the queries on the reference scene.
struct HitBuffer {
    HitBuffer() {}
    int count = 0;
    bool overflow = false;
    union {
        BoundaryHit hits[kMaxHits];
    };
};

/// RTCIntersectContext first, so Embree's context pointer is ours.
struct CollectContext {
    RTCIntersectContext ctx;
    HitBuffer *buffers;   // indexed by ray id
    const Surface *tags;  // indexed by primID
};

void collectAllHits(const RTCFilterFunctionNArguments *args) {
    auto *cc = reinterpret_cast<CollectContext *>(args->context);
    const unsigned n = args->N;
    for (unsigned i = 0; i < n; ++i) {
        if (args->valid[i] != -1) continue;
        args->valid[i] = 0;  // reject: traversal goes on and reports every hit
        const unsigned id = RTCRayN_id(args->ray, n, i);
        HitBuffer &b = cc->buffers[id];
        if (b.count == kMaxHits) {
            b.overflow = true;
            continue;
        }
        const float dn = RTCRayN_dir_x(args->ray, n, i) * RTCHitN_Ng_x(args->hit, n, i) +
                         RTCRayN_dir_y(args->ray, n, i) * RTCHitN_Ng_y(args->hit, n, i) +
                         RTCRayN_dir_z(args->ray, n, i) * RTCHitN_Ng_z(args->hit, n, i);
        const unsigned prim = RTCHitN_primID(args->hit, n, i);
        b.hits[b.count++] =
            BoundaryHit{RTCRayN_tfar(args->ray, n, i), dn < 0.f, prim, cc->tags[prim]};
    }
}

void sortHits(BoundaryHit *h, int n) {
    for (int i = 1; i < n; ++i) {
        const BoundaryHit x = h[i];
        int j = i - 1;
        while (j >= 0 && h[j].t > x.t) {
            h[j + 1] = h[j];
            --j;
        }
        h[j + 1] = x;
    }
}

struct SceneData {
    RTCScene scene = nullptr;
    std::vector<Surface> tags;
};

SceneData buildScene(const EmbreeDevice &device, const ShellMesh &mesh, bool skipSurface) {
    RTCDevice dev = device.handle();
    SceneData sd;
    std::vector<std::uint32_t> idx;
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        if (skipSurface && mesh.surface[t] == Surface::WaterSurface) continue;
        for (int c = 0; c < 3; ++c) idx.push_back(mesh.indices[3 * t + c]);
        sd.tags.push_back(mesh.surface[t]);
    }
    sd.scene = rtcNewScene(dev);
    rtcSetSceneFlags(sd.scene, RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
    rtcSetSceneBuildQuality(sd.scene, RTC_BUILD_QUALITY_HIGH);
    RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto *vb = static_cast<float *>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.vertices.size()));
    auto *ib = static_cast<unsigned *>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), idx.size() / 3));
    if (vb && ib) {
        for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
            vb[3 * v] = mesh.vertices[v].x;
            vb[3 * v + 1] = mesh.vertices[v].y;
            vb[3 * v + 2] = mesh.vertices[v].z;
        }
        std::copy(idx.begin(), idx.end(), ib);
    }
    rtcSetGeometryBuildQuality(g, RTC_BUILD_QUALITY_HIGH);
    rtcCommitGeometry(g);
    rtcAttachGeometry(sd.scene, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(sd.scene);
    try {
        device.throwIfError("building the lake shell scene");
    } catch (...) {
        rtcReleaseScene(sd.scene);
        throw;
    }
    return sd;
}

/// Per-ray state of a closest-hit walk.
struct Walk {
    glm::vec3 o, d;
    float tMin, tMax;
    float tNext;   // next query starts here
    float tFar;    // nothing can be hit beyond (box exit)
    float tPlane;  // crossing of z = 0 (analytic surface)
    float eps;     // absolute skip past a hit
    bool planePending;
    bool inside;  // current state (analytic surface: known from the start)
    bool done;
    bool broken;  // crossings did not alternate: redo with AllHits
    bool originKnown;
    int steps;
    HitBuffer hb;

    void push(float t, bool entering, std::uint32_t prim, Surface s) {
        if (entering == inside) broken = true;  // same sign twice: a half-skipped pair
        inside = entering;
        if (hb.count == kMaxHits) {
            hb.overflow = true;
            return;
        }
        hb.hits[hb.count++] = BoundaryHit{t, entering, prim, s};
    }
};

}  // namespace

struct ShellScene::Impl {
    RTCDevice device = nullptr;
    SceneData full;   // every triangle (AllHits, fallback)
    SceneData walls;  // bed + walls (Walk with the analytic surface)
    IntervalMethod method = IntervalMethod::AllHits;
    bool plane = false;    // Walk with the analytic surface
    bool useGrid = false;  // the walk's queries go to `grid` (bed + walls, walls' prim ids)
    TriangleGrid grid;
    std::vector<std::uint32_t> wallsToMesh;  // walls scene's primitive -> mesh triangle
    bool stopAtOpaque = false;
    bool lake = false;  // surface at z = 0, nothing above: the origin state is decidable
    glm::vec3 lo{0.f}, hi{0.f};
    float extent = 1.f;
    std::uint64_t id = 0;
    std::vector<glm::vec3> vertices;
    std::vector<std::uint32_t> indices;

    ~Impl() {
        if (full.scene) rtcReleaseScene(full.scene);
        if (walls.scene) rtcReleaseScene(walls.scene);
        if (device) rtcReleaseDevice(device);
    }

    /// Slab test against the mesh box widened by a margin; false if missed.
    bool clipBox(const glm::vec3 &o, const glm::vec3 &d, float &t0, float &t1) const {
        const float m = 1e-4f * extent;
        t0 = -kInf;
        t1 = kInf;
        for (int a = 0; a < 3; ++a) {
            const float lo_ = lo[a] - m, hi_ = hi[a] + m;
            if (d[a] == 0.f) {
                if (o[a] < lo_ || o[a] > hi_) return false;
                continue;
            }
            const float inv = 1.f / d[a];
            float ta = (lo_ - o[a]) * inv, tb = (hi_ - o[a]) * inv;
            if (ta > tb) std::swap(ta, tb);
            t0 = std::max(t0, ta);
            t1 = std::min(t1, tb);
        }
        return t0 <= t1;
    }

    /// Whether the ray origin is inside the water: 1 / 0, or -1 when undecidable (a mesh
    /// that is not a lake; then the first crossing decides).
    int originState(const Ray &ray) const noexcept {
        if (!lake) return -1;
        const glm::vec3 p = ray.o + ray.tMin * ray.d;  // the state at tMin, not at o
        if (p.z >= 0.f) return 0;                      // all geometry is at z <= 0
        return pointInside(p) ? 1 : 0;
    }

    /// Crossings (sorted) are consistent: the coincident groups alternate in sign starting
    /// from the origin state, and the ray (traced to +inf) ends outside.
    static bool consistent(const BoundaryHit *h, int n, int origin) noexcept {
        int state = origin;
        for (int i = 0; i < n;) {
            const float tg = h[i].t, tol = 4e-6f * std::fabs(tg);
            int net = 0, g = i;
            for (; g < n && h[g].t - tg <= tol; ++g) net += h[g].entering ? 1 : -1;
            i = g;
            if (net == 0) continue;
            const int next = net > 0 ? 1 : 0;
            if (state == -1) state = 1 - next;
            if (next == state) return false;
            state = next;
        }
        return state != 1;
    }

    void traceAll1(const glm::vec3 &o, const glm::vec3 &d, float tMin,
                   HitBuffer &hb) const noexcept {
        hb.count = 0;
        hb.overflow = false;
        CollectContext cc;
        rtcInitIntersectContext(&cc.ctx);
        cc.ctx.filter = collectAllHits;
        cc.buffers = &hb;
        cc.tags = full.tags.data();
        RTCRayHit rh = makeRayHit(o, d, tMin, kInf);
        rtcIntersect1(full.scene, &cc.ctx, &rh);
        sortHits(hb.hits, hb.count);
    }

    /// AllHits for one ray (also the fallback of a broken walk). Embree's robust mode is
    /// watertight along edges but a ray through a vertex exactly can slip between the
    /// triangles; such a ray's crossings are inconsistent and it is re-traced with its
    /// direction tilted by a few micro-radians (a few mm at the lake's scale).
    void allHits1(const Ray &ray, RayIntervals &out, int origin = -2) const noexcept {
        if (origin == -2) origin = originState(ray);
        HitBuffer hb;
        traceAll1(ray.o, ray.d, ray.tMin, hb);
        if (!consistent(hb.hits, hb.count, origin)) retryShifted(ray, hb, origin);
        finishAllHits(hb, ray, out, origin);
        truncateAtOpaque(out);
    }

    /// Re-traces from origins shifted sideways: horizontally and perpendicular to d, so a
    /// crossing of the flat water surface keeps its t exactly, by a few mm at the lake's
    /// scale (more than the rounding that let the ray slip through a vertex).
    void retryShifted(const Ray &ray, HitBuffer &hb, int origin) const noexcept {
        glm::vec3 p = glm::cross(ray.d, glm::vec3(0.f, 0.f, 1.f));
        if (glm::dot(p, p) < 1e-12f * glm::dot(ray.d, ray.d)) p = glm::vec3(1.f, 0.f, 0.f);
        p = glm::normalize(p);
        for (int attempt = 1; attempt <= 6; ++attempt) {
            const float shift =
                3e-7f * extent * float((attempt + 1) / 2) * (attempt % 2 ? 1.f : -1.f);
            traceAll1(ray.o + shift * p, ray.d, ray.tMin, hb);
            if (consistent(hb.hits, hb.count, origin)) return;
        }
    }

    static void finishAllHits(HitBuffer &hb, const Ray &ray, RayIntervals &out,
                              int origin) noexcept {
        // Traced to +inf: unless known, the ray starts inside iff its first crossing is
        // an exit.
        const int depth = origin >= 0 ? origin : (hb.count > 0 && !hb.hits[0].entering ? 1 : 0);
        buildIntervals(hb.hits, hb.count, depth, ray.tMin, ray.tMax, out);
        out.overflow = out.overflow || hb.overflow;
    }

    void truncateAtOpaque(RayIntervals &out) const noexcept {
        if (!stopAtOpaque) return;
        for (int k = 0; k < out.count; ++k)
            if (out.iv[k].exit == Surface::Bed || out.iv[k].exit == Surface::Wall) {
                out.count = k + 1;
                return;
            }
    }

    void allHitsN(const Ray *rays, int n, RayIntervals *out) const noexcept {
        alignas(64) RTCRayHit16 rh;
        alignas(64) int valid[kPacket];
        HitBuffer hb[kPacket];
        for (int base = 0; base < n; base += kPacket) {
            const int m = std::min(kPacket, n - base);
            CollectContext cc;
            rtcInitIntersectContext(&cc.ctx);
            cc.ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
            cc.ctx.filter = collectAllHits;
            cc.buffers = hb;
            cc.tags = full.tags.data();
            for (int i = 0; i < kPacket; ++i) {
                hb[i].count = 0;
                hb[i].overflow = false;
                const Ray &r = rays[base + std::min(i, m - 1)];
                valid[i] = i < m ? -1 : 0;
                setPacketLane(rh, i, r.o, r.d, r.tMin, kInf);
            }
            rtcIntersect16(valid, full.scene, &cc.ctx, &rh);
            for (int i = 0; i < m; ++i) {
                const Ray &r = rays[base + i];
                const int origin = originState(r);
                sortHits(hb[i].hits, hb[i].count);
                if (!consistent(hb[i].hits, hb[i].count, origin)) retryShifted(r, hb[i], origin);
                finishAllHits(hb[i], r, out[base + i], origin);
                truncateAtOpaque(out[base + i]);
            }
        }
    }

    /// Starts a walk; false when the ray cannot meet the shell (then `out` is empty).
    bool startWalk(const Ray &ray, Walk &w) const noexcept {
        w.o = ray.o;
        w.d = ray.d;
        w.tMin = ray.tMin;
        w.tMax = ray.tMax;
        w.hb.count = 0;
        w.hb.overflow = false;
        w.steps = 0;
        w.broken = false;
        w.done = false;
        float t0, t1;
        if (!clipBox(ray.o, ray.d, t0, t1) || t1 < ray.tMin) return false;
        const float dLen = std::sqrt(glm::dot(ray.d, ray.d));
        w.eps = 2e-5f * extent / std::max(dLen, 1e-30f);
        w.tNext = std::max(ray.tMin, t0);
        w.tFar = t1 + w.eps;
        w.planePending = false;
        w.tPlane = kInf;
        if (plane) {
            if (ray.d.z != 0.f) {
                w.tPlane = -ray.o.z / ray.d.z;
                w.planePending = w.tPlane >= ray.tMin;
            }
            w.inside = originState(ray) == 1;
            w.originKnown = true;
        } else {
            const int origin = originState(ray);
            w.originKnown = origin >= 0;
            w.inside = origin == 1;  // else decided by the first crossing
        }
        return true;
    }

    /// Inside test for a point below z = 0 (analytic-surface scene): the first bed/wall
    /// crossing straight down is an exit.
    bool pointInside(const glm::vec3 &p) const noexcept {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRayHit rh = makeRayHit(p, glm::vec3(0.f, 0.f, -1.f), 0.f, kInf);
        rtcIntersect1(walls.scene ? walls.scene : full.scene, &ctx, &rh);
        return rh.hit.geomID != RTC_INVALID_GEOMETRY_ID && rh.hit.Ng_z < 0.f;
    }

    /// Feeds the result of one closest-hit query into the walk.
    void advance(Walk &w, bool hit, float tH, float dn, std::uint32_t prim) const noexcept {
        const Surface *tags = plane ? walls.tags.data() : full.tags.data();
        if (!w.originKnown && w.hb.count == 0 && hit) w.inside = dn >= 0.f;  // first hit
        if (w.planePending && (!hit || w.tPlane <= tH)) {
            w.planePending = false;
            if (w.d.z < 0.f) {
                // Going down: the plane point is water iff the next crossing is an exit.
                if (hit && dn > 0.f) w.push(w.tPlane, true, ~0u, Surface::WaterSurface);
            } else {
                if (w.inside) w.push(w.tPlane, false, ~0u, Surface::WaterSurface);
                w.done = true;  // above z = 0 nothing can be hit
                return;
            }
        }
        if (!hit) {
            w.done = true;
            return;
        }
        const Surface tag = tags[prim];
        w.push(tH, dn < 0.f, prim, tag);
        if (stopAtOpaque && dn >= 0.f && !w.broken &&
            (tag == Surface::Bed || tag == Surface::Wall)) {
            w.done = true;  // the first opaque exit: nothing behind it is needed
            return;
        }
        w.tNext = tH + std::max(w.eps, 1e-6f * std::fabs(tH));
        if (++w.steps >= kMaxSteps || w.tNext > w.tFar) {
            if (w.planePending) {
                advance(w, false, kInf, 0.f, 0);
                return;
            }
            w.done = true;
        }
    }

    float searchLimit(const Walk &w) const noexcept {
        if (plane && w.d.z > 0.f) return std::min(w.tFar, w.tPlane + w.eps);
        return w.tFar;
    }

    void walk1(const Ray &ray, RayIntervals &out) const noexcept {
        Walk w;
        if (!startWalk(ray, w)) {
            out.count = 0;
            out.overflow = false;
            return;
        }
        // With the analytic surface the origin state is known from the start.
        const bool originInside = w.inside;
        RTCScene scene = plane ? walls.scene : full.scene;
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        while (!w.done) {
            if (useGrid) {
                const float tfar = searchLimit(w);
                if (w.tNext > tfar) {
                    advance(w, false, kInf, 0.f, 0);
                    continue;
                }
                GridHit gh;
                if (grid.closestHit(w.o, w.d, w.tNext, tfar, gh))
                    advance(w, true, gh.t, gh.dn, gh.prim);
                else
                    advance(w, false, kInf, 0.f, 0);
                continue;
            }
            RTCRayHit rh = makeRayHit(w.o, w.d, w.tNext, searchLimit(w));
            if (rh.ray.tnear > rh.ray.tfar) {
                advance(w, false, kInf, 0.f, 0);
                continue;
            }
            rtcIntersect1(scene, &ctx, &rh);
            const bool hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
            const float dn = w.d.x * rh.hit.Ng_x + w.d.y * rh.hit.Ng_y + w.d.z * rh.hit.Ng_z;
            advance(w, hit, rh.ray.tfar, dn, rh.hit.primID);
        }
        finishWalk(ray, w, out, originInside);
    }

    void finishWalk(const Ray &ray, Walk &w, RayIntervals &out, bool originInside) const noexcept {
        if (w.broken || w.inside || w.hb.overflow) {
            allHits1(ray, out, w.originKnown ? int(originInside) : -1);
            return;
        }
        const int depth =
            w.originKnown ? int(originInside) : (w.hb.count > 0 && !w.hb.hits[0].entering ? 1 : 0);
        buildIntervals(w.hb.hits, w.hb.count, depth, ray.tMin, ray.tMax, out);
    }

    void walkN(const Ray *rays, int n, RayIntervals *out) const noexcept {
        if (useGrid) {  // no packets: each ray walks its own cells
            for (int i = 0; i < n; ++i) walk1(rays[i], out[i]);
            return;
        }
        RTCScene scene = plane ? walls.scene : full.scene;
        alignas(64) RTCRayHit16 rh;
        alignas(64) int valid[kPacket];
        Walk w[kPacket];
        bool origin[kPacket], started[kPacket];
        for (int base = 0; base < n; base += kPacket) {
            const int m = std::min(kPacket, n - base);
            int active = 0;
            for (int i = 0; i < kPacket; ++i) {
                started[i] = i < m && startWalk(rays[base + i], w[i]);
                if (started[i]) {
                    origin[i] = w[i].inside;
                    ++active;
                } else {
                    w[i].done = true;
                    if (i < m) out[base + i].count = 0, out[base + i].overflow = false;
                }
            }
            RTCIntersectContext ctx;
            rtcInitIntersectContext(&ctx);
            ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
            while (active > 0) {
                int queries = 0;
                for (int i = 0; i < kPacket; ++i) {
                    valid[i] = 0;
                    if (w[i].done) continue;
                    const float tfar = searchLimit(w[i]);
                    if (w[i].tNext > tfar) {
                        advance(w[i], false, kInf, 0.f, 0);
                        if (w[i].done) continue;
                    }
                    valid[i] = -1;
                    ++queries;
                    setPacketLane(rh, i, w[i].o, w[i].d, w[i].tNext, searchLimit(w[i]));
                }
                if (queries > 0) rtcIntersect16(valid, scene, &ctx, &rh);
                active = 0;
                for (int i = 0; i < kPacket; ++i) {
                    if (valid[i] == -1) {
                        const bool hit = rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
                        const float dn = w[i].d.x * rh.hit.Ng_x[i] + w[i].d.y * rh.hit.Ng_y[i] +
                                         w[i].d.z * rh.hit.Ng_z[i];
                        advance(w[i], hit, rh.ray.tfar[i], dn, rh.hit.primID[i]);
                    }
                    if (!w[i].done) ++active;
                }
            }
            for (int i = 0; i < m; ++i)
                if (started[i]) finishWalk(rays[base + i], w[i], out[base + i], origin[i]);
        }
    }
};

ShellScene::ShellScene(const EmbreeDevice &device, const ShellMesh &mesh,
                       const ShellSceneOptions &options)
    : m_impl(new Impl) {
    try {
        if (mesh.triangleCount() == 0 || mesh.surface.size() != mesh.triangleCount())
            throw Error("lake shell scene: the mesh has no triangles or no surface tags");
        for (std::uint32_t i : mesh.indices)
            if (i >= mesh.vertices.size())
                throw Error("lake shell scene: triangle index out of range");
        static std::atomic<std::uint64_t> nextId{1};
        m_impl->id = nextId++;
        m_impl->device = device.handle();
        rtcRetainDevice(m_impl->device);
        m_impl->lo = glm::vec3(kInf);
        m_impl->hi = glm::vec3(-kInf);
        for (const auto &v : mesh.vertices) {
            m_impl->lo = glm::min(m_impl->lo, v);
            m_impl->hi = glm::max(m_impl->hi, v);
        }
        const glm::vec3 ext = m_impl->hi - m_impl->lo;
        m_impl->extent = std::max({ext.x, ext.y, ext.z, 1e-6f});

        // The analytic surface needs every WaterSurface vertex exactly at z = 0 and
        // nothing above it.
        bool lakeShape = m_impl->hi.z <= 0.f;
        bool anySurface = false;
        for (std::size_t t = 0; t < mesh.triangleCount() && lakeShape; ++t) {
            if (mesh.surface[t] != Surface::WaterSurface) continue;
            anySurface = true;
            for (int c = 0; c < 3; ++c)
                if (mesh.vertices[mesh.indices[3 * t + c]].z != 0.f) lakeShape = false;
        }
        lakeShape = lakeShape && anySurface;
        const bool planeOk = lakeShape && options.analyticSurface;
        switch (options.method) {
            case IntervalMethod::AllHits:
                m_impl->method = IntervalMethod::AllHits;
                break;
            case IntervalMethod::Walk:
                m_impl->method = IntervalMethod::Walk;
                break;
            case IntervalMethod::Auto:
                m_impl->method = planeOk ? IntervalMethod::Walk : IntervalMethod::AllHits;
                break;
        }
        m_impl->lake = lakeShape;
        m_impl->stopAtOpaque = options.stopAtOpaque;
        m_impl->plane = planeOk && m_impl->method == IntervalMethod::Walk;
        m_impl->vertices = mesh.vertices;
        m_impl->indices = mesh.indices;
        m_impl->full = buildScene(device, mesh, false);
        if (m_impl->plane) m_impl->walls = buildScene(device, mesh, true);
        if (m_impl->plane && options.triangleGrid) {
            std::vector<std::uint32_t> wallIdx;  // in the walls scene's primitive order
            for (std::size_t t = 0; t < mesh.triangleCount(); ++t)
                if (mesh.surface[t] != Surface::WaterSurface)
                    for (int c = 0; c < 3; ++c) wallIdx.push_back(mesh.indices[3 * t + c]);
            m_impl->grid = TriangleGrid(mesh.vertices, wallIdx);
            m_impl->useGrid = !m_impl->grid.empty();
        }
        if (m_impl->plane)
            for (std::size_t t = 0; t < mesh.triangleCount(); ++t)
                if (mesh.surface[t] != Surface::WaterSurface)
                    m_impl->wallsToMesh.push_back(std::uint32_t(t));
        m_scene = m_impl->full.scene;
    } catch (...) {
        delete m_impl;
        m_impl = nullptr;
        throw;
    }
}

ShellScene::~ShellScene() { delete m_impl; }

ShellScene::ShellScene(ShellScene &&other) noexcept
    : m_scene(std::exchange(other.m_scene, nullptr)),
      m_impl(std::exchange(other.m_impl, nullptr)) {}

ShellScene &ShellScene::operator=(ShellScene &&other) noexcept {
    if (this != &other) {
        delete m_impl;
        m_scene = std::exchange(other.m_scene, nullptr);
        m_impl = std::exchange(other.m_impl, nullptr);
    }
    return *this;
}

IntervalMethod ShellScene::method() const { return m_impl->method; }
bool ShellScene::analyticSurface() const { return m_impl->plane; }
bool ShellScene::triangleGrid() const { return m_impl->useGrid; }
std::uint64_t ShellScene::id() const { return m_impl ? m_impl->id : 0; }
const std::vector<glm::vec3> &ShellScene::vertices() const { return m_impl->vertices; }
const std::vector<std::uint32_t> &ShellScene::indices() const { return m_impl->indices; }
glm::vec3 ShellScene::boundsMin() const { return m_impl->lo; }
glm::vec3 ShellScene::boundsMax() const { return m_impl->hi; }

bool ShellScene::closestCrossing(const Ray &ray, bool useGrid, BoundaryHit &hit) const noexcept {
    const Impl &m = *m_impl;
    if (!m.plane || !(ray.tMin <= ray.tMax)) return false;
    float t, dn;
    std::uint32_t prim;
    if (useGrid) {
        if (!m.useGrid) return false;
        GridHit gh;
        if (!m.grid.closestHit(ray.o, ray.d, ray.tMin, ray.tMax, gh)) return false;
        t = gh.t, dn = gh.dn, prim = gh.prim;
    } else {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRayHit rh = makeRayHit(ray.o, ray.d, ray.tMin, ray.tMax);
        rtcIntersect1(m.walls.scene, &ctx, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
        t = rh.ray.tfar, prim = rh.hit.primID;
        dn = ray.d.x * rh.hit.Ng_x + ray.d.y * rh.hit.Ng_y + ray.d.z * rh.hit.Ng_z;
    }
    hit = BoundaryHit{t, dn < 0.f, m.wallsToMesh[prim], m.walls.tags[prim]};
    return true;
}

void ShellScene::intervals(const Ray &ray, RayIntervals &out) const noexcept {
    if (m_impl->method == IntervalMethod::Walk)
        m_impl->walk1(ray, out);
    else
        m_impl->allHits1(ray, out);
}

void ShellScene::intervals(const Ray *rays, int n, RayIntervals *out) const noexcept {
    if (m_impl->method == IntervalMethod::Walk)
        m_impl->walkN(rays, n, out);
    else
        m_impl->allHitsN(rays, n, out);
}

void ShellScene::intervalsSingle(const Ray *rays, int n, RayIntervals *out) const noexcept {
    for (int i = 0; i < n; ++i) intervals(rays[i], out[i]);
}

}  // namespace lakecast
