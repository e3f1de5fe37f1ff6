// cmd_info.cpp -- 'lakecast info DATA [--var V] [--json]': what is in a model output file.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>

#include "geometry/error.h"
#include "render/transfer_function.h"
#include "src/app_paths.h"
#include "src/commands.h"
#include "src/io/dataset.h"
#include "src/scene_cli.h"

namespace lakecast {
namespace {

struct InfoOptions {
    DataArgument data;
    std::string path;
    DatasetOptions dataset;
    bool json = false;
    bool noRanges = false;
};

/// Statistics of the chosen field over all time steps (one step in memory at a time).
struct FieldStats {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    std::size_t valid = 0, total = 0;
    double mean = 0.0;
};

FieldStats fieldStats(const Dataset &ds) {
    FieldStats s;
    double sum = 0.0;
    for (int t = 0; t < ds.timeCount(); ++t) {
        const auto v = ds.readStep(t);
        s.total += v.size();
        for (float x : v) {
            if (std::isnan(x)) continue;
            ++s.valid;
            sum += x;
            s.lo = std::min(s.lo, double(x));
            s.hi = std::max(s.hi, double(x));
        }
    }
    if (s.valid) s.mean = sum / double(s.valid);
    return s;
}

std::string num(double v, int prec = 6) {
    if (!std::isfinite(v)) return "nan";
    if (std::abs(v) >= 1e5 && std::abs(v) < 1e12) prec = std::max(prec, 10);  // coordinates
    char b[64];
    std::snprintf(b, sizeof b, "%.*g", prec, v);
    return b;
}

std::string jsonNum(double v) { return std::isfinite(v) ? num(v, 10) : "null"; }

std::string dimsText(const std::vector<std::string> &d) {
    std::string s = "(";
    for (std::size_t i = 0; i < d.size(); ++i) s += (i ? ", " : "") + d[i];
    return s + ")";
}

std::string durationText(double seconds) {
    const double a = std::abs(seconds);
    if (a >= 86400 && std::fmod(a, 86400) == 0) return num(seconds / 86400) + " d";
    if (a >= 3600 && std::fmod(a, 3600) == 0) return num(seconds / 3600) + " h";
    if (a >= 60 && std::fmod(a, 60) == 0) return num(seconds / 60) + " min";
    return num(seconds) + " s";
}

std::string stepText(const Dataset &ds) {
    const int n = ds.timeCount();
    if (n < 2) return {};
    const double d0 = ds.timeSeconds(1) - ds.timeSeconds(0);
    for (int t = 2; t < n; ++t)
        if (std::abs(ds.timeSeconds(t) - ds.timeSeconds(t - 1) - d0) > 1e-3)
            return "irregular steps";
    return "every " + durationText(d0);
}

std::string verticalKind(const GridGeometry &g) {
    return g.vertical == VerticalKind::Sigma ? "sigma" : "z-level";
}

void printVariables(std::ostream &out, const std::vector<VariableSummary> &vars,
                    const std::string &fieldName, bool noRanges) {
    out << "\nvariables"
        << (noRanges ? "" : " (unpacked ranges over valid values; mask not applied)") << "\n";
    std::string scalars;
    for (const auto &v : vars) {
        if (v.dims.empty()) {  // model parameters: one compact line
            scalars += (scalars.empty() ? "" : ", ") + v.name;
            if (v.hasRange) scalars += " = " + num(v.minValue);
            continue;
        }
        out << "  " << v.name << dimsText(v.dims) << "  " << v.type << (v.packed ? " packed" : "");
        if (!v.units.empty()) out << "  [" << v.units << "]";
        if (v.hasRange) {
            out << "  " << num(v.minValue) << " .. " << num(v.maxValue);
            if (v.validCount < v.totalCount)
                out << "  fill "
                    << num(100.0 * double(v.totalCount - v.validCount) / double(v.totalCount), 3)
                    << " %";
        } else if (!noRanges && v.totalCount) {
            out << "  (no valid values)";
        }
        if (v.name == fieldName) out << "  <- field";
        out << "\n";
    }
    if (!scalars.empty()) {
        // Wrap the scalar list at ~100 columns.
        out << "  scalars: ";
        std::size_t col = 11;
        std::istringstream in(scalars);
        bool firstItem = true;
        for (std::string item; std::getline(in, item, ',');) {
            if (!item.empty() && item.front() == ' ') item.erase(0, 1);
            if (!firstItem) out << ", ";
            if (!firstItem && col + item.size() > 100) {
                out << "\n           ";
                col = 11;
            }
            out << item;
            col += item.size() + 2;
            firstItem = false;
        }
        out << "\n";
    }
}

void printText(const Dataset &ds, const InfoOptions &o) {
    std::ostream &out = std::cout;
    const auto &g = ds.grid();
    const auto &l = ds.layout();
    const auto &f = ds.variable();
    out << "dataset   " << ds.path() << "\n";
    for (const auto &a : ds.globalAttributes())
        if (a.name == "title" || a.name == "Conventions" || a.name == "source" ||
            a.name == "institution")
            out << "  " << a.name << ": " << a.value << "\n";

    out << "\ndimensions\n";
    for (const auto &d : ds.dimensions())
        out << "  " << d.name << " = " << d.length << (d.unlimited ? " (unlimited)" : "") << "\n";

    out << "\nfield "
        << (o.dataset.variable.empty() ? "(default: the first 3D/4D field; choose with --var)"
                                       : "(chosen with --var)")
        << "\n";
    out << "  " << f.name << dimsText(f.dims) << "  " << f.type << (f.packed ? " packed" : "")
        << "  units: " << (f.units.empty() ? "(none)" : f.units) << "\n";
    if (!f.longName.empty()) out << "  long_name: " << f.longName << "\n";
    if (!f.standardName.empty()) out << "  standard_name: " << f.standardName << "\n";
    out << "  read as: time = " << (l.timeDim.empty() ? "(none)" : l.timeDim)
        << ", layer = " << (l.layerDim.empty() ? "(none: a 2-D field, drawn as a map)" : l.layerDim)
        << ", y = " << l.yDim << ", x = " << l.xDim << "\n";
    if (!o.noRanges) {
        const FieldStats s = fieldStats(ds);
        out << "  values: ";
        if (s.valid)
            out << num(s.lo) << " .. " << num(s.hi) << " " << f.units << " (mean " << num(s.mean)
                << ", all " << ds.timeCount() << " steps)\n";
        else
            out << "no valid values\n";
        out << "  blank: "
            << num(100.0 * double(s.total - s.valid) / double(std::max<std::size_t>(s.total, 1)), 4)
            << " % of " << s.total << " voxels (fill, missing, mask, land, below bed)\n";
    }

    out << "\ngrid\n";
    out << "  columns: " << g.nx << " x " << g.ny << ", dx = " << num(g.dx)
        << " m, dy = " << num(g.dy) << " m, extent " << num(g.nx * double(g.dx) / 1000.0, 4)
        << " x " << num(g.ny * double(g.dy) / 1000.0, 4) << " km\n";
    out << "  horizontal: " << l.horizontalDescription
        << (l.curvilinear ? "  [APPROXIMATED: curvilinear]" : "")
        << (l.geographic ? "  [lon/lat -> metres]" : "")
        << (l.flippedY ? "  [rows flipped: y decreasing]" : "")
        << (l.flippedX ? "  [columns flipped]" : "") << "\n";
    out << "  local origin: (" << num(g.originX, 10) << ", " << num(g.originY, 10)
        << ") in the CRS; cell (0,0) at local (" << num(g.x0) << ", " << num(g.y0) << ") m\n";
    out << "  CRS: " << (l.crsName.empty() ? (g.crsWkt.empty() ? "unknown" : g.crsWkt) : l.crsName)
        << (l.curvilinear || l.geographic ? " (lake-local frame derived from lon/lat)" : "")
        << "\n";
    out << "  CRS of the file: " << (l.fileCrsName.empty() ? "unknown" : l.fileCrsName)
        << (l.crsSource.empty() ? "" : ", from " + l.crsSource) << "\n";
    out << "  vertical: " << verticalKind(g) << " -- " << l.verticalDescription
        << (l.flippedK ? "  [layers flipped: file runs bed to surface]" : "") << "\n";
    out << "    " << (g.vertical == VerticalKind::Sigma ? "depth fractions" : "depths (m)")
        << " k = 0 (surface) .. " << g.nk - 1 << ":";
    for (int k = 0; k < g.nk; ++k) {
        if (g.nk > 12 && k == 6) {
            out << " ...";
            k = g.nk - 4;
        }
        out << " " << num(g.levels[k], 4);
    }
    out << "\n";
    std::size_t wet = 0;
    double hmin = std::numeric_limits<double>::infinity(), hmax = 0;
    for (float h : g.depth)
        if (std::isfinite(h)) {
            ++wet;
            hmin = std::min(hmin, double(h));
            hmax = std::max(hmax, double(h));
        }
    out << "  depth: "
        << (l.depthVariable.empty() ? "(none: nominal)" : "'" + l.depthVariable + "'") << ", "
        << (wet ? num(hmin, 4) + " .. " + num(hmax, 4) + " m" : "no water") << ", water columns "
        << wet << " of " << g.columnCount() << "\n";
    out << "  mask: "
        << (l.maskVariable.empty() ? "(none)" : "'" + l.maskVariable + "' (0 = blank)") << "\n";

    out << "\ntime\n";
    if (l.timeDim.empty()) {
        out << "  no time dimension (one step)\n";
    } else {
        out << "  " << ds.timeCount() << " step" << (ds.timeCount() == 1 ? "" : "s") << ": "
            << ds.timeLabel(0);
        if (ds.timeCount() > 1)
            out << " .. " << ds.timeLabel(ds.timeCount() - 1) << ", " << stepText(ds);
        out << "\n";
        if (!l.timeUnits.empty())
            out << "  units: \"" << l.timeUnits << "\", calendar " << l.calendar << "\n";
    }

    printVariables(out, ds.variables(!o.noRanges), f.name, o.noRanges);

    if (!l.notes.empty()) {
        out << "\nnotes\n";
        for (const auto &n : l.notes) out << "  - " << n << "\n";
    }
}

/// A NetCDF file without a (time?, layer, y, x) field: what is in it, and why it cannot be
/// rendered.
void printFileOnly(const FileSummary &f, const std::string &why, const InfoOptions &o) {
    std::ostream &out = std::cout;
    if (o.json) {
        out << "{\n  \"path\": " << jsonString(f.path)
            << ",\n  \"field\": null,\n  \"error\": " << jsonString(why)
            << ",\n  \"unsupported_grid\": " << jsonString(f.unsupportedGrid)
            << ",\n  \"dimensions\": [";
        for (std::size_t d = 0; d < f.dimensions.size(); ++d)
            out << (d ? ", " : "") << "{\"name\": " << jsonString(f.dimensions[d].name)
                << ", \"length\": " << f.dimensions[d].length << "}";
        out << "],\n  \"variables\": [";
        for (std::size_t v = 0; v < f.variables.size(); ++v) {
            const auto &x = f.variables[v];
            out << (v ? "," : "") << "\n    {\"name\": " << jsonString(x.name)
                << ", \"type\": " << jsonString(x.type) << ", \"units\": " << jsonString(x.units);
            if (x.hasRange)
                out << ", \"min\": " << jsonNum(x.minValue) << ", \"max\": " << jsonNum(x.maxValue);
            out << "}";
        }
        out << "\n  ]\n}\n";
        return;
    }
    out << "dataset   " << f.path << "\n";
    for (const auto &a : f.globalAttributes)
        if (a.name == "title" || a.name == "Conventions" || a.name == "source")
            out << "  " << a.name << ": " << a.value << "\n";
    out << "\ndimensions\n";
    for (const auto &d : f.dimensions)
        out << "  " << d.name << " = " << d.length << (d.unlimited ? " (unlimited)" : "") << "\n";
    if (!f.unsupportedGrid.empty())
        out << "\nfield\n  none: " << why << "\n";
    else
        out << "\nfield\n  none: lakecast renders 3D/4D fields (time?, layer, y, x); this file "
               "has none\n";
    printVariables(out, f.variables, "", o.noRanges);
}

void printJson(const Dataset &ds, const InfoOptions &o) {
    std::ostream &out = std::cout;
    const auto &g = ds.grid();
    const auto &l = ds.layout();
    const auto &f = ds.variable();
    const auto strArray = [&](const std::vector<std::string> &v) {
        std::string s = "[";
        for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + jsonString(v[i]);
        return s + "]";
    };
    out << "{\n  \"path\": " << jsonString(ds.path()) << ",\n";
    out << "  \"global_attributes\": {";
    bool first = true;
    for (const auto &a : ds.globalAttributes()) {
        out << (first ? "" : ",") << "\n    " << jsonString(a.name) << ": " << jsonString(a.value);
        first = false;
    }
    out << "\n  },\n  \"dimensions\": [";
    first = true;
    for (const auto &d : ds.dimensions()) {
        out << (first ? "" : ",") << "\n    {\"name\": " << jsonString(d.name)
            << ", \"length\": " << d.length
            << ", \"unlimited\": " << (d.unlimited ? "true" : "false") << "}";
        first = false;
    }
    out << "\n  ],\n  \"field\": {\n    \"name\": " << jsonString(f.name)
        << ",\n    \"units\": " << jsonString(f.units)
        << ",\n    \"standard_name\": " << jsonString(f.standardName)
        << ",\n    \"long_name\": " << jsonString(f.longName)
        << ",\n    \"type\": " << jsonString(f.type)
        << ",\n    \"packed\": " << (f.packed ? "true" : "false")
        << ",\n    \"dims\": " << strArray(f.dims)
        << ",\n    \"default\": " << (o.dataset.variable.empty() ? "true" : "false")
        << ",\n    \"time_dim\": " << jsonString(l.timeDim)
        << ", \"layer_dim\": " << jsonString(l.layerDim) << ", \"y_dim\": " << jsonString(l.yDim)
        << ", \"x_dim\": " << jsonString(l.xDim);
    if (!o.noRanges) {
        const FieldStats s = fieldStats(ds);
        out << ",\n    \"min\": " << jsonNum(s.valid ? s.lo : NAN)
            << ", \"max\": " << jsonNum(s.valid ? s.hi : NAN)
            << ", \"mean\": " << jsonNum(s.valid ? s.mean : NAN)
            << ",\n    \"valid_voxels\": " << s.valid << ", \"total_voxels\": " << s.total
            << ", \"blank_fraction\": "
            << jsonNum(double(s.total - s.valid) / double(std::max<std::size_t>(s.total, 1)));
    }
    out << "\n  },\n";
    std::size_t wet = 0;
    double hmin = INFINITY, hmax = 0;
    for (float h : g.depth)
        if (std::isfinite(h)) {
            ++wet;
            hmin = std::min(hmin, double(h));
            hmax = std::max(hmax, double(h));
        }
    out << "  \"grid\": {\n    \"nx\": " << g.nx << ", \"ny\": " << g.ny << ", \"nk\": " << g.nk
        << ",\n    \"dx\": " << jsonNum(g.dx) << ", \"dy\": " << jsonNum(g.dy)
        << ", \"x0\": " << jsonNum(g.x0) << ", \"y0\": " << jsonNum(g.y0) << ",\n    \"origin\": ["
        << jsonNum(g.originX) << ", " << jsonNum(g.originY)
        << "],\n    \"horizontal\": " << jsonString(l.horizontalDescription)
        << ",\n    \"curvilinear_approximated\": " << (l.curvilinear ? "true" : "false")
        << ", \"geographic\": " << (l.geographic ? "true" : "false")
        << ",\n    \"flipped\": {\"x\": " << (l.flippedX ? "true" : "false")
        << ", \"y\": " << (l.flippedY ? "true" : "false")
        << ", \"k\": " << (l.flippedK ? "true" : "false") << "}"
        << ",\n    \"crs_name\": " << jsonString(l.crsName)
        << ",\n    \"crs_wkt\": " << jsonString(g.crsWkt)
        << ",\n    \"file_crs\": " << jsonString(l.fileCrsName)
        << ", \"crs_source\": " << jsonString(l.crsSource)
        << ",\n    \"vertical\": " << jsonString(verticalKind(g))
        << ", \"vertical_description\": " << jsonString(l.verticalDescription)
        << ",\n    \"levels\": [";
    for (int k = 0; k < g.nk; ++k) out << (k ? ", " : "") << jsonNum(g.levels[k]);
    out << "],\n    \"depth_variable\": " << jsonString(l.depthVariable)
        << ", \"mask_variable\": " << jsonString(l.maskVariable)
        << ",\n    \"water_columns\": " << wet << ", \"depth_min\": " << jsonNum(wet ? hmin : NAN)
        << ", \"depth_max\": " << jsonNum(wet ? hmax : NAN) << "\n  },\n";
    out << "  \"time\": {\n    \"dim\": " << jsonString(l.timeDim)
        << ", \"steps\": " << ds.timeCount() << ",\n    \"units\": " << jsonString(l.timeUnits)
        << ", \"calendar\": " << jsonString(l.calendar) << ",\n    \"labels\": [";
    for (int t = 0; t < ds.timeCount(); ++t) out << (t ? ", " : "") << jsonString(ds.timeLabel(t));
    out << "],\n    \"seconds_since_1970\": [";
    for (int t = 0; t < ds.timeCount(); ++t) out << (t ? ", " : "") << jsonNum(ds.timeSeconds(t));
    out << "]\n  },\n  \"variables\": [";
    first = true;
    for (const auto &v : ds.variables(!o.noRanges)) {
        out << (first ? "" : ",") << "\n    {\"name\": " << jsonString(v.name)
            << ", \"type\": " << jsonString(v.type) << ", \"dims\": " << strArray(v.dims)
            << ", \"units\": " << jsonString(v.units)
            << ", \"standard_name\": " << jsonString(v.standardName)
            << ", \"long_name\": " << jsonString(v.longName)
            << ", \"packed\": " << (v.packed ? "true" : "false");
        if (v.hasRange)
            out << ", \"min\": " << jsonNum(v.minValue) << ", \"max\": " << jsonNum(v.maxValue);
        if (!o.noRanges && v.totalCount)
            out << ", \"fill_fraction\": "
                << jsonNum(double(v.totalCount - v.validCount) / double(v.totalCount));
        if (!v.note.empty()) out << ", \"note\": " << jsonString(v.note);
        out << "}";
        first = false;
    }
    out << "\n  ],\n  \"notes\": " << strArray(l.notes) << "\n}\n";
}

}  // namespace

void addInfoCommand(CLI::App &app) {
    auto opts = std::make_shared<InfoOptions>();
    auto *cmd = app.add_subcommand(
        "info", "Describe a NetCDF model output: dimensions, the field, grid, vertical, time, CRS");
    opts->data.addTo(*cmd, "NetCDF file (default: the embedded demo dataset)");
    cmd->add_option("--var", opts->dataset.variable,
                    "field to describe, by name or standard_name (default: first 3D/4D field)");
    cmd->add_option("--mask", opts->dataset.maskVariable,
                    "mask variable (default: auto, e.g. mask_rho)");
    cmd->add_option("--depth", opts->dataset.depthVariable,
                    "bathymetry variable (default: auto, e.g. h)");
    cmd->add_flag("--json", opts->json, "print JSON instead of text");
    cmd->add_flag("--no-ranges", opts->noRanges, "skip reading the data for value ranges (fast)");
    cmd->callback([opts] {
        opts->path = opts->data.path();
        const std::string path = opts->path.empty() ? demoDatasetPath() : opts->path;
        std::optional<Dataset> opened;
        try {
            opened.emplace(Dataset::open(path, opts->dataset));
        } catch (const Error &e) {
            // No renderable field and none asked for: still describe the file.
            const std::string why = e.what();
            if (!opts->dataset.variable.empty() ||
                (why.find("no 3D or 4D field") == std::string::npos &&
                 why.find("unstructured") == std::string::npos))
                throw;
            printFileOnly(Dataset::summarizeFile(path, !opts->noRanges), e.what(), *opts);
            std::cout.flush();
            return;
        }
        const Dataset &ds = *opened;
        if (opts->json)
            printJson(ds, *opts);
        else
            printText(ds, *opts);
        std::cout.flush();
    });
}

}  // namespace lakecast
