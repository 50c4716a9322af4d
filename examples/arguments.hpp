#pragma once
// Argument checks shared by the example programs (photon-shoot, photon-maps, photon-render), so
// that each program refuses a bad value the same way, before any work, with the option named.
#include <CLI/CLI.hpp>

#include <charconv>
#include <cstdint>
#include <string>
#include <system_error>

namespace photon::examples {

/// A whole decimal number from 0 to `most`, checked on the text before CLI11 converts it: CLI11
/// alone wraps `-1` into an unsigned (seed 18446744073709551615), reads `0x10` as 16, saturates
/// what overflows and takes '' as 0.
inline CLI::Validator whole_number(std::uint64_t most) {
    return CLI::Validator(
        [most](std::string& text) -> std::string {
            std::uint64_t value = 0;
            const char* const end = text.data() + text.size();
            const auto [ptr, ec] = std::from_chars(text.data(), end, value);
            const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
            if (!digits || ec != std::errc{} || ptr != end || value > most)
                return "expected a whole number from 0 to " + std::to_string(most) + ", got '" + text + "'";
            return {};
        },
        "0.." + std::to_string(most), "whole number");
}

} // namespace photon::examples
