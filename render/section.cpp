// section.cpp -- sampling curtains along a polyline and horizontal slices (docs/method.md §8).
#include "render/section.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace lakecast {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

/// The centre depth (true metres) of layer k under a column of depth h.
float layerCentreDepth(const GridGeometry &g, int k, float h) {
    return g.vertical == VerticalKind::Sigma ? g.levels[k] * h : g.levels[k];
}

/// The value at true depth d under lake-local (x, y) with column depth h > 0.
float sampleAt(const Volume &volume, double x, double y, float d, float h, LayerSampling mode) {
    const GridGeometry &g = volume.grid();
    if (mode == LayerSampling::Cells && g.nk > 1) {
        const detail::VolumeView &v = volume.view();
        const float level = g.vertical == VerticalKind::Sigma ? (h > 0.f ? d / h : 0.f) : d;
        const int k = std::clamp(int(std::lround(detail::invertLevels(v, level))), 0, g.nk - 1);
        d = layerCentreDepth(g, k, h);
    }
    return volume.sample(glm::vec3(float(x), float(y), -d * volume.exaggeration()));
}

}  // namespace

double polylineLength(const std::vector<glm::dvec2> &points) {
    double length = 0.0;
    for (std::size_t i = 1; i < points.size(); ++i)
        length += std::hypot(points[i].x - points[i - 1].x, points[i].y - points[i - 1].y);
    return length;
}

std::vector<double> vertexDistances(const std::vector<glm::dvec2> &points) {
    std::vector<double> d(points.size(), 0.0);
    for (std::size_t i = 1; i < points.size(); ++i)
        d[i] = d[i - 1] + std::hypot(points[i].x - points[i - 1].x, points[i].y - points[i - 1].y);
    return d;
}

glm::dvec2 pointAlong(const std::vector<glm::dvec2> &points, double s) {
    if (points.empty()) return glm::dvec2(0.0);
    if (s <= 0.0) return points.front();
    double walked = 0.0;
    for (std::size_t i = 1; i < points.size(); ++i) {
        const double seg = std::hypot(points[i].x - points[i - 1].x, points[i].y - points[i - 1].y);
        if (seg > 0.0 && walked + seg >= s) {
            const double t = (s - walked) / seg;
            return points[i - 1] + t * (points[i] - points[i - 1]);
        }
        walked += seg;
    }
    return points.back();
}

int Section::waterColumns() const {
    int n = 0;
    for (float h : bed)
        if (std::isfinite(h) && h > 0.f) ++n;
    return n;
}

float Section::maxBed() const {
    float m = 0.f;
    for (float h : bed)
        if (std::isfinite(h) && h > m) m = h;
    return m;
}

Section sampleSection(const Volume &volume, const std::vector<glm::dvec2> &polyline,
                      const SectionSampling &sampling) {
    if (polyline.size() < 2)
        throw std::invalid_argument("sampleSection: a transect needs at least 2 vertices");
    if (sampling.columns < 1 || sampling.rows < 1)
        throw std::invalid_argument("sampleSection: the raster size must be positive");
    Section s;
    s.length = polylineLength(polyline);
    if (!(s.length > 0.0) || !std::isfinite(s.length))
        throw std::invalid_argument("sampleSection: the transect has zero length");
    s.columns = sampling.columns;
    s.rows = sampling.rows;
    s.vertexDistance = vertexDistances(polyline);
    const GridGeometry &g = volume.grid();
    for (int c = 0; c < s.columns; ++c) {
        const double d = (c + 0.5) / s.columns * s.length;
        const glm::dvec2 p = pointAlong(polyline, d);
        s.distance.push_back(d);
        s.position.push_back(p);
        s.bed.push_back(volume.depthAt(float(p.x), float(p.y)));
    }
    s.depthMax = sampling.depthMax > 0.0 ? sampling.depthMax : double(s.maxBed());
    if (!(s.depthMax > 0.0)) s.depthMax = 1.0;  // no water: an empty raster of nominal depth

    s.values.assign(std::size_t(s.rows) * s.columns, kNaN);
    for (int c = 0; c < s.columns; ++c) {
        const float h = s.bed[c];
        if (!(h > 0.f)) continue;
        for (int r = 0; r < s.rows; ++r) {
            const float d = float((r + 0.5) / s.rows * s.depthMax);
            if (d > h) break;
            s.values[std::size_t(r) * s.columns + c] =
                sampleAt(volume, s.position[c].x, s.position[c].y, d, h, sampling.layers);
        }
    }

    s.layerDepth.assign(g.nk, std::vector<float>(s.columns, kNaN));
    s.interfaceDepth.assign(std::max(g.nk - 1, 0), std::vector<float>(s.columns, kNaN));
    for (int c = 0; c < s.columns; ++c) {
        const float h = s.bed[c];
        if (!(h > 0.f)) continue;
        for (int k = 0; k < g.nk; ++k) {
            const float d = layerCentreDepth(g, k, h);
            if (d <= h) s.layerDepth[k][c] = d;
        }
        for (int q = 0; q + 1 < g.nk; ++q) {
            const float d = 0.5f * (layerCentreDepth(g, q, h) + layerCentreDepth(g, q + 1, h));
            if (d < h) s.interfaceDepth[q][c] = d;
        }
    }
    return s;
}

int Slice::waterPixels() const {
    int n = 0;
    for (float h : bed)
        if (std::isfinite(h) && h > 0.f) ++n;
    return n;
}

Slice sampleSlice(const Volume &volume, const SliceSampling &sampling) {
    const GridGeometry &g = volume.grid();
    if (sampling.columns < 1 || sampling.rows < 1)
        throw std::invalid_argument("sampleSlice: the raster size must be positive");
    if (sampling.byLayer && (sampling.layer < 0 || sampling.layer >= g.nk))
        throw std::invalid_argument("sampleSlice: layer outside 0 .. nk-1");
    if (!sampling.byLayer && !(sampling.depth >= 0.0))
        throw std::invalid_argument("sampleSlice: the depth must be >= 0");
    Slice s;
    s.columns = sampling.columns;
    s.rows = sampling.rows;
    if (sampling.hi.x > sampling.lo.x && sampling.hi.y > sampling.lo.y) {
        s.lo = sampling.lo;
        s.hi = sampling.hi;
    } else {
        const Bounds3 b = volume.renderBounds();
        s.lo = glm::dvec2(b.lo.x, b.lo.y);
        s.hi = glm::dvec2(b.hi.x, b.hi.y);
    }
    const double px = (s.hi.x - s.lo.x) / s.columns, py = (s.hi.y - s.lo.y) / s.rows;
    s.bed.assign(std::size_t(s.rows) * s.columns, kNaN);
    s.values.assign(std::size_t(s.rows) * s.columns, kNaN);
    for (int r = 0; r < s.rows; ++r) {
        const double y = s.hi.y - (r + 0.5) * py;
        for (int c = 0; c < s.columns; ++c) {
            const double x = s.lo.x + (c + 0.5) * px;
            const float h = volume.depthAt(float(x), float(y));
            const std::size_t i = std::size_t(r) * s.columns + c;
            s.bed[i] = h;
            if (!(h > 0.f)) continue;
            const float d =
                sampling.byLayer ? layerCentreDepth(g, sampling.layer, h) : float(sampling.depth);
            if (d > h) continue;
            s.values[i] =
                sampleAt(volume, x, y, d, h,
                         sampling.byLayer ? LayerSampling::Interpolated : sampling.layers);
        }
    }
    return s;
}

}  // namespace lakecast
