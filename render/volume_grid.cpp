#include "render/volume_grid.h"

namespace lakecast {

std::ostream &operator<<(std::ostream &os, const GridGeometry &g) {
    return os << "GridGeometry{" << g.nx << "x" << g.ny << "x" << g.nk << ", d=" << g.dx << "x"
              << g.dy << " m, " << (g.vertical == VerticalKind::Sigma ? "sigma" : "z-level")
              << ", Hmax=" << g.maxDepth() << " m}";
}

}  // namespace lakecast
