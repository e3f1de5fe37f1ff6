// tf_setup.cpp -- settings -> histogram -> transfer function, for the app's commands.
#include "src/tf_setup.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "geometry/atomic_file.h"
#include "geometry/error.h"
#include "src/app_paths.h"
#include "render/colour_bar.h"
#include "src/scene.h"
#include "src/scene_cli.h"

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

SceneConfig sceneFromTfSettings(const TfSettings &t) {
    SceneConfig s;
    s.variable = t.variable;
    s.range = t.range;
    s.scope = t.scope;
    s.timeStep = t.frame;
    s.bins = t.bins;
    s.levels = t.levels;
    s.palette = t.palette;
    s.tf = t.kind;
    s.alphaMin = t.alphaMin;
    s.alphaMax = t.alphaMax;
    s.gamma = t.gamma;
    s.depthK = t.depthK;
    s.scale = t.scale;
    s.minLevels = t.minLevels;
    return s;
}

void addTfFlags(CLI::App &cmd, SceneFlags &flags, bool withKind) {
    SceneFlagOptions o;
    o.positional = SceneFlagOptions::Positional::Data;
    o.sizeFlag = false;
    o.frameAlias = true;
    o.keys = [withKind](const std::string &k) {
        return k == "data.file" || k == "data.variable" || k == "data.time" ||
               k == "data.time_nearest" || (k.rfind("tf.", 0) == 0 && (withKind || k != "tf.kind"));
    };
    flags.addTo(cmd, o);
}

TfCommandInput openTfCommand(const SceneFlags &flags, std::ostream *log) {
    const SceneConfig scene = flags.resolve();
    TfSettings tf = tfSettingsFromScene(scene);
    const bool timeGiven = flags.given("data.time");
    if (timeGiven) {
        if (flags.given("tf.scope") && tf.scope == "series")
            throw UsageError("--time with --scope series: choose one scope (--time implies frame)");
        tf.scope = "frame";
    }
    const std::string path = scene.dataPath.empty() ? demoDatasetPath() : scene.dataPath;
    TfCommandInput in{path, Dataset::open(path, DatasetOptions{tf.variable, {}, {}}), tf};
    if (in.tf.scope == "frame") {
        const std::string spec =
            scene.timeSpec.empty() ? std::to_string(scene.timeStep) : scene.timeSpec;
        in.tf.frame = resolveTimeSpec(spec, scene.timeNearest, in.data);
        if (log)
            *log << "time step " << in.tf.frame << " = " << in.data.timeLabel(in.tf.frame) << "\n";
    }
    return in;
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

TfSetup buildTfSetup(const Dataset &data, const TfSettings &s,
                     const std::function<void(std::uint64_t, std::uint64_t)> &progress) {
    // Validate the settings first (the scene keys' checks): cheap, before any data is read
    validateScene(sceneFromTfSettings(s));
    const TfKind kind = parseTfKind(s.kind);
    const RangeSpec spec = RangeSpec::parse(s.range);
    const ValueScale scale = parseValueScale(s.scale);
    const ValueOpacity op{s.alphaMin, s.alphaMax, s.gamma};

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

    // One streaming pass (each step read once): the exact value table gives the
    // statistics, the range (percentiles included) and the histogram. A series with more
    // distinct values than the table holds falls back to the multi-pass functions, which
    // give the same numbers (tests/render/test_histogram.cpp).
    ValueSource scanned = out.source;
    if (progress) {
        const auto read = out.source.read;
        const std::uint64_t n = std::uint64_t(out.source.steps);
        scanned.read = [read, &progress, n](int t) {
            std::vector<float> v = read(t);
            progress(std::uint64_t(t) + 1, n);
            return v;
        };
    }
    const ValueTable table = ValueTable::scan(scanned);
    out.stats = table.complete() ? table.stats() : scanValues(out.source);
    if (out.stats.valid == 0)
        throw Error(data.path() + ": variable '" + data.variable().name +
                    "' has no valid voxel in " + out.scopeLabel + " (all " +
                    std::to_string(out.stats.blank) +
                    " are blank: fill value, missing value, mask or NaN)");
    const ResolvedRange r = table.complete() ? resolveRange(spec, table, scale)
                                             : resolveRange(spec, out.source, out.stats, scale);
    out.histogram = table.complete() ? table.histogram(r.lo, r.hi, s.bins, scale)
                                     : buildHistogram(out.source, r.lo, r.hi, s.bins, scale);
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
