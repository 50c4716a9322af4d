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

/// Parses the whole of `text` as a number (one leading '+' allowed, as the scene reader allows
/// it, but not `+-` or `++`). False if it is not one or does not fit V.
template <class V>
    requires std::floating_point<V> || std::integral<V>
[[nodiscard]] bool parse_number(std::string_view text, V& out) noexcept {
    if (!text.empty() && text.front() == '+') {
        text.remove_prefix(1);
        if (!text.empty() && (text.front() == '+' || text.front() == '-')) return false;
    }
    if (text.empty()) return false;
    const auto result = std::from_chars(text.data(), text.data() + text.size(), out);
    return result.ec == std::errc{} && result.ptr == text.data() + text.size();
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
