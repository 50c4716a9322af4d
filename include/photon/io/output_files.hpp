#pragma once
/// \file
/// `output_files`: writes several files all or nothing. Each file is written to a temporary name
/// (`NAME.partial`) beside its target; `commit()` renames them all into place, setting aside the
/// files they replace until every rename has worked and putting them back if one fails. If
/// anything fails, or `commit()` is never reached (an exception, an early return), the destructor
/// removes every temporary, so a failed run leaves no half-written output file behind. A target
/// that is a folder or anything but a regular file is refused before anything moves.
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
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

    /// Writes `bytes` to a temporary file for `target`. Throws `std::runtime_error` on failure.
    void write(const std::filesystem::path& target, std::string_view bytes) {
        std::filesystem::path temporary = target;
        temporary += ".partial";
        pending_.emplace_back(target, temporary);
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        if (!out) throw std::runtime_error("cannot write " + temporary.string());
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        out.close();
        if (!out) throw std::runtime_error("cannot write " + temporary.string());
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
    std::vector<std::pair<std::filesystem::path, std::filesystem::path>> pending_;
};

} // namespace photon
