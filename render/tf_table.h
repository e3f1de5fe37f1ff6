// tf_table.h -- a transfer function baked for the marcher: per-bin affine maps into a
// colour table plus the opacity model (DESIGN.md section 3).
#pragma once

#include <algorithm>
#include <cmath>
#include <glm/vec3.hpp>
#include <vector>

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

    float normalise(float x) const {
        if (!(hi > lo)) return 0.5f;
        return std::clamp((x - lo) / (hi - lo), 0.f, 1.f);
    }
    int colourIndex(float v) const {
        const float s = v * float(bins);
        const int i = std::min(int(s), bins - 1);
        const float t = s - float(i);
        const int q = int(colBase[i] + t * colSlope[i]);
        return std::min(q, int(coloursLinear.size()) - 1);
    }
    float weight(float v) const {
        const float s = v * float(bins);
        const int i = std::min(int(s), bins - 1);
        const float t = s - float(i);
        return std::clamp(wBase[i] + t * wSlope[i], 0.f, 1.f);
    }
    float valueAlpha(float v) const {
        const float w = weight(v);
        return alphaMin + (alphaMax - alphaMin) * (gamma == 1.f ? w : std::pow(w, gamma));
    }
};

}  // namespace lakecast
