// framebuffer.h -- an RGBA float image: linear RGB, premultiplied alpha.
#pragma once

#include <cstddef>
#include <glm/vec4.hpp>
#include <vector>

namespace lakecast {

/// width x height pixels, row 0 at the top, x fastest. Colour is linear RGB
/// (Rec.709 primaries) premultiplied by alpha; alpha 0 = transparent background.
struct Framebuffer {
    int width = 0, height = 0;
    std::vector<glm::vec4> rgba;

    Framebuffer() = default;
    Framebuffer(int w, int h, glm::vec4 fill = glm::vec4(0.f))
        : width(w), height(h), rgba(std::size_t(w) * std::size_t(h), fill) {}
    glm::vec4 &at(int x, int y) { return rgba[std::size_t(y) * width + x]; }
    const glm::vec4 &at(int x, int y) const { return rgba[std::size_t(y) * width + x]; }
};

/// sRGB transfer function (IEC 61966-2-1) on [0, 1].
float srgbToLinear(float c);
float linearToSrgb(float c);

}  // namespace lakecast
