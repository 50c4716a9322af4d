#pragma once
/// \file
/// Shortest round-trip number formatting (`std::to_chars`) and strict parsing (`std::from_chars`)
/// shared by the photon stream operators and the photon files.
#include <charconv>
#include <concepts>
#include <cstddef>
#include <istream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace photon::detail {

/// A growable character buffer that numbers are appended to with `to_chars`.
class char_buffer {
public:
    /// Appends the shortest decimal form of v that reads back to v (integers as they are).
    template <class V>
        requires std::floating_point<V> || std::integral<V>
    char_buffer& number(V v) {
        constexpr std::size_t room = 32; // a double's shortest form is at most 24 characters
        const std::size_t old = bytes_.size();
        bytes_.resize(old + room);
        const auto result = std::to_chars(bytes_.data() + old, bytes_.data() + old + room, v);
        bytes_.resize(static_cast<std::size_t>(result.ptr - bytes_.data()));
        return *this;
    }
    /// Appends one character.
    char_buffer& put(char c) {
        bytes_.push_back(c);
        return *this;
    }
    [[nodiscard]] const char* data() const noexcept { return bytes_.data(); }
    [[nodiscard]] std::size_t size() const noexcept { return bytes_.size(); }
    void clear() noexcept { bytes_.clear(); }
    void reserve(std::size_t n) { bytes_.reserve(n); }

private:
    std::vector<char> bytes_;
};

/// How a whole text reads as a number.
enum class number_status {
    ok,           ///< a number (for floating point possibly NaN or infinite: `nan`, `inf`)
    not_a_number, ///< not a number, or not all of the text is one
    out_of_range, ///< a number that the type cannot hold (`1e999`, `1e-400` for double)
};

/// Reads the whole of `text` as a decimal number into `out` (left alone unless `ok`). The one home
/// of the leading-'+' rule shared by the scene reader and the photon files: `std::from_chars`
/// does not accept a '+', so one is removed here (but not two, nor `+-`).
template <class V>
    requires std::floating_point<V> || std::integral<V>
[[nodiscard]] number_status read_whole_number(std::string_view text, V& out) noexcept {
    if (!text.empty() && text.front() == '+') {
        text.remove_prefix(1);
        if (!text.empty() && (text.front() == '+' || text.front() == '-'))
            return number_status::not_a_number;
    }
    if (text.empty()) return number_status::not_a_number;
    const char* const end = text.data() + text.size();
    V value{};
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (ec == std::errc::invalid_argument || ptr != end) return number_status::not_a_number;
    if (ec == std::errc::result_out_of_range) return number_status::out_of_range;
    out = value;
    return number_status::ok;
}

/// Parses the whole of `text` as a number (`read_whole_number`'s rules). False if it is not one
/// or does not fit V.
template <class V>
    requires std::floating_point<V> || std::integral<V>
[[nodiscard]] bool parse_number(std::string_view text, V& out) noexcept {
    return read_whole_number(text, out) == number_status::ok;
}

/// Reads one whitespace-delimited token from `in` and parses it; sets failbit if it is not a number.
template <class V>
bool read_number(std::istream& in, V& out) {
    std::string token;
    if (!(in >> token)) return false;
    if (!parse_number(token, out)) {
        in.setstate(std::ios::failbit);
        return false;
    }
    return true;
}

} // namespace photon::detail
