// lake_shell.cpp -- shoreline + bathymetry for a grid, then buildLakeShell.
#include "src/io/lake_shell.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "geometry/error.h"
#include "geometry/mask_outline.h"
#include "geometry/shell_cache.h"
#include "src/io/gis.h"

namespace lakecast {

Bathymetry bathymetryFromGrid(const GridGeometry &g) {
    Bathymetry b;
    b.nx = g.nx;
    b.ny = g.ny;
    b.x0 = g.x0;
    b.y0 = g.y0;
    b.dx = g.dx;
    b.dy = g.dy;
    b.depth = g.depth;
    if (b.depth.size() != g.columnCount()) b.depth.assign(g.columnCount(), std::nanf(""));
    return b;
}

Shoreline shorelineFromGrid(const GridGeometry &g, int smoothing) {
    CellMask m;
    m.nx = g.nx;
    m.ny = g.ny;
    m.x0 = g.x0;
    m.y0 = g.y0;
    m.dx = g.dx;
    m.dy = g.dy;
    m.water.assign(g.columnCount(), 0);
    for (std::size_t c = 0; c < g.columnCount() && c < g.depth.size(); ++c)
        m.water[c] = std::isfinite(g.depth[c]) ? 1 : 0;
    return outlineMask(m, smoothing);
}

Shoreline shorelineFromBathymetry(const Bathymetry &b, int smoothing) {
    CellMask m;
    m.nx = b.nx;
    m.ny = b.ny;
    m.x0 = b.x0;
    m.y0 = b.y0;
    m.dx = b.dx;
    m.dy = b.dy;
    m.water.assign(std::size_t(b.nx) * b.ny, 0);
    for (std::size_t c = 0; c < m.water.size() && c < b.depth.size(); ++c)
        m.water[c] = std::isfinite(b.depth[c]) ? 1 : 0;
    return outlineMask(m, smoothing);
}

namespace {

/// Every shoreline vertex must lie on the grid (with one cell of slack): a shoreline from
/// another lake, or in the wrong CRS, is rejected naming the first vertex outside. One
/// within that cell beyond the grid's edge is clipped to the edge, with a warning.
void checkInsideGrid(Shoreline &s, const GridGeometry &g, const std::string &what) {
    const double slack = std::max(g.dx, g.dy);
    const double x0 = g.x0 - 0.5 * g.dx - slack, x1 = g.x0 + (g.nx - 0.5) * g.dx + slack;
    const double y0 = g.y0 - 0.5 * g.dy - slack, y1 = g.y0 + (g.ny - 0.5) * g.dy + slack;
    for (std::size_t p = 0; p < s.polygons.size(); ++p)
        for (int h = -1; h < int(s.polygons[p].holes.size()); ++h) {
            const Ring &r = h < 0 ? s.polygons[p].outer : s.polygons[p].holes[h];
            for (std::size_t i = 0; i < r.points.size(); ++i) {
                const auto q = r.points[i];
                if (q.x < x0 || q.x > x1 || q.y < y0 || q.y > y1) {
                    std::ostringstream m;
                    m.precision(10);
                    m << what << ": " << ringName(p, h) << ": vertex " << i << " at lake-local ("
                      << q.x << ", " << q.y << ") m lies outside the grid (x " << x0 << " .. " << x1
                      << ", y " << y0 << " .. " << y1 << " m); is it the right lake / CRS?";
                    throw Error(m.str());
                }
            }
        }
    // Within a cell of the edge: clip to the grid box (the volume ends there)
    const double bx0 = g.x0 - 0.5 * g.dx, bx1 = g.x0 + (g.nx - 0.5) * g.dx;
    const double by0 = g.y0 - 0.5 * g.dy, by1 = g.y0 + (g.ny - 0.5) * g.dy;
    std::size_t beyond = 0;
    double most = 0.0;
    for (const auto &p : s.polygons)
        for (int h = -1; h < int(p.holes.size()); ++h)
            for (const auto &q : (h < 0 ? p.outer : p.holes[h]).points) {
                const double d = std::max({bx0 - q.x, q.x - bx1, by0 - q.y, q.y - by1, 0.0});
                if (d > 0.0) ++beyond, most = std::max(most, d);
            }
    if (beyond == 0) return;
    s = clipShorelineToBox(s, bx0, by0, bx1, by1, what);
    std::fprintf(stderr,
                 "lakecast: warning: %s: %zu shoreline vertices lie up to %.1f m beyond the "
                 "grid's edge (less than a cell): the shoreline is clipped to the grid\n",
                 what.c_str(), beyond, most);
}

}  // namespace

LakeShell buildLakeShellForGrid(const GridGeometry &grid, const LakeShellOptions &options) {
    if (grid.nx < 2 || grid.ny < 2)
        throw Error("lake shell: the grid needs at least 2 x 2 columns, found " +
                    std::to_string(grid.nx) + " x " + std::to_string(grid.ny));
    LakeShell out;
    LakeFrame frame{grid.crsWkt, grid.originX, grid.originY};
    frame.hasBox = true;  // without --feature, the feature overlapping the grid most
    frame.boxX0 = grid.x0 - 0.5 * grid.dx;
    frame.boxX1 = grid.x0 + (grid.nx - 0.5) * grid.dx;
    frame.boxY0 = grid.y0 - 0.5 * grid.dy;
    frame.boxY1 = grid.y0 + (grid.ny - 0.5) * grid.dy;

    const BathymetryConventions &conv = options.conventions;
    const bool conventionsGiven = conv.sign != BathymetrySign::Auto || conv.hasLandValue ||
                                  conv.datumOffset != 0.0 || !conv.georef.empty();
    if (options.bathymetryPath.empty() && conventionsGiven)
        throw Error(
            "--bathymetry-sign / --land-value / --datum-offset / --georef describe a raster: "
            "they need --bathymetry FILE");

    // Bathymetry: a raster (values as stored for now), or the grid's own depth.
    if (!options.bathymetryPath.empty()) {
        BathymetryRaster r = readBathymetryRaster(options.bathymetryPath, frame, conv);
        out.bathymetry = std::move(r.values);
        out.bathymetryNotes = std::move(r.notes);
        checkRasterOverlap(out.bathymetry, grid, options.bathymetryPath);
        out.bathymetrySource = options.bathymetryPath;
    } else {
        out.bathymetry = bathymetryFromGrid(grid);
        out.bathymetrySource = "depth of the grid";
        bool any = false;
        for (float h : out.bathymetry.depth) any = any || std::isfinite(h);
        if (!any)
            throw Error(
                "lake shell: the grid has no finite depth (bathymetry) column; give "
                "--bathymetry FILE");
    }

    // Shoreline: a file, the outline of the grid's water columns, or -- when the grid has
    // no land at all -- the outline of the raster's valid cells.
    bool gridHasLand = false;
    for (std::size_t c = 0; c < grid.columnCount(); ++c)
        gridHasLand = gridHasLand || c >= grid.depth.size() || !std::isfinite(grid.depth[c]);
    if (!options.shorelinePath.empty()) {
        out.shoreline = readShoreline(options.shorelinePath, options.feature, frame);
        out.shorelineSource = options.shorelinePath;
        checkInsideGrid(out.shoreline, grid, options.shorelinePath);
    } else {
        if (!options.feature.empty()) throw Error("--feature needs --shoreline FILE");
        if (!options.bathymetryPath.empty() && !gridHasLand) {
            out.shoreline = shorelineFromBathymetry(out.bathymetry, options.smoothing);
            out.shorelineSource = "valid cells of " + options.bathymetryPath;
            if (out.shoreline.polygons.empty())
                throw Error(options.bathymetryPath +
                            ": the raster's valid cells form no lake outline; give --shoreline");
            checkInsideGrid(out.shoreline, grid, out.shorelineSource);
        } else if (options.meshShoreline) {
            out.shoreline = *options.meshShoreline;
            out.shorelineSource = "boundary of the unstructured mesh";
        } else {
            out.shoreline = shorelineFromGrid(grid, options.smoothing);
            out.shorelineSource = "water mask of the grid";
        }
    }
    if (!options.bathymetryPath.empty())
        applyBathymetryConventions(out.bathymetry, conv, &out.shoreline, out.bathymetryNotes,
                                   options.bathymetryPath);

    ShellOptions so;
    so.exaggeration =
        options.exaggeration > 0.f ? options.exaggeration : automaticExaggeration(grid);
    if (!std::isfinite(options.exaggeration) || options.exaggeration < 0.f)
        throw Error("--exaggeration: expected a positive number (0 = automatic), found " +
                    std::to_string(options.exaggeration));
    // One cell's size (geometric mean of dx, dy): the bed is sampled about once per cell.
    so.maxEdge =
        options.maxEdge > 0.0 ? options.maxEdge : std::sqrt(double(grid.dx) * double(grid.dy));
    if (options.minDepth > 0.f) so.minDepth = options.minDepth;
    // Through the shell cache (geometry/shell_cache.h): the same inputs give the same shell
    ShellCacheResult cache = ShellCacheResult::Off;
    out.mesh = buildLakeShellCached(out.shoreline, out.bathymetry, so, &out.report, &cache);
    out.cache = toString(cache);
    return out;
}

GridGeometry gridWithShellBed(const GridGeometry &grid, const LakeShell &shell,
                              std::size_t *replaced) {
    GridGeometry g = grid;
    std::size_t n = 0;
    bool gridHasLand = false;
    for (std::size_t c = 0; c < grid.columnCount(); ++c)
        gridHasLand = gridHasLand || c >= grid.depth.size() || !std::isfinite(grid.depth[c]);
    g.depth.resize(g.columnCount(), std::nanf(""));
    const Bathymetry &b = shell.bathymetry;
    const double bx0 = b.x0 - 0.5 * b.dx, bx1 = b.x0 + (b.nx - 0.5) * b.dx;
    const double by0 = b.y0 - 0.5 * b.dy, by1 = b.y0 + (b.ny - 0.5) * b.dy;
    for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
            const std::size_t c = g.columnIndex(i, j);
            const glm::dvec2 p(g.x0 + double(i) * g.dx, g.y0 + double(j) * g.dy);
            if (!containsPoint(shell.shoreline, p)) {
                if (!gridHasLand) g.depth[c] = std::nanf("");
                continue;
            }
            if (!std::isfinite(g.depth[c]) && gridHasLand) continue;  // the model's land
            const bool inRaster = p.x >= bx0 && p.x <= bx1 && p.y >= by0 && p.y <= by1;
            const float r = inRaster ? b.sample(p.x, p.y) : std::nanf("");
            if (std::isfinite(r) && r > 0.f) {
                g.depth[c] = r;
                ++n;
            } else if (!gridHasLand && !std::isfinite(g.depth[c])) {
                g.depth[c] = std::nanf("");
            }
        }
    if (replaced) *replaced = n;
    return g;
}

}  // namespace lakecast
