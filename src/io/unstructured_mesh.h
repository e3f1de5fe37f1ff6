// unstructured_mesh.h -- a 2-D unstructured mesh (FVCOM triangles, UGRID triangles and
// quads) in lake-local metres: its boundary as a shoreline (outer rings and islands from the
// triangle adjacency) and its rasterisation onto a regular grid of columns (barycentric
// weights), which lets the structured pipeline render mesh fields unchanged.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "geometry/shoreline.h"

namespace lakecast {

/// Nodes in lake-local metres and triangles (0-based node indices). Quads and larger faces
/// are split into triangles; triangleFace maps each triangle back to its face (element).
struct UnstructuredMesh {
    std::vector<glm::dvec2> nodes;
    std::vector<std::array<int, 3>> triangles;
    std::vector<int> triangleFace;  // face index per triangle
    std::size_t faceCount = 0;
};

/// Reorients every triangle counter-clockwise (by its signed area) and returns how many were
/// clockwise. Degenerate (zero-area) triangles are kept as they are and counted in
/// *degenerate (may be null).
std::size_t orientCounterClockwise(UnstructuredMesh &mesh, std::size_t *degenerate = nullptr);

/// The mesh boundary: edges used by exactly one triangle, chained into closed rings. Rings
/// with positive signed area (counter-clockwise, the water on their left) are outer rings;
/// the others are islands, each assigned to the smallest outer ring that contains it.
/// Expects counter-clockwise triangles (orientCounterClockwise). Throws lakecast::Error when
/// an edge is shared by more than two triangles or the boundary edges do not close into
/// rings. The result is validated (validateShoreline) unless a ring touches another at a
/// node, which is reported in *note.
Shoreline meshBoundary(const UnstructuredMesh &mesh, std::string *note = nullptr);

/// Median length (m) of the mesh's distinct edges (0 for an empty mesh).
double medianEdgeLength(const UnstructuredMesh &mesh);

/// A regular grid of column centres x = x0 + i*dx, y = y0 + j*dy (lake-local metres) and,
/// for each column, the triangle containing its centre (-1 = outside the mesh) with the
/// centre's barycentric weights on the triangle's three nodes.
struct MeshRaster {
    int nx = 0, ny = 0;
    double x0 = 0.0, y0 = 0.0, dx = 1.0, dy = 1.0;
    std::vector<int> triangle;                  // per column (x fastest)
    std::vector<std::array<float, 3>> weights;  // per column
    std::size_t inside() const;                 // columns with a triangle
};

/// The grid for a mesh: square cells of `cell` metres (<= 0: median edge length / 2),
/// enlarged until the grid has at most maxColumns columns, covering the mesh's bounds with
/// one cell of margin on every side. `why` (may be null) receives how the cell was chosen.
MeshRaster meshGrid(const UnstructuredMesh &mesh, double cell, std::size_t maxColumns,
                    std::string *why = nullptr);

/// Fills raster.triangle / weights: each column centre inside a triangle (barycentric
/// weights >= -1e-9) takes that triangle (the first in mesh order when on a shared edge).
void rasterizeMesh(const UnstructuredMesh &mesh, MeshRaster &raster);

/// Per-point vertical remapping: the column at one node (or face) has its values at depth
/// fractions `from` (increasing, 0 = surface, 1 = bed); returns the values at the fractions
/// `to`, linear in the fraction between the nearest two, the first / last value outside
/// `from` (clamped, as the renderer clamps at the first and last layer centre). NaN values
/// are skipped (the nearest valid neighbours are used).
void remapColumn(const float *fromFractions, const float *values, int nFrom,
                 const float *toFractions, float *out, int nTo);

}  // namespace lakecast
