#include "src/pipeline.h"

#include <cmath>
#include <cstdio>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <iostream>
#include <ostream>
#include <sstream>

#include "geometry/embree_device.h"
#include "geometry/error.h"
#include "geometry/shell_scene.h"
#include "render/colour_bar.h"
#include "render/palette.h"
#include "render/text.h"
#include "render/volume.h"
#include "src/app_paths.h"
#include "src/io/dataset.h"
#include "src/io/lake_shell.h"
#include "src/tf_setup.h"
#include "src/version.h"

namespace lakecast {

struct ScenePipeline::Impl {
    SceneConfig base;
    std::string dataPath;
    Dataset data;
    TfSetup tf;
    float exaggeration = 1.f;
    LakeShell shell;
    std::unique_ptr<EmbreeDevice> device;
    std::unique_ptr<ShellScene> shellScene;             // stops each ray at the first bed / wall
    mutable std::unique_ptr<ShellScene> shellSceneAll;  // every interval (sections), on demand
    std::unique_ptr<Volume> volume;
    Bounds3 lakeBounds;  // the shell's horizontal extent x the grid box's depth (render space)
    int timeStep = 0;
    std::unique_ptr<Font> font;
    std::vector<glm::vec3> bedTint;

    Impl(const SceneConfig &scene, std::string path)
        : base(scene),
          dataPath(std::move(path)),
          data(Dataset::open(dataPath, {scene.variable, {}, {}})) {}
};

namespace {

std::string resolvedDataPath(const SceneConfig &scene) {
    return scene.dataPath.empty() ? demoDatasetPath() : scene.dataPath;
}

glm::vec3 hexToLinear(const std::string &hex) {
    const glm::dvec3 c = parseHexColour(hex, "surfaces.background");
    return {srgbToLinear(float(c.r)), srgbToLinear(float(c.g)), srgbToLinear(float(c.b))};
}

double niceLength(double target) {
    const double p = std::pow(10.0, std::floor(std::log10(target)));
    for (double m : {5.0, 2.0, 1.0})
        if (m * p <= target) return m * p;
    return p;
}

std::string formatDistance(double metres) {
    char buf[64];
    if (metres >= 1000.0)
        std::snprintf(buf, sizeof buf, "%g km", metres / 1000.0);
    else
        std::snprintf(buf, sizeof buf, "%g m", metres);
    return buf;
}

}  // namespace

RenderSettings renderSettingsFromScene(const SceneConfig &scene) {
    RenderSettings s;
    s.width = scene.width;
    s.height = scene.height;
    s.spp = scene.spp;
    s.seed = scene.seed;
    s.stepFactor = float(scene.step);
    s.earlyExit = float(scene.earlyExit);
    s.shading = scene.shading;
    s.drawBed = scene.bed;
    s.contourInterval = float(scene.contours);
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
    shellOptions.feature = scene.feature;
    shellOptions.bathymetryPath = scene.bathymetryPath;
    shellOptions.exaggeration = m.exaggeration;
    m.shell = buildLakeShellForGrid(grid, shellOptions);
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
             << "\n";

    m.volume = std::make_unique<Volume>(grid, m.exaggeration);
    // Named views frame the water, not the grid's margins (the reference view keeps the
    // grid box, as DESIGN 5 defines it).
    m.lakeBounds = m.volume->renderBounds();
    if (!m.shell.mesh.vertices.empty()) {
        glm::vec3 lo(1e30f), hi(-1e30f);
        for (const glm::vec3 &v : m.shell.mesh.vertices) {
            lo = glm::min(lo, v);
            hi = glm::max(hi, v);
        }
        m.lakeBounds.lo.x = std::max(lo.x, m.lakeBounds.lo.x);
        m.lakeBounds.lo.y = std::max(lo.y, m.lakeBounds.lo.y);
        m.lakeBounds.hi.x = std::min(hi.x, m.lakeBounds.hi.x);
        m.lakeBounds.hi.y = std::min(hi.y, m.lakeBounds.hi.y);
    }
    setTimeStep(scene.timeStep);

    const Palette deep = builtinPalette("deep");
    for (int i = 0; i < 256; ++i) {
        const glm::dvec3 c = deep.ramp(i / 255.0);
        m.bedTint.emplace_back(srgbToLinear(float(c.r)), srgbToLinear(float(c.g)),
                               srgbToLinear(float(c.b)));
    }
}

ScenePipeline::~ScenePipeline() = default;

void ScenePipeline::setTimeStep(int t) {
    Impl &m = *m_impl;
    if (t < 0 || t >= m.data.timeCount())
        throw Error("data.time: step " + std::to_string(t) + " out of range 0.." +
                    std::to_string(m.data.timeCount() - 1) + " of " + m.dataPath);
    m.volume->setValues(m.data.readStep(t));
    m.timeStep = t;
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
                            scene.levels, opacity);
}

Camera ScenePipeline::camera(const SceneConfig &scene) const {
    const float aspect = float(scene.width) / float(scene.height);
    Camera cam;
    if (scene.position && scene.target) {
        const auto &p = *scene.position, &t = *scene.target;
        cam.position = glm::vec3(float(p[0]), float(p[1]), float(p[2]));
        cam.target = glm::vec3(float(t[0]), float(t[1]), float(t[2]));
        if (scene.up)
            cam.up = glm::vec3(float((*scene.up)[0]), float((*scene.up)[1]), float((*scene.up)[2]));
        cam.fovDegrees = float(scene.fovDegrees);
        cam.orthographic = scene.projection == "orthographic";
        if (cam.orthographic) {
            const Bounds3 b = m_impl->volume->renderBounds();
            cam.orthoHeight = (b.hi.y - b.lo.y) * 1.1f;
        }
    } else {
        cam = namedView(
            scene.view,
            scene.view == "reference" ? m_impl->volume->renderBounds() : m_impl->lakeBounds,
            aspect);
        if (scene.projection == "orthographic" && !cam.orthographic) {
            const Bounds3 b = m_impl->volume->renderBounds();
            cam.orthographic = true;
            cam.orthoHeight = std::max((b.hi.y - b.lo.y), (b.hi.x - b.lo.x) / aspect) * 1.1f;
        }
        // Leave the right edge to the colour bar: frame the lake in the left (1 - f) of the image.
        if (scene.colourBar) {
            const float f = 0.12f;
            const glm::vec3 fwd = glm::normalize(cam.target - cam.position);
            const glm::vec3 right = glm::normalize(glm::cross(fwd, cam.up));
            float shift = 0.f;
            if (cam.orthographic) {
                cam.orthoHeight /= (1.f - f);
                shift = 0.5f * f * cam.orthoHeight * aspect;
            } else {
                const float dist = glm::length(cam.target - cam.position) / (1.f - f);
                cam.position = cam.target - fwd * dist;
                shift =
                    0.5f * f * 2.f * dist * std::tan(glm::radians(0.5f * cam.fovDegrees)) * aspect;
            }
            cam.position += right * shift;
            cam.target += right * shift;
        }
    }
    return cam;
}

/// What renderVolume and tracePixel share: the baked TF, the settings, the scene to query.
struct ScenePipeline::Prepared {
    TfTable table;
    RenderSettings settings;
    const ShellScene *shell = nullptr;
    Camera camera;
};

ScenePipeline::Prepared ScenePipeline::prepare(const SceneConfig &scene,
                                               const TransferFunction &tf) const {
    const Impl &m = *m_impl;
    Prepared p;
    const double depthK = scene.depthK >= 0 ? scene.depthK : defaultDepthK(m.volume->maxDepth());
    p.table = bakeTfTable(tf, depthK, m.volume->smallestSpacing());
    p.settings = renderSettingsFromScene(scene);
    if (scene.bedTint) p.settings.bedTintLinear = m.bedTint;
    if (const auto clip = parseClip(scene.clip)) {
        // Keep one side of the cut through the grid box; everything else (bed, walls and
        // the shell's margin beyond the box included) is removed.
        const Bounds3 b = m.volume->renderBounds();
        const float cut =
            b.lo[clip->axis] + float(clip->fraction) * (b.hi[clip->axis] - b.lo[clip->axis]);
        p.settings.clip = true;
        p.settings.clipBox.lo = glm::vec3(-1e30f);
        p.settings.clipBox.hi = glm::vec3(1e30f);
        if (clip->keepBelow)
            p.settings.clipBox.hi[clip->axis] = cut;
        else
            p.settings.clipBox.lo[clip->axis] = cut;
    }
    // The default scene stops each ray at the first bed / wall; a section can remove that
    // bed, so it needs every interval of the ray.
    p.shell = m.shellScene.get();
    if (p.settings.clip) {
        if (!m.shellSceneAll)
            m.shellSceneAll = std::make_unique<ShellScene>(*m.device, m.shell.mesh);
        p.shell = m.shellSceneAll.get();
    }
    p.camera = camera(scene);
    return p;
}

Framebuffer ScenePipeline::renderVolume(const SceneConfig &scene, const TransferFunction &tf,
                                        RenderStats *stats) const {
    const Prepared p = prepare(scene, tf);
    return renderFrame(*m_impl->volume, p.table, p.shell, p.camera, p.settings, stats);
}

std::string ScenePipeline::tracePixel(const SceneConfig &scene, int x, int y) const {
    const Prepared p = prepare(scene, transferFunction(scene));
    return lakecast::tracePixel(*m_impl->volume, p.table, p.shell, p.camera, p.settings, x, y);
}

void ScenePipeline::drawOverlays(Framebuffer &fb, const SceneConfig &scene,
                                 const TransferFunction &tf) const {
    const Impl &m = *m_impl;
    if (!scene.colourBar && scene.title.empty() && !scene.timestamp && !scene.scaleBar) return;
    if (!m.font) m_impl->font = std::make_unique<Font>(fontPath());
    const Font &font = *m.font;
    const float scale = std::max(0.6f, fb.height / 720.f);
    const glm::vec4 white(1.f), panel(0.f, 0.f, 0.f, 0.45f);
    const int margin = int(16 * scale);

    // Title and time stamp, top left on a translucent panel
    std::vector<std::pair<std::string, float>> lines;
    if (!scene.title.empty()) lines.emplace_back(scene.title, 22.f * scale);
    if (scene.timestamp) lines.emplace_back(m.data.timeLabel(m.timeStep), 16.f * scale);
    if (!lines.empty()) {
        int w = 0, h = 0;
        for (const auto &[text, px] : lines) {
            const TextExtent e = measureText(font, text, px);
            w = std::max(w, e.width);
            h += e.height() + int(4 * scale);
        }
        const int pad = int(8 * scale);
        fillRect(fb, margin, margin, w + 2 * pad, h + 2 * pad - int(4 * scale), panel);
        int y = margin + pad;
        for (const auto &[text, px] : lines) {
            drawText(fb, font, margin + pad, y, text, px, white);
            y += measureText(font, text, px).height() + int(4 * scale);
        }
    }

    // Colour bar, right edge
    if (scene.colourBar) {
        ColourBarOptions o;
        o.vertical = true;
        o.length = int(fb.height * 0.55f);
        o.thickness = int(22 * scale);
        o.fontPx = 14.f * scale;
        o.title = variableTitle(m.tf.variable);
        const PixelRect r = colourBarExtent(tf, font, o);
        o.x = fb.width - r.w - margin;
        o.y = std::max(margin, (fb.height - r.h) / 2);
        drawColourBar(fb, tf, font, o);
    }

    // Scale bar, bottom left: exact for orthographic views, at the view centre otherwise
    if (scene.scaleBar) {
        const Camera cam = camera(scene);
        double metresPerPixel = 0.0;
        if (cam.orthographic)
            metresPerPixel = cam.orthoHeight / fb.height;
        else
            metresPerPixel = 2.0 * glm::length(cam.target - cam.position) *
                             std::tan(glm::radians(double(cam.fovDegrees)) / 2.0) / fb.height;
        if (metresPerPixel > 0) {
            const double len = niceLength(metresPerPixel * fb.width * 0.18);
            const int px = int(std::lround(len / metresPerPixel));
            const std::string label =
                formatDistance(len) + (cam.orthographic ? "" : " (at view centre)");
            const float fontPx = 14.f * scale;
            const TextExtent e = measureText(font, label, fontPx);
            const int pad = int(8 * scale), barH = std::max(3, int(5 * scale));
            const int boxW = std::max(px, e.width) + 2 * pad, boxH = e.height() + barH + 3 * pad;
            const int x0 = margin, y0 = fb.height - margin - boxH;
            fillRect(fb, x0, y0, boxW, boxH, panel);
            fillRect(fb, x0 + pad, y0 + pad, px, barH, white);
            drawText(fb, font, x0 + pad, y0 + 2 * pad + barH, label, fontPx, white);
        }
    }
}

Framebuffer ScenePipeline::render(const SceneConfig &scene, RenderStats *stats) const {
    const TransferFunction tf = transferFunction(scene);
    Framebuffer fb = renderVolume(scene, tf, stats);
    drawOverlays(fb, scene, tf);
    return fb;
}

ImageMetadata ScenePipeline::metadata(const SceneConfig &scene, const RenderStats *stats) const {
    const Impl &m = *m_impl;
    ImageMetadata md;
    md.emplace_back("Software", std::string("lakecast ") + kVersion);
    std::ostringstream desc;
    desc << "lakecast " << scene.tf << " TF volume rendering of " << m.data.variable().name
         << " from " << m.dataPath << ", time step " << m.timeStep << " ("
         << m.data.timeLabel(m.timeStep) << ")";
    md.emplace_back("ImageDescription", desc.str());
    md.emplace_back("lakecast:scene", sceneToToml(scene));
    md.emplace_back("lakecast:data", m.dataPath);
    md.emplace_back("lakecast:variable", m.data.variable().name);
    md.emplace_back("lakecast:time", m.data.timeLabel(m.timeStep));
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
