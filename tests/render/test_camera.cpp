#include <catch2/catch.hpp>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "geometry/error.h"
#include "render/camera.h"

using namespace lakecast;

namespace {

/// Projects p with the camera rays' inverse: returns NDC x, y in [-1, 1] when visible.
glm::vec2 project(const Camera &c, float aspect, glm::vec3 p) {
    const glm::vec3 f = glm::normalize(c.target - c.position);
    glm::vec3 up = c.up;
    if (glm::length(glm::cross(f, up)) < 1e-6f) up = {0, 1, 0};
    const glm::vec3 r = glm::normalize(glm::cross(f, up));
    const glm::vec3 u = glm::cross(r, f);
    const glm::vec3 q = p - c.position;
    if (c.orthographic) {
        const float hh = 0.5f * c.orthoHeight;
        return {glm::dot(q, r) / (hh * aspect), glm::dot(q, u) / hh};
    }
    const float th = std::tan(0.5f * c.fovDegrees * 3.14159265f / 180.f);
    const float z = glm::dot(q, f);
    return {glm::dot(q, r) / (z * th * aspect), glm::dot(q, u) / (z * th)};
}

}  // namespace

TEST_CASE("named views frame the whole box", "[render]") {
    const Bounds3 b{{0.f, 0.f, -400.f}, {50000.f, 20000.f, 0.f}};
    const float aspect = 16.f / 9.f;
    for (const std::string &name : namedViewNames()) {
        CAPTURE(name);
        const Camera c = namedView(name, b, aspect);
        float maxX = 0.f, maxAll = 0.f;
        for (int n = 0; n < 8; ++n) {
            const glm::vec3 p((n & 1) ? b.hi.x : b.lo.x, (n & 2) ? b.hi.y : b.lo.y,
                              (n & 4) ? b.hi.z : b.lo.z);
            const glm::vec2 ndc = project(c, aspect, p);
            CHECK(std::abs(ndc.x) <= 1.f);
            CHECK(std::abs(ndc.y) <= 1.f);
            maxX = std::max(maxX, std::abs(ndc.x));
            maxAll = std::max({maxAll, std::abs(ndc.x), std::abs(ndc.y)});
        }
        if (name == "reference") CHECK(maxX == Approx(0.9f).margin(0.005f));
        CHECK(maxAll > 0.85f);  // framed tightly, not a speck
    }
    const Camera top = namedView("top", b, aspect);
    CHECK(top.orthographic);
    CHECK(glm::normalize(top.target - top.position).z == Approx(-1.f));
    const Camera south = namedView("south", b, aspect);
    CHECK(south.position.y < b.lo.y);  // from the south
    const Camera ref = namedView("reference", b, aspect);
    const glm::vec3 toCam = glm::normalize(ref.position - ref.target);
    CHECK(std::asin(toCam.z) * 180.f / 3.14159265f == Approx(40.f).margin(0.01f));
    CHECK(std::atan2(toCam.x, -toCam.y) * 180.f / 3.14159265f == Approx(15.f).margin(0.01f));
}

TEST_CASE("an unknown view name lists the valid ones", "[render]") {
    const Bounds3 b{{0.f, 0.f, -1.f}, {1.f, 1.f, 0.f}};
    try {
        namedView("diagonal", b, 1.f);
        FAIL("no exception");
    } catch (const Error &e) {
        const std::string what = e.what();
        CHECK(what.find("diagonal") != std::string::npos);
        CHECK(what.find("oblique") != std::string::npos);
        CHECK(what.find("reference") != std::string::npos);
    }
}

TEST_CASE("camera rays: unit directions, centre ray along the view", "[render]") {
    Camera c;
    c.position = {0.f, -10.f, 5.f};
    c.target = {0.f, 0.f, 0.f};
    const CameraRays rays(c, 64, 48);
    glm::vec3 o, d;
    rays.ray(32.f, 24.f, o, d);
    CHECK(glm::length(d) == Approx(1.f));
    CHECK(glm::dot(d, glm::normalize(c.target - c.position)) == Approx(1.f));
    rays.ray(0.f, 0.f, o, d);  // top-left corner: to the left and up
    const glm::vec3 f = glm::normalize(c.target - c.position);
    CHECK(glm::dot(glm::cross(f, d), glm::vec3(0, 0, 1)) > 0.f);  // left of the view
    CHECK(d.z > f.z);
    // vertical fov: top and bottom edge rays span fovDegrees
    glm::vec3 dt, db;
    rays.ray(32.f, 0.f, o, dt);
    rays.ray(32.f, 48.f, o, db);
    CHECK(std::acos(glm::dot(dt, db)) * 180.f / 3.14159265f == Approx(c.fovDegrees).epsilon(1e-3));
}
