// contours.h -- bed depth contours drawn over the rendered image: isolines of the column
// depth H(x, y) every `interval` metres, placed on the water surface (z = 0, where nothing
// hides them from above), stroked dark on a light halo so they read over any TF colour, and
// labelled with their depth.
#pragma once

#include <functional>
#include <glm/vec2.hpp>
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/colour_bar.h"
#include "render/framebuffer.h"
#include "render/text.h"

namespace lakecast {

class Volume;

/// One isoline of the column depth, in lake-local metres.
struct ContourLine {
    double level = 0.0;  // true metres
    std::vector<glm::dvec2> points;
    bool closed = false;
};

/// The isolines of H at interval, 2 interval, ... below the deepest column (marching squares
/// on the column centres, linear along the cell edges; a square with a land corner is
/// skipped), joined into polylines. interval <= 0: none.
std::vector<ContourLine> depthContours(const Volume &volume, double interval);

struct ContourStyle {
    float lineWidth = 1.6f;  // pixels, at the image's scale 1 (720 px tall)
    float haloWidth = 4.5f;
    glm::vec4 line{0.08f, 0.08f, 0.1f, 1.f};  // straight sRGB + alpha
    glm::vec4 halo{1.f, 1.f, 1.f, 0.75f};
    float labelPx = 13.f;           // label size at scale 1
    float minLabelSpacing = 420.f;  // pixels along a line between its labels
};

/// A depth label placed on a line.
struct ContourLabel {
    std::string text;  // "2 m"
    PixelRect rect;
};

/// What drawContours drew.
struct ContourDrawing {
    std::vector<ContourLabel> labels;
    std::size_t segments = 0;  // screen segments stroked
};

/// Projects the lines at z = 0 through the camera and strokes them over fb (linear
/// premultiplied), halo first, with a label ("2 m") every minLabelSpacing pixels along each
/// line long enough, in a gap of the line where it runs straight (moved along the line up to a
/// third of the spacing to find such a stretch); labels do not overlap one another or `avoid`.
/// `keep` (may be empty) says which render-space points are drawn (e.g. inside a clip).
ContourDrawing drawContours(Framebuffer &fb, const Camera &camera,
                            const std::vector<ContourLine> &lines, const Font &font,
                            const ContourStyle &style = {},
                            const std::function<bool(glm::vec3)> &keep = {},
                            const std::vector<PixelRect> &avoid = {});

}  // namespace lakecast
