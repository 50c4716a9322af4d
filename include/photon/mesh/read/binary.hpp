#pragma once
/// \file
/// Fixed-size numbers out of a binary mesh file's bytes (binary STL, binary PLY), in either byte
/// order, without alignment or aliasing assumptions (std::memcpy). The caller checks that the
/// bytes are there before it reads them: nothing here reads past `size()`.
#include <bit>
#include <cstdint>
#include <cstring>
#include <string_view>

namespace photon::detail {

/// Byte order of a binary file.
enum class byte_order { little, big };

/// Reads a T stored in `order` at `p` (T an arithmetic type of 1, 2, 4 or 8 bytes).
template <class T>
[[nodiscard]] T load_bytes(const char* p, byte_order order) noexcept {
    unsigned char b[sizeof(T)];
    std::memcpy(b, p, sizeof(T));
    const bool host_little = std::endian::native == std::endian::little;
    if ((order == byte_order::little) != host_little)
        for (std::size_t i = 0; i < sizeof(T) / 2; ++i) {
            const unsigned char c = b[i];
            b[i] = b[sizeof(T) - 1 - i];
            b[sizeof(T) - 1 - i] = c;
        }
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
}

} // namespace photon::detail
