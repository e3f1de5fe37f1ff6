#include "render/volume.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "geometry/error.h"

namespace lakecast {

namespace {

constexpr int kMinLevelLut = 64;
/// Render grid: nodes per vertical spacing of the deepest column (the thinnest layer there).
constexpr int kRenderZRefine = 2;
/// Render grid size cap (nodes); beyond it the vertical spacing grows.
constexpr std::size_t kMaxRenderNodes = std::size_t(1) << 26;

/// FNV-1a over raw bytes.
std::uint64_t fnv1a(std::uint64_t h, const void *data, std::size_t bytes) {
    const auto *p = static_cast<const unsigned char *>(data);
    for (std::size_t i = 0; i < bytes; ++i) {
        h ^= p[i];
        h *= 0x100000001b3ULL;
    }
    return h;
}

std::uint64_t geometryFingerprint(const GridGeometry &g, float exaggeration) {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    const int dims[4] = {g.nx, g.ny, g.nk, int(g.vertical)};
    const float spacing[5] = {g.dx, g.dy, g.x0, g.y0, exaggeration};
    h = fnv1a(h, dims, sizeof dims);
    h = fnv1a(h, spacing, sizeof spacing);
    h = fnv1a(h, g.levels.data(), g.levels.size() * sizeof(float));
    return fnv1a(h, g.depth.data(), g.depth.size() * sizeof(float));
}

}  // namespace

Volume::Volume(const GridGeometry &grid, float exaggeration)
    : m_grid(grid), m_exaggeration(exaggeration) {
    // Validate what the sampler relies on
    if (grid.nx < 1 || grid.ny < 1 || grid.nk < 1) {
        std::ostringstream msg;
        msg << "volume grid: expected at least 1x1x1 cells, found " << grid.nx << "x" << grid.ny
            << "x" << grid.nk;
        throw Error(msg.str());
    }
    if (!(grid.dx > 0.f) || !(grid.dy > 0.f))
        throw Error("volume grid: cell spacing dx, dy must be positive, found " +
                    std::to_string(grid.dx) + ", " + std::to_string(grid.dy));
    if (!(exaggeration > 0.f) || !std::isfinite(exaggeration))
        throw Error("exaggeration: expected a positive number, found " +
                    std::to_string(exaggeration));
    if (grid.depth.size() != grid.columnCount())
        throw Error("volume grid: expected " + std::to_string(grid.columnCount()) +
                    " column depths, found " + std::to_string(grid.depth.size()));
    if (grid.levels.size() != std::size_t(grid.nk))
        throw Error("volume grid: expected " + std::to_string(grid.nk) + " layer levels, found " +
                    std::to_string(grid.levels.size()));
    for (int k = 1; k < grid.nk; ++k)
        if (!(grid.levels[k] > grid.levels[k - 1]))
            throw Error("volume grid: layer levels must increase with k; level " +
                        std::to_string(k) + " is " + std::to_string(grid.levels[k]) + " after " +
                        std::to_string(grid.levels[k - 1]));
    for (float &h : m_grid.depth)
        if (std::isfinite(h) && h < 0.f) h = 0.f;
    m_maxDepth = m_grid.maxDepth();

    // Bounds: whole cells horizontally, the deepest column vertically
    m_bounds.lo =
        glm::vec3(grid.x0 - 0.5f * grid.dx, grid.y0 - 0.5f * grid.dy, -m_maxDepth * exaggeration);
    m_bounds.hi = glm::vec3(grid.x0 + (float(grid.nx) - 0.5f) * grid.dx,
                            grid.y0 + (float(grid.ny) - 0.5f) * grid.dy, 0.f);

    // Reference spacing: min(dx, dy, vertical spacing at the deepest column, exaggerated)
    float minDl = 1.f;  // smallest level step in level units
    if (grid.nk > 1) {
        minDl = grid.levels[1] - grid.levels[0];
        for (int k = 2; k < grid.nk; ++k)
            minDl = std::min(minDl, grid.levels[k] - grid.levels[k - 1]);
    } else {
        minDl = grid.vertical == VerticalKind::Sigma ? 1.f : std::max(m_maxDepth, 1e-3f);
    }
    const float dzTrue = grid.vertical == VerticalKind::Sigma ? minDl * m_maxDepth : minDl;
    m_verticalSpacing = dzTrue > 0.f ? dzTrue * exaggeration : std::min(grid.dx, grid.dy);
    m_smallestSpacing = std::min({grid.dx, grid.dy, m_verticalSpacing});

    // Level inversion table: for each uniform bin, the lowest segment that can hold it
    const int nk = grid.nk;
    if (nk > 1) {
        const float first = grid.levels[0], last = grid.levels[nk - 1];
        const int size = std::max(kMinLevelLut, 4 * nk);
        const float scale = float(size) / (last - first);
        m_levelLut.assign(size, 0);
        int extra = 1;
        for (int b = 0; b < size; ++b) {
            // Bins are widened by half a bin each side to absorb rounding of the bin index.
            const float binLo = first + (float(b) - 0.5f) / scale;
            const float binHi = first + (float(b) + 1.5f) / scale;
            int m = 0;
            while (m < nk - 2 && grid.levels[m + 1] <= binLo) ++m;
            m_levelLut[b] = m;
            int steps = 0;
            for (int q = m + 1; q <= nk - 2; ++q)
                if (grid.levels[q] <= binHi) ++steps;
            extra = std::max(extra, steps + 1);
        }
        m_view.levelLutScale = scale;
        m_view.levelLutSize = size;
        m_view.levelLutExtra = extra;
    } else {
        m_levelLut.assign(1, 0);
        m_view.levelLutScale = 0.f;
        m_view.levelLutSize = 1;
        m_view.levelLutExtra = 0;
    }
    m_values.assign(grid.voxelCount(), detail::nanValue());
    // Render grid: the columns, and nodes every verticalSpacing / kRenderZRefine in z from the
    // surface to the deepest bed (at least 2 nodes each way)
    m_rnx = std::max(grid.nx, 2);
    m_rny = std::max(grid.ny, 2);
    const float zDepth = -m_bounds.lo.z;
    const std::size_t plane = std::size_t(m_rnx) * std::size_t(m_rny);
    if (zDepth > 0.f) {
        const float dz = m_verticalSpacing / float(kRenderZRefine);
        const double want = std::ceil(double(zDepth) / double(dz)) + 1.0;
        const double cap = std::max(2.0, double(kMaxRenderNodes / plane));
        m_nz = int(std::max(2.0, std::min(want, cap)));
        m_dz = zDepth / float(m_nz - 1);
    } else {
        m_nz = 2;
        m_dz = 1.f;
    }
    m_render.assign(plane * std::size_t(m_nz), detail::nanValue());
    m_geometryId = geometryFingerprint(m_grid, m_exaggeration);
    rebuildView();
}

void Volume::rebuildView() {
    detail::VolumeView &v = m_view;
    v.values = m_values.data();
    v.depth = m_grid.depth.data();
    v.nx = m_grid.nx;
    v.ny = m_grid.ny;
    v.nk = m_grid.nk;
    v.x0 = m_grid.x0;
    v.y0 = m_grid.y0;
    v.invDx = 1.f / m_grid.dx;
    v.invDy = 1.f / m_grid.dy;
    v.invExaggeration = 1.f / m_exaggeration;
    v.sigma = m_grid.vertical == VerticalKind::Sigma;
    v.levels = m_grid.levels.data();
    v.levelLut = m_levelLut.data();
    v.render = m_render.data();
    v.rnx = m_rnx;
    v.rny = m_rny;
    v.nz = m_nz;
    v.invDz = 1.f / m_dz;
    // A sliver of tolerance so samples on a face survive rounding.
    const glm::vec3 ext = m_bounds.extent();
    const float tol = 1e-5f;
    for (int a = 0; a < 3; ++a) {
        const float pad = tol * std::max(ext[a], 1e-3f) + 1e-6f * std::abs(m_bounds.hi[a]);
        v.boxLo[a] = m_bounds.lo[a] - pad;
        v.boxHi[a] = m_bounds.hi[a] + pad;
    }
}

Volume::Volume(const Volume &other)
    : m_grid(other.m_grid),
      m_exaggeration(other.m_exaggeration),
      m_maxDepth(other.m_maxDepth),
      m_smallestSpacing(other.m_smallestSpacing),
      m_verticalSpacing(other.m_verticalSpacing),
      m_bounds(other.m_bounds),
      m_values(other.m_values),
      m_levelLut(other.m_levelLut),
      m_render(other.m_render),
      m_rnx(other.m_rnx),
      m_rny(other.m_rny),
      m_nz(other.m_nz),
      m_dz(other.m_dz),
      m_hasValues(other.m_hasValues),
      m_geometryId(other.m_geometryId),
      m_view(other.m_view) {
    rebuildView();
}

Volume &Volume::operator=(const Volume &other) {
    if (this != &other) {
        Volume copy(other);
        *this = std::move(copy);
    }
    return *this;
}

Volume::Volume(Volume &&other) noexcept
    : m_grid(std::move(other.m_grid)),
      m_exaggeration(other.m_exaggeration),
      m_maxDepth(other.m_maxDepth),
      m_smallestSpacing(other.m_smallestSpacing),
      m_verticalSpacing(other.m_verticalSpacing),
      m_bounds(other.m_bounds),
      m_values(std::move(other.m_values)),
      m_levelLut(std::move(other.m_levelLut)),
      m_render(std::move(other.m_render)),
      m_rnx(other.m_rnx),
      m_rny(other.m_rny),
      m_nz(other.m_nz),
      m_dz(other.m_dz),
      m_hasValues(other.m_hasValues),
      m_geometryId(other.m_geometryId),
      m_view(other.m_view) {
    rebuildView();
}

Volume &Volume::operator=(Volume &&other) noexcept {
    m_grid = std::move(other.m_grid);
    m_exaggeration = other.m_exaggeration;
    m_maxDepth = other.m_maxDepth;
    m_smallestSpacing = other.m_smallestSpacing;
    m_verticalSpacing = other.m_verticalSpacing;
    m_bounds = other.m_bounds;
    m_values = std::move(other.m_values);
    m_levelLut = std::move(other.m_levelLut);
    m_render = std::move(other.m_render);
    m_rnx = other.m_rnx;
    m_rny = other.m_rny;
    m_nz = other.m_nz;
    m_dz = other.m_dz;
    m_hasValues = other.m_hasValues;
    m_geometryId = other.m_geometryId;
    m_view = other.m_view;
    rebuildView();
    return *this;
}

void Volume::setValues(const float *values) {
    std::copy(values, values + m_values.size(), m_values.begin());
    m_hasValues = true;
    rebuildView();
    buildRenderGrid();
}

void Volume::buildRenderGrid() {
    // Each water column's own profile at the node depths: k from its layer table (sigma: d / H
    // of that column), linear between the two layers, blanks renormalised as in sample(). The
    // depth grows with the node, so the layer segment is found by walking forward (the
    // segment invertLevels finds: the number of inner levels at or below s).
    const int nx = m_grid.nx, ny = m_grid.ny, nk = m_grid.nk, nz = m_nz;
    const std::size_t plane = std::size_t(m_rnx) * std::size_t(m_rny);
    const std::size_t layer = m_grid.columnCount();
    const float *levels = m_grid.levels.data();
    const bool sigma = m_grid.vertical == VerticalKind::Sigma;
    // valid[c]: column c holds values at every node (after the column pass a column is either
    // wholly valid or wholly blank). Rows of columns in parallel: each column writes only its
    // own nodes and flag.
    std::vector<unsigned char> valid(layer, 0);
    tbb::parallel_for(0, ny, [&](int j) {
        std::vector<float> column(static_cast<std::size_t>(nz));
        for (int i = 0; i < nx; ++i) {
            const std::size_t c = m_grid.columnIndex(i, j);
            float *dst = m_render.data() + std::size_t(j) * m_rnx + i;
            const float h = m_grid.depth[c];
            for (int kz = 0; kz < nz; ++kz) dst[std::size_t(kz) * plane] = detail::nanValue();
            if (std::isnan(h)) continue;  // land: filled from its neighbours below
            const float *src = m_values.data() + c;
            int lastValid = -1, m = 0;
            for (int kz = 0; kz < nz; ++kz) {
                const float d = float(kz) * m_dz / m_exaggeration;
                float fk = 0.f;
                if (nk > 1) {
                    const float s = std::min(
                        std::max(sigma ? (h > 0.f ? d / h : 0.f) : d, levels[0]), levels[nk - 1]);
                    while (m < nk - 2 && s >= levels[m + 1]) ++m;
                    fk = float(m) + (s - levels[m]) / (levels[m + 1] - levels[m]);
                }
                const int k0 = std::min(int(fk), std::max(nk - 2, 0));
                const int k1 = std::min(k0 + 1, nk - 1);
                const float tk = fk - float(k0);
                const float a = src[std::size_t(k0) * layer], b = src[std::size_t(k1) * layer];
                float sum = 0.f, wsum = 0.f;
                if (!std::isnan(a)) sum += (1.f - tk) * a, wsum += 1.f - tk;
                if (!std::isnan(b)) sum += tk * b, wsum += tk;
                column[kz] = wsum > 0.f ? sum / wsum : detail::nanValue();
                if (!std::isnan(column[kz])) lastValid = kz;
            }
            if (lastValid < 0) continue;  // a blank column stays blank
            // Blank nodes (e.g. below a z-level bed) take the nearest valid node of the column
            int prev = -1;
            for (int kz = 0; kz < nz; ++kz) {
                if (!std::isnan(column[kz])) {
                    prev = kz;
                    continue;
                }
                int next = kz + 1;
                while (next < nz && std::isnan(column[next])) ++next;
                const int pick =
                    prev < 0 ? next : (next >= nz || kz - prev <= next - kz ? prev : next);
                column[kz] = column[pick];
            }
            for (int kz = 0; kz < nz; ++kz) dst[std::size_t(kz) * plane] = column[kz];
            valid[c] = 1;
        }
    });
    // Blank columns next to valid ones take the mean of their valid 8-neighbours, node by
    // node: one ring for every blank column, a second one for land columns only. Then the
    // trilinear corners of every point over water are filled, and a blank water column stays
    // transparent about where the model sampler would find all its corners blank. In
    // parallel by rows: a pass writes only columns blank before it and reads only valid ones.
    std::vector<unsigned char> before;
    for (int pass = 0; pass < 2; ++pass) {
        before = valid;
        tbb::parallel_for(0, ny, [&](int j) {
            std::vector<int> nb;
            nb.reserve(8);
            for (int i = 0; i < nx; ++i) {
                const std::size_t c = m_grid.columnIndex(i, j);
                if (before[c]) continue;
                if (pass > 0 && !std::isnan(m_grid.depth[c])) continue;
                nb.clear();
                for (int b = std::max(j - 1, 0); b <= std::min(j + 1, ny - 1); ++b)
                    for (int a = std::max(i - 1, 0); a <= std::min(i + 1, nx - 1); ++a)
                        if (before[m_grid.columnIndex(a, b)]) nb.push_back(b * m_rnx + a);
                if (nb.empty()) continue;
                const float inv = 1.f / float(nb.size());
                float *dst = m_render.data() + std::size_t(j) * m_rnx + i;
                for (int kz = 0; kz < nz; ++kz) {
                    const float *p = m_render.data() + std::size_t(kz) * plane;
                    float sum = 0.f;
                    for (int q : nb) sum += p[q];
                    dst[std::size_t(kz) * plane] = sum * inv;
                }
                valid[c] = 1;
            }
        });
    }
    // A single column or row is stored twice
    for (int kz = 0; kz < nz; ++kz) {
        float *p = m_render.data() + std::size_t(kz) * plane;
        if (nx == 1)
            for (int j = 0; j < ny; ++j) p[std::size_t(j) * m_rnx + 1] = p[std::size_t(j) * m_rnx];
        if (ny == 1) std::copy(p, p + m_rnx, p + m_rnx);
    }
}

void Volume::setValues(const std::vector<float> &values) {
    if (values.size() != m_values.size())
        throw Error("volume values: expected " + std::to_string(m_values.size()) +
                    " voxels, found " + std::to_string(values.size()));
    setValues(values.data());
}

float Volume::sample(glm::vec3 p) const { return detail::sampleVolume(m_view, p.x, p.y, p.z); }

float Volume::sampleRender(glm::vec3 p) const {
    return detail::sampleRender(m_view, p.x, p.y, p.z);
}

std::ostream &operator<<(std::ostream &os, const Volume &v) {
    return os << "Volume{" << v.grid() << ", E=" << v.exaggeration() << ", " << v.renderBounds()
              << ", dref=" << v.smallestSpacing() << "}";
}

}  // namespace lakecast
