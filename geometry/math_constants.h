// math_constants.h -- the project's one definition of pi.
#pragma once

namespace lakecast {

inline constexpr double kPi = 3.14159265358979323846;

}  // namespace lakecast
