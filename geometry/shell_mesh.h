// shell_mesh.h -- the closed, outward-oriented triangle mesh of the lake's water body.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "geometry/ray_intervals.h"

namespace lakecast {

/// Triangle mesh in render space: lake-local metres east (x) / north (y), z up with the
/// water surface at z = 0 and the bed at z = -depth * exaggeration. Triangles are
/// counter-clockwise seen from outside (outward normals). `surface[i]` tags triangle i.
struct ShellMesh {
    std::vector<glm::vec3> vertices;
    std::vector<std::uint32_t> indices;  // 3 per triangle
    std::vector<Surface> surface;        // 1 per triangle
    float exaggeration = 1.f;

    std::size_t triangleCount() const { return indices.size() / 3; }
};

std::ostream &operator<<(std::ostream &os, const ShellMesh &m);

/// Writes PLY (binary little-endian unless `ascii`): vertices float x y z; faces with
/// `vertex_indices`, `surface` (uchar: 1 bed, 2 wall, 3 water surface) and a red/green/blue
/// colour per surface so mesh viewers show the parts. Temp file, then rename.
/// Throws lakecast::Error when the file cannot be written.
void writePly(const std::string &path, const ShellMesh &mesh, bool ascii = false);
/// Writes Wavefront OBJ with one group per surface (g bed / g wall / g water_surface).
void writeObj(const std::string &path, const ShellMesh &mesh);
/// Picks PLY or OBJ from the extension (.ply / .obj, case-insensitive); else lakecast::Error.
void writeShellMesh(const std::string &path, const ShellMesh &mesh);
/// Surface tag name: "none", "bed", "wall", "water_surface".
const char *surfaceName(Surface s);

}  // namespace lakecast
