#include "src/pipeline.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/geometric.hpp>
#include <iostream>
#include <mutex>
#include <ostream>
#include <sstream>

#include "geometry/embree_device.h"
#include "geometry/error.h"
#include "geometry/sha256.h"
#include "geometry/shell_cache.h"
#include "geometry/shell_scene.h"
#include "render/bed_occlusion.h"
#include "render/contours.h"
#include "render/drape.h"
#include "render/exploded.h"
#include "render/overlay_layout.h"
#include "render/palette.h"
#include "render/surface_shading.h"
#include "render/text.h"
#include "render/volume.h"
#include "src/app_paths.h"
#include "src/io/dataset.h"
#include "src/io/lake_shell.h"
#include "src/io/transect_input.h"
#include "src/tf_setup.h"
#include "src/version.h"

namespace lakecast {

struct ScenePipeline::Impl {
    /// Renders, and warns once per pipeline (a movie renders many frames) when rays had more
    /// water intervals than the interval list holds.
    Framebuffer renderWarned(const Prepared &p, RenderStats *stats, FrameCache *cache) const;
    mutable std::atomic<bool> warnedOverflow{false};
    SceneConfig base;
    std::string dataPath;
    Dataset data;
    TfSetup tf;
    float exaggeration = 1.f;
    LakeShell shell;
    std::unique_ptr<EmbreeDevice> device;
    std::unique_ptr<ShellScene> shellScene;  // stops each ray at the first bed / wall
    // Every interval of a ray (sections), built on first use; call_once makes that safe
    // from concurrent const calls.
    mutable std::once_flag shellSceneAllOnce;
    mutable std::once_flag shaOnce;
    std::string shorelineUsed;  // the shoreline file the shell was built from ("" = grid mask)
    mutable std::string dataSha;
    mutable std::uint64_t dataSize = 0;
    mutable std::unique_ptr<ShellScene> shellSceneAll;
    std::unique_ptr<Volume> volume;
    Bounds3 lakeBounds;  // the shell's horizontal extent x the grid box's depth (render space)
    int timeStep = 0;
    std::string frameLabel;  // set by setFrameValues; empty = the step's label
    std::vector<glm::vec3> bedTint;
    std::function<void(std::uint64_t, std::uint64_t)> progress;  // RenderSettings::progress
    /// The bed's ambient occlusion for the last (strength, relief) asked for: built once per
    /// pipeline, not per frame (the volume's geometry does not change).
    mutable std::mutex occlusionMutex;
    mutable std::shared_ptr<const BedOcclusion> occlusion;
    std::shared_ptr<const BedOcclusion> bedOcclusion(float strength, float relief) const {
        std::lock_guard<std::mutex> lock(occlusionMutex);
        if (!occlusion || occlusion->strength() != strength || occlusionRelief != relief) {
            occlusion = std::make_shared<const BedOcclusion>(*volume, strength, relief);
            occlusionRelief = relief;
        }
        return occlusion;
    }
    mutable float occlusionRelief = 0.f;

    Impl(const SceneConfig &scene, std::string path)
        : base(scene),
          dataPath(std::move(path)),
          data(Dataset::open(dataPath,
                             {scene.variable, {}, scene.depthVariable, scene.assumeDepth})) {}
};

std::string datasetShoreline(const Dataset &data, const std::string &dataPath) {
    namespace fs = std::filesystem;
    for (const auto &a : data.globalAttributes()) {
        if (a.name != "lakecast_shoreline" || a.value.empty()) continue;
        fs::path p(a.value);
        if (p.is_relative()) p = fs::path(dataPath).parent_path() / p;
        std::error_code ec;
        if (fs::is_regular_file(p, ec)) return p.lexically_normal().string();
        std::fprintf(stderr,
                     "lakecast: warning: %s: its lakecast_shoreline attribute names %s, which is "
                     "not there; the grid's water mask outlines the lake\n",
                     dataPath.c_str(), p.string().c_str());
        return "";
    }
    return "";
}

namespace {

std::string resolvedDataPath(const SceneConfig &scene) {
    return scene.dataPath.empty() ? demoDatasetPath() : scene.dataPath;
}

/// render.clip's cuts as render-space planes, for every form but the single x / y cut
/// (that one stays the clip box, see clipKeepBox); empty when there are none.
std::vector<ClipPlane> clipPlanesOf(const SceneConfig &scene, const Bounds3 &box) {
    std::vector<ClipPlane> planes;
    if (scene.clip.empty() || parseClip(scene.clip)) return planes;
    const auto list = parseClipList(scene.clip);
    if (!list) return planes;
    const glm::vec3 ext = box.extent();
    for (const ClipHalfSpace &h : *list) {
        // sum c_a (p_a - lo_a) / ext_a < bound
        glm::dvec3 n(0.0);
        double w = h.bound;
        for (int a = 0; a < 3; ++a) {
            const double e = ext[a] > 0.f ? double(ext[a]) : 1.0;
            n[a] = h.coef[a] / e;
            w += h.coef[a] * double(box.lo[a]) / e;
        }
        const double l = glm::length(n);
        planes.push_back(ClipPlane{glm::vec3(n / l), float(w / l)});
    }
    return planes;
}

/// The grid with every water column at least minDepth deep (surfaces.min_wall); land stays.
GridGeometry withMinimumDepth(GridGeometry g, float minDepth) {
    if (minDepth > 0.f)
        for (float &h : g.depth)
            if (std::isfinite(h)) h = std::max(h, minDepth);
    return g;
}

glm::vec3 hexToLinear(const std::string &hex) {
    const glm::dvec3 c = parseHexColour(hex, "surfaces.background");
    return {srgbToLinear(float(c.r)), srgbToLinear(float(c.g)), srgbToLinear(float(c.b))};
}

}  // namespace

RenderSettings renderSettingsFromScene(const SceneConfig &scene) {
    RenderSettings s;
    s.width = scene.width;
    s.height = scene.height;
    s.spp = scene.spp;
    s.edgeSamples = scene.edgeSamples;
    s.bedRelief = float(scene.bedRelief);
    s.seed = scene.seed;
    s.stepFactor = float(scene.step);
    s.earlyExit = float(scene.earlyExit);
    s.shading = scene.shading;
    s.drawBed = scene.bed;
    // scene.contours are drawn over the image (ScenePipeline::drawOverlays), not on the bed
    s.drawWalls = scene.walls;
    s.drawWaterSurface = scene.waterSurface;
    s.marcher =
        scene.marcher == "scalar" ? RenderSettings::Marcher::Scalar : RenderSettings::Marcher::Simd;
    if (scene.background == "transparent") {
        s.transparentBackground = true;
    } else if (scene.background != "gradient") {
        s.backgroundTop = s.backgroundBottom = hexToLinear(scene.background);
    }
    return s;
}

ScenePipeline::ScenePipeline(const SceneConfig &sceneIn, std::ostream *log)
    : m_impl(std::make_unique<Impl>(sceneIn, resolvedDataPath(sceneIn))) {
    Impl &m = *m_impl;
    const GridGeometry &grid = m.data.grid();
    if (log)
        *log << "data      " << m.dataPath << ": " << m.data.variable().name << " on " << grid.nx
             << " x " << grid.ny << " x " << grid.nk << ", " << m.data.timeCount()
             << " time steps\n";
    // Sigma layers without a depth: no geometry to draw (not a nominal 1 m "certified" lake),
    // unless a bathymetry raster gives the bed (the volume then takes its depth, see
    // gridWithShellBed)
    if (sceneIn.bathymetryPath.empty())
        requireWaterDepth(m.data, "--depth VAR (data.depth)",
                          "--bathymetry FILE (a raster gives the bed) or --assume-depth METRES "
                          "(data.assume_depth)");
    printDatasetWarnings(m.data, std::cerr);  // approximations: always, even when quiet
    m.base = resolveSceneForDataset(sceneIn, m.data, log);  // cheap checks before building
    const SceneConfig &scene = m.base;
    if (scene.timeStep >= m.data.timeCount())
        throw Error("data.time: step " + std::to_string(scene.timeStep) + " requested, but " +
                    m.dataPath + " has " + std::to_string(m.data.timeCount()) + " time steps (0.." +
                    std::to_string(m.data.timeCount() - 1) + ")");

    // Histogram and range over the TF scope (one step in memory at a time)
    m.tf = buildTfSetup(m.data, tfSettingsFromScene(scene));
    for (const auto &w : m.tf.warnings) std::fprintf(stderr, "lakecast: warning: %s\n", w.c_str());

    // Lake shell: shoreline + bathymetry at the chosen exaggeration, certified
    m.exaggeration =
        scene.exaggeration > 0 ? float(scene.exaggeration) : automaticExaggeration(grid);
    LakeShellOptions shellOptions;
    shellOptions.shorelinePath = scene.shorelinePath;
    if (shellOptions.shorelinePath.empty() && scene.dataPath.empty())
        shellOptions.shorelinePath = demoShorelinePath();
    if (shellOptions.shorelinePath.empty()) {
        // The dataset may name its shoreline (global attribute lakecast_shoreline, a path
        // relative to the file), so it renders the same however it is given
        shellOptions.shorelinePath = datasetShoreline(m.data, m.dataPath);
        if (!shellOptions.shorelinePath.empty() && log)
            *log << "shoreline " << shellOptions.shorelinePath
                 << " (named by the file's lakecast_shoreline attribute)\n";
    }
    m.shorelineUsed = shellOptions.shorelinePath;
    shellOptions.feature = scene.feature;
    shellOptions.bathymetryPath = scene.bathymetryPath;
    shellOptions.conventions = makeBathymetryConventions(scene.bathymetrySign, scene.landValue,
                                                         scene.datumOffset, scene.georef);
    shellOptions.exaggeration = m.exaggeration;
    shellOptions.meshShoreline = m.data.meshShoreline();
    // surfaces.min_wall: the shore's walls at least that fraction of the deepest bed tall; the
    // volume's columns take the same minimum depth below (one bed for both)
    const float minDepth = float(scene.minWall) * grid.maxDepth();
    if (minDepth > 0.f) shellOptions.minDepth = minDepth;
    m.shell = buildLakeShellForGrid(grid, shellOptions);
    for (const auto &note : m.shell.bathymetryNotes)
        std::fprintf(stderr, "lakecast: bathymetry %s: %s\n", m.shell.bathymetrySource.c_str(),
                     note.c_str());
    if (!scene.bathymetryPath.empty() && scene.shorelinePath.empty())
        std::fprintf(stderr, "lakecast: shoreline: %s\n", m.shell.shorelineSource.c_str());
    m.device = std::make_unique<EmbreeDevice>();
    // The renderer treats the bed and walls as opaque, so the scene may stop each ray
    // there (measured ~30 % faster interval queries); sections use a second scene.
    ShellSceneOptions sceneOptions;
    sceneOptions.stopAtOpaque = true;
    m.shellScene = std::make_unique<ShellScene>(*m.device, m.shell.mesh, sceneOptions);
    if (log)
        *log << "shell     " << m.shell.mesh.triangleCount() << " triangles, exaggeration "
             << m.exaggeration
             << (m.shell.report.certified ? ", certified closed / outward / no self-intersections"
                                          : ", NOT certified")
             << " (shell cache: " << m.shell.cache << ")\n";

    if (!scene.bathymetryPath.empty()) {
        // One lakebed: the volume's columns take the raster's depth, as the shell's bed did
        std::size_t replaced = 0;
        m.volume = std::make_unique<Volume>(
            withMinimumDepth(gridWithShellBed(grid, m.shell, &replaced), minDepth), m.exaggeration);
        std::fprintf(stderr,
                     "lakecast: bathymetry %s: the bed of %zu of %zu grid columns (sigma "
                     "depths, shading, contours) comes from the raster, as the shell's does\n",
                     scene.bathymetryPath.c_str(), replaced, grid.columnCount());
    } else if (minDepth > 0.f) {
        m.volume = std::make_unique<Volume>(withMinimumDepth(grid, minDepth), m.exaggeration);
    } else {
        m.volume = std::make_unique<Volume>(grid, m.exaggeration);
    }
    // Named views frame the water, not the grid's margins (the reference view keeps the
    // grid box, as docs/method.md §5 defines it).
    m.lakeBounds = lakeFramingBox(m.volume->renderBounds(), m.shell.mesh.vertices);
    setTimeStep(scene.timeStep);

    m.bedTint = defaultBedTint();
}

ScenePipeline::~ScenePipeline() = default;

void ScenePipeline::setTimeStep(int t) {
    Impl &m = *m_impl;
    if (t < 0 || t >= m.data.timeCount())
        throw Error("data.time: step " + std::to_string(t) + " out of range 0.." +
                    std::to_string(m.data.timeCount() - 1) + " of " + m.dataPath);
    std::vector<float> values = m.data.readStep(t);
    // The log scale renders ln x against a table over [ln lo, ln hi] (docs/method.md §3)
    if (m.tf.histogram.scale == ValueScale::Log) toLogValues(values, m.tf.histogram.lo);
    m.volume->setValues(values);
    m.timeStep = t;
    m.frameLabel.clear();
}

void ScenePipeline::setFrameValues(const std::vector<float> &values, const std::string &timeLabel) {
    Impl &m = *m_impl;
    if (values.size() != m.data.grid().voxelCount())
        throw std::logic_error("ScenePipeline::setFrameValues: wrong number of values");
    m.volume->setValues(values);
    m.frameLabel = timeLabel;
}

std::string ScenePipeline::currentTimeLabel() const {
    const Impl &m = *m_impl;
    return m.frameLabel.empty() ? m.data.timeLabel(m.timeStep) : m.frameLabel;
}

int ScenePipeline::timeStep() const { return m_impl->timeStep; }
int ScenePipeline::timeCount() const { return m_impl->data.timeCount(); }
std::string ScenePipeline::timeLabel(int t) const { return m_impl->data.timeLabel(t); }
const SceneConfig &ScenePipeline::scene() const { return m_impl->base; }
const Dataset &ScenePipeline::dataset() const { return m_impl->data; }
const TfSetup &ScenePipeline::tfSetup() const { return m_impl->tf; }
const Volume &ScenePipeline::volume() const { return *m_impl->volume; }
float ScenePipeline::exaggeration() const { return m_impl->exaggeration; }
std::string ScenePipeline::shellSummary() const { return toJson(m_impl->shell.report); }

TransferFunction ScenePipeline::transferFunction(const SceneConfig &scene) const {
    const TfSetup &setup = m_impl->tf;
    if (scene.bins != setup.histogram.bins() || scene.range != m_impl->base.range ||
        scene.scope != m_impl->base.scope)
        throw std::logic_error(
            "ScenePipeline: bins, range and scope are fixed when the pipeline is built");
    ValueOpacity opacity{scene.alphaMin, scene.alphaMax, scene.gamma};
    return TransferFunction(parseTfKind(scene.tf), setup.histogram, resolvePalette(scene.palette),
                            scene.levels, opacity, scene.minLevels);
}

Camera ScenePipeline::camera(const SceneConfig &scene) const {
    ViewRequest r;
    r.view = scene.view;
    r.orthographic = scene.projection == "orthographic";
    if (scene.position && scene.target) {
        const auto &p = *scene.position, &t = *scene.target;
        r.explicitPose = true;
        r.position = glm::vec3(float(p[0]), float(p[1]), float(p[2]));
        r.target = glm::vec3(float(t[0]), float(t[1]), float(t[2]));
        if (scene.up) {
            r.explicitUp = true;
            r.up = glm::vec3(float((*scene.up)[0]), float((*scene.up)[1]), float((*scene.up)[2]));
        }
        r.fovDegrees = float(scene.fovDegrees);
    }
    const OverlayLayout layout(scene.width, scene.height, scene.colourBar);
    const float aspect = float(scene.width) / float(scene.height);
    Camera cam = frameCamera(r, m_impl->volume->renderBounds(), m_impl->lakeBounds, aspect,
                             layout.colourBarReserve());
    if (r.explicitPose || r.view == "reference") return cam;
    // Named views: fit what is drawn -- the shell's vertices, those a clip keeps -- into the
    // width the colour bar leaves free (measured from the bar itself), or the height.
    std::vector<glm::vec3> points;
    Bounds3 keep = clipKeepBox(scene);
    const Bounds3 grid = m_impl->volume->renderBounds();
    for (int a = 0; a < 2; ++a) {
        keep.lo[a] = std::max(keep.lo[a], grid.lo[a]);
        keep.hi[a] = std::min(keep.hi[a], grid.hi[a]);
    }
    // The silhouette is the water surface's outline and the walls (the bed lies inside it)
    const ShellMesh &mesh = m_impl->shell.mesh;
    std::vector<char> outline(mesh.vertices.size(), 0);
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t)
        if (mesh.surface[t] != Surface::Bed)
            for (int c = 0; c < 3; ++c) outline[mesh.indices[3 * t + c]] = 1;
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        const glm::vec3 &v = mesh.vertices[i];
        if (outline[i] && v.x >= keep.lo.x && v.x <= keep.hi.x && v.y >= keep.lo.y &&
            v.y <= keep.hi.y)
            points.push_back(v);
    }
    if (scene.exploded > 0.0) {
        // The exploded view: the outline at every slab's top and bottom
        const ExplodedView ev = explodedView(scene);
        std::vector<glm::vec3> stacked;
        for (int k = 0; k < m_impl->volume->grid().nk; ++k)
            for (const glm::vec3 &v : points) {
                stacked.emplace_back(v.x, v.y, ev.sheetZ(k));
                stacked.emplace_back(v.x, v.y, ev.sheetZ(k) - ev.thickness());
            }
        points.swap(stacked);
    }
    const std::vector<ClipPlane> planes = clipPlanesOf(scene, m_impl->volume->renderBounds());
    if (!planes.empty() && scene.exploded <= 0.0) {
        // Cut by planes: the kept outline vertices, and the kept part of the water columns
        // (its ends lie on the cut faces, the surface or the bed)
        std::vector<glm::vec3> kept;
        for (const glm::vec3 &v : points) {
            bool in = true;
            for (const ClipPlane &pl : planes) in = in && glm::dot(pl.n, v) <= pl.w;
            if (in) kept.push_back(v);
        }
        points.swap(kept);
        const Bounds3 b = m_impl->lakeBounds;
        const float E = m_impl->exaggeration;
        constexpr int kN = 96;
        for (int j = 0; j <= kN; ++j)
            for (int i = 0; i <= kN; ++i) {
                const float x = b.lo.x + float(i) / kN * (b.hi.x - b.lo.x);
                const float y = b.lo.y + float(j) / kN * (b.hi.y - b.lo.y);
                const float h = m_impl->volume->depthAt(x, y);
                if (!(h > 0.f)) continue;
                float c0 = 0.f, c1 = h * E;
                const glm::vec3 o(x, y, 0.f), d(0.f, 0.f, -1.f);
                if (!clipToPlanes(planes, o, d, c0, c1)) continue;
                points.push_back(o + c0 * d);
                points.push_back(o + c1 * d);
            }
    }
    if (const auto clip = parseClip(scene.clip)) {
        // the cut face: its outline on the grid box's plane, at the surface and the bottom
        const Bounds3 b = m_impl->lakeBounds;
        const int a = clip->axis;
        const float cut = clip->keepBelow ? keep.hi[a] : keep.lo[a];
        for (int n = 0; n <= 64; ++n) {
            glm::vec3 p(0.f);
            p[a] = cut;
            p[1 - a] = b.lo[1 - a] + float(n) / 64.f * (b.hi[1 - a] - b.lo[1 - a]);
            const float h = m_impl->volume->depthAt(p.x, p.y);
            if (!(h > 0.f)) continue;
            points.push_back(p);
            points.push_back(glm::vec3(p.x, p.y, -h * m_impl->exaggeration));
        }
    }
    float reserve = 0.f;
    if (scene.colourBar) {
        const Font font(fontPath());
        const TransferFunction tf = transferFunction(scene);
        const PixelRect bar = colourBarExtent(
            tf, font,
            layout.colourBar(tf, font,
                             colourBarLabel(m_impl->tf.variable, scene.barLabel, scene.units)));
        if (scene.barOrientation != "horizontal")
            reserve = std::max(layout.colourBarReserve(),
                               float(scene.width - bar.x + layout.margin()) / float(scene.width));
    }
    fitCameraToPoints(cam, points, aspect, reserve);
    return cam;
}

Bounds3 ScenePipeline::clipKeepBox(const SceneConfig &scene) const {
    Bounds3 keep;
    keep.lo = glm::vec3(-1e30f);
    keep.hi = glm::vec3(1e30f);
    if (const auto clip = parseClip(scene.clip)) {
        const Bounds3 b = m_impl->volume->renderBounds();
        const float cut =
            b.lo[clip->axis] + float(clip->fraction) * (b.hi[clip->axis] - b.lo[clip->axis]);
        if (clip->keepBelow)
            keep.hi[clip->axis] = cut;
        else
            keep.lo[clip->axis] = cut;
    }
    return keep;
}

/// What renderVolume and tracePixel share: the baked TF, the settings, the scene to query.
struct ScenePipeline::Prepared {
    TfTable table;
    RenderSettings settings;
    const ShellScene *shell = nullptr;
    Camera camera;
};

Framebuffer ScenePipeline::Impl::renderWarned(const Prepared &p, RenderStats *stats,
                                              FrameCache *cache) const {
    RenderStats local;
    RenderStats *st = stats ? stats : &local;
    Framebuffer fb = renderFrame(*volume, p.table, p.shell, p.camera, p.settings, st, cache);
    const std::string w = overflowWarning(*st);
    if (!w.empty() && !warnedOverflow.exchange(true))
        std::fprintf(stderr, "lakecast: warning: %s\n", w.c_str());
    return fb;
}

ScenePipeline::Prepared ScenePipeline::prepare(const SceneConfig &scene,
                                               const TransferFunction &tf) const {
    const Impl &m = *m_impl;
    Prepared p;
    const double depthK = scene.depthK >= 0 ? scene.depthK : defaultDepthK(m.volume->maxDepth());
    p.table = bakeTfTable(tf, depthK, m.volume->smallestSpacing());
    p.settings = renderSettingsFromScene(scene);
    p.settings.progress = m.progress;
    if (scene.bedTint) p.settings.bedTintLinear = m.bedTint;
    if (scene.bed && scene.bedAo > 0)
        p.settings.bedOcclusion = m.bedOcclusion(float(scene.bedAo), float(scene.bedRelief));
    if (scene.drape) {
        // The 2-D field coloured on the bed (render/drape.h); the water itself stays clear
        if (!m.data.layout().layerDim.empty())
            throw Error("render.drape: " + m.dataPath +
                        ": expected a 2-D variable (time?, y, x) "
                        "such as h or zeta to drape on the bed, found " +
                        m.tf.variable.name + " with a layer dimension (" +
                        m.data.layout().layerDim + ")");
        const GridGeometry &g = m.volume->grid();
        const float *v = m.volume->view().values;
        p.settings.drape = std::make_shared<const BedDrape>(
            g, std::vector<float>(v, v + g.columnCount()), p.table);
        p.table.alphaMin = p.table.alphaMax = 0.f;
    }
    if (const auto clip = parseClip(scene.clip)) {
        // Keep one side of the cut through the grid box; everything else (bed, walls and
        // the shell's margin beyond the box included) is removed.
        p.settings.clip = true;
        p.settings.clipBox = clipKeepBox(scene);
    }
    SectionSurfaces &sec = p.settings.sections;
    sec.clipPlanes = clipPlanesOf(scene, m.volume->renderBounds());
    sec.solidCut = scene.cutFace == "solid";
    sec.layerLines = scene.layerLines;
    sec.curtainFrontOpacity = float(scene.curtainFront);
    if (!scene.curtain.empty()) {
        const FieldLayout &layout = m.data.layout();
        const Transect tr = resolveTransect(scene.curtain, m.volume->grid(),
                                            layout.geographic || layout.curvilinear);
        for (const glm::dvec2 &v : tr.local) sec.curtain.emplace_back(float(v.x), float(v.y));
    }
    if (!scene.slice.empty()) {
        const auto spec = parseSliceSpec(scene.slice);
        if (!spec) throw Error("render.slice: expected depth:D or layer:K, found " + scene.slice);
        const int nk = m.volume->grid().nk;
        if (spec->byLayer && spec->layer >= nk)
            throw Error("render.slice: layer " + std::to_string(spec->layer) + " requested, but " +
                        m.dataPath + " has " + std::to_string(nk) + " layers (0.." +
                        std::to_string(nk - 1) + ")");
        if (!spec->byLayer && !(spec->depth < m.volume->maxDepth()))
            throw Error("render.slice: depth " + std::to_string(spec->depth) +
                        " m lies at or below the deepest bed (" +
                        std::to_string(m.volume->maxDepth()) + " m) of " + m.dataPath);
        sec.slice = spec->byLayer ? SectionSurfaces::Slice::Layer : SectionSurfaces::Slice::Depth;
        sec.sliceDepth = float(spec->depth);
        sec.sliceLayer = spec->layer;
    }
    // The default scene stops each ray at the first bed / wall; a section can remove that
    // bed, so it needs every interval of the ray.
    p.shell = m.shellScene.get();
    if (p.settings.clip || !sec.clipPlanes.empty()) {
        std::call_once(m.shellSceneAllOnce, [&m] {
            m.shellSceneAll = std::make_unique<ShellScene>(*m.device, m.shell.mesh);
        });
        p.shell = m.shellSceneAll.get();
    }
    p.camera = camera(scene);
    return p;
}

ExplodedView ScenePipeline::explodedView(const SceneConfig &scene) const {
    const Bounds3 &b = m_impl->lakeBounds;
    ExplodedView ev;
    ev.spacing = float(scene.exploded) * std::max(b.hi.x - b.lo.x, b.hi.y - b.lo.y);
    // The slabs' outline: the shell's water surface (the shoreline, not the cells' staircase)
    const ShellMesh &mesh = m_impl->shell.mesh;
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t)
        if (mesh.surface[t] == Surface::WaterSurface)
            for (int c = 0; c < 3; ++c) {
                const glm::vec3 &v = mesh.vertices[mesh.indices[3 * t + c]];
                ev.outline.emplace_back(v.x, v.y);
            }
    return ev;
}

void ScenePipeline::drawExplodedLabels(Framebuffer &fb, const SceneConfig &scene,
                                       const Camera &camera) const {
    const Volume &vol = *m_impl->volume;
    const GridGeometry &g = vol.grid();
    const ExplodedView ev = explodedView(scene);
    // Each slab's label sits above its west end
    const ShellMesh &mesh = m_impl->shell.mesh;
    glm::vec3 west(1e30f);
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t)
        if (mesh.surface[t] != Surface::Bed)
            for (int c = 0; c < 3; ++c) {
                const glm::vec3 &v = mesh.vertices[mesh.indices[3 * t + c]];
                if (v.x < west.x) west = v;
            }
    if (!(west.x < 1e29f)) return;
    const Font font(fontPath());
    const OverlayLayout layout(fb.width, fb.height, scene.colourBar);
    const CameraRays rays(camera, fb.width, fb.height);
    const float px = layout.labelPx();
    for (int k = 0; k < g.nk; ++k) {
        float x, y;
        if (!rays.project(glm::vec3(west.x, west.y, ev.sheetZ(k)), x, y)) continue;
        char text[96];
        const float mean = meanLayerDepth(vol, k);
        if (g.vertical == VerticalKind::Sigma)
            std::snprintf(text, sizeof text, "layer %d: %.2f of the depth, mean %.1f m", k,
                          double(g.levels[k]), double(mean));
        else
            std::snprintf(text, sizeof text, "layer %d: %.1f m", k, double(g.levels[k]));
        const TextExtent e = measureText(font, text, px);
        const int pad = int(4 * layout.scale());
        const int x0 = std::max(layout.margin(), int(x) - pad);
        const int y0 = int(y) - e.height() - 3 * pad;
        fillRect(fb, x0, y0, e.width + 2 * pad, e.height() + 2 * pad,
                 glm::vec4(0.f, 0.f, 0.f, 0.45f));
        drawText(fb, font, x0 + pad, y0 + pad, text, px, glm::vec4(1.f));
    }
}

Framebuffer ScenePipeline::renderVolume(const SceneConfig &scene, const TransferFunction &tf,
                                        RenderStats *stats, FrameCache *cache) const {
    if (scene.exploded > 0.0) {
        const Prepared p = prepare(scene, tf);
        return renderExploded(*m_impl->volume, p.table, p.camera, p.settings, explodedView(scene),
                              stats, cache ? &cache->exploded() : nullptr);
    }
    const Prepared p = prepare(scene, tf);
    return m_impl->renderWarned(p, stats, cache);
}

Framebuffer ScenePipeline::renderVolume(const SceneConfig &scene, const TransferFunction &tf,
                                        const Camera &camera, RenderStats *stats) const {
    Prepared p = prepare(scene, tf);
    p.camera = camera;
    return m_impl->renderWarned(p, stats, nullptr);
}

std::string ScenePipeline::tracePixel(const SceneConfig &scene, int x, int y) const {
    const Prepared p = prepare(scene, transferFunction(scene));
    return lakecast::tracePixel(*m_impl->volume, p.table, p.shell, p.camera, p.settings, x, y);
}

OverlayContent ScenePipeline::overlayContent(const SceneConfig &scene) const {
    OverlayContent c;
    c.colourBar = scene.colourBar;
    c.colourBarTitle = colourBarLabel(m_impl->tf.variable, scene.barLabel, scene.units);
    c.colourBarHorizontal = scene.barOrientation == "horizontal";
    c.title = scene.title;
    if (scene.timestamp) c.timeLabel = currentTimeLabel();
    c.scaleBar = scene.scaleBar;
    c.northArrow = scene.northArrow;
    return c;
}

void ScenePipeline::drawOverlays(Framebuffer &fb, const SceneConfig &scene,
                                 const TransferFunction &tf, const Camera &camera) const {
    const OverlayContent content = overlayContent(scene);
    if (!content.any() && !(scene.contours > 0.0 && scene.exploded <= 0.0)) return;
    // A Font is not safe to share between threads; loading one per image keeps const
    // calls independent (a few milliseconds).
    const Font font(fontPath());
    if (scene.contours > 0.0 && scene.exploded <= 0.0) {
        // Depth contours at the water surface, where nothing hides them; only over what a
        // clip keeps
        const Bounds3 keepBox = clipKeepBox(scene);
        const std::vector<ClipPlane> planes = clipPlanesOf(scene, m_impl->volume->renderBounds());
        auto keep = [&](glm::vec3 p) {
            if (p.x < keepBox.lo.x || p.x > keepBox.hi.x || p.y < keepBox.lo.y ||
                p.y > keepBox.hi.y || p.z < keepBox.lo.z || p.z > keepBox.hi.z)
                return false;
            for (const ClipPlane &pl : planes)
                if (glm::dot(pl.n, p) > pl.w) return false;
            return true;
        };
        // Labels keep clear of the overlays drawn next (title, colour bar, arrow, scale bar)
        const std::vector<PixelRect> avoid =
            content.any() ? overlayRects(OverlayLayout(fb.width, fb.height, scene.colourBar),
                                         content, tf, camera, font)
                                .all()
                          : std::vector<PixelRect>{};
        drawContours(fb, camera, depthContours(*m_impl->volume, scene.contours), font, {}, keep,
                     avoid);
    }
    if (!content.any()) return;
    lakecast::drawOverlays(fb, OverlayLayout(fb.width, fb.height, scene.colourBar), content, tf,
                           camera, font);
}

void ScenePipeline::drawOverlays(Framebuffer &fb, const SceneConfig &scene,
                                 const TransferFunction &tf) const {
    drawOverlays(fb, scene, tf, camera(scene));
}

Framebuffer ScenePipeline::render(const SceneConfig &scene, RenderStats *stats,
                                  FrameCache *cache) const {
    const TransferFunction tf = transferFunction(scene);
    const Prepared p = prepare(scene, tf);
    if (scene.exploded > 0.0) {
        Framebuffer fb =
            renderExploded(*m_impl->volume, p.table, p.camera, p.settings, explodedView(scene),
                           stats, cache ? &cache->exploded() : nullptr);
        drawExplodedLabels(fb, scene, p.camera);
        drawOverlays(fb, scene, tf, p.camera);
        return fb;
    }
    Framebuffer fb = m_impl->renderWarned(p, stats, cache);
    drawOverlays(fb, scene, tf, p.camera);
    return fb;
}

void ScenePipeline::setProgress(std::function<void(std::uint64_t, std::uint64_t)> progress) {
    m_impl->progress = std::move(progress);
}

const std::string &ScenePipeline::dataSha256(std::uint64_t *size) const {
    const Impl &m = *m_impl;
    std::call_once(m.shaOnce, [&m] { m.dataSha = sha256FileCached(m.dataPath, &m.dataSize); });
    if (size) *size = m.dataSize;
    return m.dataSha;
}

SceneConfig ScenePipeline::resolvedScene(const SceneConfig &scene) const {
    namespace fs = std::filesystem;
    const Impl &m = *m_impl;
    auto absolute = [](const std::string &p) {
        return p.empty() ? p : fs::absolute(fs::path(p)).lexically_normal().string();
    };
    SceneConfig r = scene;
    r.shorelinePath = absolute(m.shorelineUsed);
    r.dataPath = absolute(m.dataPath);
    r.variable = m.data.variable().name;
    r.bathymetryPath = absolute(scene.bathymetryPath);
    r.timeSpec.clear();
    r.timeStep = m.timeStep;
    r.exaggeration = m.exaggeration;
    r.depthK = scene.depthK >= 0 ? scene.depthK : defaultDepthK(m.volume->maxDepth());
    return r;
}

std::string ScenePipeline::resolvedSceneToml(const SceneConfig &scene) const {
    const Impl &m = *m_impl;
    const SceneConfig r = resolvedScene(scene);
    std::uint64_t size = 0;
    const std::string &sha = dataSha256(&size);
    const Camera cam = camera(r);
    auto v3 = [](glm::vec3 v) {
        std::ostringstream os;
        os.precision(9);
        os << "[" << v.x << ", " << v.y << ", " << v.z << "]";
        return os.str();
    };
    std::ostringstream os;
    os.precision(9);
    os << "# lakecast " << kVersion << ": the scene as rendered (lakecast render --from-image "
       << "IMAGE -o NEW.png renders it again)\n"
       << "# data: " << r.dataPath << ", " << size << " bytes, sha256 " << sha << "\n"
       << "# variable: " << m.data.variable().name << ", time step " << r.timeStep << " of "
       << m.data.timeCount() << " = " << currentTimeLabel() << "\n"
       << "# tf: " << r.tf << ", range " << m.tf.histogram.lo << " .. " << m.tf.histogram.hi << " ("
       << r.range << ", scope " << r.scope << "), " << r.bins << " bins, k_d " << r.depthK
       << " per m\n"
       << "# camera: " << (cam.orthographic ? "orthographic" : "perspective") << ", position "
       << v3(cam.position) << ", target " << v3(cam.target) << ", up " << v3(cam.up)
       << (cam.orthographic ? ", view height " : ", fov ")
       << (cam.orthographic ? cam.orthoHeight : cam.fovDegrees) << (cam.orthographic ? "" : " deg")
       << " (render space: lake-local m, z x " << r.exaggeration << ")\n";
    os << sceneToToml(r, /*withOutput=*/false);
    return os.str();
}

ImageMetadata ScenePipeline::metadata(const SceneConfig &scene, const RenderStats *stats) const {
    const Impl &m = *m_impl;
    ImageMetadata md;
    md.emplace_back("Software", std::string("lakecast ") + kVersion);
    std::ostringstream desc;
    desc << "lakecast " << scene.tf << " TF volume rendering of " << m.data.variable().name
         << " from " << m.dataPath << ", time step " << m.timeStep << " (" << currentTimeLabel()
         << ")";
    md.emplace_back("ImageDescription", desc.str());
    md.emplace_back("lakecast:scene", resolvedSceneToml(scene));
    md.emplace_back("lakecast:data", m.dataPath);
    md.emplace_back("lakecast:data_sha256", dataSha256());
    md.emplace_back("lakecast:variable", m.data.variable().name);
    md.emplace_back("lakecast:time", currentTimeLabel());
    md.emplace_back("lakecast:range",
                    std::to_string(m.tf.histogram.lo) + ":" + std::to_string(m.tf.histogram.hi));
    md.emplace_back("lakecast:exaggeration", std::to_string(m.exaggeration));
    md.emplace_back("lakecast:shell", shellSummary());
    if (stats) {
        std::ostringstream os;
        os << *stats;
        md.emplace_back("lakecast:stats", os.str());
    }
    return md;
}

}  // namespace lakecast
