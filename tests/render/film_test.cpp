// The film and the shared per-pixel loop: indexing against the camera's own projection, camera
// streams apart from photon streams, and the same bits for any thread count.
#include <photon/random/pcg32.hpp>
#include <photon/render/film.hpp>
#include <photon/render/pixel_loop.hpp>
#include <photon/render/render_options.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <set>

using namespace photon;

TEST_CASE("film: at_camera(i, j) is the pixel camera::project puts the centre ray's points in") {
    camera c;
    c.width = 7;
    c.height = 5;
    film f(c.width, c.height);
    for (int j = 0; j < c.height; ++j)
        for (int i = 0; i < c.width; ++i) {
            const ray_t r = c.pixel_ray(i, j, 0.5, 0.5);
            const auto p = c.project(r.origin() + 3.0 * r.direction());
            REQUIRE(p);
            const int column = int(std::lround(p->column)), row = int(std::lround(p->row));
            REQUIRE(column == i);
            REQUIRE(&f.at(column, row) == &f.at_camera(i, j));
        }
}

TEST_CASE("film: add ignores pixels outside, merge adds, merge refuses another size") {
    film a(3, 2), b(3, 2);
    a.add(0, 0, dvec3(1.0));
    a.add(-1, 0, dvec3(5.0));
    a.add(3, 1, dvec3(5.0));
    b.add(2, 1, dvec3(2.0));
    a.merge(b);
    CHECK(a.at(0, 0) == dvec3(1.0));
    CHECK(a.at(2, 1) == dvec3(2.0));
    CHECK(a.mean() == dvec3(0.5));
    film c(2, 3);
    CHECK_THROWS_AS(a.merge(c), std::invalid_argument);
}

TEST_CASE("camera streams never share a key with a photon stream of the first lights") {
    std::set<std::uint64_t> keys;
    for (std::uint64_t p = 0; p < 64; ++p) keys.insert(stream_key(camera_stream(1, p)));
    for (std::uint32_t light = 0; light < 4; ++light)
        for (std::uint64_t i = 0; i < 64; ++i) {
            keys.insert(stream_key(stream_id{1, light, stream_pass::caustic, 0, i}));
            keys.insert(stream_key(stream_id{1, light, stream_pass::global, 0, i}));
        }
    CHECK(keys.size() == 64 + 4 * 64 * 2);
}

TEST_CASE("render_pixels: the same film bits for 1, 2 and 3 threads, a pixel's value is its samples' mean") {
    camera c;
    c.width = 13;
    c.height = 9;
    // A sample function that draws a varying number of uniforms (as a renderer does): any mix-up
    // of streams between pixels or threads changes the bits.
    const auto make = [] {
        return [](const ray_t& r, pcg32& rng) {
            const int draws = 1 + int(rng.uniform() * 5);
            double s = 0;
            for (int d = 0; d < draws; ++d) s += rng.uniform();
            return dvec3(s, r.direction().x, r.direction().y);
        };
    };
    render_options o;
    o.samples_per_pixel = 3;
    o.seed = 7;
    INFO("seed 7");
    o.threads = 1;
    const film one = render_pixels(c, o, make);
    for (unsigned t : {2u, 3u}) {
        o.threads = t;
        CHECK(render_pixels(c, o, make) == one);
    }
    // Replay pixel (column 4, row 2) by hand.
    pcg32 rng = pcg32::keyed(camera_stream(7, one.index(4, 2)));
    dvec3 sum(0.0);
    for (int s = 0; s < 3; ++s) {
        const double u = rng.uniform(), v = rng.uniform();
        const ray_t r = c.pixel_ray(4, c.height - 1 - 2, u, v);
        const int draws = 1 + int(rng.uniform() * 5);
        double x = 0;
        for (int d = 0; d < draws; ++d) x += rng.uniform();
        sum += dvec3(x, r.direction().x, r.direction().y);
    }
    CHECK(one.at(4, 2) == sum / 3.0);
}

TEST_CASE("check names the bad shared option") {
    camera c;
    render_options o;
    CHECK_FALSE(check(o, c));
    o.width = 1;
    REQUIRE(check(o, c));
    CHECK(check(o, c)->rfind("--width", 0) == 0);
    o.width = 0;
    o.samples_per_pixel = 0;
    REQUIRE(check(o, c));
    CHECK(check(o, c)->rfind("--spp", 0) == 0);
}
