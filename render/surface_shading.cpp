#include "render/surface_shading.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>
#include <glm/vec4.hpp>
#include <memory>
#include <mutex>

#include "render/bed_occlusion.h"
#include "render/detail/shading_constants.h"
#include "render/framebuffer.h"
#include "render/drape.h"

namespace lakecast {

namespace {

constexpr float kAmbient = 0.35f;
const glm::vec3 kSand(0.48f, 0.42f, 0.32f);
const glm::vec3 kWall(0.36f, 0.33f, 0.30f);

glm::vec3 safeSun(const RenderSettings &s) {
    const float l = glm::length(s.sunDirection);
    return l > 0.f ? s.sunDirection / l : glm::vec3(0, 0, 1);
}

/// bedNormal for a known h = vol.depthAt(x, y).
glm::vec3 bedNormalAt(const Volume &vol, float x, float y, float h, float relief) {
    const GridGeometry &g = vol.grid();
    const float hx = 0.5f * g.dx, hy = 0.5f * g.dy;
    const float gx =
        detail::centralDifference(vol.depthAt(x - hx, y), h, vol.depthAt(x + hx, y), hx);
    const float gy =
        detail::centralDifference(vol.depthAt(x, y - hy), h, vol.depthAt(x, y + hy), hy);
    // The bed is z = -E * H(x, y): upward normal along (E * dH/dx, E * dH/dy, 1).
    const float e = vol.exaggeration() * relief;
    return glm::normalize(glm::vec3(e * gx, e * gy, 1.f));
}

/// bedNormalAt (relief 1) and the depth at the nodes of a grid twice as fine as the columns,
/// over the whole box (nodes x0 - dx/2 + i dx/2, i = 0 .. 2 nx, and the same in y), for one
/// Volume geometry. The bed shading interpolates it bilinearly instead of taking five depths
/// per hit: in a "pure" cell (its four nodes have a normal and the four columns of the column
/// cell it lies in all have a depth) Volume::depthAt is bilinear in the columns, so the
/// bilinear interpolation of the node depths is the same function (to float rounding).
struct BedNormalGrid {
    std::uint64_t geometryId = 0;
    float x0 = 0.f, y0 = 0.f, invStepX = 1.f, invStepY = 1.f;
    int nx = 0, ny = 0;
    std::vector<glm::vec4> n;         // unit normal (xyz), depth (w); NaN normal: none
    std::vector<std::uint8_t> pure;   // per cell (nx - 1) x (ny - 1)

    explicit BedNormalGrid(const Volume &vol) : geometryId(vol.geometryId()) {
        const GridGeometry &g = vol.grid();
        const float sx = 0.5f * g.dx, sy = 0.5f * g.dy;
        x0 = g.x0 - sx;
        y0 = g.y0 - sy;
        invStepX = 1.f / sx;
        invStepY = 1.f / sy;
        nx = 2 * g.nx + 1;
        ny = 2 * g.ny + 1;
        n.resize(std::size_t(nx) * std::size_t(ny));
        // The node depths first: a node's neighbours half a cell away are nodes too
        std::vector<float> h(std::size_t(nx) * std::size_t(ny));
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i)
                h[std::size_t(j) * nx + i] = vol.depthAt(x0 + float(i) * sx, y0 + float(j) * sy);
        // depthAt(px, py) at node (i, j)'s neighbour (px, py): the stored node depth where the
        // neighbour's position is bit for bit the node's, else computed
        auto depth = [&](int i, int j, float px, float py) {
            if (i >= 0 && i < nx && j >= 0 && j < ny && px == x0 + float(i) * sx &&
                py == y0 + float(j) * sy)
                return h[std::size_t(j) * nx + i];
            return vol.depthAt(px, py);
        };
        const float e = vol.exaggeration();
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                const float hc = h[std::size_t(j) * nx + i];
                const float x = x0 + float(i) * sx, y = y0 + float(j) * sy;
                const float hw = depth(i - 1, j, x - sx, y), he = depth(i + 1, j, x + sx, y),
                            hs = depth(i, j - 1, x, y - sy), hn = depth(i, j + 1, x, y + sy);
                // Near land or the box edge the differences are one-sided: no node there (NaN),
                // the shading takes the exact normal. Else bedNormalAt's central differences.
                const bool full = hc == hc && hw == hw && he == he && hs == hs && hn == hn;
                const glm::vec3 nn =
                    full ? glm::normalize(glm::vec3(e * ((he - hw) / (2.f * sx)),
                                                    e * ((hn - hs) / (2.f * sy)), 1.f))
                         : glm::vec3(detail::nanValue());
                n[std::size_t(j) * nx + i] = glm::vec4(nn, hc);
            }
        // Fine cell i spans column coordinates [(i - 1) / 2, i / 2]: inside the column grid
        // for 1 <= i <= 2 (g.nx - 1), in column cell (i - 1) / 2.
        pure.assign(std::size_t(nx - 1) * std::size_t(ny - 1), 0);
        auto wet = [&](int ci, int cj) {
            const float hc = g.depth[g.columnIndex(ci, cj)];
            return hc == hc;
        };
        for (int j = 1; j <= 2 * (g.ny - 1); ++j)
            for (int i = 1; i <= 2 * (g.nx - 1); ++i) {
                const int ci = (i - 1) / 2, cj = (j - 1) / 2;
                if (!(wet(ci, cj) && wet(ci + 1, cj) && wet(ci, cj + 1) && wet(ci + 1, cj + 1)))
                    continue;
                const glm::vec4 *r0 = &n[std::size_t(j) * nx + i], *r1 = r0 + nx;
                if (r0[0].z == r0[0].z && r0[1].z == r0[1].z && r1[0].z == r1[0].z &&
                    r1[1].z == r1[1].z && r0[0].w == r0[0].w && r0[1].w == r0[1].w &&
                    r1[0].w == r1[0].w && r1[1].w == r1[1].w)
                    pure[std::size_t(j) * (nx - 1) + i] = 1;
            }
    }

    /// The interpolated normal, or NaN where a corner node has none.
    glm::vec3 at(float x, float y) const {
        const float fx = std::clamp((x - x0) * invStepX, 0.f, float(nx - 1));
        const float fy = std::clamp((y - y0) * invStepY, 0.f, float(ny - 1));
        const int i = std::min(int(fx), nx - 2), j = std::min(int(fy), ny - 2);
        return glm::normalize(glm::vec3(bilinear(i, j, fx - float(i), fy - float(j))));
    }

    /// In a pure cell: the interpolated (not normalised) normal in xyz and the depth in w;
    /// false elsewhere (outside the grid, near land).
    bool pureAt(float x, float y, glm::vec4 &out) const {
        const float fx = (x - x0) * invStepX, fy = (y - y0) * invStepY;
        if (!(fx >= 0.f && fy >= 0.f && fx < float(nx - 1) && fy < float(ny - 1))) return false;
        const int i = int(fx), j = int(fy);
        if (!pure[std::size_t(j) * (nx - 1) + i]) return false;
        out = bilinear(i, j, fx - float(i), fy - float(j));
        return true;
    }

    /// The nodes of fine cell (i, j) interpolated at (tx, ty) in [0, 1]^2.
    glm::vec4 bilinear(int i, int j, float tx, float ty) const {
        const glm::vec4 *r0 = &n[std::size_t(j) * nx + i], *r1 = r0 + nx;
        return (1.f - ty) * ((1.f - tx) * r0[0] + tx * r0[1]) +
               ty * ((1.f - tx) * r1[0] + tx * r1[1]);
    }
};

/// The BedNormalGrid of vol's geometry: built once per geometry and process (the latest one
/// is kept), looked up without a lock while a thread keeps seeing the same geometry.
const BedNormalGrid &bedNormalGrid(const Volume &vol) {
    thread_local std::shared_ptr<const BedNormalGrid> mine;
    if (mine && mine->geometryId == vol.geometryId()) return *mine;
    static std::mutex mutex;
    static std::shared_ptr<const BedNormalGrid> latest;
    std::lock_guard<std::mutex> lock(mutex);
    if (!latest || latest->geometryId != vol.geometryId())
        latest = std::make_shared<const BedNormalGrid>(vol);
    mine = latest;
    return *mine;
}

/// safeSun(s), kept per thread while the sun direction stays the same.
glm::vec3 unitSun(const RenderSettings &s) {
    thread_local glm::vec3 raw(0.f), unit(0.f, 0.f, 1.f);
    if (!(s.sunDirection == raw)) {
        unit = safeSun(s);
        raw = s.sunDirection;
    }
    return unit;
}

}  // namespace

std::vector<glm::vec3> defaultBedTint() {
    // sRGB end points: light warm grey at the shore, dark slate grey at the deepest bed
    const glm::vec3 shore(0.66f, 0.64f, 0.60f), deep(0.30f, 0.31f, 0.32f);
    std::vector<glm::vec3> ramp(256);
    for (int i = 0; i < 256; ++i) {
        const glm::vec3 c = glm::mix(shore, deep, float(i) / 255.f);
        ramp[i] = glm::vec3(srgbToLinear(c.r), srgbToLinear(c.g), srgbToLinear(c.b));
    }
    return ramp;
}

glm::vec3 bedNormal(const Volume &vol, float x, float y, float relief) {
    return bedNormalAt(vol, x, y, vol.depthAt(x, y), relief);
}

glm::vec3 bedAlbedo(const Volume &vol, const RenderSettings &s, glm::vec3 /*p*/, float depth) {
    if (s.bedTintLinear.empty() || !(vol.maxDepth() > 0.f)) return kSand;
    const int size = int(s.bedTintLinear.size());
    const int q = std::clamp(int(depth / vol.maxDepth() * float(size)), 0, size - 1);
    return s.bedTintLinear[q];
}

glm::vec3 shadeBed(const Volume &vol, const RenderSettings &s, glm::vec3 p, float footprint) {
    const BedNormalGrid &grid = bedNormalGrid(vol);
    const float relief = std::max(s.bedRelief, 0.f);
    float depth, lambert;
    glm::vec3 n;  // the unit normal (for the contours)
    glm::vec4 v;
    if (grid.pureAt(p.x, p.y, v)) {
        // normalize(relief * n.xy, n.z) of n = normalize(v.xyz) is normalize(relief * v.xy, v.z)
        depth = v.w;
        const glm::vec3 w(relief * v.x, relief * v.y, v.z);
        const float d = glm::dot(w, unitSun(s));
        lambert = d > 0.f ? d / std::sqrt(glm::dot(w, w)) : 0.f;
        if (s.contourInterval > 0.f) n = glm::normalize(glm::vec3(v));
    } else {
        depth = vol.depthAt(p.x, p.y);
        // Over a land column (a smoothed grid-mask shoreline cuts across land-cell corners) the
        // volume has no depth: take the hit point's own, before the normal needs it
        if (depth != depth) depth = std::max(-p.z / vol.exaggeration(), 0.f);
        n = grid.at(p.x, p.y);
        if (n.z != n.z) n = bedNormalAt(vol, p.x, p.y, depth, 1.f);
        // Hillshade: the lighting sees the relief exaggerated by bedRelief (the geometry does not)
        const glm::vec3 nLight =
            relief == 1.f ? n : glm::normalize(glm::vec3(relief * n.x, relief * n.y, n.z));
        lambert = std::max(0.f, glm::dot(nLight, unitSun(s)));
    }
    glm::vec3 base = bedAlbedo(vol, s, p, depth);
    if (s.drape) base = s.drape->albedo(p.x, p.y, base);  // a 2-D field draped on the bed
    glm::vec3 c = base * (kAmbient + (1.f - kAmbient) * lambert);
    if (s.bedOcclusion) c *= s.bedOcclusion->factorAt(p.x, p.y);  // ambient occlusion
    if (s.contourInterval > 0.f) {
        // Distance to the nearest contour, converted to a horizontal distance by the slope
        const float level = std::round(depth / s.contourInterval);
        if (level >= 1.f) {
            const float dm = std::abs(depth - level * s.contourInterval);
            const float e = vol.exaggeration();
            const float slope = std::sqrt(n.x * n.x + n.y * n.y) / std::max(n.z, 1e-4f) / e;
            const float horizontal = slope > 1e-9f ? dm / slope : INFINITY;
            if (horizontal < 0.75f * footprint) c *= 0.3f;
        }
    }
    return c;
}

glm::vec3 shadeWall(const RenderSettings &s, glm::vec3 d) {
    glm::vec3 n(-d.x, -d.y, 0.f);
    const float l = glm::length(n);
    n = l > 1e-6f ? n / l : glm::vec3(0, 0, 1);
    return kWall * (kAmbient + (1.f - kAmbient) * std::max(0.f, glm::dot(n, unitSun(s))));
}

glm::vec3 waterSurfaceColour() { return glm::vec3(0.55f, 0.72f, 0.85f); }

}  // namespace lakecast
