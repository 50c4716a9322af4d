#pragma once
/// \file
/// `output_files`: writes several files all or nothing. Each file is written to a temporary name
/// (`NAME.partial`) beside its target; `commit()` renames them all into place, setting aside the
/// files they replace until every rename has worked and putting them back if one fails. If
/// anything fails, or `commit()` is never reached (an exception, an early return), the destructor
/// removes every temporary, so a failed run leaves no half-written output file behind. A target
/// that is a folder or anything but a regular file is refused before anything moves.
/// `write_all` writes several temporaries at once on several threads (each file on one thread,
/// its pieces end to end): the bytes of every file are those of writing its pieces in order. A
/// piece is either bytes made before or a maker called while its file is written, into a buffer
/// the writing thread reuses (for bytes cheaper to make again for each file than to keep: binary
/// records, whose fresh buffers would cost more in page faults than the packing does).
#include <photon/core/parallel.hpp>

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <span>
#include <utility>
#include <vector>

namespace photon {

/// A set of output files written together.
class output_files {
public:
    output_files() = default;
    output_files(const output_files&) = delete;
    output_files& operator=(const output_files&) = delete;
    ~output_files() { discard(); }

    /// Writes a piece's bytes at its argument (room for `piece::most` bytes); returns their end.
    using maker = std::function<char*(char*)>;

    /// A piece of a file: `bytes`, or, if `make` is set, what `make` writes (at most `most` bytes).
    struct piece {
        std::string_view bytes{}; ///< the bytes (when `make` is empty)
        std::size_t most = 0;     ///< `make`: the most bytes it writes
        maker make{};             ///< makes the bytes while the file is written (called once a file)
        [[nodiscard]] std::size_t size_hint() const noexcept { return make ? most : bytes.size(); }
    };

    /// One file to write: its target and its bytes, as pieces written end to end.
    struct contents {
        std::filesystem::path target; ///< where the file goes on commit
        std::vector<piece> pieces;    ///< its bytes, in order
    };

    /// Writes `bytes` to a temporary file for `target`. Throws `std::runtime_error` on failure.
    void write(const std::filesystem::path& target, std::string_view bytes) {
        write(target, std::span<const std::string_view>(&bytes, 1));
    }

    /// Writes `pieces` end to end to a temporary file for `target`.
    void write(const std::filesystem::path& target, std::span<const std::string_view> pieces) {
        std::vector<piece> all;
        for (const auto bytes : pieces) all.push_back({.bytes = bytes});
        write_temporary(add_pending(target), all);
    }

    /// Writes every file of `files` to its temporary, on up to `threads` threads (0: all), the
    /// largest first. Every temporary is registered before any is written, so a failure on any
    /// thread leaves none behind. Throws the first failure after every thread has stopped.
    void write_all(std::span<const contents> files, unsigned threads) {
        std::vector<std::filesystem::path> temporaries;
        for (const auto& f : files) temporaries.push_back(add_pending(f.target));
        std::vector<std::size_t> order(files.size());
        std::vector<std::size_t> bytes(files.size(), 0);
        for (std::size_t i = 0; i < files.size(); ++i) {
            order[i] = i;
            for (const auto& p : files[i].pieces) bytes[i] += p.size_hint();
        }
        // Largest first: on two threads the big file runs beside all the small ones.
        std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return bytes[a] > bytes[b]; });
        parallel_for(files.size(), threads, 1, [&](std::size_t begin, std::size_t end) {
            for (std::size_t k = begin; k < end; ++k)
                write_temporary(temporaries[order[k]], files[order[k]].pieces);
        });
    }

    /// Moves every temporary into place, all or nothing: a file that was already there is first
    /// set aside, and if any rename fails every target is put back as it was.
    void commit() {
        std::vector<std::pair<std::filesystem::path, std::filesystem::path>> set_aside, placed;
        const auto roll_back = [&]() noexcept {
            std::error_code ignored;
            for (const auto& target : placed) std::filesystem::remove(target.first, ignored);
            for (const auto& [target, backup] : set_aside) std::filesystem::rename(backup, target, ignored);
        };
        for (const auto& entry : pending_) {
            std::error_code error;
            const auto status = std::filesystem::symlink_status(entry.first, error);
            if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
                throw std::runtime_error("cannot create " + entry.first.string() +
                                         ": something other than a file is in the way");
        }
        for (const auto& [target, temporary] : pending_) {
            std::error_code error;
            if (std::filesystem::exists(target, error)) {
                std::filesystem::path backup = target;
                backup += ".previous";
                std::filesystem::rename(target, backup, error);
                if (error) {
                    roll_back();
                    throw std::runtime_error("cannot replace " + target.string() + ": " + error.message());
                }
                set_aside.emplace_back(target, backup);
            }
            std::filesystem::rename(temporary, target, error);
            if (error) {
                roll_back();
                throw std::runtime_error("cannot create " + target.string() + ": " + error.message());
            }
            placed.emplace_back(target, temporary);
        }
        pending_.clear();
        for (const auto& entry : set_aside) {
            std::error_code ignored;
            std::filesystem::remove(entry.second, ignored);
        }
    }

    /// Removes every temporary not yet committed.
    void discard() noexcept {
        for (const auto& entry : pending_) {
            std::error_code ignored;
            std::filesystem::remove(entry.second, ignored);
        }
        pending_.clear();
    }

private:
    std::filesystem::path add_pending(const std::filesystem::path& target) {
        std::filesystem::path temporary = target;
        temporary += ".partial";
        pending_.emplace_back(target, temporary);
        return temporary;
    }

    static void write_temporary(const std::filesystem::path& temporary, std::span<const piece> pieces) {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        if (!out) throw std::runtime_error("cannot write " + temporary.string());
        std::unique_ptr<char[]> buffer; // the made pieces', reused: its pages are faulted in once
        std::size_t capacity = 0;
        for (const auto& p : pieces) {
            std::string_view bytes = p.bytes;
            if (p.make) {
                if (p.most > capacity) {
                    buffer = std::make_unique_for_overwrite<char[]>(p.most);
                    capacity = p.most;
                }
                bytes = std::string_view(buffer.get(), static_cast<std::size_t>(p.make(buffer.get()) - buffer.get()));
            }
            if (!bytes.empty()) out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        }
        out.close();
        if (!out) throw std::runtime_error("cannot write " + temporary.string());
    }

    std::vector<std::pair<std::filesystem::path, std::filesystem::path>> pending_;
};

} // namespace photon
