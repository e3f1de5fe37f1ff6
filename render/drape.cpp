#include "render/drape.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace lakecast {

namespace {
std::atomic<std::uint64_t> nextDrapeId{1};
}

BedDrape::BedDrape(const GridGeometry &grid, std::vector<float> values, TfTable tf)
    : m_nx(grid.nx),
      m_ny(grid.ny),
      m_x0(grid.x0),
      m_y0(grid.y0),
      m_invDx(1.f / grid.dx),
      m_invDy(1.f / grid.dy),
      m_xHi(grid.x0 + (float(grid.nx) - 0.5f) * grid.dx),
      m_yHi(grid.y0 + (float(grid.ny) - 0.5f) * grid.dy),
      m_values(std::move(values)),
      m_tf(std::move(tf)),
      m_id(nextDrapeId++) {
    if (m_values.size() != grid.columnCount())
        throw std::invalid_argument("BedDrape: expected one value per grid column");
    if (m_tf.coloursLinear.empty() || m_tf.bins < 1)
        throw std::invalid_argument("BedDrape: the TF has no colours");
}

float BedDrape::valueAt(float x, float y) const {
    const float xLo = m_x0 - 0.5f / m_invDx, yLo = m_y0 - 0.5f / m_invDy;
    if (!(x >= xLo && x <= m_xHi && y >= yLo && y <= m_yHi))
        return std::numeric_limits<float>::quiet_NaN();
    const float fi = std::clamp((x - m_x0) * m_invDx, 0.f, float(m_nx - 1));
    const float fj = std::clamp((y - m_y0) * m_invDy, 0.f, float(m_ny - 1));
    const int i0 = std::min(int(fi), std::max(m_nx - 2, 0)), i1 = std::min(i0 + 1, m_nx - 1);
    const int j0 = std::min(int(fj), std::max(m_ny - 2, 0)), j1 = std::min(j0 + 1, m_ny - 1);
    const float ti = fi - float(i0), tj = fj - float(j0);
    const float v[4] = {
        m_values[std::size_t(j0) * m_nx + i0], m_values[std::size_t(j0) * m_nx + i1],
        m_values[std::size_t(j1) * m_nx + i0], m_values[std::size_t(j1) * m_nx + i1]};
    const float w[4] = {(1 - ti) * (1 - tj), ti * (1 - tj), (1 - ti) * tj, ti * tj};
    float sum = 0.f, wsum = 0.f;
    for (int c = 0; c < 4; ++c)
        if (!std::isnan(v[c]) && w[c] > 0.f) {
            sum += w[c] * v[c];
            wsum += w[c];
        }
    return wsum > 0.f ? sum / wsum : std::numeric_limits<float>::quiet_NaN();
}

glm::vec3 BedDrape::albedo(float x, float y, glm::vec3 fallback) const {
    const float v = valueAt(x, y);
    if (std::isnan(v)) return fallback;
    return m_tf.coloursLinear[std::size_t(m_tf.colourIndex(m_tf.normalise(v)))];
}

}  // namespace lakecast
