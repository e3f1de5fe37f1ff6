// shoreline.h -- the lake outline: outer rings with islands as holes, in lake-local metres.
#pragma once

#include <cstddef>
#include <glm/vec2.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace lakecast {

/// A closed polygon ring in lake-local metres (x east, y north), double precision.
/// Stored open: the last point is NOT a repeat of the first (readers drop the repeat).
struct Ring {
    std::vector<glm::dvec2> points;
};

/// One water polygon: an outer ring and its islands (holes).
/// Orientation after validateShoreline(): outer counter-clockwise, holes clockwise.
struct LakePolygon {
    Ring outer;
    std::vector<Ring> holes;
};

/// The lake outline: one or more water polygons (a multipolygon). Lake-local metres.
struct Shoreline {
    std::vector<LakePolygon> polygons;

    std::size_t ringCount() const;
    std::size_t vertexCount() const;
    /// Axis-aligned bounds (min, max); {+inf, -inf} when empty.
    void bounds(glm::dvec2 &lo, glm::dvec2 &hi) const;
};

/// Signed area (shoelace): positive for counter-clockwise rings.
double signedArea(const Ring &ring);
/// Enclosed water area of the shoreline (outer areas minus hole areas), m^2.
double waterArea(const Shoreline &shoreline);
/// Even-odd point-in-water test over all rings (a point on an edge is unspecified).
bool containsPoint(const Shoreline &shoreline, glm::dvec2 p);

/// Validates and normalises in place; throws lakecast::Error naming the polygon, ring and
/// vertex index (`what` prefixes the message, e.g. the file name). It
///  - drops a closing repeat of the first point and consecutive duplicate points,
///  - rejects an empty shoreline, rings with fewer than 3 distinct points, zero-area rings,
///    non-finite coordinates, self-intersecting rings, rings crossing or touching each
///    other, and holes that are not inside their outer ring,
///  - reorients silently: outer rings counter-clockwise, holes clockwise.
void validateShoreline(Shoreline &shoreline, const char *what = "shoreline");

/// Human-readable ring name used in messages: "polygon 0 outer ring" / "polygon 0 hole 2".
std::string ringName(std::size_t polygon, int hole);

std::ostream &operator<<(std::ostream &os, const Shoreline &s);

}  // namespace lakecast
