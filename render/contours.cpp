// contours.cpp -- bed depth contours over the image: marching squares on the column depths,
// projected at the water surface, stroked with a halo and labelled.
#include "render/contours.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <unordered_map>

#include "render/volume.h"

namespace lakecast {

namespace {

/// A contour segment between two cell edges (edge ids: 2 (j nx + i) for the edge from
/// column (i, j) east, + 1 for the one north).
struct Seg {
    std::uint64_t e0, e1;
    glm::dvec2 p0, p1;
};

void levelSegments(const GridGeometry &g, double level, std::vector<Seg> &out) {
    auto H = [&](int i, int j) { return double(g.depth[g.columnIndex(i, j)]); };
    auto pos = [&](int i, int j) {
        return glm::dvec2(g.x0 + double(i) * g.dx, g.y0 + double(j) * g.dy);
    };
    auto edgeId = [&](int i, int j, int north) {
        return 2 * (std::uint64_t(j) * std::uint64_t(g.nx) + std::uint64_t(i)) +
               std::uint64_t(north);
    };
    for (int j = 0; j + 1 < g.ny; ++j)
        for (int i = 0; i + 1 < g.nx; ++i) {
            // corners a (i, j), b (i+1, j), c (i+1, j+1), d (i, j+1)
            const int ci[4] = {i, i + 1, i + 1, i};
            const int cj[4] = {j, j, j + 1, j + 1};
            double h[4];
            bool land = false;
            for (int k = 0; k < 4; ++k) {
                h[k] = H(ci[k], cj[k]);
                land = land || !(h[k] > 0.0);
            }
            if (land) continue;
            bool up[4];
            for (int k = 0; k < 4; ++k) up[k] = h[k] > level;
            if (up[0] == up[1] && up[1] == up[2] && up[2] == up[3]) continue;
            // edges: 0 bottom a-b, 1 right b-c, 2 top d-c, 3 left a-d
            const int ea[4] = {0, 1, 3, 0}, eb[4] = {1, 2, 2, 3};
            const std::uint64_t ids[4] = {edgeId(i, j, 0), edgeId(i + 1, j, 1), edgeId(i, j + 1, 0),
                                          edgeId(i, j, 1)};
            glm::dvec2 p[4];
            bool cross[4];
            for (int e = 0; e < 4; ++e) {
                const int a = ea[e], b = eb[e];
                cross[e] = up[a] != up[b];
                if (!cross[e]) continue;
                const double t = (level - h[a]) / (h[b] - h[a]);
                p[e] = pos(ci[a], cj[a]) + t * (pos(ci[b], cj[b]) - pos(ci[a], cj[a]));
            }
            auto add = [&](int e0, int e1) { out.push_back({ids[e0], ids[e1], p[e0], p[e1]}); };
            int n = 0, list[4];
            for (int e = 0; e < 4; ++e)
                if (cross[e]) list[n++] = e;
            if (n == 2) {
                add(list[0], list[1]);
            } else if (n == 4) {
                // A saddle: the centre's side decides which corners connect
                const bool centreUp = 0.25 * (h[0] + h[1] + h[2] + h[3]) > level;
                if (centreUp == up[0]) {
                    add(0, 1);  // b cut off
                    add(2, 3);  // d cut off
                } else {
                    add(3, 0);  // a cut off
                    add(1, 2);  // c cut off
                }
            }
        }
}

/// Joins segments sharing an edge into polylines.
void joinSegments(const std::vector<Seg> &segs, double level, std::vector<ContourLine> &out) {
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> byEdge;
    for (std::size_t s = 0; s < segs.size(); ++s) {
        byEdge[segs[s].e0].push_back(s);
        byEdge[segs[s].e1].push_back(s);
    }
    std::vector<char> used(segs.size(), 0);
    auto next = [&](std::uint64_t edge, std::size_t from) -> long {
        for (std::size_t s : byEdge[edge])
            if (s != from && !used[s]) return long(s);
        return -1;
    };
    for (std::size_t s0 = 0; s0 < segs.size(); ++s0) {
        if (used[s0]) continue;
        used[s0] = 1;
        std::vector<glm::dvec2> fwd{segs[s0].p0, segs[s0].p1};
        // forward from e1
        std::uint64_t edge = segs[s0].e1;
        std::size_t cur = s0;
        for (long n; (n = next(edge, cur)) >= 0;) {
            used[std::size_t(n)] = 1;
            const Seg &q = segs[std::size_t(n)];
            const bool same = q.e0 == edge;
            fwd.push_back(same ? q.p1 : q.p0);
            edge = same ? q.e1 : q.e0;
            cur = std::size_t(n);
        }
        const bool closed = edge == segs[s0].e0;
        std::vector<glm::dvec2> back;
        if (!closed) {
            edge = segs[s0].e0;
            cur = s0;
            for (long n; (n = next(edge, cur)) >= 0;) {
                used[std::size_t(n)] = 1;
                const Seg &q = segs[std::size_t(n)];
                const bool same = q.e0 == edge;
                back.push_back(same ? q.p1 : q.p0);
                edge = same ? q.e1 : q.e0;
                cur = std::size_t(n);
            }
        }
        ContourLine line;
        line.level = level;
        line.closed = closed;
        line.points.assign(back.rbegin(), back.rend());
        line.points.insert(line.points.end(), fwd.begin(), fwd.end());
        out.push_back(std::move(line));
    }
}

std::string levelText(double level) {
    char b[32];
    if (std::abs(level - std::round(level)) < 1e-6)
        std::snprintf(b, sizeof b, "%.0f m", level);
    else
        std::snprintf(b, sizeof b, "%.3g m", level);
    return b;
}

bool overlaps(const PixelRect &a, const PixelRect &b) {
    return a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
}

bool insideRect(const PixelRect &r, int x, int y) {
    return x >= r.x && x < r.x + r.w && y >= r.y && y < r.y + r.h;
}

}  // namespace

std::vector<ContourLine> depthContours(const Volume &volume, double interval) {
    std::vector<ContourLine> out;
    if (!(interval > 0.0) || !std::isfinite(interval)) return out;
    const GridGeometry &g = volume.grid();
    const double hMax = g.maxDepth();
    std::vector<Seg> segs;
    for (int m = 1; m * interval < hMax && m < 10000; ++m) {
        segs.clear();
        levelSegments(g, m * interval, segs);
        joinSegments(segs, m * interval, out);
    }
    return out;
}

ContourDrawing drawContours(Framebuffer &fb, const Camera &camera,
                            const std::vector<ContourLine> &lines, const Font &font,
                            const ContourStyle &style, const std::function<bool(glm::vec3)> &keep,
                            const std::vector<PixelRect> &avoid) {
    ContourDrawing out;
    const CameraRays rays(camera, fb.width, fb.height);
    const float scale = std::max(0.6f, float(fb.height) / 720.f);
    const float lineW = style.lineWidth * scale, haloW = style.haloWidth * scale;
    const float labelPx = style.labelPx * scale;
    const int pad = std::max(2, int(std::lround(3 * scale)));

    // Screen polylines (runs of kept, projectable points)
    std::vector<std::pair<std::size_t, std::vector<glm::vec2>>> runs;  // (line, points)
    for (std::size_t l = 0; l < lines.size(); ++l) {
        std::vector<glm::vec2> run;
        auto flush = [&] {
            if (run.size() >= 2) runs.emplace_back(l, run);
            run.clear();
        };
        for (const glm::dvec2 &p : lines[l].points) {
            const glm::vec3 q(float(p.x), float(p.y), 0.f);
            float x, y;
            if ((keep && !keep(q)) || !rays.project(q, x, y) || !std::isfinite(x) ||
                !std::isfinite(y)) {
                flush();
                continue;
            }
            run.emplace_back(x, y);
        }
        flush();
    }

    // Labels: along each run every minLabelSpacing pixels (one at the middle of a shorter
    // run that can hold it), moved along the line to a straight stretch nearby, not
    // overlapping other labels, `avoid` or the image edge
    std::vector<PixelRect> placed;
    const PixelRect image{0, 0, fb.width, fb.height};
    for (const auto &[l, pts] : runs) {
        std::vector<float> along(pts.size(), 0.f);
        for (std::size_t k = 1; k < pts.size(); ++k)
            along[k] = along[k - 1] + glm::length(pts[k] - pts[k - 1]);
        const float total = along.back();
        const std::string text = levelText(lines[l].level);
        const TextExtent e = measureText(font, text, labelPx);
        const float need = 2.5f * float(e.width + 2 * pad);
        if (total < need) continue;
        const float spacing = style.minLabelSpacing * scale;
        const int count = std::max(1, int(total / spacing));
        // The point at arc length s along the run
        auto pointAt = [&](float s) {
            const std::size_t k = std::min<std::size_t>(
                std::upper_bound(along.begin(), along.end(), s) - along.begin(), pts.size() - 1);
            const float t = k > 0 && along[k] > along[k - 1]
                                ? (s - along[k - 1]) / (along[k] - along[k - 1])
                                : 0.f;
            return k > 0 ? pts[k - 1] + t * (pts[k] - pts[k - 1]) : pts[0];
        };
        // A horizontal label reads as belonging to its line where the line runs straight
        // under it: every vertex within the label's half-width (plus a label height) of s
        // lies within a quarter of the label's height of the chord through the stretch
        const float half = 0.5f * float(e.width + 2 * pad) + float(e.height());
        auto straight = [&](float s) {
            if (s - half < 0.f || s + half > total) return false;
            const glm::vec2 a = pointAt(s - half), b = pointAt(s + half);
            const glm::vec2 ab = b - a;
            const float len = glm::length(ab);
            if (len < 1.f) return false;
            for (std::size_t k = 0; k < pts.size(); ++k) {
                if (along[k] <= s - half || along[k] >= s + half) continue;
                const glm::vec2 q = pts[k] - a;
                if (std::abs(ab.x * q.y - ab.y * q.x) / len > 0.25f * float(e.height()))
                    return false;
            }
            return true;
        };
        for (int c = 0; c < count; ++c) {
            // Candidates from the evenly spaced place outwards, within a third of the
            // spacing (or the run): the first straight, free one is taken
            const float s0 = total * (float(c) + 0.5f) / float(count);
            const float reach = std::min(spacing, total / float(count)) / 3.f;
            const int tries = 12;
            for (int tI = 0; tI <= 2 * tries; ++tI) {
                const float off =
                    reach * float((tI + 1) / 2) / float(tries) * (tI % 2 ? 1.f : -1.f);
                const float s = s0 + off;
                if (!straight(s)) continue;
                const glm::vec2 at = pointAt(s);
                PixelRect r{int(at.x) - e.width / 2 - pad, int(at.y) - e.height() / 2 - pad,
                            e.width + 2 * pad, e.height() + 2 * pad};
                if (r.x < 0 || r.y < 0 || r.x + r.w > image.w || r.y + r.h > image.h) continue;
                // Labels keep a label's height apart from one another
                const int gap = e.height();
                const PixelRect wide{r.x - gap, r.y - gap, r.w + 2 * gap, r.h + 2 * gap};
                bool free = true;
                for (const PixelRect &q : placed) free = free && !overlaps(q, wide);
                for (const PixelRect &q : avoid) free = free && !overlaps(q, r);
                if (!free) continue;
                placed.push_back(r);
                out.labels.push_back({text, r});
                break;
            }
        }
    }

    // Coverage of the halo and the line, max over segments, gaps under the labels
    const std::size_t n = std::size_t(fb.width) * fb.height;
    std::vector<float> halo(n, 0.f), ink(n, 0.f);
    auto inLabel = [&](int x, int y) {
        for (const PixelRect &r : placed)
            if (insideRect(r, x, y)) return true;
        return false;
    };
    for (const auto &[l, pts] : runs) {
        (void)l;
        for (std::size_t k = 1; k < pts.size(); ++k) {
            const glm::vec2 a = pts[k - 1], b = pts[k];
            ++out.segments;
            const float reach = 0.5f * haloW + 1.f;
            const int x0 = std::max(0, int(std::floor(std::min(a.x, b.x) - reach)));
            const int x1 = std::min(fb.width - 1, int(std::ceil(std::max(a.x, b.x) + reach)));
            const int y0 = std::max(0, int(std::floor(std::min(a.y, b.y) - reach)));
            const int y1 = std::min(fb.height - 1, int(std::ceil(std::max(a.y, b.y) + reach)));
            const glm::vec2 ab = b - a;
            const float len2 = glm::dot(ab, ab);
            for (int y = y0; y <= y1; ++y)
                for (int x = x0; x <= x1; ++x) {
                    const glm::vec2 q(float(x) + 0.5f, float(y) + 0.5f);
                    const float t =
                        len2 > 0.f ? std::clamp(glm::dot(q - a, ab) / len2, 0.f, 1.f) : 0.f;
                    const float d = glm::length(q - (a + t * ab));
                    const float ch = std::clamp(0.5f * haloW + 0.5f - d, 0.f, 1.f);
                    if (ch <= 0.f || inLabel(x, y)) continue;
                    const std::size_t i = std::size_t(y) * fb.width + x;
                    halo[i] = std::max(halo[i], ch);
                    ink[i] = std::max(ink[i], std::clamp(0.5f * lineW + 0.5f - d, 0.f, 1.f));
                }
        }
    }
    const glm::vec4 haloC = premultipliedLinear(style.halo), inkC = premultipliedLinear(style.line);
    for (int y = 0; y < fb.height; ++y)
        for (int x = 0; x < fb.width; ++x) {
            const std::size_t i = std::size_t(y) * fb.width + x;
            if (halo[i] > 0.f) blendPixel(fb, x, y, halo[i] * haloC);
            if (ink[i] > 0.f) blendPixel(fb, x, y, ink[i] * inkC);
        }
    for (const ContourLabel &lab : out.labels) {
        fillRect(fb, lab.rect.x, lab.rect.y, lab.rect.w, lab.rect.h, style.halo);
        drawText(fb, font, lab.rect.x + lab.rect.w / 2, lab.rect.y + lab.rect.h / 2, lab.text,
                 labelPx, style.line, {0.5f, 0.5f});
    }
    return out;
}

}  // namespace lakecast
