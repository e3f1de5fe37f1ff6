// classify-inl.h -- the transfer-function and opacity formulas (docs/method.md §3), written once over an
// arithmetic backend B. No include guard on purpose: render/detail/classify.h includes it once
// for plain floats (the scalar marcher, tracePixel, TfTable), and render/marcher_simd.cpp
// includes it inside every Highway target's namespace for vectors, so all of them evaluate
// the same expressions in the same order.
//
// A backend B provides the types F (float or vector of floats), I (int or vector of ints),
// M (bool or mask) and the static functions
//   F set(float);  F min(F, F);  F max(F, F);  I toInt(F) (truncates);  F toFloat(I);
//   I minI(I, int);  F gather(const float *, I);  F exp(F);  F log(F);  F select(M, F, F);
//   F gatherBin(const float *table, int bins, I) (a lookup in a per-bin table, which holds at
//   least kBinStride floats);
// plus the arithmetic operators + - * / and the comparison > on F.

/// v = clamp((x - lo) / (hi - lo), 0, 1); 0.5 when hi == lo. x must not be NaN.
template <class B>
inline typename B::F tfNormalise(float lo, float hi, typename B::F x) {
    using F = typename B::F;
    if (!(hi > lo)) return B::set(0.5f);
    const F v = (x - B::set(lo)) / B::set(hi - lo);
    return B::min(B::max(v, B::set(0.f)), B::set(1.f));
}

/// i = min(floor(v * bins), bins - 1), t = v * bins - i, for v in [0, 1].
template <class B>
inline void tfBin(int bins, typename B::F v, typename B::I &i, typename B::F &t) {
    const typename B::F s = v * B::set(float(bins));
    i = B::minI(B::toInt(s), bins - 1);
    t = s - B::toFloat(i);
}

/// Colour table index q = min(floor(colBase[i] + t * colSlope[i]), colours - 1).
template <class B>
inline typename B::I tfColourIndex(const float *colBase, const float *colSlope, int bins,
                                   int colours, typename B::I i, typename B::F t) {
    return B::minI(B::toInt(B::gatherBin(colBase, bins, i) + t * B::gatherBin(colSlope, bins, i)),
                   colours - 1);
}

/// Opacity weight w = clamp(wBase[i] + t * wSlope[i], 0, 1).
template <class B>
inline typename B::F tfWeight(const float *wBase, const float *wSlope, int bins, typename B::I i,
                              typename B::F t) {
    const typename B::F w = B::gatherBin(wBase, bins, i) + t * B::gatherBin(wSlope, bins, i);
    return B::min(B::max(w, B::set(0.f)), B::set(1.f));
}

/// Value opacity alpha_v = alphaMin + (alphaMax - alphaMin) * w^gamma (w^gamma as
/// exp(gamma ln w), 0 at w = 0).
template <class B>
inline typename B::F tfValueAlpha(float alphaMin, float alphaMax, float gamma, typename B::F w) {
    using F = typename B::F;
    F wg = w;
    if (gamma != 1.f) {
        const auto positive = w > B::set(0.f);
        wg =
            B::select(positive, B::exp(B::set(gamma) * B::log(B::select(positive, w, B::set(1.f)))),
                      B::set(0.f));
    }
    return B::set(alphaMin) + B::set(alphaMax - alphaMin) * wg;
}

/// alpha = clamp(alpha_v * exp(-depthK * d), 0, kMaxAlpha), d the true depth in metres.
template <class B>
inline typename B::F tfDepthAlpha(float depthK, typename B::F alphaV, typename B::F depthM) {
    const typename B::F a = alphaV * B::exp(B::set(-depthK) * depthM);
    return B::min(B::max(a, B::set(0.f)), B::set(kMaxAlpha));
}

/// Post-classification of a raw value x (not NaN) at true depth d: the linear colour and the
/// opacity alpha of a reference-length segment.
template <class B>
inline void classifyWith(const TfView &tf, typename B::F x, typename B::F depthM, typename B::F &r,
                         typename B::F &g, typename B::F &b, typename B::F &alpha) {
    typename B::I i;
    typename B::F t;
    tfBin<B>(tf.bins, tfNormalise<B>(tf.lo, tf.hi, x), i, t);
    const typename B::I q = tfColourIndex<B>(tf.colBase, tf.colSlope, tf.bins, tf.colours, i, t);
    r = B::gather(tf.r, q);
    g = B::gather(tf.g, q);
    b = B::gather(tf.b, q);
    const typename B::F w = tfWeight<B>(tf.wBase, tf.wSlope, tf.bins, i, t);
    alpha =
        tfDepthAlpha<B>(tf.depthK, tfValueAlpha<B>(tf.alphaMin, tf.alphaMax, tf.gamma, w), depthM);
}

/// Opacity correction: a sample of length ds has alpha_s = 1 - (1 - alpha)^(ds / refLength),
/// evaluated as 1 - exp(ds / refLength * ln(1 - alpha)) (alpha <= kMaxAlpha keeps it finite).
template <class B>
inline typename B::F stepOpacityWith(typename B::F alpha, typename B::F ds, float invRefLength) {
    return B::set(1.f) - B::exp(ds * B::set(invRefLength) * B::log(B::set(1.f) - alpha));
}
