// The scene grammar's table and its one number rule: every block kind of photon::block_kinds is
// readable and named once; the leading-'+' rule is written once (detail::read_whole_number) and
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
#include <string>
#include <system_error>
#include <tuple>
#include <utility>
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
                  "every kind of photon::block_kinds satisfies photon::readable_block");
    return {photon::block_grammar<K>::kind...};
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

TEST_CASE("block_kinds names each kind once, and every object kind is one of them", "[grammar]") {
    const auto words = kind_words(static_cast<photon::block_kinds*>(nullptr));
    CHECK(std::set<std::string_view>(words.begin(), words.end()).size() == words.size());
    // The builder's loaders name the description type their block reads into.
    static_assert(photon::loadable_shape<photon::sphere> && photon::loadable_shape<photon::plane>);
    // Every kind word opens a block that parses (objects with a material; mesh with its file).
    for (const auto word : words) {
        INFO(word);
        std::string text = "material m { }\n" + std::string(word) + " x { ";
        if (word != "camera" && word != "light" && word != "material") text += "material m ";
        if (word == "mesh") text += "file a.off ";
        text += "}\n";
        const auto d = photon::parse_scene(text, "t.txt");
        CHECK(d.cameras.size() + d.lights.size() + d.materials.size() + d.objects.size() == 2);
    }
}
