// marcher_simd.cpp -- TEMPORARY: forwards to the scalar marcher until the Highway kernel lands.
#include "render/marcher.h"

namespace lakecast {
namespace detail {
void marchSimd(const VolumeView &vol, const TfView &tf, const MarchParams &p,
               const MarchRay *rays, int n, MarchResult *out) {
    marchScalar(vol, tf, p, rays, n, out);
}
std::vector<std::int64_t> supportedSimdTargets() { return {}; }
std::string simdTargetName(std::int64_t) { return "scalar"; }
ScopedSimdTarget::ScopedSimdTarget(std::int64_t) {}
ScopedSimdTarget::~ScopedSimdTarget() {}
}  // namespace detail
std::string simdTargetName() { return "scalar (Highway kernel pending)"; }
std::vector<std::string> compiledSimdTargets() { return {}; }
}  // namespace lakecast
