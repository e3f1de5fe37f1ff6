// text.cpp -- FreeType rasterisation of UTF-8 lines into a Framebuffer, with a
// per-glyph font fallback through fontconfig: a character the main font lacks (CJK,
// say) is drawn from an installed font that has it; if none has it, a warning names it.
#include "render/text.h"

#include <fontconfig/fontconfig.h>
#include <ft2build.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <set>
#include <vector>
#include FT_FREETYPE_H

#include "geometry/error.h"

namespace lakecast {

struct Font::Impl {
    FT_Library library = nullptr;
    FT_Face face = nullptr;  // the main face
    std::string path;
    std::vector<FT_Face> fallbacks;  // loaded on demand, in the order found
    std::vector<std::string> fallbackPaths;
    std::map<char32_t, int> faceOf;  // -1 main, k = fallbacks[k], -2 no font has it
    std::set<char32_t> missing;      // warned about
    std::map<FT_Face, long> sizeOf;  // the size each face was last set to (26.6)
    ~Impl() {
        for (FT_Face f : fallbacks) FT_Done_Face(f);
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

/// A face from fontconfig that has a glyph for cp (not the main face's file), or null.
FT_Face findFallback(Font::Impl &m, char32_t cp) {
    if (!FcInit()) return nullptr;
    FcPattern *pat = FcPatternCreate();
    FcCharSet *cs = FcCharSetCreate();
    FcCharSetAddChar(cs, FcChar32(cp));
    FcPatternAddCharSet(pat, FC_CHARSET, cs);
    FcPatternAddString(pat, FC_FAMILY, reinterpret_cast<const FcChar8 *>("sans-serif"));
    FcConfigSubstitute(nullptr, pat, FcMatchPattern);
    FcDefaultSubstitute(pat);
    FcResult result = FcResultNoMatch;
    FcFontSet *set = FcFontSort(nullptr, pat, FcFalse, nullptr, &result);
    FT_Face found = nullptr;
    for (int k = 0; set && k < set->nfont && !found; ++k) {
        FcCharSet *fcs = nullptr;
        if (FcPatternGetCharSet(set->fonts[k], FC_CHARSET, 0, &fcs) != FcResultMatch ||
            !FcCharSetHasChar(fcs, FcChar32(cp)))
            continue;
        FcChar8 *file = nullptr;
        int index = 0;
        if (FcPatternGetString(set->fonts[k], FC_FILE, 0, &file) != FcResultMatch) continue;
        FcPatternGetInteger(set->fonts[k], FC_INDEX, 0, &index);
        const std::string path = reinterpret_cast<const char *>(file);
        FT_Face f = nullptr;
        if (FT_New_Face(m.library, path.c_str(), index, &f) != 0) continue;
        if (FT_Get_Char_Index(f, FT_ULong(cp)) == 0) {
            FT_Done_Face(f);
            continue;
        }
        m.fallbacks.push_back(f);
        m.fallbackPaths.push_back(path);
        found = f;
    }
    if (set) FcFontSetDestroy(set);
    FcCharSetDestroy(cs);
    FcPatternDestroy(pat);
    return found;
}

/// The face that draws cp: the main face if it has the glyph, else a fallback (searched
/// once per character); the main face (its empty box) if no installed font has it.
FT_Face faceFor(Font::Impl &m, char32_t cp) {
    if (cp < 0x20 || FT_Get_Char_Index(m.face, FT_ULong(cp)) != 0) return m.face;
    const auto it = m.faceOf.find(cp);
    if (it != m.faceOf.end())
        return it->second >= 0 ? m.fallbacks[std::size_t(it->second)] : m.face;
    for (std::size_t k = 0; k < m.fallbacks.size(); ++k)
        if (FT_Get_Char_Index(m.fallbacks[k], FT_ULong(cp)) != 0) {
            m.faceOf[cp] = int(k);
            return m.fallbacks[k];
        }
    if (FT_Face f = findFallback(m, cp)) {
        m.faceOf[cp] = int(m.fallbacks.size()) - 1;
        return f;
    }
    m.faceOf[cp] = -2;
    return m.face;
}

std::string utf8Of(char32_t cp) {
    std::string s;
    if (cp < 0x80) {
        s += char(cp);
    } else if (cp < 0x800) {
        s += char(0xC0 | (cp >> 6));
        s += char(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
        s += char(0xE0 | (cp >> 12));
        s += char(0x80 | ((cp >> 6) & 0x3F));
        s += char(0x80 | (cp & 0x3F));
    } else {
        s += char(0xF0 | (cp >> 18));
        s += char(0x80 | ((cp >> 12) & 0x3F));
        s += char(0x80 | ((cp >> 6) & 0x3F));
        s += char(0x80 | (cp & 0x3F));
    }
    return s;
}

/// Warns (once per character and font) about characters no installed font can draw.
void warnMissing(Font::Impl &m, const std::vector<char32_t> &text, const std::string &utf8) {
    std::string list;
    int count = 0;
    for (char32_t cp : text) {
        const auto it = m.faceOf.find(cp);
        if (it == m.faceOf.end() || it->second != -2 || m.missing.count(cp)) continue;
        m.missing.insert(cp);
        char code[16];
        std::snprintf(code, sizeof code, "U+%04X", unsigned(cp));
        list += (count++ ? ", " : "") + std::string("'") + utf8Of(cp) + "' (" + code + ")";
    }
    if (count > 0)
        std::fprintf(stderr,
                     "lakecast: warning: no installed font has a glyph for %s in the text "
                     "\"%s\" (font %s and the fontconfig fallbacks); drawn as empty boxes\n",
                     list.c_str(), utf8.c_str(), m.path.c_str());
}

/// One line rasterised into a coverage mask with the text box's metrics.
struct Coverage {
    int width = 0, height = 0, ascent = 0;
    std::vector<float> a;  // width x height, row 0 at the top of the box
};

void setSize(Font::Impl &m, FT_Face face, float sizePx) {
    const long size = std::lround(std::max(sizePx, 1.f) * 64.f);
    auto it = m.sizeOf.find(face);
    if (it != m.sizeOf.end() && it->second == size) return;
    FT_Set_Char_Size(face, 0, FT_F26Dot6(size), 72, 72);
    m.sizeOf[face] = size;
}

int lineAscent(FT_Face face) { return int(std::ceil(face->size->metrics.ascender / 64.0)); }
int lineDescent(FT_Face face) { return int(std::ceil(-face->size->metrics.descender / 64.0)); }

/// The line metrics of a text: the main face's, grown by the fallback faces it uses.
void lineMetrics(Font::Impl &m, const std::vector<char32_t> &text, float sizePx, int &ascent,
                 int &descent) {
    setSize(m, m.face, sizePx);
    ascent = lineAscent(m.face);
    descent = lineDescent(m.face);
    for (char32_t cp : text) {
        FT_Face f = faceFor(m, cp);
        if (f == m.face) continue;
        setSize(m, f, sizePx);
        ascent = std::max(ascent, lineAscent(f));
        descent = std::max(descent, lineDescent(f));
    }
}

/// Walks the glyphs, each from the face that has it; calls f(glyph slot, pen x in 26.6)
/// for each, returns the advance.
template <class F>
long layout(Font::Impl &m, const std::vector<char32_t> &text, float sizePx, bool render, F &&f) {
    long pen = 0;
    FT_UInt prev = 0;
    FT_Face prevFace = nullptr;
    for (char32_t cp : text) {
        FT_Face face = faceFor(m, cp);
        setSize(m, face, sizePx);
        const FT_UInt gi = FT_Get_Char_Index(face, FT_ULong(cp));
        if (face == prevFace && FT_HAS_KERNING(face) && prev && gi) {
            FT_Vector k;
            if (FT_Get_Kerning(face, prev, gi, FT_KERNING_DEFAULT, &k) == 0) pen += k.x;
        }
        if (FT_Load_Glyph(face, gi, render ? FT_LOAD_RENDER : FT_LOAD_DEFAULT) != 0) continue;
        if (render) f(face->glyph, pen);
        pen += face->glyph->advance.x;
        prev = gi;
        prevFace = face;
    }
    return pen;
}

Coverage rasterise(const Font &font, const std::string &utf8, float sizePx) {
    Font::Impl &m = font.impl();
    const auto text = decodeUtf8(utf8);
    Coverage cov;
    int descent = 0;
    lineMetrics(m, text, sizePx, cov.ascent, descent);
    warnMissing(m, text, utf8);
    cov.height = cov.ascent + descent;
    const long advance = layout(m, text, sizePx, false, [](FT_GlyphSlot, long) {});
    // Glyph ink may overhang the advance box slightly: pad by a few pixels
    const int pad = int(std::ceil(sizePx * 0.25f)) + 1;
    cov.width = int(std::ceil(advance / 64.0)) + 2 * pad;
    cov.a.assign(std::size_t(cov.width) * std::size_t(cov.height), 0.f);
    layout(m, text, sizePx, true, [&](FT_GlyphSlot g, long pen) {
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
    Font::Impl &m = font.impl();
    const auto text = decodeUtf8(utf8);
    TextExtent e;
    lineMetrics(m, text, sizePx, e.ascent, e.descent);
    e.width = int(std::ceil(layout(m, text, sizePx, false, [](FT_GlyphSlot, long) {}) / 64.0));
    return e;
}

std::vector<char32_t> missingGlyphs(const Font &font, const std::string &utf8) {
    Font::Impl &m = font.impl();
    std::vector<char32_t> out;
    for (char32_t cp : decodeUtf8(utf8)) {
        faceFor(m, cp);
        const auto it = m.faceOf.find(cp);
        if (it != m.faceOf.end() && it->second == -2 &&
            std::find(out.begin(), out.end(), cp) == out.end())
            out.push_back(cp);
    }
    return out;
}

std::vector<std::string> fallbackFontPaths(const Font &font) { return font.impl().fallbackPaths; }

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
