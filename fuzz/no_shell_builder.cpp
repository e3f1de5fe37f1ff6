// no_shell_builder.cpp -- the fuzz targets leave the CGAL shell builder out (it is slow to
// compile under the sanitizers and no parser reaches it), but the CRS facts cache links
// geometry/shell_cache.cpp for its folder, which names the builder. These stand in for it:
// a fuzz input that got as far as building a shell would be a bug, so they abort.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "geometry/shell_builder.h"

namespace lakecast {

ShellMesh buildLakeShell(const Shoreline &, const Bathymetry &, const ShellOptions &,
                         ShellReport *) {
    std::fputs("fuzz target: buildLakeShell is not linked into the fuzz targets\n", stderr);
    std::abort();
}

std::string shellBuilderIdentity() { return "fuzz-target-without-shell-builder"; }

}  // namespace lakecast
