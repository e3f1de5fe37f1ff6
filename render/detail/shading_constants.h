// shading_constants.h -- the volume's Blinn-Phong headlight constants, shared by both marchers.
#pragma once

namespace lakecast::detail {

constexpr float kShadeAmbient = 0.35f;
constexpr float kShadeDiffuse = 0.65f;
constexpr float kShadeSpecular = 0.2f;  // white highlight, exponent 16 (four squarings)

/// One-sided where a neighbour is blank, 0 where both are.
inline float centralDifference(float vm, float v, float vp, float h) {
    const bool okP = vp == vp, okM = vm == vm;
    if (okP && okM) return (vp - vm) / (2.f * h);
    if (okP) return (vp - v) / h;
    if (okM) return (v - vm) / h;
    return 0.f;
}

}  // namespace lakecast::detail
