#include "src/movie/movie_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include "geometry/error.h"
#include "render/volume.h"
#include "src/io/dataset.h"
#include "src/movie/frame_store.h"
#include "src/pipeline.h"

namespace lakecast {

namespace {

std::string vecText(glm::vec3 p) {
    std::ostringstream os;
    os << std::setprecision(7) << "[" << p.x << ", " << p.y << ", " << p.z << "]";
    return os.str();
}

void setCamera(SceneConfig &s, const Camera &c) {
    s.position = std::vector<double>{c.position.x, c.position.y, c.position.z};
    s.target = std::vector<double>{c.target.x, c.target.y, c.target.z};
    s.up = std::vector<double>{c.up.x, c.up.y, c.up.z};
    s.fovDegrees = c.fovDegrees;
}

}  // namespace

std::string frameTimeLabel(const Dataset &data, const FrameTime &t) {
    if (t.exactStep()) return data.timeLabel(t.exactIndex());
    // Between two steps: the interpolated time, to the minute (to the second when the steps
    // are less than ten minutes apart), so the stamp does not show spurious milliseconds
    const double dv = data.timeValue(t.b) - data.timeValue(t.a);
    const double ds = data.timeSeconds(t.b) - data.timeSeconds(t.a);
    double value = t.timeValue;
    if (dv > 0 && ds > 0) {
        const double secondsPerUnit = ds / dv;
        const double q = ds >= 600.0 ? 60.0 : 1.0;
        value = std::round(value * secondsPerUnit / q) * q / secondsPerUnit;
    }
    return data.timeLabelAt(value);
}

SceneConfig movieScene(SceneConfig scene, const MovieSettings &settings, bool warn) {
    (void)settings;
    if (scene.scope != "series") {
        if (warn)
            std::fprintf(stderr,
                         "lakecast: warning: tf.scope = %s: a movie uses one transfer function "
                         "over the whole series (scope series), so a colour means the same value "
                         "in every frame\n",
                         scene.scope.c_str());
        scene.scope = "series";
    }
    return scene;
}

MoviePlan planMovie(const ScenePipeline &pipeline, const SceneConfig &scene,
                    const MovieSettings &settings) {
    validateMovieSettings(settings);
    MoviePlan plan;
    plan.scene = scene;
    plan.settings = settings;
    const Dataset &data = pipeline.dataset();
    parseStepRange(settings.steps, data.timeCount(), plan.first, plan.last);
    plan.frames = resolveFrameCount(settings, plan.last - plan.first + 1);
    std::vector<double> times(data.timeCount());
    for (int t = 0; t < data.timeCount(); ++t) times[t] = data.timeValue(t);
    plan.times = frameTimes(times, plan.first, plan.last, plan.frames);

    // The camera path
    const Camera base = pipeline.camera(scene);
    if (!settings.keyframes.empty()) {
        std::vector<ResolvedKeyframe> keys;
        for (const CameraKeyframe &k : settings.keyframes) {
            ResolvedKeyframe r;
            r.frame = k.frame ? *k.frame : *k.time * settings.fps;
            Camera c;
            if (k.position) {
                c.position = *k.position;
                c.target = *k.target;
            } else {
                SceneConfig v = scene;
                v.view = k.view;
                v.position.reset();
                v.target.reset();
                validateScene(v);
                c = pipeline.camera(v);
            }
            r.position = c.position;
            r.target = c.target;
            r.fovDegrees = float(k.fovDegrees ? *k.fovDegrees : scene.fovDegrees);
            keys.push_back(r);
        }
        plan.path = CameraPath::keyframes(base, keys);
    } else if (settings.orbitDegrees != 0.0) {
        const Bounds3 b = pipeline.volume().renderBounds();
        plan.path =
            CameraPath::orbit(base, 0.5f * (b.lo + b.hi), settings.orbitDegrees, plan.frames);
    } else {
        plan.path = CameraPath::fixed(base);
    }

    // What decides the pixels: the scene (without its output name), the movie, the size
    SceneConfig keyed = scene;
    keyed.output.clear();
    std::ostringstream key;
    key << "lakecast movie v1\n"
        << sceneToToml(keyed) << movieSettingsToToml(settings, plan.frames, plan.first, plan.last);
    plan.key = hashText(key.str());
    std::ostringstream desc;
    desc << data.variable().name << " from " << data.path() << ", steps " << plan.first << ":"
         << plan.last << " (" << data.timeLabel(plan.first) << " .. " << data.timeLabel(plan.last)
         << "), " << plan.frames << " frames at " << settings.fps << " fps, " << scene.width << "x"
         << scene.height;
    plan.description = desc.str();
    return plan;
}

std::string describePlan(const ScenePipeline &pipeline, const MoviePlan &plan) {
    std::ostringstream os;
    SceneConfig s = plan.scene;
    os << sceneToToml(s);
    os << movieSettingsToToml(plan.settings, plan.frames, plan.first, plan.last);
    const char *kind = plan.path.kind() == CameraPath::Kind::Fixed   ? "fixed"
                       : plan.path.kind() == CameraPath::Kind::Orbit ? "orbit"
                                                                     : "keyframes";
    os << "\n# resolved: " << plan.description << "\n# camera path: " << kind;
    if (plan.path.kind() == CameraPath::Kind::Orbit)
        os << ", " << plan.path.orbitDegrees() << " degrees about the vertical through "
           << vecText(plan.path.pivot());
    if (plan.path.kind() == CameraPath::Kind::Keyframes)
        os << ", cubic Hermite (Catmull-Rom tangents) through " << plan.path.keys().size()
           << " keyframes";
    os << "\n# frame  step a  step b  w       time stamp                position        "
          "                  target                            fov\n";
    std::vector<int> rows;
    if (plan.frames <= 60) {
        for (int f = 0; f < plan.frames; ++f) rows.push_back(f);
    } else {
        for (int i = 0; i < 60; ++i)
            rows.push_back(int(std::lround(double(i) * (plan.frames - 1) / 59.0)));
        for (const auto &k : plan.path.keys())
            if (k.frame >= 0 && k.frame < plan.frames) rows.push_back(int(std::lround(k.frame)));
        std::sort(rows.begin(), rows.end());
        rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
    }
    const Dataset &data = pipeline.dataset();
    for (int f : rows) {
        const FrameTime &t = plan.times[f];
        const Camera c = plan.path.at(f);
        char buf[400];
        const std::string label = frameTimeLabel(data, t);
        std::snprintf(buf, sizeof buf, "# %5d  %6d  %6d  %.4f  %-24s  %-32s  %-32s  %.2f\n", f, t.a,
                      t.b, t.w, label.c_str(), vecText(c.position).c_str(),
                      vecText(c.target).c_str(), c.fovDegrees);
        os << buf;
    }
    if (plan.path.isFixed() && !plan.scene.position)
        os << "# (fixed camera: the scene's named view '" << plan.scene.view << "')\n";
    return os.str();
}

MovieFrameRenderer::MovieFrameRenderer(ScenePipeline &pipeline, const MoviePlan &plan,
                                       bool useCache)
    : m_pipeline(pipeline), m_plan(plan), m_useCache(useCache) {
    m_tf = std::make_unique<TransferFunction>(pipeline.transferFunction(plan.scene));
}

MovieFrameRenderer::~MovieFrameRenderer() = default;

int MovieFrameRenderer::residentSteps() const {
    return int(m_held[0].index >= 0) + int(m_held[1].index >= 0);
}

const std::vector<float> &MovieFrameRenderer::step(int t, int keep) {
    for (Held &h : m_held)
        if (h.index == t) return h.values;
    // Replace a slot that does not hold `keep` (the frame's other step), the empty or older
    // one first. Free it before reading, so no more than two steps are ever resident.
    Held *slot = nullptr;
    if (m_held[0].index == keep && keep >= 0)
        slot = &m_held[1];
    else if (m_held[1].index == keep && keep >= 0)
        slot = &m_held[0];
    else
        slot = m_held[0].index <= m_held[1].index ? &m_held[0] : &m_held[1];
    Held &h = *slot;
    h.index = -1;
    std::vector<float>().swap(h.values);
    h.values = m_pipeline.dataset().readStep(t);
    h.index = t;
    ++m_stepsRead;
    return h.values;
}

SceneConfig MovieFrameRenderer::sceneAt(int frame) const {
    SceneConfig s = m_plan.scene;
    if (!m_plan.path.isFixed()) setCamera(s, m_plan.path.at(frame));
    return s;
}

Framebuffer MovieFrameRenderer::render(int frame, RenderStats *stats) {
    if (frame < 0 || frame >= m_plan.frames)
        throw Error("movie: frame " + std::to_string(frame) + " outside 0.." +
                    std::to_string(m_plan.frames - 1));
    const FrameTime &t = m_plan.times[frame];
    const Dataset &data = m_pipeline.dataset();

    // The field at the frame's time: one step, or two blended (time_interp.h)
    if (t.exactStep()) {
        const int s = t.exactIndex();
        m_pipeline.setFrameValues(step(s, -1), data.timeLabel(s));
    } else {
        const std::vector<float> &va = step(t.a, t.b);
        const std::vector<float> &vb = step(t.b, t.a);  // keeps a
        blendSteps(va, vb, t.w, m_blend);
        m_pipeline.setFrameValues(m_blend, frameTimeLabel(data, t));
    }

    const SceneConfig s = sceneAt(frame);
    FrameCache *cache = (m_useCache && m_plan.path.isFixed()) ? &m_cache : nullptr;
    Framebuffer fb = m_pipeline.renderVolume(s, *m_tf, stats, cache);
    m_pipeline.drawOverlays(fb, s, *m_tf);
    return fb;
}

ImageMetadata MovieFrameRenderer::metadata(int frame) const {
    // Deterministic: no timings (the shell report holds build times) and no output name, so
    // a frame's bytes depend only on the movie and its index
    SceneConfig s = sceneAt(frame);
    s.output.clear();
    ImageMetadata md;
    for (auto &kv : m_pipeline.metadata(s))
        if (kv.first != "lakecast:shell" && kv.first != "lakecast:stats") md.push_back(kv);
    md.emplace_back("lakecast:frame", std::to_string(frame) + " of " +
                                          std::to_string(m_plan.frames) + " (" +
                                          std::to_string(m_plan.settings.fps) + " fps)");
    md.emplace_back("lakecast:movie", m_plan.description);
    return md;
}

}  // namespace lakecast
