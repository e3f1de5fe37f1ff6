// text.h -- TrueType text (FreeType inside) drawn into a Framebuffer: titles, tick
// labels, time stamps. Characters the font lacks are drawn from an installed font that
// has them (fontconfig fallback, per glyph), so "巢湖 叶绿素a" works with a Latin font;
// characters no installed font has are drawn as the font's empty box and a warning
// naming them goes to stderr (once per character).
#pragma once

#include <glm/vec4.hpp>
#include <memory>
#include <string>
#include <vector>

#include "render/framebuffer.h"

namespace lakecast {

/// A loaded TrueType/OpenType face (e.g. DejaVu Sans). Move-only; not thread-safe
/// (drawing changes the face's size), so draw overlays from one thread.
class Font {
  public:
    /// Throws lakecast::Error naming the path if it cannot be loaded.
    explicit Font(const std::string &path);
    ~Font();
    Font(Font &&) noexcept;
    Font &operator=(Font &&) noexcept;
    Font(const Font &) = delete;
    Font &operator=(const Font &) = delete;

    const std::string &path() const;

    struct Impl;
    Impl &impl() const { return *m_impl; }

  private:
    std::unique_ptr<Impl> m_impl;
};

/// Size of a line of text at sizePx (the em size in pixels). ascent/descent are the
/// font's line metrics (not the string's ink), so labels of one size align.
struct TextExtent {
    int width = 0, ascent = 0, descent = 0;
    int height() const { return ascent + descent; }
};

/// Measures UTF-8 text (one line; kerning applied). With fallback glyphs the ascent and
/// descent grow to the fallback faces' line metrics.
TextExtent measureText(const Font &font, const std::string &utf8, float sizePx);

/// The characters of utf8 that neither the font nor any installed fallback can draw.
std::vector<char32_t> missingGlyphs(const Font &font, const std::string &utf8);
/// The fallback font files loaded so far (in the order they were needed).
std::vector<std::string> fallbackFontPaths(const Font &font);

/// Where (x, y) sits on the text's box: align = 0 left/top, 0.5 centre, 1 right/bottom.
/// The box is measureText's width x (ascent + descent).
struct TextAlign {
    float x = 0.f, y = 0.f;
};

/// Draws UTF-8 text with its box's anchor `align` at pixel (x, y). colour is straight
/// (non-premultiplied) sRGB + alpha in [0, 1]; the glyph coverage is composited "over"
/// the linear premultiplied framebuffer. Clipped to the framebuffer.
void drawText(Framebuffer &fb, const Font &font, int x, int y, const std::string &utf8,
              float sizePx, const glm::vec4 &colourSrgb, TextAlign align = {});

/// As drawText, rotated 90 degrees counter-clockwise (reads bottom to top), for axis
/// titles. align refers to the rotated box (width = text height).
void drawTextVertical(Framebuffer &fb, const Font &font, int x, int y, const std::string &utf8,
                      float sizePx, const glm::vec4 &colourSrgb, TextAlign align = {});

/// Fills a rectangle (clipped) with straight sRGB + alpha, composited "over".
void fillRect(Framebuffer &fb, int x, int y, int w, int h, const glm::vec4 &colourSrgb);

/// Straight sRGB + alpha -> the framebuffer's linear premultiplied RGBA.
glm::vec4 premultipliedLinear(const glm::vec4 &colourSrgb);

/// Composites linear premultiplied `src` over pixel (x, y), if inside.
void blendPixel(Framebuffer &fb, int x, int y, const glm::vec4 &src);

}  // namespace lakecast
