// test_shore_artefacts.cpp -- the image artefacts of issue 11 item 6 at their cause: the
// volume's bed under every part of the shell (dark notches at the corners of grid-mask
// shores), and the shell's bed along a diagonal grid shore (sawtooth at high exaggeration).
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "geometry/shoreline.h"
#include "render/volume.h"
#include "src/io/lake_shell.h"

using namespace lakecast;

namespace {

/// 24 x 18 cells of 100 m: water inside an ellipse (a staircase shore on the diagonals),
/// a one-cell island and a 2 x 2 island; depth 1 + 5 (1 - r^2) m.
GridGeometry maskLake() {
    GridGeometry g;
    g.nx = 24, g.ny = 18, g.nk = 3;
    g.dx = g.dy = 100.f;
    g.x0 = 50.f, g.y0 = 50.f;
    g.levels = {1.f / 6, 0.5f, 5.f / 6};
    g.depth.resize(g.columnCount());
    for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
            const double x = (i - 11.5) / 10.5, y = (j - 8.5) / 7.5;
            const double r2 = x * x + y * y;
            g.depth[g.columnIndex(i, j)] = r2 < 1.0 ? float(1.0 + 5.0 * (1.0 - r2)) : NAN;
        }
    g.depth[g.columnIndex(7, 8)] = NAN;  // a one-cell island
    for (int j = 8; j < 10; ++j)
        for (int i = 15; i < 17; ++i) g.depth[g.columnIndex(i, j)] = NAN;
    return g;
}

}  // namespace

TEST_CASE("the volume's bed lies under every bed vertex of a grid-mask shell",
          "[geometry][artefacts]") {
    // The mask's outline (marching squares through the face midpoints) cuts across the
    // corners of land cells with water on three sides and turns a one-cell island into a
    // diamond, so the shell's water reaches into land cells. There the volume's column had
    // no depth: the bed was drawn without a normal or tint (ROMS top view: dark notches at
    // the cell corners, dark boxes around islands).
    const GridGeometry grid = maskLake();
    LakeShellOptions o;
    o.exaggeration = 20.f;
    const LakeShell shell = buildLakeShellForGrid(grid, o);
    const ShellMesh &m = shell.mesh;
    const std::size_t n = m.vertices.size() / 2;  // surface copy i, bed copy n + i
    const float E = m.exaggeration;

    const Volume before(grid, E);
    const GridGeometry under = gridUnderShell(grid, shell);
    const Volume after(under, E);
    std::size_t noDepthBefore = 0, noDepthAfter = 0;
    double worst = 0.0;
    for (std::size_t v = n; v < 2 * n; ++v) {
        const glm::vec3 p = m.vertices[v];
        const float shellDepth = -p.z / E;
        // A vertex on a cell face (a straight shore on the face between a water and a land
        // cell) is a tie for the nearest column: the water side holds its depth.
        const float fi = (p.x - grid.x0) / grid.dx + 0.5f, fj = (p.y - grid.y0) / grid.dy + 0.5f;
        if (std::abs(fi - std::round(fi)) < 1e-4f || std::abs(fj - std::round(fj)) < 1e-4f)
            continue;
        if (!std::isfinite(before.depthAt(p.x, p.y))) ++noDepthBefore;
        const float h = after.depthAt(p.x, p.y);
        if (!std::isfinite(h)) {
            ++noDepthAfter;
            continue;
        }
        worst = std::max(worst, double(std::abs(h - shellDepth)));
    }
    INFO(noDepthBefore << " of " << n << " bed vertices had no volume depth before");
    CHECK(noDepthBefore > 0u);  // the fixture has such corners
    CHECK(noDepthAfter == 0u);
    // The same bed: the shell samples the filled raster bilinearly, the volume its columns
    CHECK(worst < 0.05 * grid.maxDepth());

    // Only land columns change, and only those the shoreline's water reaches
    std::size_t gained = 0;
    for (int j = 0; j < grid.ny; ++j)
        for (int i = 0; i < grid.nx; ++i) {
            const std::size_t c = grid.columnIndex(i, j);
            if (std::isfinite(grid.depth[c])) {
                CHECK(under.depth[c] == grid.depth[c]);
                continue;
            }
            if (!std::isfinite(under.depth[c])) continue;
            ++gained;
            CHECK(under.depth[c] > 0.f);
            CHECK(under.depth[c] <= grid.maxDepth());
            // a land column with no water column among its 8 neighbours is never reached
            bool nextToWater = false;
            for (int b = std::max(j - 1, 0); b <= std::min(j + 1, grid.ny - 1); ++b)
                for (int a = std::max(i - 1, 0); a <= std::min(i + 1, grid.nx - 1); ++a)
                    nextToWater = nextToWater || std::isfinite(grid.depth[grid.columnIndex(a, b)]);
            CHECK(nextToWater);
        }
    CHECK(gained > 0u);
    // The islands' centres stay land (the diamond around them is the shell's hole)
    CHECK(!containsPoint(shell.shoreline, {grid.x0 + 7 * grid.dx, grid.y0 + 8 * grid.dy}));
}
