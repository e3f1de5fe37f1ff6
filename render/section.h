// section.h -- vertical sections (curtains) along a polyline and horizontal slices through
// a Volume, sampled at the true sigma / z positions of the grid (docs/method.md §8).
#pragma once

#include <glm/vec2.hpp>
#include <vector>

#include "render/volume.h"

namespace lakecast {

/// Length in metres of a polyline in lake-local metres (the sum of its segments).
double polylineLength(const std::vector<glm::dvec2> &points);
/// The distance along the polyline of each vertex (0 for the first, the length for the last).
std::vector<double> vertexDistances(const std::vector<glm::dvec2> &points);
/// The point at distance s along the polyline, s clamped to [0, length].
glm::dvec2 pointAlong(const std::vector<glm::dvec2> &points, double s);

/// How a section or slice turns the grid's layers into values.
enum class LayerSampling {
    Interpolated,  // trilinear, exactly as the renderer samples (docs/method.md §2)
    Cells,         // each layer keeps its own value between its interfaces (nearest layer)
};

struct SectionSampling {
    int columns = 800;      // samples along the transect, at s = (c + 0.5) / columns * length
    int rows = 400;         // samples over depth, at d = (r + 0.5) / rows * depthMax
    double depthMax = 0.0;  // true metres at the bottom of the raster; <= 0: the deepest bed
    LayerSampling layers = LayerSampling::Interpolated;
};

/// A curtain: the field along a polyline against true depth. Row 0 is at the surface.
struct Section {
    int columns = 0, rows = 0;
    double length = 0.0;                 // metres along the polyline
    double depthMax = 0.0;               // true metres at the bottom edge of the raster
    std::vector<double> vertexDistance;  // distance of each vertex of the polyline
    std::vector<double> distance;        // distance of each column's centre
    std::vector<glm::dvec2> position;    // lake-local metres of each column's centre
    /// Column depth H (true metres) under each column; NaN over land or outside the grid.
    std::vector<float> bed;
    /// rows x columns values (row-major, row 0 at the surface) as the Volume stores them;
    /// NaN where blank: land, below the bed, blank voxels.
    std::vector<float> values;
    /// interfaceDepth[q][c]: depth of the interface between layers q and q+1 (q = 0 ..
    /// nk-2) under column c -- half-way between the two layer centres (sigma: of their
    /// sigma values times H; z-level: of their depths); NaN where it lies below the bed or
    /// over land.
    std::vector<std::vector<float>> interfaceDepth;
    /// layerDepth[k][c]: depth of layer k's centre under column c, NaN where there is no
    /// water there (over land, or a z level below the bed).
    std::vector<std::vector<float>> layerDepth;

    float value(int row, int column) const { return values[std::size_t(row) * columns + column]; }
    /// Columns with water (a finite bed deeper than 0).
    int waterColumns() const;
    /// The deepest bed along the section (0 when it has no water).
    float maxBed() const;
};

/// Samples the Volume along `polyline` (lake-local metres, >= 2 vertices, length > 0):
/// column c at distance s_c, row r at true depth d_r; a sample is water when the column
/// has a depth H > 0 (Volume::depthAt) and d_r <= H, and then holds Volume::sample at
/// render z = -d_r * E (Cells: at the centre depth of the layer nearest in the grid's
/// continuous layer coordinate). Throws std::invalid_argument for < 2 vertices, a zero
/// length or a non-positive size.
Section sampleSection(const Volume &volume, const std::vector<glm::dvec2> &polyline,
                      const SectionSampling &sampling);

/// A horizontal slice at a true depth or through one layer.
struct SliceSampling {
    bool byLayer = false;
    double depth = 0.0;  // true metres below the surface (byLayer = false)
    int layer = 0;       // layer index, 0 at the surface (byLayer = true)
    int columns = 800, rows = 400;
    /// Lake-local extent of the raster (x east, y north); empty (lo == hi) = the grid box.
    glm::dvec2 lo{0.0}, hi{0.0};
    LayerSampling layers = LayerSampling::Interpolated;
};

/// A map of the field: row 0 is the north edge, column 0 the west edge.
struct Slice {
    int columns = 0, rows = 0;
    glm::dvec2 lo{0.0}, hi{0.0};  // lake-local extent: pixel (c, r) centre at
                                  // x = lo.x + (c + 0.5) dx, y = hi.y - (r + 0.5) dy
    std::vector<float> bed;       // column depth H per pixel; NaN over land
    /// Values as the Volume stores them; NaN over land, where the depth lies below the bed
    /// (or a z level is below it), and at blank voxels.
    std::vector<float> values;
    float value(int row, int column) const { return values[std::size_t(row) * columns + column]; }
    int waterPixels() const;
};

/// Depth slice: at each pixel with a column depth H >= depth (and H > 0), Volume::sample at
/// z = -depth * E. Layer slice: at the layer's centre depth (sigma: levels[k] * H; z:
/// levels[k] where <= H). Throws std::invalid_argument for a negative depth, a layer
/// outside 0 .. nk-1 or a non-positive size.
Slice sampleSlice(const Volume &volume, const SliceSampling &sampling);

}  // namespace lakecast
