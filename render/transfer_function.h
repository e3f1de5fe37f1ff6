// transfer_function.h -- the paper's three transfer functions (segment, linear,
// frequency) and the opacity model, exactly as docs/method.md §3 defines them.
#pragma once

#include <array>
#include <glm/vec3.hpp>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "render/histogram.h"
#include "render/palette.h"
#include "render/tf_table.h"

namespace lakecast {

enum class TfKind { Segment, Linear, Frequency };

/// The largest P accepted (keeps the exact allocation arithmetic in 64 bits).
constexpr int kMaxLevels = 65536;

std::string toString(TfKind kind);
/// "segment" | "linear" | "frequency"; throws lakecast::Error listing them.
TfKind parseTfKind(const std::string &text);

/// The value term of the opacity: alpha_v = alphaMin + (alphaMax - alphaMin) * w^gamma,
/// w = u(v) for the frequency TF and w = v for the others. alpha_v is the opacity of a
/// segment of the reference length (docs/method.md §3), before the depth term.
struct ValueOpacity {
    double alphaMin = 0.02, alphaMax = 0.6, gamma = 1.0;
};

/// A transfer function over normalised values v in [0, 1] (docs/method.md §3):
/// - band(): the P-pixel colour band, pixel p = Ramp((p + 0.5)/P), sRGB in [0, 1].
/// - Segment:   colour(v) = Ramp((bin(v) + 0.5)/N).
/// - Linear:    colour(v) = band[min(floor(v P), P - 1)].
/// - Frequency: m_i = largest-remainder rounding of P F_i / sum F (ties to lower i),
///   S_i = sum_{k<i} m_k, u(v) = (S_i + t m_i)/P with i = bin(v), t = v N - i,
///   colour(v) = band[min(floor(u(v) P), P - 1)]; floor(u P) is evaluated as
///   floor(S_i + t m_i), the same real number without the division's rounding.
/// Colours are sRGB in [0, 1] (not quantised); the exported LUT rounds 255 x colour.
class TransferFunction {
  public:
    /// Throws lakecast::Error if levels < 1 or the histogram has no voxel (all blank).
    /// minLevels (docs/method.md §3, `--min-levels K`, frequency TF only): every
    /// non-empty bin first gets K pixels, the rest is shared by the largest-remainder
    /// rule (allocatePixelsWithFloor); 0 = the paper's allocation exactly.
    TransferFunction(TfKind kind, Histogram histogram, Palette palette, int levels = 256,
                     ValueOpacity opacity = {}, int minLevels = 0);

    TfKind kind() const { return m_kind; }
    const Histogram &histogram() const { return m_hist; }
    const Palette &palette() const { return m_palette; }
    const ValueOpacity &opacity() const { return m_opacity; }
    int bins() const { return m_hist.bins(); }
    int levels() const { return int(m_band.size()); }
    double lo() const { return m_hist.lo; }
    double hi() const { return m_hist.hi; }
    /// True when hi == lo: every value normalises to 0.5 (callers warn).
    bool constantField() const { return m_hist.constant(); }

    double normalise(double x) const { return m_hist.normalise(x); }
    ValueScale scale() const { return m_hist.scale; }
    int minLevels() const { return m_minLevels; }
    int bin(double v) const { return binOf(v, bins()); }
    /// The frequency TF's u(v); v itself for segment and linear.
    double u(double v) const;
    /// Band pixel (linear, frequency) or bin (segment) that colours v.
    int colourIndex(double v) const;
    /// colour(v), sRGB in [0, 1].
    glm::dvec3 colour(double v) const;
    /// The opacity weight w (u(v) for frequency, v otherwise) and alpha_v.
    double weight(double v) const;
    double valueAlpha(double v) const;

    const std::vector<glm::dvec3> &band() const { return m_band; }
    /// m_i for the frequency TF; for the others the number of LUT entries q whose
    /// v_q = (q + 0.5)/P falls in bin i (the JSON "pixels").
    const std::vector<int> &pixels() const { return m_pixels; }
    /// S_i (frequency only; zeros otherwise), N + 1 entries with S_N = P.
    const std::vector<int> &starts() const { return m_starts; }
    /// Where the boundary between bins i-1 and i (i = 0..N) sits along the colour band,
    /// as a fraction in [0, 1]: S_i / P for frequency, i / N for the others.
    double boundaryPosition(int i) const;
    /// The raw value of boundary i: lo + i (hi - lo)/N (log scale: lo (hi/lo)^(i/N)).
    double boundaryValue(int i) const;

    /// The exported LUT (docs/method.md §3): P entries, entry q = TF at v_q = (q + 0.5)/P;
    /// rgb = round(255 x colour(v_q)), a = alpha_v(v_q).
    struct LutEntry {
        int r, g, b;
        double a;
    };
    std::vector<LutEntry> lut() const;

  private:
    TfKind m_kind;
    Histogram m_hist;
    Palette m_palette;
    ValueOpacity m_opacity;
    int m_minLevels = 0;
    std::vector<glm::dvec3> m_band;
    std::vector<int> m_pixels, m_starts;
};

std::ostream &operator<<(std::ostream &os, const TransferFunction &tf);

/// Largest-remainder allocation of `levels` pixels to bins in proportion to counts:
/// floor(P F_i / sum F) each, then one more pixel to each of the largest remainders,
/// ties to the lower i; sum = P. Exact integer arithmetic. All counts 0 -> all 0.
std::vector<int> allocatePixels(const std::vector<std::uint64_t> &counts, int levels);

/// The level floor of docs/method.md §3 (`--min-levels K`): with n the number of bins
/// with F_i > 0, m_i = K + LR_i(P - K n) for F_i > 0 and 0 otherwise, LR the
/// largest-remainder allocation above over the same F_i. K = 0 is allocatePixels.
/// Throws lakecast::Error naming K, n and P if K n > P (or K < 0).
std::vector<int> allocatePixelsWithFloor(const std::vector<std::uint64_t> &counts, int levels,
                                         int minLevels);

/// The log scale's value transform for the marcher: a Volume holding ln x renders a
/// log-scale TF (bakeTfTable sets the table's lo/hi to ln lo / ln hi). Valid x > 0 ->
/// ln x; valid x <= 0 -> ln lo (v = 0); blanks (non-finite) stay blank.
void toLogValues(std::vector<float> &values, double lo);

/// round(255 x c) as an 8-bit value (c clamped to [0, 1]): std::lround of the double,
/// i.e. exact .5 ties away from zero. The Ramp is evaluated in double exactly as docs/method.md §3
/// writes it, (1 - f) C_k + f C_{k+1} with C = byte / 255, so a recomputation in IEEE
/// double with the same formula gets the same bytes (Python's round() differs on exact
/// ties only: it rounds them to even).
int toByte(double c);

/// docs/method.md §3 default depth coefficient: ln 4 / H_max (a voxel at the deepest point keeps
/// a quarter of its surface opacity); 0 when H_max <= 0.
double defaultDepthK(double maxDepthMetres);
/// Opacity of a sample of length ds given alpha for the reference length:
/// 1 - (1 - alpha)^(ds / refLength).
double stepAlpha(double alpha, double ds, double refLength);

/// Bakes a TF for the marcher (render/tf_table.h). Segment: N colours Ramp((i+0.5)/N),
/// colBase = i, colSlope = 0; linear: the band, colBase = i P/N, colSlope = P/N;
/// frequency: the band, colBase = S_i, colSlope = m_i. Weights: wBase/wSlope so that
/// w = v (segment, linear) or u(v) (frequency). coloursLinear = the 8-bit sRGB colours
/// (rounded as in the LUT) converted to linear once. depthK per true metre; refLength
/// the reference segment in render units. On the log scale the table's lo/hi are
/// ln lo / ln hi and the volume must hold ln x (toLogValues).
TfTable bakeTfTable(const TransferFunction &tf, double depthK, double refLength);

/// Extra top-level members for the JSON: key and an already-serialised JSON value.
using JsonMembers = std::vector<std::pair<std::string, std::string>>;

/// The tf JSON of docs/method.md §3: {"tf", "range", "bins": [{"lo","hi","count","pixels"}],
/// "lut": [[r, g, b, a], ...]}, then "levels", "palette", "opacity", then `extra`.
std::string tfToJson(const TransferFunction &tf, const JsonMembers &extra = {});

/// JSON helpers shared by the exporters: a quoted, escaped string; a number with
/// round-trip precision (non-finite -> null).
std::string jsonString(const std::string &s);
std::string jsonNumber(double x);

}  // namespace lakecast
