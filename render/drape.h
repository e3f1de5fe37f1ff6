// drape.h -- a 2-D field draped on the lakebed: the bed's albedo at a point is the
// transfer function's colour of the field's value there (docs/method.md §8).
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

#include "render/tf_table.h"
#include "render/volume_grid.h"

namespace lakecast {

/// A field on the columns of a grid (bathymetry, surface elevation, a surface layer) and the
/// baked TF that colours it. The value at lake-local (x, y) is bilinear between column
/// centres with the weights renormalised over the non-blank ones (as Volume samples);
/// the albedo is tf.coloursLinear[tf.colourIndex(tf.normalise(value))], linear RGB.
class BedDrape {
  public:
    /// values: grid.columnCount() floats in columnIndex order, NaN blank, in the TF's value
    /// space (log values on a log scale). Throws std::invalid_argument on a wrong count or
    /// a TF without colours.
    BedDrape(const GridGeometry &grid, std::vector<float> values, TfTable tf);

    /// The field at lake-local (x, y); NaN outside the grid box or where every corner is
    /// blank.
    float valueAt(float x, float y) const;
    /// The TF colour (linear RGB) of valueAt(x, y); `fallback` where it is NaN.
    glm::vec3 albedo(float x, float y, glm::vec3 fallback) const;
    /// A number unique to this drape (FrameCache's key: a new drape is a new id).
    std::uint64_t id() const { return m_id; }
    const TfTable &tf() const { return m_tf; }

  private:
    int m_nx = 0, m_ny = 0;
    float m_x0 = 0.f, m_y0 = 0.f, m_invDx = 1.f, m_invDy = 1.f;
    float m_xHi = 0.f, m_yHi = 0.f;  // the grid box's east / north edges (x0 - dx/2 = west)
    std::vector<float> m_values;
    TfTable m_tf;
    std::uint64_t m_id = 0;
};

}  // namespace lakecast
