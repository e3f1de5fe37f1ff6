// classify.h -- the transfer function as the marchers see it (TfView) and the one definition
// of classification and opacity correction (docs/method.md §3), for plain floats. The formulas live
// in classify-inl.h; the Highway marcher instantiates the same templates for vectors.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace lakecast::detail {

/// The per-bin arrays of a TfView hold at least this many floats (zero padded), so a vector
/// backend can load one whole (16 = the widest Highway vector of floats).
constexpr int kBinStride = 16;

/// A TfTable flattened for the marchers (colours split into r, g, b arrays).
struct TfView {
    float lo = 0.f, hi = 1.f;
    int bins = 1;
    const float *colBase = nullptr, *colSlope = nullptr, *wBase = nullptr, *wSlope = nullptr;
    const float *r = nullptr, *g = nullptr, *b = nullptr;
    int colours = 1;
    float alphaMin = 0.f, alphaMax = 1.f, gamma = 1.f, depthK = 0.f;
    float invRefLength = 1.f;
    // The lookup table the marchers classify with (docs/method.md §3, "Lookup table"):
    // lutSize entries over v in [0, 1] (entry e = min(floor(v * lutSize), lutSize - 1) holds the
    // TF at v_e = (e + 0.5) / lutSize): linear colour lutRgb[e] (packLutColour: one 64-bit word,
    // so a vector marcher fetches it with one gather), and the log transmittance
    // per render unit lambda = ln(1 - alpha) / refLength at true depth r / lutRowScale in
    // lutL[e * lutRows + r] (one row when depthK = 0), linear between rows.
    int lutSize = 0;  // 0: none (PreparedTf always builds one)
    int lutRows = 1;
    float lutRowScale = 0.f;  // rows per true metre
    float invRange = 0.f;     // 1 / (hi - lo); 0 when hi <= lo (v = 0.5)
    const std::uint64_t *lutRgb = nullptr;
    const float *lutL = nullptr;
};

/// The lookup table's colours: r, g and b in [0, 1] as 21-bit fixed point in one 64-bit word
/// (r in bits 0-20, g in 21-41, b in 42-62), i.e. within 2.4e-7 of the float colour.
constexpr int kLutColourBits = 21;
constexpr std::uint32_t kLutColourMask = (1u << kLutColourBits) - 1u;
constexpr float kLutColourScale = 1.f / float(kLutColourMask);

inline std::uint64_t packLutColour(float r, float g, float b) {
    const auto q = [](float c) {
        return std::uint64_t(std::lround(double(std::clamp(c, 0.f, 1.f)) * kLutColourMask));
    };
    return q(r) | q(g) << kLutColourBits | q(b) << (2 * kLutColourBits);
}

/// The colour of a packed word, from its low and high 32 bits (as the vector marcher splits
/// it). Integer fields converted and scaled exactly as its vector twin does.
inline void unpackLutColour(std::uint32_t lo, std::uint32_t hi, float &r, float &g, float &b) {
    r = float(std::int32_t(lo & kLutColourMask)) * kLutColourScale;
    g = float(std::int32_t((lo >> kLutColourBits) | (hi & 0x3ffu) << (32 - kLutColourBits))) *
        kLutColourScale;
    b = float(std::int32_t(hi >> (2 * kLutColourBits - 32))) * kLutColourScale;
}

/// Entries of the classification lookup table, and the depth step of its rows in units of
/// depthK * d (a finer row spacing for a TF whose opacity falls off faster with depth).
constexpr int kLutSize = 2048;
constexpr float kLutRowStep = 0.125f;
constexpr int kLutMaxRows = 33;

/// Largest opacity a sample may have (keeps log(1 - alpha) finite in both marchers).
constexpr float kMaxAlpha = 0.999999f;

/// The plain-float backend of classify-inl.h.
struct ScalarMath {
    using F = float;
    using I = int;
    using M = bool;
    static F set(float x) { return x; }
    static F min(F a, F b) { return std::min(a, b); }
    static F max(F a, F b) { return std::max(a, b); }
    static I toInt(F x) { return int(x); }
    static F toFloat(I i) { return float(i); }
    static I minI(I a, int b) { return std::min(a, b); }
    static F gather(const float *table, I i) { return table[i]; }
    static F gatherBin(const float *table, int, I i) { return table[i]; }
    static F exp(F x) { return std::exp(x); }
    static F log(F x) { return std::log(x); }
    static F select(M m, F a, F b) { return m ? a : b; }
};

#include "render/detail/classify-inl.h"

/// Post-classification of a raw value x (not NaN) at true depth d (metres): linear colour
/// and the opacity of a reference-length segment.
inline void classify(const TfView &tf, float x, float depthM, float &r, float &g, float &b,
                     float &alpha) {
    classifyWith<ScalarMath>(tf, x, depthM, r, g, b, alpha);
}

/// Opacity of a sample of length ds: 1 - (1 - alpha)^(ds * invRefLength).
inline float stepOpacity(float alpha, float ds, float invRefLength) {
    return stepOpacityWith<ScalarMath>(alpha, ds, invRefLength);
}

/// The marchers' classification through the lookup table: linear colour and lambda, the log
/// transmittance per render unit (a sample of length ds has opacity 1 - exp(ds * lambda)).
/// x must not be NaN; depthM >= 0.
inline void classifyLut(const TfView &tf, float x, float depthM, float &r, float &g, float &b,
                        float &lambda) {
    const float v =
        tf.invRange > 0.f ? std::min(std::max((x - tf.lo) * tf.invRange, 0.f), 1.f) : 0.5f;
    const int e = std::min(int(v * float(tf.lutSize)), tf.lutSize - 1);
    const std::uint64_t w = tf.lutRgb[e];
    unpackLutColour(std::uint32_t(w), std::uint32_t(w >> 32), r, g, b);
    if (tf.lutRows == 1) {
        lambda = tf.lutL[e];
    } else {
        const float u = std::min(depthM * tf.lutRowScale, float(tf.lutRows - 1));
        const int r0 = std::min(int(u), tf.lutRows - 2);
        const float t = u - float(r0);
        const float *l = tf.lutL + e * tf.lutRows + r0;
        lambda = l[0] + t * (l[1] - l[0]);
    }
}

/// Opacity of a sample of length ds from its lambda: 1 - exp(ds * lambda).
inline float lutOpacity(float lambda, float ds) { return 1.f - std::exp(ds * lambda); }

/// True depth (metres, >= 0) of a render-space height z.
inline float trueDepth(float z, float invExaggeration) {
    return std::max(-z * invExaggeration, 0.f);
}

}  // namespace lakecast::detail
