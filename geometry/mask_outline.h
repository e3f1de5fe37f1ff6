// mask_outline.h -- the shoreline of a grid's water mask: marching squares, then smoothing.
#pragma once

#include <cstdint>
#include <vector>

#include "geometry/shoreline.h"

namespace lakecast {

/// A boolean mask on cell centres x = x0 + i*dx, y = y0 + j*dy (x fastest, j northward).
struct CellMask {
    int nx = 0, ny = 0;
    double x0 = 0.0, y0 = 0.0, dx = 1.0, dy = 1.0;
    std::vector<std::uint8_t> water;  // nx*ny, non-zero = water
};

/// Outline of the water cells: marching squares at level 1/2 on the cell-centre samples
/// (the contour runs through the midpoints between a water and a land centre, i.e. on
/// the cell faces, except that it cuts across the corner of a land cell with water on three
/// sides and makes a one-cell island a diamond), with diagonal-only contacts kept apart,
/// then `smoothing` rounds of Chaikin corner cutting so cells do not show (which also cuts
/// into the land cells at the water's reflex corners). So the shell's water and bed lie over
/// land columns there, where the volume has no depth (bed shading must not need it).
/// Islands become holes. Water patches smaller than `minCells` cells are dropped.
/// If smoothing makes rings touch, fewer rounds are used. The result is validated.
/// Throws lakecast::Error when the mask has no water.
Shoreline outlineMask(const CellMask &mask, int smoothing = 3, double minCells = 1.0);

}  // namespace lakecast
