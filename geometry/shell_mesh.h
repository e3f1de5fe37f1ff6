// shell_mesh.h -- the closed, outward-oriented triangle mesh of the lake's water body.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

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

}  // namespace lakecast
