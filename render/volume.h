// volume.h -- one time step of a lake grid prepared for sampling in render space (docs/method.md
// §2).
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <ostream>
#include <vector>

#include "render/bounds.h"
#include "render/detail/volume_view.h"
#include "render/volume_grid.h"

namespace lakecast {

/// A GridGeometry plus one time step of values, ready for the marchers.
///
/// Render space: lake-local metres x east, y north, z up with the water surface at z = 0;
/// render z = world z * exaggeration (true depth d = -z / E). Samples sit at cell centres
/// (x0 + i*dx, y0 + j*dy, layer centre of k); the box spans whole cells horizontally and
/// [-Hmax*E, 0] vertically. Sigma layers: d = levels[k] * H(x, y), H bilinear between
/// column centres; z-level layers: d = levels[k]. Outside the centres the coordinates clamp
/// to the first / last centre. Trilinear in (i, j, k) with the weights renormalised over
/// the non-blank corners; all eight blank, a land column (NaN depth) under the point, or a
/// point outside the box is transparent (NaN).
class Volume {
  public:
    /// Prepares the static part (depths, layer table, bounds). Throws lakecast::Error on a
    /// grid that cannot be sampled (empty, non-increasing levels, bad spacing).
    Volume(const GridGeometry &grid, float exaggeration);

    /// Installs one time step: voxelCount() floats in GridGeometry::voxelIndex order, NaN
    /// blank. The values are copied.
    void setValues(const float *values);
    void setValues(const std::vector<float> &values);

    /// Value at a render-space point by the model's own sampling (sigma / z layers, blanks
    /// renormalised; docs/method.md §2); NaN if transparent. Sections and figures use it.
    float sample(glm::vec3 pRender) const;
    /// Value at a render-space point on the render grid (what the marchers see); NaN if
    /// transparent.
    float sampleRender(glm::vec3 pRender) const;
    /// Render grid: node count in z and its spacing (render units).
    int renderNodesZ() const { return m_view.nz; }
    float renderSpacingZ() const { return 1.f / m_view.invDz; }

    const GridGeometry &grid() const { return m_grid; }
    Bounds3 renderBounds() const { return m_bounds; }
    float exaggeration() const { return m_exaggeration; }
    /// The smallest exaggerated voxel spacing Delta_ref (render units): min(dx, dy, vertical
    /// layer spacing at the deepest column * E). The TF's refLength should be this.
    float smallestSpacing() const { return m_smallestSpacing; }
    /// Exaggerated vertical layer spacing used for gradients (render units).
    float verticalSpacing() const { return m_verticalSpacing; }
    float maxDepth() const { return m_maxDepth; }
    /// Bilinear column depth H in true metres at lake-local (x, y); NaN over a land column
    /// (the cell holding the point has no depth) and outside the box.
    float depthAt(float x, float y) const;
    bool hasValues() const { return m_hasValues; }
    /// A fingerprint of everything but the values (grid, column depths, layers, exaggeration):
    /// equal ids sample at the same places. Fixed at construction (FrameCache's key).
    std::uint64_t geometryId() const { return m_geometryId; }

    /// The flat view the marchers use; valid while this Volume lives and is not modified.
    const detail::VolumeView &view() const { return m_view; }

  private:
    void rebuildView();
    void buildRenderGrid();

    GridGeometry m_grid;
    float m_exaggeration = 1.f;
    float m_maxDepth = 0.f;
    float m_smallestSpacing = 1.f;
    float m_verticalSpacing = 1.f;
    Bounds3 m_bounds;
    std::vector<float> m_values;
    std::vector<int> m_levelLut;
    std::vector<float> m_render;  // the render grid (docs/method.md §2)
    int m_rnx = 2, m_rny = 2, m_nz = 2;
    float m_dz = 1.f;
    bool m_hasValues = false;
    std::uint64_t m_geometryId = 0;
    detail::VolumeView m_view;

  public:
    Volume(const Volume &other);
    Volume &operator=(const Volume &other);
    Volume(Volume &&other) noexcept;
    Volume &operator=(Volume &&other) noexcept;
    ~Volume() = default;
};

std::ostream &operator<<(std::ostream &os, const Volume &v);

// Inline: the bed shading calls it five times per bed pixel.
inline float Volume::depthAt(float x, float y) const {
    float fi, fj;
    if (!detail::columnCoords(m_view, x, y, fi, fj)) return detail::nanValue();
    return detail::bilinearDepth(m_view, fi, fj);
}

}  // namespace lakecast
