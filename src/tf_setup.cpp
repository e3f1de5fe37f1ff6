// tf_setup.cpp -- settings -> histogram -> transfer function, for the app's commands.
#include "src/tf_setup.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "geometry/atomic_file.h"
#include "geometry/error.h"
#include "render/colour_bar.h"
#include "src/scene.h"

namespace lakecast {

TfSettings tfSettingsFromScene(const SceneConfig &scene) {
    TfSettings s;
    s.variable = scene.variable;
    s.range = scene.range;
    s.scope = scene.scope;
    s.frame = scene.timeStep;
    s.bins = scene.bins;
    s.levels = scene.levels;
    s.palette = scene.palette;
    s.kind = scene.tf;
    s.alphaMin = scene.alphaMin;
    s.alphaMax = scene.alphaMax;
    s.gamma = scene.gamma;
    s.depthK = scene.depthK;
    s.scale = scene.scale;
    s.minLevels = scene.minLevels;
    return s;
}

void addTfOptions(CLI::App &cmd, TfSettings &s, bool withKind) {
    cmd.add_option("--var", s.variable, "variable name or standard_name (default: the main field)");
    cmd.add_option(
           "--range", s.range,
           "value range: minmax | LO:HI | pA:pB percentiles (e.g. p1:p99) | mixed (min:p95)")
        ->capture_default_str();
    cmd.add_option("--scope", s.scope, "range/histogram scope: series (all time steps) | frame")
        ->capture_default_str();
    cmd.add_option("--bins", s.bins, "histogram bins N")->capture_default_str();
    cmd.add_option("--levels", s.levels, "colour levels P (pixels of the colour band)")
        ->capture_default_str();
    cmd.add_option(
           "--palette", s.palette,
           "palette: paper, the cmocean set (thermal haline solar ice gray oxy deep dense algae "
           "matter turbid speed amp tempo rain phase balance delta curl diff tarn topo), viridis, "
           "cividis, magma, or a palette file; case-insensitive; NAME_r reverses it")
        ->capture_default_str();
    cmd.add_option("--scale", s.scale,
                   "value scale: linear | log (v = (ln x - ln lo)/(ln hi - ln lo); automatic lo "
                   "= the smallest positive value)")
        ->capture_default_str();
    cmd.add_option("--min-levels", s.minLevels,
                   "frequency TF: every non-empty bin gets at least K colour levels (0 = the "
                   "paper's allocation)")
        ->capture_default_str();
    if (withKind)
        cmd.add_option("--tf", s.kind, "transfer function: segment | linear | frequency")
            ->capture_default_str();
    cmd.add_option("--alpha-min", s.alphaMin, "opacity at the lowest value")->capture_default_str();
    cmd.add_option("--alpha-max", s.alphaMax, "opacity at the highest value")
        ->capture_default_str();
    cmd.add_option("--gamma", s.gamma, "opacity exponent")->capture_default_str();
    cmd.add_option("--kd", s.depthK, "depth attenuation per metre (negative: ln 4 / H_max)")
        ->capture_default_str();
}

ValueSource datasetSource(const Dataset &data, const std::string &scope, int frame) {
    if (scope == "frame") {
        if (frame < 0 || frame >= data.timeCount())
            throw Error(data.path() + ": time step " + std::to_string(frame) +
                        " out of range; the file has " + std::to_string(data.timeCount()) +
                        " (0.." + std::to_string(data.timeCount() - 1) + ")");
        const Dataset *d = &data;
        return ValueSource{1, [d, frame](int) { return d->readStep(frame); }};
    }
    if (scope != "series") throw Error("--scope '" + scope + "': expected series or frame");
    const Dataset *d = &data;
    return ValueSource{data.timeCount(), [d](int t) { return d->readStep(t); }};
}

std::string variableTitle(const VariableSummary &v, bool preferLongName) {
    std::string name = preferLongName && !v.longName.empty() ? v.longName : v.name;
    const std::string units = prettyUnits(v.units);  // CF "degC" -> "°C", "mg m-3" -> "µg/L"
    if (!units.empty()) name += " (" + units + ")";
    return name;
}

std::string colourBarLabel(const VariableSummary &v, const std::string &label,
                           const std::string &units) {
    std::string out = label.empty() ? v.name : label;
    const std::string u = units == "none" ? "" : prettyUnits(units.empty() ? v.units : units);
    if (!u.empty()) out += " (" + u + ")";
    return out;
}

TransferFunction TfSetup::makeTf(TfKind k) const {
    return TransferFunction(k, histogram, palette, levels, opacity, minLevels);
}

TfSetup buildTfSetup(const Dataset &data, const TfSettings &s) {
    // Validate the settings first: cheap, and before any data is read
    const TfKind kind = parseTfKind(s.kind);
    if (s.bins < 1 || s.bins > 1000)
        throw Error("--bins: expected 1..1000, found " + std::to_string(s.bins));
    if (s.levels < 1 || s.levels > kMaxLevels)
        throw Error("--levels: expected 1.." + std::to_string(kMaxLevels) + ", found " +
                    std::to_string(s.levels));
    const RangeSpec spec = RangeSpec::parse(s.range);
    const ValueScale scale = parseValueScale(s.scale);
    if (s.minLevels < 0)
        throw Error("--min-levels: expected K >= 0, found " + std::to_string(s.minLevels));
    ValueOpacity op{s.alphaMin, s.alphaMax, s.gamma};
    if (!(op.alphaMin >= 0 && op.alphaMin <= 1))
        throw Error("--alpha-min: expected a value in [0, 1]");
    if (!(op.alphaMax >= 0 && op.alphaMax <= 1))
        throw Error("--alpha-max: expected a value in [0, 1]");
    if (!(op.gamma > 0) || !std::isfinite(op.gamma))
        throw Error("--gamma: expected a positive number");
    if (!std::isfinite(s.depthK)) throw Error("--kd: expected a number");

    TfSetup out;
    out.palette = resolvePalette(s.palette);
    out.dataPath = data.path();
    out.variable = data.variable();
    out.kind = kind;
    out.levels = s.levels;
    out.minLevels = s.minLevels;
    out.opacity = op;
    out.source = datasetSource(data, s.scope, s.frame);
    if (s.scope == "frame") {
        out.scopeLabel = "time step " + std::to_string(s.frame);
        const std::string label = data.timeLabel(s.frame);
        if (!label.empty()) out.scopeLabel += " (" + label + ")";
    } else {
        out.scopeLabel = data.timeCount() == 1
                             ? "the single time step"
                             : "all " + std::to_string(data.timeCount()) + " time steps";
    }

    out.stats = scanValues(out.source);
    if (out.stats.valid == 0)
        throw Error(data.path() + ": variable '" + data.variable().name +
                    "' has no valid voxel in " + out.scopeLabel + " (all " +
                    std::to_string(out.stats.blank) +
                    " are blank: fill value, missing value, mask or NaN)");
    const ResolvedRange r = resolveRange(spec, out.source, out.stats, scale);
    out.histogram = buildHistogram(out.source, r.lo, r.hi, s.bins, scale);
    if (scale == ValueScale::Log && out.histogram.nonPositive > 0)
        out.warnings.push_back("--scale log: " + std::to_string(out.histogram.nonPositive) +
                               " valid voxel(s) of '" + data.variable().name + "' in " +
                               out.scopeLabel + " are <= 0 and map to v = 0 (the lowest colour)");
    // The level floor must fit: K per non-empty bin (the error names K, n and P)
    if (s.minLevels > 0) allocatePixelsWithFloor(out.histogram.counts, s.levels, s.minLevels);
    if (out.histogram.constant()) {
        std::ostringstream w;
        if (out.stats.min == out.stats.max)
            w << "variable '" << data.variable().name << "' is constant (" << r.lo << ") over "
              << out.scopeLabel << "; every voxel gets v = 0.5";
        else
            w << "--range '" << s.range << "' has lo == hi = " << r.lo
              << "; every voxel gets v = 0.5";
        out.warnings.push_back(w.str());
    }
    const double hMax = data.grid().maxDepth();
    out.depthK = s.depthK >= 0.0 ? s.depthK : defaultDepthK(hMax);
    return out;
}

std::vector<ColourMetrics> computeAllTfMetrics(const TfSetup &setup) {
    const TransferFunction seg = setup.makeTf(TfKind::Segment);
    const TransferFunction lin = setup.makeTf(TfKind::Linear);
    const TransferFunction freq = setup.makeTf(TfKind::Frequency);
    return computeColourMetrics({&seg, &lin, &freq}, setup.source, setup.stats);
}

namespace {

std::string contextMembers(const TfSetup &setup) {
    std::ostringstream os;
    os << "\"data\": " << jsonString(setup.dataPath)
       << ", \"variable\": " << jsonString(setup.variable.name)
       << ", \"long_name\": " << jsonString(setup.variable.longName)
       << ", \"units\": " << jsonString(setup.variable.units)
       << ", \"scope\": " << jsonString(setup.scopeLabel);
    return os.str();
}

}  // namespace

std::string tfJsonWithContext(const TransferFunction &tf, const TfSetup &setup,
                              const ColourMetrics *metrics) {
    JsonMembers extra{{"data", jsonString(setup.dataPath)},
                      {"variable", jsonString(setup.variable.name)},
                      {"long_name", jsonString(setup.variable.longName)},
                      {"units", jsonString(setup.variable.units)},
                      {"scope", jsonString(setup.scopeLabel)},
                      {"valid_voxels", std::to_string(setup.stats.valid)},
                      {"depth_k_per_metre", jsonNumber(setup.depthK)}};
    if (metrics) extra.push_back({"metrics", colourMetricsJson(*metrics)});
    return tfToJson(tf, extra);
}

std::string metricsJson(const TfSetup &setup, const std::vector<ColourMetrics> &metrics) {
    std::ostringstream os;
    os << "{\n  " << contextMembers(setup) << ",\n";
    os << "  \"range\": [" << jsonNumber(setup.histogram.lo) << ", "
       << jsonNumber(setup.histogram.hi) << "], \"bins\": " << setup.histogram.bins()
       << ", \"levels\": " << setup.levels << ", \"palette\": " << jsonString(setup.palette.name)
       << ",\n";
    os << "  \"definitions\": {\"distinct_colours_top_bin\": \"number of distinct 8-bit sRGB "
          "colours "
          "given to the voxels of the most populated bin\", \"mean_delta_e76_percentiles\": \"mean "
          "CIE76 "
          "dE (CIELAB, D65) between the colours of adjacent voxel percentiles 1..99\"";
    bool layers = false;
    for (const auto &m : metrics) layers = layers || m.meanDeltaELayers.has_value();
    if (layers)
        os << ", \"mean_delta_e76_layers\": \"mean CIE76 dE (CIELAB, D65) between the 8-bit "
              "colours at the centres of vertically adjacent layers, over every column of the "
              "Fig. 4 section (docs/method.md section 8)\"";
    os << "},\n";
    const ColourMetrics *freq = nullptr;
    for (const auto &m : metrics) {
        os << "  " << jsonString(m.tf) << ": " << colourMetricsJson(m) << ",\n";
        if (m.tf == "frequency") freq = &m;
    }
    bool beats = freq != nullptr;
    for (const auto &m : metrics)
        if (freq && &m != freq)
            beats = beats && freq->distinctColoursTopBin > m.distinctColoursTopBin &&
                    freq->meanDeltaE > m.meanDeltaE;
    os << "  \"frequency_beats_others\": " << (beats ? "true" : "false") << "\n}\n";
    return os.str();
}

void writeMetricsJson(const std::string &path, const TfSetup &setup,
                      const std::vector<ColourMetrics> &metrics) {
    writeTextFileAtomic(path, metricsJson(setup, metrics));
}

void writeTextFileAtomic(const std::string &path, const std::string &text) {
    writeFileAtomically(path, text);
}

}  // namespace lakecast
