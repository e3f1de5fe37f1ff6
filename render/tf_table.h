// tf_table.h -- a transfer function baked for the marcher: per-bin affine maps into a
// colour table plus the opacity model (docs/method.md §3).
#pragma once

#include <glm/vec3.hpp>
#include <vector>

#include "render/detail/classify.h"

namespace lakecast {

/// All three TFs (segment, linear, frequency) reduce to this form. For a raw value x:
///   v = clamp((x - lo) / (hi - lo), 0, 1)   (v = 0.5 when hi == lo)
///   i = min(floor(v * bins), bins - 1),  t = v * bins - i
///   colour index q = min(floor(colBase[i] + t * colSlope[i]), colours - 1)
///   opacity weight w = wBase[i] + t * wSlope[i]          (w in [0, 1])
///   alpha_v = alphaMin + (alphaMax - alphaMin) * w^gamma
///   alpha   = alpha_v * exp(-depthK * d), d the true depth in metres
/// alpha is the opacity of a segment of length refLength (render units); a sample of
/// length ds uses 1 - (1 - alpha)^(ds / refLength).
/// Linear: colBase = i*P/N, colSlope = P/N. Frequency: colBase = S_i, colSlope = m_i.
/// Segment: N colours, colBase = i, colSlope = 0.
struct TfTable {
    float lo = 0.f, hi = 1.f;
    int bins = 10;
    std::vector<float> colBase, colSlope;  // bins entries
    std::vector<float> wBase, wSlope;      // bins entries
    std::vector<glm::vec3> coloursLinear;  // linear RGB, from the 8-bit sRGB LUT
    float alphaMin = 0.02f, alphaMax = 0.6f, gamma = 1.f;
    float depthK = 0.f;     // k_d, per true metre
    float refLength = 1.f;  // render units

    // The formulas themselves live once in render/detail/classify-inl.h.
    float normalise(float x) const { return detail::tfNormalise<detail::ScalarMath>(lo, hi, x); }
    int colourIndex(float v) const {
        int i;
        float t;
        detail::tfBin<detail::ScalarMath>(bins, v, i, t);
        return detail::tfColourIndex<detail::ScalarMath>(colBase.data(), colSlope.data(), bins,
                                                         int(coloursLinear.size()), i, t);
    }
    float weight(float v) const {
        int i;
        float t;
        detail::tfBin<detail::ScalarMath>(bins, v, i, t);
        return detail::tfWeight<detail::ScalarMath>(wBase.data(), wSlope.data(), bins, i, t);
    }
    float valueAlpha(float v) const {
        return detail::tfValueAlpha<detail::ScalarMath>(alphaMin, alphaMax, gamma, weight(v));
    }
};

}  // namespace lakecast
