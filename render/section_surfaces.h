// section_surfaces.h -- opaque, value-coloured surfaces inside the translucent volume: a
// curtain along a polyline, a horizontal slice (a true depth or one layer), the solid faces
// of cuts, and the general cut planes (docs/method.md §8).
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "render/marcher.h"

namespace lakecast {

class Volume;
struct TfTable;

/// A half-space of render space kept by a cut: the points p with dot(n, p) <= w.
struct ClipPlane {
    glm::vec3 n{0.f, 0.f, 1.f};
    float w = 0.f;
};
bool operator==(const ClipPlane &a, const ClipPlane &b);

/// The section surfaces of a frame (RenderSettings::sections). All are camera-fixed
/// geometry; their colour is the transfer function's colour of the value at the point,
/// opaque, looked up when the frame is shaded (so a FrameCache serves new values).
struct SectionSurfaces {
    /// A vertical wall from the water surface to the bed along this polyline (lake-local
    /// metres x east, y north); fewer than 2 vertices = none.
    std::vector<glm::vec2> curtain;
    enum class Slice { None, Depth, Layer };
    Slice slice = Slice::None;
    float sliceDepth = 0.f;  // true metres below the surface (Slice::Depth)
    int sliceLayer = 0;      // layer index, 0 at the surface (Slice::Layer)
    /// Cut planes (kept where dot(n, p) <= w), in addition to RenderSettings::clipBox.
    std::vector<ClipPlane> clipPlanes;
    /// Where a ray enters the water through a cut face (clipBox or a plane), draw that face
    /// as an opaque value-coloured surface instead of marching into the volume behind it.
    bool solidCut = false;
    /// Faint lines where layer interfaces meet curtains and cut faces.
    bool layerLines = false;
    /// Darken the border of every section surface (where it meets the shell or a cut).
    bool outline = true;
    /// The volume between the camera and a curtain is drawn with this fraction of its
    /// opacity (its premultiplied colour and alpha scaled), so the curtain shows through;
    /// 1 = as everywhere else.
    float curtainFrontOpacity = 1.f;

    bool hasSurfaces() const { return curtain.size() >= 2 || slice != Slice::None; }
};
bool operator==(const SectionSurfaces &a, const SectionSurfaces &b);

/// Narrows [c0, c1] of the ray o + t d to the half-spaces. Returns false when nothing is
/// left. `entry` (may be null) gets the index of the plane that set c0, or -1.
bool clipToPlanes(const std::vector<ClipPlane> &planes, glm::vec3 o, glm::vec3 d, float &c0,
                  float &c1, int *entry = nullptr);

/// True when render-space point p lies in the water the volume samples (a water column,
/// between the bed and the surface) and inside every plane, allowing `tol` (render units)
/// beyond the surface, the bed and the planes.
bool inSectionWater(const Volume &volume, const std::vector<ClipPlane> &planes, glm::vec3 p,
                    float tol = 0.f);

/// The nearest curtain or slice point along the ray inside the march spans. On a hit sets t
/// and the surface's unit normal (facing the ray) and returns true.
bool nearestSectionSurface(const Volume &volume, const SectionSurfaces &s, glm::vec3 o, glm::vec3 d,
                           const detail::MarchSpan *spans, int spanCount, float &t,
                           glm::vec3 &normal);

/// The camera-fixed brightness factor of a section surface at p with normal n (facing the
/// viewer): soft light from the sun, the dark outline within ~1 pixel (`footprint`, render
/// units) of the surface's border and, when asked, layer-interface lines.
float sectionShade(const Volume &volume, const SectionSurfaces &s, glm::vec3 p, glm::vec3 n,
                   glm::vec3 sun, float footprint);

/// The opaque colour (linear RGB) the TF gives the value at p; a neutral grey where the
/// value is blank.
glm::vec3 sectionColour(const Volume &volume, const TfTable &tf, glm::vec3 p);

}  // namespace lakecast
