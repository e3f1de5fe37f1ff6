// shell_builder.h -- builds and certifies the closed lake shell (CGAL lives in the .cpp only).
#pragma once

#include <functional>
#include <ostream>
#include <string>

#include "geometry/bathymetry.h"
#include "geometry/shell_mesh.h"
#include "geometry/shoreline.h"

namespace lakecast {

struct ShellOptions {
    /// Vertical exaggeration E: bed vertices at z = -H * E (render units).
    float exaggeration = 1.f;
    /// Largest triangle edge of the refined surface/bed triangulation (metres); tie it to
    /// the grid spacing. <= 0: 1/100 of the shoreline's longest extent.
    double maxEdge = 0.0;
    /// Delaunay refinement shape bound B = 1/(4 sin^2 angle); 0.125 is CGAL's safe minimum
    /// (smallest angle ~20.7 degrees).
    double shapeBound = 0.125;
    /// Every bed vertex sits at least this deep (true metres), so the shore has a wall of
    /// positive height, the bed never touches the water surface and the shell is always a
    /// closed 2-manifold. Depths are also clamped >= 0 before this.
    float minDepth = 0.01f;
    /// Refuse to build more than this many 2D triangles (guards a tiny maxEdge).
    std::size_t maxTriangles = 4'000'000;
    /// Run the CGAL PMP certification (closed, bounds a volume, outward, no self-hits).
    bool certify = true;
};

/// What buildLakeShell measured and certified.
struct ShellReport {
    bool closed = false;
    bool boundsVolume = false;
    bool outward = false;
    bool selfIntersects = true;
    bool certified = false;  // all four checks ran and passed
    std::size_t triangles = 0, vertices = 0;
    std::size_t bedTriangles = 0, wallTriangles = 0, surfaceTriangles = 0;
    double surfaceArea = 0.0;  // m^2 of the water surface (z = 0 face), true metres
    double shellArea = 0.0;    // m^2 of the whole shell in render units
    double volume = 0.0;       // m^3 enclosed, true metres (render volume / E)
    double maxDepth = 0.0;     // m, deepest bed vertex (true metres)
    double buildMs = 0.0, certifyMs = 0.0;
    float exaggeration = 1.f;
    double maxEdge = 0.0;
};

/// Depth H(x, y) in metres (positive down) at lake-local (x, y); NaN = unknown.
using DepthFunction = std::function<float(double x, double y)>;

/// Constrained Delaunay triangulation of the (validated) shoreline with islands as holes,
/// refined to options.maxEdge; bed at z = -max(H, minDepth) * E, water surface at z = 0
/// (the same triangulation, flipped), vertical walls along every ring. Unknown (NaN)
/// depths become 0 before the minDepth clamp. Certified with CGAL PMP when
/// options.certify; throws lakecast::Error naming what broke.
ShellMesh buildLakeShell(const Shoreline &shoreline, const DepthFunction &depth,
                         const ShellOptions &options, ShellReport *report = nullptr);

/// Same, with the depth from a raster: NaN samples are first filled from the nearest valid
/// ones (fillNoData), so the shore takes the nearest valid depth.
ShellMesh buildLakeShell(const Shoreline &shoreline, const Bathymetry &bathymetry,
                         const ShellOptions &options, ShellReport *report = nullptr);

/// Certifies an arbitrary mesh with CGAL PMP (fills the first four fields and certified,
/// area, volume / mesh.exaggeration). Does not throw for a failed check.
ShellReport certifyShell(const ShellMesh &mesh);

/// What the shells depend on besides their inputs: CGAL's version and a hash of the
/// builder's sources (the shell cache's key includes it; geometry/shell_cache.h).
std::string shellBuilderIdentity();

std::ostream &operator<<(std::ostream &os, const ShellReport &r);
/// The report as one JSON object.
std::string toJson(const ShellReport &r);

}  // namespace lakecast
