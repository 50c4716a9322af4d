// Deposit files: what is written reads back to the same bits, and a malformed line is reported
// at its file, line and column.
#include <photon/io/deposit_file.hpp>
#include <photon/random/pcg32.hpp>

#include <catch2/catch.hpp>

#include <string>
#include <vector>

TEST_CASE("a deposit file reads back bit for bit", "[deposit_file]") {
    photon::pcg32 rng(77);
    INFO("seed 77");
    std::vector<photon::deposit> v(500);
    for (auto& d : v) {
        d.position = {rng.uniform() * 1e3 - 500, rng.uniform() * 1e-7, -rng.uniform()};
        d.direction = glm::vec3(float(rng.uniform()), -float(rng.uniform()), float(rng.uniform()) * 1e-30f);
        d.normal = glm::vec3(0, 1, 0);
        d.power = glm::vec3(float(rng.uniform()) * 1e-9f, 0.0f, 3.0f);
        d.surface = std::uint32_t(rng.uniform() * 1e9);
        d.bounces = std::uint16_t(rng.uniform() * 65535);
        d.specular_path = rng.uniform() < 0.5;
    }
    const std::string text = photon::deposit_text(v);
    CHECK(text.rfind(std::string(photon::deposit_file_header) + "\n", 0) == 0);
    CHECK(photon::parse_deposits(text, "t.txt") == v);
    CHECK(photon::parse_deposits(photon::deposit_text({}), "empty.txt").empty());
}

TEST_CASE("a malformed deposit line names its place", "[deposit_file]") {
    const std::string head = std::string(photon::deposit_file_header) + "\n";
    const std::string good = "1 2 3 0 -1 0 0 1 0 0.5 0.5 0.5 4 2 1\n";
    const auto message = [&](const std::string& text) {
        try {
            (void)photon::parse_deposits(text, "m.txt");
        } catch (const photon::parse_error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    CHECK(message(head + good + "1 2 3 0 -1 0 0 1 0 0.5 0.5\n") ==
          "m.txt:3:27: expected 15 numbers 'x y z dx dy dz nx ny nz r g b surface bounces specular', got 11");
    CHECK(message(head + "1 2 nan 0 -1 0 0 1 0 0.5 0.5 0.5 4 2 1\n") == "m.txt:2:5: expected a finite number for z, got 'nan'");
    CHECK(message(head + "1 2 3 0 -1 0 0 1 0 0.5 0.5 0.5 -4 2 1\n") ==
          "m.txt:2:32: expected a non-negative integer for surface, got '-4'");
    CHECK(message(head + "1 2 3 0 -1 0 0 1 0 0.5 0.5 0.5 4 2 yes\n") == "m.txt:2:36: expected 0 or 1 for specular, got 'yes'");
    CHECK(message(head + good.substr(0, good.size() - 1) + " 9\n") ==
          "m.txt:2:38: expected the end of the line after 15 numbers, got '9'");
    CHECK(message(head + good) == "no error");
}
