// tf_setup.h -- app glue for the transfer functions: flags -> histogram over the chosen
// scope of a Dataset -> TransferFunction, shared by histogram, tf, render and demo.
#pragma once

#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "render/color_metrics.h"
#include "render/histogram.h"
#include "render/transfer_function.h"
#include "src/io/dataset.h"

namespace CLI {
class App;
}

namespace lakecast {

struct SceneConfig;
class SceneFlags;

/// Everything that chooses a TF: the [tf] scene keys, data.variable and data.time.
struct TfSettings {
    std::string variable;            // --var; empty = the file's main field
    std::string range = "minmax";    // --range: minmax | LO:HI | pA:pB | mixed (min:p95)
    std::string scope = "series";    // --scope: series (all time steps) | frame
    int frame = 0;                   // the time step for scope = frame
    int bins = 10;                   // --bins N
    int levels = 256;                // --levels P
    std::string palette = "paper";   // --palette NAME|FILE
    std::string kind = "frequency";  // --tf segment | linear | frequency
    double alphaMin = 0.02, alphaMax = 0.6, gamma = 1.0;  // --alpha-min --alpha-max --gamma
    double depthK = -1.0;                                 // --kd per metre; < 0 = ln 4 / H_max
    std::string scale = "linear";  // --scale linear | log (docs/method.md §3)
    int minLevels = 0;             // --min-levels K (frequency TF level floor; 0 = the paper's)
};

/// The TF settings of a scene ([tf] keys, data.variable; frame = data.time_step).
TfSettings tfSettingsFromScene(const SceneConfig &scene);

/// The inverse: a default scene with the TF settings (for validateScene).
SceneConfig sceneFromTfSettings(const TfSettings &settings);

/// Registers the flags the TF commands (histogram, tf) share: DATA / --data, --var, --time
/// (hidden alias --frame), --time-nearest and the [tf] keys (--tf only when withKind).
void addTfFlags(CLI::App &cmd, SceneFlags &flags, bool withKind);

/// The validated settings of a TF command and its open dataset. A --time selects the
/// one-frame scope (with --scope series it is an error); the step chosen is logged.
struct TfCommandInput {
    std::string path;
    Dataset data;
    TfSettings tf;
};
TfCommandInput openTfCommand(const SceneFlags &flags, std::ostream *log);

/// The values of a Dataset over a scope: every step ("series") or one step ("frame").
ValueSource datasetSource(const Dataset &data, const std::string &scope, int frame);

/// The histogram and TF for a dataset, with what the commands print.
struct TfSetup {
    std::string dataPath;
    VariableSummary variable;
    std::string scopeLabel;  // "all 8 time steps" / "time step 3 (2024-...)"
    ValueSource source;      // the scope; reads through the Dataset, which must outlive it
    ValueStats stats;        // over the scope
    Histogram histogram;
    Palette palette;
    ValueOpacity opacity;
    TfKind kind = TfKind::Frequency;
    int levels = 256;
    int minLevels = 0;                  // the frequency TF's level floor K
    double depthK = 0.0;                // resolved (default ln 4 / H_max)
    std::vector<std::string> warnings;  // e.g. the constant-field warning

    /// The TF of `kind` on this histogram (the other kinds share the histogram).
    TransferFunction makeTf(TfKind kind) const;
    TransferFunction makeTf() const { return makeTf(kind); }
};

/// Validates the settings, reads the scope (memory: one step at a time), resolves the
/// range, builds the histogram. Throws lakecast::Error for bad settings and for a scope
/// without any valid voxel (naming the file and the variable). Warnings (constant
/// field) go to setup.warnings; the caller prints them. `progress` (optional) gets
/// (steps read, steps in the scope) as the scan reads each step.
TfSetup buildTfSetup(const Dataset &data, const TfSettings &settings,
                     const std::function<void(std::uint64_t, std::uint64_t)> &progress = {});

/// Colour-discrimination metrics of the segment, linear and frequency TFs on the setup's
/// histogram and scope (render/color_metrics.h), in that order.
std::vector<ColourMetrics> computeAllTfMetrics(const TfSetup &setup);

/// Writes {"variable", "units", "range", "scope", "segment": {...}, "linear": {...},
/// "frequency": {...}, "frequency_beats_others": bool} to path (atomically).
void writeMetricsJson(const std::string &path, const TfSetup &setup,
                      const std::vector<ColourMetrics> &metrics);
/// The text writeMetricsJson writes.
std::string metricsJson(const TfSetup &setup, const std::vector<ColourMetrics> &metrics);

/// The JSON of docs/method.md §3 for one TF plus "variable", "units", "scope" and "metrics".
std::string tfJsonWithContext(const TransferFunction &tf, const TfSetup &setup,
                              const ColourMetrics *metrics);

/// "chla (µg/L)" from the variable's long name / name and units (pretty-printed by
/// prettyUnits: "degC" -> "°C", "mg m-3" -> "µg/L", ...).
std::string variableTitle(const VariableSummary &v, bool preferLongName = false);

/// The colour bar's label: `label` (default: the variable's name) and the units in
/// parentheses, `units` if given (pretty-printed too; "none" = no units) else the file's.
std::string colourBarLabel(const VariableSummary &v, const std::string &label,
                           const std::string &units);

/// Writes text to path atomically (writeFileAtomically); lakecast::Error on failure.
void writeTextFileAtomic(const std::string &path, const std::string &text);

}  // namespace lakecast
