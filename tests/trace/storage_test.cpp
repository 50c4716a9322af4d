// Photons and their storage: copy and assignment, exact stream round trip, and the spec's vector
// of pointers owning nothing by hand.
#include <photon/random/pcg32.hpp>
#include <photon/store/storage.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <vector>

using photon::dvec3;
using photon::photon_t;

namespace {
double random_double(photon::pcg32& rng) { // any finite double: random bits, exponents and all
    for (;;) {
        const std::uint64_t bits = (std::uint64_t(rng.next()) << 32) | rng.next();
        const double d = std::bit_cast<double>(bits);
        if (std::isfinite(d)) return d;
    }
}
bool same_bits(const dvec3& a, const dvec3& b) {
    for (int k = 0; k < 3; ++k)
        if (std::bit_cast<std::uint64_t>(a[k]) != std::bit_cast<std::uint64_t>(b[k])) return false;
    return true;
}
bool same_bits(const photon_t& a, const photon_t& b) { // == would call -0.0 and 0.0 equal
    return same_bits(a.position(), b.position()) && same_bits(a.direction(), b.direction()) &&
           same_bits(a.power(), b.power()) && a.surface() == b.surface();
}
} // namespace

TEST_CASE("photon_t is a ray_t with power, copyable and assignable", "[photon]") {
    static_assert(std::is_base_of_v<photon::ray_t, photon_t>);
    static_assert(std::is_copy_constructible_v<photon_t> && std::is_copy_assignable_v<photon_t>);
    photon_t p({1, 2, 3}, {0, -1, 0});
    CHECK(p.power() == dvec3(100.0)); // the spec's initial power
    CHECK(p.surface() == photon_t::no_surface);
    photon_t q = p;
    q.stick({4, 5, 6}, 3);
    CHECK(p.position() == dvec3(1, 2, 3));
    p = q;
    CHECK(p == q);
    const photon::ray_t& as_ray = p;
    CHECK(as_ray.origin() == dvec3(4, 5, 6));
}

TEST_CASE("operator<< and operator>> round-trip photons bit for bit", "[photon]") {
    photon::pcg32 rng(123);
    std::stringstream text;
    std::vector<photon_t> written;
    for (int i = 0; i < 2000; ++i) {
        photon_t p({random_double(rng), random_double(rng), random_double(rng)},
                   {random_double(rng), random_double(rng), random_double(rng)},
                   {random_double(rng), random_double(rng), random_double(rng)});
        p.stick(p.position(), rng.next());
        written.push_back(p);
        text << p << '\n';
    }
    photon_t extreme({std::numeric_limits<double>::denorm_min(), -0.0, std::numeric_limits<double>::max()},
                     {1e-300, -1e300, 0.1});
    written.push_back(extreme);
    text << extreme << '\n';
    for (const photon_t& expected : written) {
        photon_t read;
        REQUIRE(text >> read);
        CHECK(same_bits(read, expected));
    }
    photon_t none;
    CHECK_FALSE(text >> none);
}

TEST_CASE("operator>> fails on a malformed photon and leaves the target alone", "[photon]") {
    std::istringstream text("1 2 3 0 -1 0 100 100 abc 0");
    photon_t p({7, 7, 7}, {0, 0, 1});
    const photon_t before = p;
    CHECK_FALSE(text >> p);
    CHECK(p == before);
}

TEST_CASE("pointer_storage: the assignment's vector of pointers, owning its photons", "[storage]") {
    photon::pointer_storage s;
    for (int i = 0; i < 10000; ++i) s.push_back(photon_t({double(i), 0, 0}, {0, 1, 0}));
    const std::vector<photon_t*>& pointers = s.pointers();
    REQUIRE(pointers.size() == 10000);
    for (int i = 0; i < 10000; ++i) CHECK(pointers[std::size_t(i)]->position().x == double(i));

    photon::pointer_storage copy = s; // a deep copy: its pointers point into itself
    CHECK(copy.pointers()[5] != s.pointers()[5]);
    CHECK(*copy.pointers()[5] == *s.pointers()[5]);
    photon::pointer_storage moved = std::move(copy);
    CHECK(moved[9999].position().x == 9999.0);
    std::size_t count = 0;
    for (const photon_t& p : moved) count += p.position().x >= 0 ? 1 : 0;
    CHECK(count == 10000);
    s = moved;
    CHECK(s.pointers()[0] != moved.pointers()[0]);
    s.clear();
    CHECK(s.size() == 0);
}

TEST_CASE("contiguous_storage keeps photons side by side", "[storage]") {
    photon::contiguous_storage s;
    s.push_back(photon_t({1, 0, 0}, {0, 1, 0}));
    s.push_back(photon_t({2, 0, 0}, {0, 1, 0}));
    CHECK(&s.photons()[1] == &s.photons()[0] + 1);
    CHECK(s[1].position().x == 2.0);
}

TEST_CASE("pointer_storage's iterators work with the standard algorithms", "[storage]") {
    photon::pointer_storage s;
    for (int i = 0; i < 5; ++i) s.push_back(photon_t({double(i), 0, 0}, {0, 1, 0}));
    const std::vector<photon_t> copied(s.begin(), s.end());
    REQUIRE(copied.size() == 5);
    CHECK(copied[3].position().x == 3.0);
    CHECK(std::distance(s.begin(), s.end()) == 5);
    CHECK(std::find_if(s.begin(), s.end(), [](const photon_t& p) { return p.position().x == 4.0; })->position().x == 4.0);
}

TEMPLATE_TEST_CASE("append(from, threads, finish) equals push_back(finish(p)) photon by photon", "[storage]",
                   photon::pointer_storage, photon::contiguous_storage) {
    photon::pcg32 rng(7);
    std::vector<photon_t> a, b;
    for (int i = 0; i < 30000; ++i) a.emplace_back(dvec3(random_double(rng), i, 0), dvec3(0, 1, 0), dvec3(i));
    for (int i = 0; i < 777; ++i) b.emplace_back(dvec3(-i, 0, 0), dvec3(1, 0, 0));
    const auto halve = [](const photon_t& p) {
        photon_t q = p;
        q.set_power(p.power() * 0.5);
        return q;
    };
    for (unsigned threads : {1u, 2u, 3u}) {
        INFO("threads " << threads);
        TestType by_one, at_once;
        by_one.push_back(b[0]);
        at_once.push_back(b[0]);
        for (const photon_t& p : a) by_one.push_back(halve(p));
        for (const photon_t& p : b) by_one.push_back(p);
        at_once.append(a, threads, halve);
        const photon_t* first = &at_once[1];
        at_once.append(b, threads, [](const photon_t& p) { return p; });
        at_once.append({}, threads, halve); // nothing
        REQUIRE(at_once.size() == by_one.size());
        bool same = true;
        for (std::size_t i = 0; i < by_one.size(); ++i) same = same && same_bits(at_once[i], by_one[i]);
        CHECK(same);
        if constexpr (std::is_same_v<TestType, photon::pointer_storage>) {
            CHECK(&at_once[1] == first); // a later append moves no photon
            const std::vector<photon_t*>& pointers = at_once.pointers();
            CHECK(std::all_of(pointers.begin(), pointers.end(), [](const photon_t* p) { return p != nullptr; }));
        }
    }
}

TEST_CASE("pointer_storage::append with a finish that throws leaves the storage as it was", "[storage]") {
    photon::pointer_storage s;
    s.push_back(photon_t({1, 0, 0}, {0, 1, 0}));
    std::vector<photon_t> from(20000, photon_t({2, 0, 0}, {0, 1, 0}));
    from[15000] = photon_t({-1, 0, 0}, {0, 1, 0});
    const auto refuse_negative = [](const photon_t& p) {
        if (p.position().x < 0) throw std::domain_error("negative x");
        return p;
    };
    CHECK_THROWS_AS(s.append(from, 2, refuse_negative), std::domain_error);
    REQUIRE(s.size() == 1);
    CHECK(s[0].position().x == 1.0);
    s.push_back(photon_t({3, 0, 0}, {0, 1, 0})); // and it goes on working
    CHECK(s.size() == 2);
    CHECK(s[1].position().x == 3.0);
}
