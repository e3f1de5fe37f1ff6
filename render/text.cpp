// text.cpp -- FreeType rasterisation of UTF-8 lines into a Framebuffer.
#include "render/text.h"

#include <ft2build.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>
#include FT_FREETYPE_H

#include "geometry/error.h"

namespace lakecast {

struct Font::Impl {
    FT_Library library = nullptr;
    FT_Face face = nullptr;
    std::string path;
    ~Impl() {
        if (face) FT_Done_Face(face);
        if (library) FT_Done_FreeType(library);
    }
};

Font::Font(const std::string &path) : m_impl(std::make_unique<Impl>()) {
    m_impl->path = path;
    if (FT_Init_FreeType(&m_impl->library) != 0) throw Error("FreeType: cannot initialise");
    if (FT_New_Face(m_impl->library, path.c_str(), 0, &m_impl->face) != 0)
        throw Error(path +
                    ": cannot load font (expected a TrueType/OpenType file, e.g. DejaVuSans.ttf)");
}
Font::~Font() = default;
Font::Font(Font &&) noexcept = default;
Font &Font::operator=(Font &&) noexcept = default;
const std::string &Font::path() const { return m_impl->path; }

namespace {

std::vector<char32_t> decodeUtf8(const std::string &s) {
    std::vector<char32_t> out;
    for (std::size_t i = 0; i < s.size();) {
        const unsigned char c = (unsigned char)s[i];
        int len = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
        if (len == 0 || i + std::size_t(len) > s.size()) {
            out.push_back(0xFFFD);
            ++i;
            continue;
        }
        char32_t cp = len == 1 ? c : len == 2 ? (c & 0x1F) : len == 3 ? (c & 0x0F) : (c & 0x07);
        bool ok = true;
        for (int k = 1; k < len; ++k) {
            const unsigned char cc = (unsigned char)s[i + k];
            if ((cc >> 6) != 2) ok = false;
            cp = (cp << 6) | (cc & 0x3F);
        }
        out.push_back(ok ? cp : 0xFFFD);
        i += ok ? std::size_t(len) : 1;
    }
    return out;
}

/// One line rasterised into a coverage mask with the text box's metrics.
struct Coverage {
    int width = 0, height = 0, ascent = 0;
    std::vector<float> a;  // width x height, row 0 at the top of the box
};

void setSize(FT_Face face, float sizePx) {
    FT_Set_Char_Size(face, 0, FT_F26Dot6(std::lround(std::max(sizePx, 1.f) * 64.f)), 72, 72);
}

int lineAscent(FT_Face face) { return int(std::ceil(face->size->metrics.ascender / 64.0)); }
int lineDescent(FT_Face face) { return int(std::ceil(-face->size->metrics.descender / 64.0)); }

/// Walks the glyphs; calls f(glyph slot, pen x in 26.6) for each, returns the advance.
template <class F>
long layout(FT_Face face, const std::vector<char32_t> &text, bool render, F &&f) {
    long pen = 0;
    FT_UInt prev = 0;
    const bool kerning = FT_HAS_KERNING(face);
    for (char32_t cp : text) {
        const FT_UInt gi = FT_Get_Char_Index(face, FT_ULong(cp));
        if (kerning && prev && gi) {
            FT_Vector k;
            if (FT_Get_Kerning(face, prev, gi, FT_KERNING_DEFAULT, &k) == 0) pen += k.x;
        }
        if (FT_Load_Glyph(face, gi, render ? FT_LOAD_RENDER : FT_LOAD_DEFAULT) != 0) continue;
        if (render) f(face->glyph, pen);
        pen += face->glyph->advance.x;
        prev = gi;
    }
    return pen;
}

Coverage rasterise(const Font &font, const std::string &utf8, float sizePx) {
    FT_Face face = font.impl().face;
    setSize(face, sizePx);
    const auto text = decodeUtf8(utf8);
    Coverage cov;
    cov.ascent = lineAscent(face);
    cov.height = cov.ascent + lineDescent(face);
    const long advance = layout(face, text, false, [](FT_GlyphSlot, long) {});
    // Glyph ink may overhang the advance box slightly: pad by a few pixels
    const int pad = int(std::ceil(sizePx * 0.25f)) + 1;
    cov.width = int(std::ceil(advance / 64.0)) + 2 * pad;
    cov.a.assign(std::size_t(cov.width) * std::size_t(cov.height), 0.f);
    layout(face, text, true, [&](FT_GlyphSlot g, long pen) {
        const FT_Bitmap &bm = g->bitmap;
        const int ox = pad + int(std::lround(pen / 64.0)) + g->bitmap_left;
        const int oy = cov.ascent - g->bitmap_top;
        for (unsigned r = 0; r < bm.rows; ++r)
            for (unsigned c = 0; c < bm.width; ++c) {
                const int x = ox + int(c), y = oy + int(r);
                if (x < 0 || y < 0 || x >= cov.width || y >= cov.height) continue;
                float v = 0.f;
                if (bm.pixel_mode == FT_PIXEL_MODE_GRAY)
                    v = bm.buffer[r * bm.pitch + c] / 255.f;
                else if (bm.pixel_mode == FT_PIXEL_MODE_MONO)
                    v = (bm.buffer[r * bm.pitch + (c >> 3)] >> (7 - (c & 7))) & 1 ? 1.f : 0.f;
                float &dst = cov.a[std::size_t(y) * cov.width + x];
                dst = std::min(1.f, dst + v);
            }
    });
    return cov;  // the padding stays inside; callers offset by -pad
}

int padFor(float sizePx) { return int(std::ceil(sizePx * 0.25f)) + 1; }

}  // namespace

glm::vec4 premultipliedLinear(const glm::vec4 &c) {
    return glm::vec4(srgbToLinear(c.r) * c.a, srgbToLinear(c.g) * c.a, srgbToLinear(c.b) * c.a,
                     c.a);
}

void blendPixel(Framebuffer &fb, int x, int y, const glm::vec4 &src) {
    if (x < 0 || y < 0 || x >= fb.width || y >= fb.height) return;
    glm::vec4 &d = fb.at(x, y);
    d = src + (1.f - src.a) * d;
}

void fillRect(Framebuffer &fb, int x, int y, int w, int h, const glm::vec4 &colourSrgb) {
    const glm::vec4 src = premultipliedLinear(colourSrgb);
    const int x0 = std::max(x, 0), y0 = std::max(y, 0);
    const int x1 = std::min(x + w, fb.width), y1 = std::min(y + h, fb.height);
    for (int yy = y0; yy < y1; ++yy)
        for (int xx = x0; xx < x1; ++xx) blendPixel(fb, xx, yy, src);
}

TextExtent measureText(const Font &font, const std::string &utf8, float sizePx) {
    FT_Face face = font.impl().face;
    setSize(face, sizePx);
    TextExtent e;
    e.width =
        int(std::ceil(layout(face, decodeUtf8(utf8), false, [](FT_GlyphSlot, long) {}) / 64.0));
    e.ascent = lineAscent(face);
    e.descent = lineDescent(face);
    return e;
}

void drawText(Framebuffer &fb, const Font &font, int x, int y, const std::string &utf8,
              float sizePx, const glm::vec4 &colourSrgb, TextAlign align) {
    const Coverage cov = rasterise(font, utf8, sizePx);
    const int pad = padFor(sizePx);
    const int boxW = cov.width - 2 * pad;
    const int left = x - int(std::lround(align.x * boxW)) - pad;
    const int top = y - int(std::lround(align.y * cov.height));
    const glm::vec4 src = premultipliedLinear(colourSrgb);
    for (int r = 0; r < cov.height; ++r)
        for (int c = 0; c < cov.width; ++c) {
            const float a = cov.a[std::size_t(r) * cov.width + c];
            if (a > 0.f) blendPixel(fb, left + c, top + r, src * a);
        }
}

void drawTextVertical(Framebuffer &fb, const Font &font, int x, int y, const std::string &utf8,
                      float sizePx, const glm::vec4 &colourSrgb, TextAlign align) {
    const Coverage cov = rasterise(font, utf8, sizePx);
    const int pad = padFor(sizePx);
    const int boxW = cov.height, boxH = cov.width - 2 * pad;  // rotated box
    const int left = x - int(std::lround(align.x * boxW));
    const int top = y - int(std::lround(align.y * boxH));
    const glm::vec4 src = premultipliedLinear(colourSrgb);
    // Counter-clockwise: coverage (c, r) lands at (r, boxH - 1 - (c - pad))
    for (int r = 0; r < cov.height; ++r)
        for (int c = 0; c < cov.width; ++c) {
            const float a = cov.a[std::size_t(r) * cov.width + c];
            if (a > 0.f) blendPixel(fb, left + r, top + boxH - 1 - (c - pad), src * a);
        }
}

}  // namespace lakecast
