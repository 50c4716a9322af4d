// photon-check's diagnosis when mistakes combine: every pair of the six simulated mistakes
// (mistakes.hpp) and the triple seen in real student files (Snell's law + plane hits at z > 0
// ignored + downward emission). The report must fail the files and name every mistake present and
// no absent one, except where a present mistake is masked by another (`unnamed` below, with the
// reason; docs/conformance.md). Family level 0.001 (the tool's default), reference seed 1, file
// seed 11, 50,000 photons of each kind: the distance cap's signature then has |z| >= 8.4 where
// the naming threshold is 4, except beside negated reflect (z -5.7, ratio 0.81 where the
// signature needs 0.85: the thinnest margin; see docs/conformance.md for the sizes).
#include "judge.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace check = photon::check;
namespace test = photon::test;

namespace {

struct simulated {
    const char* name;
    check::mistake id;
    void (*set)(test::mistakes&);
};

// The cap is the one a public implementation used (`dis > 100`), tested before the segment is added.
const simulated six[] = {
    {"Snell", check::mistake::snell_refraction, [](test::mistakes& m) { m.snell_refraction = true; }},
    {"downward", check::mistake::downward_emission, [](test::mistakes& m) { m.downward_emission = true; }},
    {"z>0 ignored", check::mistake::front_plane_hits_ignored, [](test::mistakes& m) { m.front_plane_hits_ignored = true; }},
    {"opaque first hit", check::mistake::opaque_first_hit, [](test::mistakes& m) { m.opaque_first_hit_sticks = true; }},
    {"negated reflect", check::mistake::negated_reflect, [](test::mistakes& m) { m.negated_reflect = true; }},
    {"cap 100", check::mistake::distance_cap, [](test::mistakes& m) { m.distance_cap_before_segment = 100.0; }},
};

/// A present mistake the report cannot name when another is present too, and why.
struct unnamed {
    check::mistake present, with;
    const char* reason;
};
const unnamed masked[] = {
    {check::mistake::distance_cap, check::mistake::downward_emission,
     "masked physically: the cap cuts paths that travel 100 before a bounce, which are mostly upward ones "
     "(the infinite walls high up); emitted downward, photons meet the floor first, so the cap cuts 9% of "
     "the far photons instead of 31% (ratio 0.91 against a reference emitting downward, z -2.8, where "
     "the signature needs 0.85 and |z| > 4)"},
};

constexpr std::uint64_t file_seed = 11;
constexpr std::size_t photons = 50'000;

std::string names(const std::vector<check::mistake>& v) {
    std::string s;
    for (auto m : v) s += std::string(s.empty() ? "" : ", ") + check::describe(m);
    return s.empty() ? "none" : s;
}

void judge_combination(const std::vector<const simulated*>& present) {
    test::mistakes m;
    std::string label, why;
    std::vector<check::mistake> ids, expected;
    for (const auto* s : present) {
        s->set(m);
        label += std::string(label.empty() ? "" : " + ") + s->name;
        ids.push_back(s->id);
    }
    const auto has = [&](check::mistake x) { return std::find(ids.begin(), ids.end(), x) != ids.end(); };
    for (check::mistake x : ids) {
        bool hidden = false;
        for (const unnamed& u : masked)
            if (u.present == x && has(u.with)) {
                hidden = true;
                why += std::string(check::describe(x)) + " not named: " + u.reason;
            }
        if (!hidden) expected.push_back(x);
    }
    const auto report = test::judge_shared(test::mistaken_run(m, photons, file_seed));
    std::vector<check::mistake> named;
    for (const auto& c : report.causes) named.push_back(c.what);
    std::sort(expected.begin(), expected.end());
    std::sort(named.begin(), named.end());
    INFO(label << " (" << photons << " photons of each kind, file seed " << file_seed << ", reference seed "
               << test::reference_seed << ")\n" << why << "\n" << check::text_report(report));
    CHECK_FALSE(report.pass);
    CHECK(names(named) == names(expected));
    std::printf("%-36s named: %s\n", label.c_str(), names(named).c_str());
    for (const auto& c : report.causes) std::printf("    %s: %s\n", check::identifier(c.what), c.evidence.c_str());
    if (!why.empty()) std::printf("    %s\n", why.c_str());
    test::print_features(report);
}

} // namespace

TEST_CASE("photon-check names both mistakes of every pair", "[check][combinations]") {
    for (std::size_t i = 0; i < std::size(six); ++i)
        for (std::size_t j = i + 1; j < std::size(six); ++j) judge_combination({&six[i], &six[j]});
}

TEST_CASE("photon-check names Snell + z > 0 ignored + downward emission together", "[check][combinations]") {
    judge_combination({&six[0], &six[2], &six[1]});
}
