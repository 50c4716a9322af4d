// The scene grammar's table and its one number rule: every block kind of the core reader
// (photon::core_scene_grammar) is readable and named once; a kind of the test's own (`disc`) is
// added the way the mesh extension adds `mesh`, and only the reader given it knows it; the
// leading-'+' rule is written once (detail::read_whole_number) and
// both of its users, the scene reader's tokens and the photon files' numbers, follow it. The
// oracle for the rule is the C library's strtod / strtoll, which accept one sign of either kind
// natively: a reader that dropped the '+' rule, or let `+-1` through, would disagree with them.
#include <photon/io/photon_file.hpp>
#include <photon/scene/build.hpp>
#include <photon/scene/parser.hpp>

#include <catch2/catch.hpp>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <set>
#include <string_view>
#include <string>
#include <system_error>
#include <tuple>
#include <utility>
#include <variant>
#include <vector>

namespace {

using photon::detail::number_status;

/// What strtod says of the whole text: ok (with the value), out of range, or not a number.
std::pair<number_status, double> strtod_oracle(const std::string& text) {
    if (text.empty()) return {number_status::not_a_number, 0.0};
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end != text.c_str() + text.size()) return {number_status::not_a_number, 0.0};
    if (errno == ERANGE) return {number_status::out_of_range, 0.0};
    return {number_status::ok, v};
}

std::pair<number_status, long long> strtoll_oracle(const std::string& text) {
    if (text.empty()) return {number_status::not_a_number, 0};
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(text.c_str(), &end, 10);
    if (end != text.c_str() + text.size()) return {number_status::not_a_number, 0};
    if (errno == ERANGE) return {number_status::out_of_range, 0};
    return {number_status::ok, v};
}

bool same_double(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

/// Every sign prefix (none, one, two) before every body: hex is left out, since strtod reads it
/// and from_chars (decimal only) does not; whitespace too, which strtod skips and no token holds.
std::vector<std::string> tokens(const std::vector<std::string>& bodies) {
    std::vector<std::string> out;
    for (const char* sign : {"", "+", "-", "++", "+-", "-+", "--"})
        for (const auto& body : bodies) out.push_back(sign + body);
    return out;
}

template <class... K>
std::vector<std::string_view> kind_words(std::tuple<K...>*) {
    static_assert((photon::readable_block<K> && ...),
                  "every kind of the scene grammar satisfies photon::readable_block");
    return {photon::block_grammar<K>::kind...};
}

/// A block kind of the test's own, `disc NAME { material M radius R }`: what a user adding a kind
/// writes (the value type and its grammar), as photon/mesh/grammar.hpp does for `mesh`.
struct disc_description {
    double radius = 1.0;
};

/// A second grammar with the word `sphere`, which a scene grammar must refuse.
struct other_sphere {};

} // namespace

template <>
struct photon::block_grammar<disc_description> {
    static constexpr std::string_view kind = "disc";
    static constexpr std::string_view attributes = "radius";
    disc_description value;
    bool read(block_reader& in, const scene_token& attr) {
        if (attr.text != "radius") return false;
        value.radius = in.positive(attr);
        return true;
    }
};

template <>
struct photon::block_grammar<other_sphere> {
    static constexpr std::string_view kind = "sphere";
    static constexpr std::string_view attributes = "";
    other_sphere value;
    bool read(block_reader&, const scene_token&) { return false; }
};

namespace {

using disc_grammar = photon::core_scene_grammar::with<disc_description>;

/// The message of the parse_error `f` throws, or "" if it throws none.
template <class F>
std::string error_of(F f) {
    try {
        f();
    } catch (const photon::parse_error& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST_CASE("the scene reader and the photon files read numbers by one rule, strtod's", "[grammar][number]") {
    const auto all = tokens({"1", "0", ".5", "2.", "1e3", "1E-3", "123456789.125", "inf", "infinity", "nan",
                             "1e999", "1e-400", "", "e5", "1x", "abc", ".", "1e", "0.1.2"});
    for (const auto& t : all) {
        INFO("token '" << t << "'");
        const auto [status, value] = strtod_oracle(t);
        // The scene reader's tokens.
        const auto scene = photon::detail::parse_number(t);
        CHECK(scene.status == status);
        if (status == number_status::ok) CHECK(same_double(scene.value, value));
        // The photon files' numbers.
        double file_value = -7.0;
        CHECK(photon::detail::parse_number(t, file_value) == (status == number_status::ok));
        if (status == number_status::ok) CHECK(same_double(file_value, value));
        else CHECK(file_value == -7.0); // left alone
    }
}

TEST_CASE("the oracle rejects a reader without the '+' rule", "[grammar][number]") {
    // std::from_chars alone, the reader before the rule, refuses "+1", which strtod reads as 1:
    // the test above would fail for it.
    double v = 0.0;
    const char text[] = "+1";
    CHECK(std::from_chars(text, text + 2, v).ec == std::errc::invalid_argument);
    CHECK(strtod_oracle(text) == std::pair(number_status::ok, 1.0));
}

TEST_CASE("whole numbers follow the same rule, as strtoll reads them", "[grammar][number]") {
    for (const auto& t : tokens({"0", "7", "9223372036854775807", "9223372036854775808", "12a", "", "1.0"})) {
        INFO("token '" << t << "'");
        const auto [status, value] = strtoll_oracle(t);
        std::int64_t got = -7;
        CHECK(photon::detail::read_whole_number(t, got) == status);
        if (status == number_status::ok) CHECK(got == value);
    }
}

TEST_CASE("the core reader names each kind once, and each opens a block", "[grammar]") {
    const auto words = kind_words(static_cast<photon::core_scene_grammar::kinds*>(nullptr));
    CHECK(words == std::vector<std::string_view>{"camera", "light", "material", "plane", "sphere"});
    CHECK(std::set<std::string_view>(words.begin(), words.end()).size() == words.size());
    // The builder's loaders name the description type their block reads into.
    static_assert(photon::loadable_shape<photon::sphere> && photon::loadable_shape<photon::plane>);
    // Every kind word opens a block that parses (objects with a material).
    for (const auto word : words) {
        INFO(word);
        std::string text = "material m { }\n" + std::string(word) + " x { ";
        if (word != "camera" && word != "light" && word != "material") text += "material m ";
        text += "}\n";
        const auto d = photon::parse_scene(text, "t.txt");
        CHECK(d.cameras.size() + d.lights.size() + d.materials.size() + d.objects.size() == 2);
    }
}

TEST_CASE("a block kind is added by a grammar, and only its reader knows it", "[grammar]") {
    // Two grammars with one word cannot make a scene grammar (its static_assert).
    static_assert(photon::detail::distinct_kinds<photon::sphere_description, disc_description>());
    static_assert(!photon::detail::distinct_kinds<photon::sphere_description, other_sphere>());
    const auto words = kind_words(static_cast<disc_grammar::kinds*>(nullptr));
    CHECK(words ==
          std::vector<std::string_view>{"camera", "light", "material", "plane", "sphere", "disc"});

    const std::string text = "material m { }\nsphere s { material m }\n  disc d { material m radius 2 }\n";
    const auto d = photon::parse_scene<disc_grammar>(text, "t.txt");
    REQUIRE(d.objects.size() == 2);
    CHECK(d.objects[1].kind == "disc");
    CHECK(d.objects[1].name == "d");
    CHECK(d.objects[1].material == 0);
    CHECK(d.objects[1].where == photon::text_position{"t.txt", 3, 3});
    CHECK(std::get<disc_description>(d.objects[1].geometry).radius == 2.0);
    CHECK(std::get<photon::sphere_description>(d.objects[0].geometry).radius == 1.0);

    // The reader's messages list the kind, and the rules every block shares hold for it.
    CHECK(error_of([] { (void)photon::parse_scene<disc_grammar>("dsc d { }", "t.txt"); }) ==
          "t.txt:1:1: unknown block kind 'dsc' (expected camera, light, material, plane, sphere or "
          "disc)");
    CHECK(error_of([] { (void)photon::parse_scene<disc_grammar>("disc d { size 1 }", "t.txt"); }) ==
          "t.txt:1:10: unknown attribute 'size' in disc 'd' (expected material, radius or '}')");
    CHECK(error_of([] { (void)photon::parse_scene<disc_grammar>("disc d { radius 0 }", "t.txt"); }) ==
          "t.txt:1:17: expected a number > 0 after 'radius', got '0'");
    CHECK(error_of([] { (void)photon::parse_scene<disc_grammar>("disc d { }", "t.txt"); }) ==
          "t.txt:1:1: expected 'material NAME' in disc 'd' (every object needs a material)");
    CHECK(error_of([] {
              (void)photon::parse_scene<disc_grammar>(
                  "material m { } disc x { material m } sphere x { material m }", "t.txt");
          }) == "t.txt:1:45: duplicate name 'x': disc 'x' is already defined at t.txt:1:16");

    // The core reader does not know it.
    CHECK(error_of([&] { (void)photon::parse_scene(text, "t.txt"); }) ==
          "t.txt:3:3: unknown block kind 'disc' (expected camera, light, material, plane or sphere)");

    // A scene type without a loader for the kind refuses it at its block.
    using scene_sp = photon::scene<photon::sphere, photon::plane>;
    CHECK(error_of([&] { (void)photon::make_scene<scene_sp>(d); }) ==
          "t.txt:3:3: this program's scene type has no 'disc' primitive for object 'd'");
    // A description of fewer kinds builds in a scene type that has more.
    const auto core = photon::parse_scene("material m { } plane p { material m }", "t.txt");
    CHECK(photon::make_scene<scene_sp>(core).surfaces().size() == 1);
}
