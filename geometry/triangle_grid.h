// triangle_grid.h -- closest-hit queries over a triangle set by a 2-D uniform grid (a DDA
// in x, y), for height-field-like meshes: the lake shell's bed and walls.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

namespace lakecast {

/// The nearest crossing found by TriangleGrid::closestHit.
struct GridHit {
    float t = 0.f;
    /// dot(d, N) with N = cross(v1 - v0, v2 - v0) (outward for counter-clockwise seen from
    /// outside): < 0 entering, > 0 leaving.
    float dn = 0.f;
    std::uint32_t prim = 0;  // index of the triangle in the list the grid was built from
};

/// The triangles binned into a 2-D grid: each is listed in the cells its x-y projection
/// reaches (the triangle clipped to the cell's column widened by a small margin), and each
/// cell keeps the z range of the clipped parts. A query walks the cells the ray's x-y
/// projection crosses in order (Amanatides-Woo DDA), skips a cell when the ray is above or
/// below all of its triangles there, and tests the cell's triangles with a watertight
/// ray-triangle test (the ray-space shear of Woop, Benthin and Wald 2013; edge functions of
/// a shared edge are exact negatives, so a ray through an edge or vertex of a closed mesh
/// meets at least one of the triangles there). It stops when the nearest hit so far lies
/// before the next cell.
class TriangleGrid {
  public:
    TriangleGrid() = default;
    /// `indices` holds 3 vertex indices per triangle; prim = triangle number.
    TriangleGrid(const std::vector<glm::vec3> &vertices, const std::vector<std::uint32_t> &indices);

    /// Nearest crossing with t in [tnear, tfar] of p = o + t d; false if none.
    bool closestHit(const glm::vec3 &o, const glm::vec3 &d, float tnear, float tfar,
                    GridHit &hit) const noexcept;

    bool empty() const { return m_prim.empty(); }
    int cellsX() const { return m_nx; }
    int cellsY() const { return m_ny; }
    /// Triangle references over all cells, padding included (a triangle is listed in every
    /// cell it may touch).
    std::size_t references() const { return m_prim.size(); }

  private:
    /// References per block: each cell's references are padded to whole blocks.
    static constexpr int kLanes = 4;
    /// Vertex coordinates of every reference in blocks of kLanes references, structure of
    /// arrays inside a block (a cell's triangles are tested in a loop the compiler
    /// vectorises): coordinate c (v0.x, v0.y, v0.z, v1.x, ...) of reference r at
    /// m_blocks[(r / kLanes) * 9 * kLanes + c * kLanes + r % kLanes]; padding is NaN.
    std::vector<float> m_blocks;
    std::vector<std::uint32_t> m_prim;       // per reference: the triangle number (~0u: pad)
    std::vector<std::uint32_t> m_cellStart;  // m_nx * m_ny + 1 offsets into the references
    std::vector<float> m_zLo, m_zHi;         // per cell: z range of its triangles
    glm::vec3 m_lo{0.f}, m_hi{0.f};
    float m_cellX = 1.f, m_cellY = 1.f, m_zMargin = 0.f;
    int m_nx = 0, m_ny = 0;
};

}  // namespace lakecast
