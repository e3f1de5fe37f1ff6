// framebuffer.h -- an RGBA float image: linear RGB, premultiplied alpha.
#pragma once

#include <cstddef>
#include <glm/vec4.hpp>
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace lakecast {

/// std::allocator, except that a value-initialising construct (vector::resize(n)) leaves the
/// element default-initialised: for a pixel, unwritten. So a renderer that writes every pixel
/// itself does not pay for zeroing the image first (renderFrame: one write per pixel, done
/// by the worker threads).
template <class T>
struct DefaultInitAllocator : std::allocator<T> {
    template <class U>
    struct rebind {
        using other = DefaultInitAllocator<U>;
    };
    DefaultInitAllocator() = default;
    template <class U>
    DefaultInitAllocator(const DefaultInitAllocator<U> &) noexcept {}
    template <class U>
    void construct(U *p) noexcept {
        ::new (static_cast<void *>(p)) U;
    }
    template <class U, class... Args>
    void construct(U *p, Args &&...args) {
        ::new (static_cast<void *>(p)) U(std::forward<Args>(args)...);
    }
};

/// width x height pixels, row 0 at the top, x fastest. Colour is linear RGB
/// (Rec.709 primaries) premultiplied by alpha; alpha 0 = transparent background.
struct Framebuffer {
    int width = 0, height = 0;
    std::vector<glm::vec4, DefaultInitAllocator<glm::vec4>> rgba;

    /// Marks the constructor that leaves the pixels unwritten (the caller writes them all).
    struct Unwritten {};

    Framebuffer() = default;
    Framebuffer(int w, int h, glm::vec4 fill = glm::vec4(0.f))
        : width(w), height(h), rgba(std::size_t(w) * std::size_t(h), fill) {}
    Framebuffer(int w, int h, Unwritten) : width(w), height(h) {
        rgba.resize(std::size_t(w) * std::size_t(h));
    }
    glm::vec4 &at(int x, int y) { return rgba[std::size_t(y) * width + x]; }
    const glm::vec4 &at(int x, int y) const { return rgba[std::size_t(y) * width + x]; }
};

/// sRGB transfer function (IEC 61966-2-1) on [0, 1].
float srgbToLinear(float c);
float linearToSrgb(float c);

}  // namespace lakecast
