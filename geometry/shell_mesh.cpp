// shell_mesh.cpp -- ShellMesh printing and PLY / OBJ export (through AtomicFile).
#include "geometry/shell_mesh.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <sstream>

#include "geometry/atomic_file.h"
#include "geometry/error.h"

namespace lakecast {

namespace {

void surfaceColour(Surface s, unsigned char rgb[3]) {
    switch (s) {
        case Surface::Bed:
            rgb[0] = 150, rgb[1] = 110, rgb[2] = 70;
            break;
        case Surface::Wall:
            rgb[0] = 170, rgb[1] = 170, rgb[2] = 170;
            break;
        case Surface::WaterSurface:
            rgb[0] = 60, rgb[1] = 130, rgb[2] = 220;
            break;
        default:
            rgb[0] = rgb[1] = rgb[2] = 255;
            break;
    }
}

}  // namespace

const char *surfaceName(Surface s) {
    switch (s) {
        case Surface::Bed:
            return "bed";
        case Surface::Wall:
            return "wall";
        case Surface::WaterSurface:
            return "water_surface";
        default:
            return "none";
    }
}

std::ostream &operator<<(std::ostream &os, const ShellMesh &m) {
    return os << "ShellMesh{" << m.vertices.size() << " vertices, " << m.triangleCount()
              << " triangles, exaggeration " << m.exaggeration << "}";
}

void writePly(const std::string &path, const ShellMesh &mesh, bool ascii) {
    AtomicFile f(path);
    auto &o = f.stream();
    o << "ply\nformat " << (ascii ? "ascii" : "binary_little_endian") << " 1.0\n"
      << "comment lakecast lake shell: lake-local metres, z up, water surface z = 0, "
         "bed z = -depth * exaggeration\n"
      << "comment exaggeration " << mesh.exaggeration << "\n"
      << "comment surface: 1 bed, 2 wall, 3 water surface\n"
      << "element vertex " << mesh.vertices.size() << "\n"
      << "property float x\nproperty float y\nproperty float z\n"
      << "element face " << mesh.triangleCount() << "\n"
      << "property list uchar uint vertex_indices\nproperty uchar surface\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      << "end_header\n";
    if (ascii) {
        o.precision(9);
        for (const auto &v : mesh.vertices) o << v.x << " " << v.y << " " << v.z << "\n";
        for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
            unsigned char c[3];
            surfaceColour(mesh.surface[t], c);
            o << "3 " << mesh.indices[3 * t] << " " << mesh.indices[3 * t + 1] << " "
              << mesh.indices[3 * t + 2] << " " << int(mesh.surface[t]) << " " << int(c[0]) << " "
              << int(c[1]) << " " << int(c[2]) << "\n";
        }
    } else {
        // Little-endian hosts only (x86-64 / aarch64), like the rest of lakecast.
        o.write(reinterpret_cast<const char *>(mesh.vertices.data()),
                std::streamsize(mesh.vertices.size() * sizeof(glm::vec3)));
        std::vector<char> rec(1 + 12 + 4);
        for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
            rec[0] = 3;
            std::copy_n(reinterpret_cast<const char *>(&mesh.indices[3 * t]), 12, &rec[1]);
            rec[13] = char(mesh.surface[t]);
            unsigned char c[3];
            surfaceColour(mesh.surface[t], c);
            rec[14] = char(c[0]), rec[15] = char(c[1]), rec[16] = char(c[2]);
            o.write(rec.data(), std::streamsize(rec.size()));
        }
    }
    f.commit();
}

void writeObj(const std::string &path, const ShellMesh &mesh) {
    AtomicFile f(path);
    auto &o = f.stream();
    o << "# lakecast lake shell: lake-local metres, z up, water surface z = 0, bed z = "
         "-depth * exaggeration (exaggeration "
      << mesh.exaggeration << ")\n";
    o.precision(9);
    for (const auto &v : mesh.vertices) o << "v " << v.x << " " << v.y << " " << v.z << "\n";
    for (Surface s : {Surface::Bed, Surface::Wall, Surface::WaterSurface}) {
        o << "g " << surfaceName(s) << "\n";
        for (std::size_t t = 0; t < mesh.triangleCount(); ++t)
            if (mesh.surface[t] == s)
                o << "f " << mesh.indices[3 * t] + 1 << " " << mesh.indices[3 * t + 1] + 1 << " "
                  << mesh.indices[3 * t + 2] + 1 << "\n";
    }
    f.commit();
}

void writeShellMesh(const std::string &path, const ShellMesh &mesh) {
    std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : "";
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == ".ply") return writePly(path, mesh);
    if (ext == ".obj") return writeObj(path, mesh);
    throw Error(path + ": unknown mesh format; expected a .ply or .obj file name");
}

}  // namespace lakecast
