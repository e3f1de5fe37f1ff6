// render_section.cpp -- the section / slice plots of `lakecast render` (docs/method.md §8).
#include "src/render_section.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "geometry/error.h"
#include "render/image_io.h"
#include "render/volume.h"
#include "src/app_paths.h"
#include "src/io/dataset.h"
#include "src/io/transect_input.h"
#include "src/pipeline.h"
#include "src/section_plot.h"
#include "src/tf_setup.h"

namespace lakecast {

namespace {

std::string fmt(double v, int precision = 6) {
    char b[64];
    std::snprintf(b, sizeof b, "%.*g", precision, v);
    return b;
}

/// The grid's water columns' extent in its CRS, for "misses the water" messages.
std::string waterExtentText(const GridGeometry &g) {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
            const float h = g.depth[g.columnIndex(i, j)];
            if (!(std::isfinite(h) && h > 0.f)) continue;
            const double x = g.originX + g.x0 + i * double(g.dx);
            const double y = g.originY + g.y0 + j * double(g.dy);
            x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
        }
    if (x0 > x1) return "the grid has no water column";
    return "the water columns span x " + fmt(x0, 9) + " .. " + fmt(x1, 9) + ", y " + fmt(y0, 9) +
           " .. " + fmt(y1, 9) + " in the grid's coordinates";
}

std::string defaultTitle(const ScenePipeline &p, const SceneConfig &scene) {
    if (!scene.title.empty()) return scene.title;
    const VariableSummary &v = p.tfSetup().variable;
    const std::string name = v.longName.empty() ? v.name : v.longName;
    const std::string when = p.currentTimeLabel();
    return name + (when.empty() ? "" : ", " + when) + ", " + scene.tf + " TF";
}

}  // namespace

void addSectionOptions(CLI::App &cmd, SectionRequest &r) {
    cmd.add_option("--transect", r.transect,
                   "2-D section plot along a polyline instead of the 3-D image: "
                   "\"x0,y0;x1,y1[;...]\" in the grid's CRS or lon/lat (see --transect-crs), "
                   "or a GeoJSON LineString file")
        ->group("Sections and slices");
    cmd.add_option("--transect-crs", r.transectCrs,
                   "how --transect vertices are read: auto (lon/lat on a lon/lat grid, or when "
                   "every vertex is a valid lon/lat outside the grid's extent; else the grid's "
                   "CRS), grid or lonlat")
        ->capture_default_str()
        ->group("Sections and slices");
    cmd.add_option("--slice-depth", r.sliceDepth,
                   "horizontal slice at this true depth (m) as a north-up map")
        ->group("Sections and slices");
    cmd.add_option("--slice-layer", r.sliceLayer,
                   "horizontal slice through sigma layer / z level K (0 = surface) as a map")
        ->group("Sections and slices");
    cmd.add_flag("--layer-cells", r.layerCells,
                 "sections and depth slices: each layer keeps its own value between its "
                 "interfaces (default: interpolated like the 3-D renderer)")
        ->group("Sections and slices");
    cmd.add_flag("--no-interfaces", r.noInterfaces, "sections: do not draw the layer interfaces")
        ->group("Sections and slices");
}

void runSectionRequest(const SceneConfig &requested, const SectionRequest &r, bool quiet) {
    const int kinds = int(!r.transect.empty()) + int(bool(r.sliceDepth)) + int(bool(r.sliceLayer));
    if (kinds > 1)
        throw Error("--transect, --slice-depth and --slice-layer: give one of them, found " +
                    std::to_string(kinds));
    const TransectCrs crsMode = parseTransectCrs(r.transectCrs);
    if (!r.transect.empty() && !isTransectFile(r.transect))
        parseTransectText(r.transect);  // bad numbers fail before the data is read
    if (r.sliceDepth && !(std::isfinite(*r.sliceDepth) && *r.sliceDepth >= 0.0))
        throw Error("--slice-depth: expected a depth >= 0 in metres, found " + fmt(*r.sliceDepth));
    if (requested.width < 320 || requested.height < 200)
        throw Error(
            "render.width / height: a section or slice plot needs at least 320 x 200 "
            "pixels, found " +
            std::to_string(requested.width) + " x " + std::to_string(requested.height));
    checkImagePath(requested.output);

    const auto t0 = std::chrono::steady_clock::now();
    ScenePipeline pipeline(requested, quiet ? nullptr : &std::cerr);
    const SceneConfig &scene = pipeline.scene();  // the time step resolved
    const Volume &volume = pipeline.volume();
    const GridGeometry &grid = volume.grid();
    const TransferFunction tf = pipeline.transferFunction(scene);
    const bool logValues = pipeline.tfSetup().histogram.scale == ValueScale::Log;
    const Font font(fontPath());

    SectionPlotOptions o;
    o.width = scene.width;
    o.height = scene.height;
    o.title = defaultTitle(pipeline, scene);
    o.colourBarTitle = pipeline.overlayContent(scene).colourBarTitle;
    o.logValues = logValues;
    o.layers = r.layerCells ? LayerSampling::Cells : LayerSampling::Interpolated;
    o.interfaces = !r.noInterfaces;
    o.colourBar = scene.colourBar;
    o.crsOrigin = glm::dvec2(grid.originX, grid.originY);
    o.crsName = pipeline.dataset().layout().crsName;
    if (r.map2d) o.subtitle = "a 2-D field (" + pipeline.dataset().variable().name + "), north up";

    ImageMetadata md = pipeline.metadata(scene);
    Framebuffer image;
    std::string what;
    if (!r.transect.empty()) {
        const FieldLayout &layout = pipeline.dataset().layout();
        const Transect t =
            resolveTransect(r.transect, grid, layout.geographic || layout.curvilinear, crsMode);
        SectionSampling probe;
        probe.columns = 2048;
        probe.rows = 1;
        const Section bedOnly = sampleSection(volume, t.local, probe);
        if (bedOnly.waterColumns() == 0) {
            std::string verts;
            for (std::size_t i = 0; i < t.given.size() && i < 6; ++i)
                verts += (i ? "; " : "") + fmt(t.given[i].x, 9) + "," + fmt(t.given[i].y, 9);
            const std::string ll = waterLonLatExtent(grid);
            const std::string lonLat = ll.empty() ? std::string() : " (" + ll + ")";
            throw Error("--transect '" + r.transect +
                        "': the transect does not cross the water "
                        "(vertices read " +
                        t.how + ": " + verts + "); " + waterExtentText(grid) + lonLat);
        }
        const SectionPlot plot = plotSection(volume, t.local, tf, font, o);
        image = plot.image;
        std::ostringstream os;
        os << "transect " << t.how << ", " << t.given.size() << " vertices, "
           << fmt(plot.section.length) << " m, " << plot.section.waterColumns() << " of "
           << plot.section.columns << " columns in water, deepest bed "
           << fmt(plot.section.maxBed()) << " m";
        what = os.str();
        md.emplace_back("lakecast:transect", r.transect);
    } else {
        SliceSampling sp;
        if (r.sliceLayer) {
            if (*r.sliceLayer < 0 || *r.sliceLayer >= grid.nk)
                throw Error("--slice-layer: expected a layer 0 .. " + std::to_string(grid.nk - 1) +
                            " (the grid has " + std::to_string(grid.nk) + " layers), found " +
                            std::to_string(*r.sliceLayer));
            sp.byLayer = true;
            sp.layer = *r.sliceLayer;
        } else {
            if (*r.sliceDepth > volume.maxDepth())
                throw Error("--slice-depth " + fmt(*r.sliceDepth) + ": no water that deep (the " +
                            "deepest column of " + pipeline.dataset().path() + " is " +
                            fmt(volume.maxDepth()) + " m)");
            sp.depth = *r.sliceDepth;
            sp.layers = o.layers;
        }
        const SlicePlot plot = plotSlice(volume, sp, tf, font, o);
        if (plot.slice.waterPixels() == 0)
            throw Error("slice: the map holds no water (" + waterExtentText(grid) + ")");
        image = plot.image;
        what = r.sliceLayer ? "slice through layer " + std::to_string(*r.sliceLayer)
                            : "slice at " + fmt(*r.sliceDepth) + " m";
        md.emplace_back("lakecast:slice", r.sliceLayer ? "layer " + std::to_string(*r.sliceLayer)
                                                       : "depth " + fmt(*r.sliceDepth) + " m");
    }
    writeImage(scene.output, image, md);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!quiet)
        std::cerr << "section   " << what << "\nwrote     " << scene.output << " (" << ms
                  << " ms in all)\n";
}

}  // namespace lakecast
