// The course camera (photon/scene/camera.hpp): pixel points and projection through the eye.
#include <photon/scene/camera.hpp>

#include <catch2/catch.hpp>

using photon::dvec3;

TEST_CASE("a point seen through a pixel projects back to that pixel", "[camera]") {
    photon::camera c; // airball's: 640x480 over 8x6, eye at (4, 3, 6)
    const double i = GENERATE(0.0, 1.0, 319.5, 639.0);
    const double j = GENERATE(0.0, 240.0, 479.0);
    const double t = GENERATE(1.0, 2.5, 10.0); // 1: the pixel point itself; > 1: behind the image plane
    INFO("pixel (" << i << ", " << j << "), t = " << t);
    const dvec3 pixel = c.pixel_point(i, j);
    CHECK(pixel.z == 0.0);
    const dvec3 p = c.viewpoint + t * (pixel - c.viewpoint);
    const auto q = c.project(p);
    REQUIRE(q.has_value());
    CHECK(q->column == Approx(i).margin(1e-9));
    CHECK(q->row == Approx(479.0 - j).margin(1e-9)); // row 0 of the image is the top row, j = H-1
}

TEST_CASE("pixel_point spans the world window", "[camera]") {
    photon::camera c;
    c.width = 5;
    c.height = 3;
    c.world_width = 2.0;
    c.world_height = 1.0;
    CHECK(c.pixel_point(0, 0) == dvec3(0, 0, 0));
    CHECK(c.pixel_point(4, 2) == dvec3(2, 1, 0));
    CHECK(c.pixel_point(2, 1) == dvec3(1, 0.5, 0));
}

TEST_CASE("points not in front of the eye do not project", "[camera]") {
    const photon::camera c;
    CHECK_FALSE(c.project(dvec3(4, 3, 6)).has_value());  // the eye itself
    CHECK_FALSE(c.project(dvec3(4, 3, 7)).has_value());  // behind it
    CHECK(c.project(dvec3(4, 3, 5.9)).has_value());      // between the eye and the image plane
}

TEST_CASE("the camera ray through a pixel's centre projects back to that pixel", "[camera][rays]") {
    photon::camera c; // airball's
    c.width = 64;
    c.height = 48;
    const int i = GENERATE(0, 1, 31, 63);
    const int j = GENERATE(0, 20, 47);
    const double t = GENERATE(0.5, 3.0, 40.0); // between the eye and the image plane, and beyond it
    INFO("pixel (" << i << ", " << j << "), t = " << t);
    const photon::ray_t r = c.pixel_ray(i, j, 0.5, 0.5);
    CHECK(r.origin() == c.viewpoint);
    CHECK(glm::length(r.direction()) == Approx(1.0).margin(1e-15));
    CHECK(r.direction().z < 0.0); // the eye looks toward -z
    const auto q = c.project(r.origin() + t * r.direction());
    REQUIRE(q.has_value());
    CHECK(q->column == Approx(double(i)).margin(1e-9));
    CHECK(q->row == Approx(double(c.height - 1 - j)).margin(1e-9)); // row 0 on top: j = H-1
}

TEST_CASE("a jittered camera ray stays inside its pixel's square", "[camera][rays]") {
    photon::camera c;
    c.width = 64;
    c.height = 48;
    // (u, v) at the corners and inside: the ray lands at (i + u - 1/2, j + v - 1/2) exactly, so a
    // pixel's rays cover its square and no other pixel's (a ray landing a pixel off would show here).
    const double u = GENERATE(0.0, 0.25, 0.999);
    const double v = GENERATE(0.0, 0.6, 0.999);
    const int i = 10, j = 7;
    const photon::ray_t r = c.pixel_ray(i, j, u, v);
    const auto q = c.project(r.origin() + 2.0 * r.direction());
    REQUIRE(q.has_value());
    CHECK(q->column == Approx(i + u - 0.5).margin(1e-9));
    CHECK(q->row == Approx(c.height - 1 - (j + v - 0.5)).margin(1e-9));
    // Inside the square [i - 1/2, i + 1/2) x [j - 1/2, j + 1/2) (its lower edges within rounding).
    const double film_j = c.height - 1 - q->row;
    CHECK(q->column >= i - 0.5 - 1e-9);
    CHECK(q->column < i + 0.5);
    CHECK(film_j >= j - 0.5 - 1e-9);
    CHECK(film_j < j + 0.5);
}
