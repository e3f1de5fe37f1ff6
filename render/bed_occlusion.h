// bed_occlusion.h -- ambient occlusion of the lakebed: a horizon-based term per bathymetry
// column, precomputed once per Volume geometry and read bilinearly at a bed hit
// (docs/method.md §4, "Bed ambient occlusion").
#pragma once

#include <cstdint>
#include <vector>

namespace lakecast {

class Volume;

/// The share of the sky each bed column sees, from the heights of the bed around it.
///
/// At each column centre with a depth, for kDirections directions evenly spaced in azimuth
/// the bed is sampled out to `radius` (render units = lake-local metres horizontally). The
/// horizon is measured above the bed's tangent plane at the centre (its slope by central
/// differences), so a plane, however steep, is open and only concave relief occludes: the
/// largest rise of the bed above the tangent, as a tangent of an angle, each sample's rise
/// weighted by 1 - (t / radius)^2 at distance t so that far relief fades in smoothly.
/// Land and points outside the grid stand at the water surface (z = 0): the shore is a rim.
/// Heights are the drawn ones (z = -E * H) times `relief` (the hillshade's
/// surfaces.bed_relief, so the shading and the occlusion see the same relief).
/// Openness = 1 - mean over directions of (sin(horizon) - sin(tangent)), in [0, 1]: 1 on a
/// flat open bed and on a plane slope, lower at the foot of a slope and in a trench.
/// factor = openness ^ strength: 1 everywhere at strength 0.
class BedOcclusion {
  public:
    static constexpr int kDirections = 16;

    /// radius <= 0: the default, 5 % of the grid's longest horizontal extent (at least two
    /// cells). Throws std::invalid_argument on a negative strength.
    BedOcclusion(const Volume &volume, float strength, float relief, float radius = 0.f);

    /// The light factor (openness ^ strength) at lake-local (x, y): bilinear between column
    /// centres, the weights renormalised over columns with a depth (clamped to the edge
    /// columns outside the grid); 1 where none has one.
    float factorAt(float x, float y) const;
    /// Openness of column (i, j) (before the strength); 1 for a land column.
    float openness(int i, int j) const { return m_open[std::size_t(j) * m_nx + i]; }
    float strength() const { return m_strength; }
    float radius() const { return m_radius; }
    /// A number unique to this object (FrameCache's key).
    std::uint64_t id() const { return m_id; }

  private:
    int m_nx = 0, m_ny = 0;
    float m_x0 = 0.f, m_y0 = 0.f, m_invDx = 1.f, m_invDy = 1.f;
    float m_strength = 0.f, m_radius = 0.f;
    std::vector<float> m_open;    // per column, 1 on land
    std::vector<float> m_factor;  // openness ^ strength, NaN on land (skipped in factorAt)
    std::uint64_t m_id = 0;
};

}  // namespace lakecast
