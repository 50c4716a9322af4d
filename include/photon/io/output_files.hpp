#pragma once
/// \file
/// `output_files`: writes several files all or nothing. Each file is written to a temporary name
/// beside its target; `commit()` renames them all into place. If anything fails, or `commit()` is
/// never reached (an exception, an early return), the destructor removes every temporary, so a
/// failed run leaves no half-written output file behind.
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

    /// Moves every temporary into place.
    void commit() {
        for (const auto& [target, temporary] : pending_) {
            std::error_code error;
            std::filesystem::rename(temporary, target, error);
            if (error) throw std::runtime_error("cannot create " + target.string() + ": " + error.message());
        }
        pending_.clear();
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
