#pragma once
/// \file
/// SPPM's pieces as bytes, for running one iteration on R processes (render/sppm.hpp, "Sharded";
/// rendering-notes, "Past one machine"). Conventions:
/// - a share is rank r of R taking the contiguous items [floor(n r / R), floor(n (r + 1) / R)) of n
///   (camera rows, photon batches): in rank order the shares are the items in order;
/// - bytes are the host's (memcpy of IEEE doubles and fixed-width integers): every process of a run
///   is the same program on the same architecture, so a double arrives with its bits;
/// - a process owns the pixels of its camera rows: it alone adds their Ld, merges their splats and
///   updates their N, r, tau (its pixels' beta and Ld never travel);
/// - a camera part: the first pixel and pixel count (u64 each), then per pixel a u32 material index
///   (`no_point`: no visible point, nothing follows) and position, normal, wo and the pixel's
///   current radius (10 doubles, what the other processes' photons need): 84 bytes a pixel that has
///   a visible point, 4 one that has none;
/// - a photon part: per process r in rank order, a section of the splats on r's pixels: its splat
///   count (u64), then per splat the pixel (u32) and f Phi (3 doubles): 28 bytes a splat, in the
///   part's photon order; a process reads only its own section of each part;
/// - a state part (once, before the image is written): the first pixel and count (u64 each), then
///   per own pixel Ld, tau, r, N (8 doubles, 64 bytes);
/// - a decoder checks sizes and indices and throws `std::runtime_error` on a malformed part.
#include <photon/math/vec.hpp>
#include <photon/render/sppm_events.hpp>
#include <photon/trace/batch_sharing.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace photon {

/// This process's place among the processes sharing an SPPM run.
struct sppm_share {
    unsigned rank = 0;  ///< this process, 0 .. ranks - 1
    unsigned ranks = 1; ///< processes sharing the run
};

/// The contiguous items [begin, end) of n that share `s` takes (see the file comment): the
/// photon passes' rule (`share_begin`, trace/batch_sharing.hpp).
[[nodiscard]] constexpr std::pair<std::size_t, std::size_t> share_range(std::size_t n, sppm_share s) noexcept {
    const unsigned ranks = s.ranks == 0 ? 1 : s.ranks;
    return {share_begin(n, s.rank, ranks), share_begin(n, s.rank + 1, ranks)};
}

/// The material index of a pixel without a visible point.
inline constexpr std::uint32_t no_point = 0xffff'ffffu;

/// Appends fixed-width values to a byte buffer.
class wire_writer {
public:
    /// Appends the bytes of a trivially copyable value.
    template <class T>
    void put(const T& value) {
        const std::size_t at = bytes_.size();
        bytes_.resize(at + sizeof(T));
        std::memcpy(bytes_.data() + at, &value, sizeof(T));
    }
    /// Appends a vector's three doubles.
    void put(const dvec3& v) {
        put(v.x);
        put(v.y);
        put(v.z);
    }
    /// Reserves room for `n` more bytes.
    void reserve(std::size_t n) { bytes_.reserve(bytes_.size() + n); }
    /// The bytes so far (moved out).
    [[nodiscard]] std::vector<std::byte> take() noexcept { return std::move(bytes_); }

private:
    std::vector<std::byte> bytes_;
};

/// Reads fixed-width values from bytes, throwing on a short part.
class wire_reader {
public:
    /// A reader of `bytes`; `what` names the part in errors.
    wire_reader(std::span<const std::byte> bytes, std::string what) : bytes_(bytes), what_(std::move(what)) {}

    /// The next value.
    template <class T>
    [[nodiscard]] T get() {
        need(sizeof(T));
        T value;
        std::memcpy(&value, bytes_.data() + at_, sizeof(T));
        at_ += sizeof(T);
        return value;
    }
    /// The next three doubles.
    [[nodiscard]] dvec3 get_vec() {
        const double x = get<double>(), y = get<double>(), z = get<double>();
        return {x, y, z};
    }
    /// Skips `n` bytes.
    void skip(std::size_t n) {
        need(n);
        at_ += n;
    }
    /// Throws unless every byte was read.
    void finish() const {
        if (at_ != bytes_.size()) fail(std::to_string(bytes_.size() - at_) + " bytes left over");
    }
    /// Throws a malformed-part error saying `why`.
    [[noreturn]] void fail(const std::string& why) const {
        throw std::runtime_error("sppm: malformed " + what_ + ": " + why);
    }

private:
    void need(std::size_t n) const {
        if (bytes_.size() - at_ < n) fail("ends early (" + std::to_string(bytes_.size()) + " bytes)");
    }
    std::span<const std::byte> bytes_;
    std::string what_;
    std::size_t at_ = 0;
};

/// Bytes a splat takes on the wire.
inline constexpr std::size_t splat_wire_bytes = sizeof(std::uint32_t) + 3 * sizeof(double);
/// Bytes a pixel with a visible point takes in a camera part.
inline constexpr std::size_t camera_wire_bytes = sizeof(std::uint32_t) + 10 * sizeof(double);
/// Bytes a pixel takes in a state part.
inline constexpr std::size_t state_wire_bytes = 8 * sizeof(double);

/// The photon part of splat logs (in order): for each owner r (pixels [bounds[r], bounds[r + 1])),
/// in rank order, a section of its splats, concatenated in log order.
[[nodiscard]] inline std::vector<std::byte> encode_splats(std::span<const std::vector<sppm_splat>> logs,
                                                          std::span<const std::size_t> bounds) {
    const std::size_t owners = bounds.size() - 1;
    std::vector<std::uint64_t> count(owners, 0);
    std::size_t all = 0;
    for (const auto& log : logs)
        for (const sppm_splat& s : log) {
            ++count[std::size_t(std::upper_bound(bounds.begin() + 1, bounds.end() - 1, std::size_t(s.pixel)) - (bounds.begin() + 1))];
            ++all;
        }
    // Each splat written straight into its section: the sections' offsets from their counts.
    std::vector<std::byte> out(owners * sizeof(std::uint64_t) + all * splat_wire_bytes);
    std::vector<std::size_t> at(owners);
    std::size_t offset = 0;
    for (std::size_t r = 0; r < owners; ++r) {
        std::memcpy(out.data() + offset, &count[r], sizeof count[r]);
        at[r] = offset + sizeof count[r];
        offset = at[r] + std::size_t(count[r]) * splat_wire_bytes;
    }
    for (const auto& log : logs)
        for (const sppm_splat& s : log) {
            const auto r = std::size_t(std::upper_bound(bounds.begin() + 1, bounds.end() - 1, std::size_t(s.pixel)) - (bounds.begin() + 1));
            std::byte* to = out.data() + at[r];
            std::memcpy(to, &s.pixel, sizeof s.pixel);
            const double v[3] = {s.value.x, s.value.y, s.value.z};
            std::memcpy(to + sizeof s.pixel, v, sizeof v);
            at[r] += splat_wire_bytes;
        }
    return out;
}

/// The splats of owner `rank`'s section of a photon part (the owners' pixel `bounds` as in
/// `encode_splats`), each pixel checked to be the owner's; the other sections are skipped (their
/// sizes checked, so that the part ends where its last section does).
[[nodiscard]] inline std::vector<sppm_splat> decode_splats(std::span<const std::byte> part, std::span<const std::size_t> bounds,
                                                           unsigned rank, const std::string& what) {
    wire_reader r(part, what);
    std::vector<sppm_splat> out;
    for (std::size_t owner = 0; owner + 1 < bounds.size(); ++owner) {
        const auto count = r.get<std::uint64_t>();
        if (count > part.size() / splat_wire_bytes) r.fail("claims " + std::to_string(count) + " splats");
        if (owner != rank) {
            r.skip(std::size_t(count) * splat_wire_bytes);
            continue;
        }
        out.resize(static_cast<std::size_t>(count));
        for (sppm_splat& s : out) {
            s.pixel = r.get<std::uint32_t>();
            if (s.pixel < bounds[owner] || s.pixel >= bounds[owner + 1])
                r.fail("pixel " + std::to_string(s.pixel) + " out of [" + std::to_string(bounds[owner]) + ", " +
                       std::to_string(bounds[owner + 1]) + ")");
            s.value = r.get_vec();
        }
    }
    r.finish();
    return out;
}

} // namespace photon
