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
/// - a photon part: the batches it traced, one after another in the order it traced them (a
///   process may trace any batches, handed out as it comes free), each as its index (u32), its
///   splat count on each process's pixels (R x u64, in rank order), then those splats, process 0's,
///   then process 1's, ...: per splat the pixel (u32) and f Phi (3 doubles), 28 bytes a splat, in
///   photon order; so a batch is written as soon as it is traced (its log then reused: the part is
///   the only copy of a process's splats that grows with its photons). A process reads only its own
///   splats of each batch, and merges the batches of all parts in batch order (every batch in
///   exactly one part);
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
#include <type_traits>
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

/// Every process's bytes of one round, in rank order, as views (into the exchange's buffer: no
/// copy a part); what the sharded steps read.
using sppm_parts = std::span<const std::span<const std::byte>>;

/// Views of parts held as vectors (a caller with its own copies, as the tests).
[[nodiscard]] inline std::vector<std::span<const std::byte>> part_views(std::span<const std::vector<std::byte>> parts) {
    return {parts.begin(), parts.end()};
}

/// The material index of a pixel without a visible point.
inline constexpr std::uint32_t no_point = 0xffff'ffffu;

/// Appends fixed-width values to a byte buffer. The buffer's size runs ahead of what is written
/// (grown by doubling, or by `reserve`), so that a value is a memcpy and a cursor step: resizing the
/// vector at every value (zeroing its new bytes first) made an SPPM camera part's 10 values a pixel
/// cost 36 ns a pixel.
class wire_writer {
public:
    /// A writer of a new buffer.
    wire_writer() = default;
    /// A writer that starts empty in `reuse`'s memory (its bytes dropped, its capacity and size
    /// kept as room): a caller that writes a part every round hands the last round's buffer back,
    /// so the pages are not faulted in, nor zeroed, afresh.
    explicit wire_writer(std::vector<std::byte> reuse) noexcept : bytes_(std::move(reuse)) {}

    /// Appends the bytes of a trivially copyable value.
    template <class T>
    void put(const T& value) {
        static_assert(std::is_trivially_copyable_v<T>, "photon::wire_writer: values travel as their bytes");
        if (bytes_.size() - at_ < sizeof(T)) grow(sizeof(T));
        std::memcpy(bytes_.data() + at_, &value, sizeof(T));
        at_ += sizeof(T);
    }
    /// Appends a vector's three doubles.
    void put(const dvec3& v) {
        put(v.x);
        put(v.y);
        put(v.z);
    }
    /// Makes room for `n` more bytes.
    void reserve(std::size_t n) {
        if (bytes_.size() - at_ < n) bytes_.resize(at_ + n);
    }
    /// Appends `n` bytes for the caller to write, through the pointer returned (valid until the
    /// next call).
    [[nodiscard]] std::byte* extend(std::size_t n) {
        if (bytes_.size() - at_ < n) grow(n);
        return bytes_.data() + std::exchange(at_, at_ + n);
    }
    /// The bytes written (moved out).
    [[nodiscard]] std::vector<std::byte> take() noexcept {
        bytes_.resize(at_); // shrinking: no byte is written
        at_ = 0;
        return std::move(bytes_);
    }

private:
    void grow(std::size_t n) { bytes_.resize(std::max(at_ + n, 2 * bytes_.size())); }

    std::vector<std::byte> bytes_; // [0, at_) written; the rest room
    std::size_t at_ = 0;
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
    /// The next `n` bytes, as a view.
    [[nodiscard]] std::span<const std::byte> view(std::size_t n) {
        need(n);
        const auto v = bytes_.subspan(at_, n);
        at_ += n;
        return v;
    }
    /// The bytes not read yet.
    [[nodiscard]] std::size_t left() const noexcept { return bytes_.size() - at_; }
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

/// Reading a splat as a photon part holds it (28 bytes from `at`, no padding: the pixel, then f Phi).
struct wire_splat {
    /// The pixel.
    [[nodiscard]] static std::uint32_t pixel_at(const std::byte* at) noexcept {
        std::uint32_t pixel;
        std::memcpy(&pixel, at, sizeof pixel);
        return pixel;
    }
    /// f Phi.
    [[nodiscard]] static dvec3 value_at(const std::byte* at) noexcept {
        double v[3];
        std::memcpy(v, at + sizeof(std::uint32_t), sizeof v);
        return {v[0], v[1], v[2]};
    }
};

/// A batch's log in a sharded iteration: split by owner (see `encode_splats`). A type of its own,
/// so that the photon walk into it is a function of its own too: sharing one with `photon_pass`'s
/// logs, the walk has two callers and g++ 12 no longer inlines it into either (3 % more
/// instructions in a 2-rank SPPM run, callgrind).
class sppm_owner_log : public sppm_split_log {
public:
    using sppm_split_log::sppm_split_log;
};

/// One batch's splats on one owner's pixels, as a photon part holds them: `splats.size() /
/// splat_wire_bytes` wire splats (see `wire_splat`), in photon order.
struct sppm_batch_splats {
    std::uint32_t batch = 0;            ///< the batch's index in its iteration
    std::span<const std::byte> splats;  ///< into the part's bytes
};

/// What an owner reads of a photon part: its splats, batch by batch (views into the part: the
/// part's bytes must outlive it).
struct sppm_decoded_part {
    std::vector<sppm_batch_splats> batches; ///< in the part's order
};

/// Appends batch `batch` of the iteration, traced into `log` (split by owner as it was traced:
/// part r holds owner r's pixels), to a photon part being written into `out` (see the file
/// comment). The logs keep `sppm_splat`s, converted here: logging the 28 wire bytes instead took
/// 7.3 ns a splat against 2.1 (a loop of pushes on this machine), in the photon stage's inner loop.
inline void encode_batch(std::uint32_t batch, const sppm_owner_log& log, std::size_t owners, wire_writer& out) {
    if (log.parts() != owners) throw std::logic_error("sppm: a photon log not split by owner");
    std::byte* at = out.extend(sizeof batch + owners * sizeof(std::uint64_t) + log.size() * splat_wire_bytes);
    const auto put = [&at](const void* from, std::size_t n) {
        std::memcpy(at, from, n);
        at += n;
    };
    put(&batch, sizeof batch);
    for (std::size_t r = 0; r < owners; ++r) {
        const std::uint64_t count = log.part(r).size();
        put(&count, sizeof count);
    }
    for (std::size_t r = 0; r < owners; ++r)
        for (const sppm_splat& s : log.part(r)) {
            const double v[3] = {s.value.x, s.value.y, s.value.z};
            put(&s.pixel, sizeof s.pixel);
            put(v, sizeof v);
        }
}

/// Owner `rank`'s splats in a photon part (the owners' pixel `bounds`: owner r's are [bounds[r],
/// bounds[r + 1])), batch by batch: each batch index checked to be below `batch_count` (that no
/// batch is in two parts, or twice in one, is the caller's check), each of the owner's pixels to
/// be its own; the other owners' splats are skipped (their sizes checked, so that the part ends
/// where its last batch does), into `out` (its memory reused: an owner decodes a part every round).
inline void decode_splats(std::span<const std::byte> part, std::span<const std::size_t> bounds, unsigned rank,
                          std::size_t batch_count, const std::string& what, sppm_decoded_part& out) {
    wire_reader r(part, what);
    if (bounds.size() < 2 || rank + 1 >= bounds.size()) throw std::logic_error("sppm: decode_splats for an owner past the bounds");
    const std::size_t owners = bounds.size() - 1;
    const std::size_t most = part.size() / splat_wire_bytes; // no count can claim more splats than the part holds
    out.batches.clear();
    while (r.left() > 0) {
        const auto b = r.get<std::uint32_t>();
        if (b >= batch_count) r.fail("batch " + std::to_string(b) + " out of range");
        if (out.batches.size() >= batch_count) r.fail("more batches than the iteration's " + std::to_string(batch_count));
        std::uint64_t before = 0, mine = 0, splats = 0;
        for (std::size_t o = 0; o < owners; ++o) {
            const auto c = r.get<std::uint64_t>();
            if (c > most || (splats += c) > most) r.fail("claims " + std::to_string(c) + " splats");
            if (o < rank) before += c;
            if (o == rank) mine = c;
        }
        r.skip(std::size_t(before) * splat_wire_bytes);
        const std::span<const std::byte> own = r.view(std::size_t(mine) * splat_wire_bytes);
        r.skip(std::size_t(splats - before - mine) * splat_wire_bytes);
        // Every pixel the owner's: the merge adds them unchecked.
        for (std::size_t at = 0; at < own.size(); at += splat_wire_bytes)
            if (const std::uint32_t pixel = wire_splat::pixel_at(own.data() + at); pixel < bounds[rank] || pixel >= bounds[rank + 1])
                r.fail("pixel " + std::to_string(pixel) + " out of [" + std::to_string(bounds[rank]) + ", " +
                       std::to_string(bounds[rank + 1]) + ")");
        out.batches.push_back({b, own});
    }
}

} // namespace photon
